#include "mbtrack/observe/skin_model.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace mbtrack {
namespace {

Rgb8 Scaled(const Rgb8& c, double k) {
  Rgb8 out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<std::uint8_t>(std::min(255.0, c[i] * k));
  return out;
}

// Typical skin tones from light to dark (Fitzpatrick types I-VI, sRGB of lit skin).
const Rgb8 kSkinTones[] = {{241, 194, 167}, {224, 172, 138}, {198, 134, 99}, {141, 85, 54}, {92, 58, 40}};

TEST(SkinModel, ChrominanceIsIntensityNormalised) {
  const auto grey = Chrominance({100, 100, 100});
  EXPECT_NEAR(grey[0], 128.0f, 1e-3);
  EXPECT_NEAR(grey[1], 128.0f, 1e-3);
  // Halving the intensity of a mid-luma colour leaves its chrominance unchanged.
  const auto a = Chrominance({224, 172, 138});
  const auto b = Chrominance({112, 86, 69});
  EXPECT_NEAR(a[0], b[0], 0.5f);
  EXPECT_NEAR(a[1], b[1], 0.5f);
  // Plain BT.601 at the reference luma: pure red has Cr = 128 + 0.5 * 255 * gain.
  EXPECT_GT(Chrominance({255, 0, 0})[1], 200.0f);
  EXPECT_NEAR(Luma({255, 255, 255}), 255.0f, 1e-3);
}

TEST(SkinModel, BayesRuleOnHandMadeHistograms) {
  SkinHistograms h = SkinHistograms::Empty(2);
  // Bin 0 (Cb < 128, Cr < 128): 30 skin, 10 non-skin; bin 3 (both >= 128): 10 skin, 50 non-skin.
  h.skin = {30, 0, 0, 10};
  h.nonskin = {10, 0, 0, 50};
  const SkinModel m(h, 0.4);
  // P(c|s) = 0.75, P(c|n) = 1/6: 0.75 * 0.4 / (0.75 * 0.4 + 1/6 * 0.6) = 0.75.
  EXPECT_NEAR(m.ProbabilityOfBin(0, 0), 0.75, 1e-6);
  EXPECT_NEAR(m.ProbabilityOfBin(1, 1), 0.25 * 0.4 / (0.25 * 0.4 + 5.0 / 6 * 0.6), 1e-6);
  EXPECT_EQ(m.ProbabilityOfBin(0, 1), 0.0f);  // never seen
  EXPECT_EQ(h.BinOf({128, 128, 128}), 3);
}

TEST(SkinModel, DefaultModelAcceptsSkinTonesUnderShadingAndRejectsSceneColours) {
  const SkinModel m = DefaultSkinModel();
  for (const Rgb8& tone : kSkinTones) {
    for (double k : {0.45, 0.7, 1.0, 1.1}) {
      const Rgb8 c = Scaled(tone, k);
      EXPECT_GT(m.Probability(c), 0.5) << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
    }
  }
  const Rgb8 non_skin[] = {{128, 128, 128}, {110, 120, 140}, {90, 90, 95},   {240, 240, 235}, {200, 40, 40},
                           {60, 140, 60},   {40, 60, 160},   {220, 200, 60}, {230, 140, 40},  {20, 20, 20}};
  for (const Rgb8& c : non_skin) {
    EXPECT_LT(m.Probability(c), 0.15) << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
  }
}

TEST(SkinModel, TrainingLearnsTheMaskedColours) {
  // Left half "skin" in an unusual green-blue, right half in a red: train, then classify.
  Image<Rgb8> img(40, 20);
  Image<std::uint8_t> mask(40, 20, 0);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) {
      img(x, y) = x < 20 ? Rgb8{40, 160, 150} : Rgb8{200, 40, 40};
      mask(x, y) = x < 20;
    }
  }
  SkinTrainOptions o;
  o.blur_sigma_bins = 0;
  const Image<Rgb8> images[] = {img};
  const Image<std::uint8_t> masks[] = {mask};
  const SkinModel m = TrainSkinModel(images, masks, o);
  EXPECT_NEAR(m.skin_prior(), 0.5, 1e-12);
  EXPECT_FLOAT_EQ(m.Probability({40, 160, 150}), 1.0f);
  EXPECT_FLOAT_EQ(m.Probability({200, 40, 40}), 0.0f);
  // With the published prior mixed in, real skin is still recognised.
  o.prior_pseudo_pixels = 1000;
  o.skin_prior = 0.3;
  EXPECT_GT(TrainSkinModel(images, masks, o).Probability(kSkinTones[1]), 0.5);
}

