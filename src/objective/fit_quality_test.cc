#include "mbtrack/objective/fit_quality.h"

#include <gtest/gtest.h>

namespace mbtrack {
namespace {

// A 20 x 20 observation: hand pixels with depth 500 mm in the box [4, 16) x [4, 16).
struct Scene {
  RenderedImages rendered{Image<float>(20, 20, 0.0f), Image<std::uint8_t>(20, 20, 0)};
  Image<float> depth{20, 20, 0.0f};
  Image<std::uint8_t> skin{20, 20, 0};
  std::array<std::uint8_t, 256> parts{};

  Scene() {
    for (int y = 4; y < 16; ++y) {
      for (int x = 4; x < 16; ++x) {
        depth(x, y) = 500;
        skin(x, y) = 1;
      }
    }
    parts[1] = 1;  // label 1 is part 0; label 2 is not a part (an object)
  }
  void Render(int x0, int x1, int y0, int y1, float z, std::uint8_t label = 1) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        rendered.depth_mm(x, y) = z;
        rendered.labels(x, y) = label;
      }
    }
  }
  FitQuality Measure() const { return MeasureFit(rendered, depth, skin, parts, 1, 40.0); }
};

TEST(FitQuality, CountsExplainedConfirmedAndTheResidual) {
  Scene s;
  s.Render(4, 16, 4, 16, 510);   // covers the hand exactly, 10 mm behind
  s.Render(16, 18, 4, 16, 510);  // and two columns of background
  const FitQuality q = s.Measure();
  EXPECT_EQ(q.observed_pixels, 144);
  EXPECT_EQ(q.explained_pixels, 144);
  EXPECT_DOUBLE_EQ(q.explained(), 1.0);
  EXPECT_EQ(q.parts[0].visible_pixels, 144 + 24);
  EXPECT_EQ(q.parts[0].matched_pixels, 144);
  EXPECT_NEAR(q.parts[0].precision(), 144.0 / 168, 1e-12);
  EXPECT_NEAR(q.depth_residual_mm, 10.0, 1e-9);
  EXPECT_EQ(q.unexplained_core, 0);
  EXPECT_EQ(JudgeFit(q, FitVerdictOptions{}), FitVerdict::kGood);
}

TEST(FitQuality, DepthBeyondTheClampIsNotExplained) {
  Scene s;
  s.Render(4, 16, 4, 16, 560);  // 60 mm off: nothing agrees
  const FitQuality q = s.Measure();
  EXPECT_EQ(q.explained_pixels, 0);
  EXPECT_EQ(q.parts[0].matched_pixels, 0);
  EXPECT_EQ(JudgeFit(q, FitVerdictOptions{}), FitVerdict::kBad);
}

TEST(FitQuality, EdgeSliversAreNotACoreButAMissedFingerIs) {
  Scene s;
  // The model misses a one-pixel border on every side: 44 pixels unexplained, no core.
  s.Render(5, 15, 5, 15, 500);
  FitQuality q = s.Measure();
  EXPECT_EQ(q.observed_pixels - q.explained_pixels, 44);
  EXPECT_EQ(q.unexplained_core, 0);
  // A 4 x 12 strip unexplained (a missed finger): its interior 2 x 10 is the core.
  Scene finger;
  finger.Render(4, 12, 4, 16, 500);
  q = finger.Measure();
  EXPECT_EQ(q.observed_pixels - q.explained_pixels, 48);
  EXPECT_EQ(q.unexplained_core, 2 * 10);
  EXPECT_NEAR(q.unexplained_core_fraction(), 20.0 / 144, 1e-12);
  FitVerdictOptions o;
  EXPECT_EQ(JudgeFit(q, o), FitVerdict::kSuspect);
  o.max_unexplained_core = 0.2;
  EXPECT_EQ(JudgeFit(q, o), FitVerdict::kGood);
  o.min_explained = 0.7;  // 96 of 144 explained
  EXPECT_EQ(JudgeFit(q, o), FitVerdict::kBad);
}

TEST(FitQuality, PixelsOfOtherLabelsExplainNothing) {
  Scene s;
  s.Render(4, 16, 4, 16, 500, 2);  // an object in front of everything
  const FitQuality q = s.Measure();
  EXPECT_EQ(q.explained_pixels, 0);
  EXPECT_EQ(q.unexplained_skin, 144);
  EXPECT_EQ(q.parts[0].visible_pixels, 0);
  // The hidden part is judged by the skin left unexplained.
  EXPECT_FALSE(PartVerified(q, 0, FitVerdictOptions{}));
}

TEST(FitQuality, SkinWithoutDepthConfirmsButIsNotCountedAsObserved) {
  Scene s;
  for (int y = 4; y < 16; ++y) s.depth(4, y) = 0;  // a column of skin without depth
  s.Render(4, 16, 4, 16, 500);
  const FitQuality q = s.Measure();
  EXPECT_EQ(q.observed_pixels, 132);
  EXPECT_EQ(q.observed_skin, 144);
  EXPECT_EQ(q.parts[0].matched_pixels, 144);
}

TEST(FitQuality, RejectsMismatchedSizesAndInvalidOptions) {
  Scene s;
  const Image<float> small(10, 10, 0.0f);
  EXPECT_THROW(MeasureFit(s.rendered, small, s.skin, s.parts, 1, 40.0), std::invalid_argument);
  FitVerdictOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.min_explained = 2;
  EXPECT_FALSE(o.Validate().empty());
  o = {};
  o.max_unexplained_core = -0.1;
  EXPECT_FALSE(o.Validate().empty());
}

}  // namespace
}  // namespace mbtrack