TEST(SkinModel, BadInputIsRejected) {
  Image<Rgb8> img(4, 4);
  Image<std::uint8_t> small(3, 4, 1), none(4, 4, 0), all(4, 4, 1);
  const Image<Rgb8> images[] = {img};
  EXPECT_THROW(TrainSkinModel(images, std::span<const Image<std::uint8_t>>(&small, 1), {}), std::invalid_argument);
  EXPECT_THROW(TrainSkinModel(images, std::span<const Image<std::uint8_t>>(&none, 1), {}), std::invalid_argument);
  EXPECT_THROW(TrainSkinModel(images, std::span<const Image<std::uint8_t>>(&all, 1), {}), std::invalid_argument);
  EXPECT_THROW(TrainSkinModel(images, {}, {}), std::invalid_argument);
  SkinTrainOptions bad;
  bad.bins = 1;
  EXPECT_FALSE(bad.Validate().empty());
  SkinHistograms h = SkinHistograms::Empty(4);
  EXPECT_THROW(SkinModel(h, 0.5), std::invalid_argument);  // empty
  h.skin[0] = 1;
  h.nonskin[1] = 1;
  EXPECT_THROW(SkinModel(h, 1.0), std::invalid_argument);
  h.nonskin[2] = -1;
  EXPECT_THROW(SkinModel(h, 0.5), std::invalid_argument);
  h.nonskin.pop_back();
  EXPECT_THROW(SkinModel(h, 0.5), std::invalid_argument);
}

TEST(SkinModel, BlurKeepsMassAwayFromTheBorder) {
  SkinHistograms h = SkinHistograms::Empty(16);
  h.skin[8 * 16 + 8] = 1;
  h.nonskin[0] = 1;
  h.Blur(1.0);
  double total = 0;
  for (double v : h.skin) total += v;
  EXPECT_NEAR(total, 2 * 3.14159265 * 1.0, 0.01);  // unnormalised Gaussian kernel mass
  EXPECT_GT(h.skin[8 * 16 + 9], 0.5);
  EXPECT_LT(h.skin[8 * 16 + 9], h.skin[8 * 16 + 8]);
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

// The batched loop gives exactly the per-pixel Probability (or 0 below the luma threshold).
TEST(SkinModel, BatchedProbabilitiesEqualThePerPixelOnes) {
  const SkinModel model = DefaultSkinModel();
  std::vector<Rgb8> pixels;
  std::uint32_t state = 12345;
  for (int i = 0; i < 100000; ++i) {
    state = state * 1664525u + 1013904223u;
    pixels.push_back({static_cast<std::uint8_t>(state >> 24), static_cast<std::uint8_t>(state >> 16),
                      static_cast<std::uint8_t>(state >> 8)});
  }
  std::vector<float> out(pixels.size());
  model.Probabilities(pixels, 40, out);
  int differ = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    const float expected = Luma(pixels[i]) >= 40.0f ? model.Probability(pixels[i]) : 0.0f;
    differ += out[i] != expected;
  }
  EXPECT_EQ(differ, 0);
  std::vector<float> wrong(3);
  EXPECT_THROW(model.Probabilities(pixels, 40, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
