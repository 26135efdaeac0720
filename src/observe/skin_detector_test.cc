#include "mbtrack/observe/skin_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mbtrack/core/random.h"

namespace mbtrack {
namespace {

int Count(const Image<std::uint8_t>& m) {
  int n = 0;
  for (std::uint8_t v : m.pixels()) n += v != 0;
  return n;
}

TEST(SkinDetector, HysteresisGrowsOnlyFromSeeds) {
  Image<float> p(10, 3, 0.0f);
  // Row 0: a weak run (0.3) touching a seed (0.9) at x = 2; row 2: a weak run without a seed.
  for (int x = 0; x < 5; ++x) p(x, 0) = 0.3f;
  p(2, 0) = 0.9f;
  p(5, 1) = 0.3f;  // diagonal neighbour of (4, 0): joins by 8-connectivity
  for (int x = 7; x < 10; ++x) p(x, 2) = 0.3f;
  const Image<std::uint8_t> m = HysteresisThreshold(p, 0.15, 0.5);
  EXPECT_EQ(Count(m), 6);
  EXPECT_EQ(m(5, 1), 1);
  EXPECT_EQ(m(8, 2), 0);
}

TEST(SkinDetector, LargestBlobAndDisc) {
  Image<std::uint8_t> m(30, 30, 0);
  for (int y = 2; y < 6; ++y)
    for (int x = 2; x < 6; ++x) m(x, y) = 1;  // 16 pixels
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 15; ++x) m(x, y) = 1;  // 50 pixels
  const Image<std::uint8_t> big = KeepLargestBlob(m);
  EXPECT_EQ(Count(big), 50);
  EXPECT_EQ(big(3, 3), 0);
  EXPECT_EQ(Count(KeepLargestBlob(Image<std::uint8_t>(5, 5, 0))), 0);
  // Two hands: the two largest, unless the second is a speck next to the first.
  m(25, 25) = 1;
  EXPECT_EQ(Count(KeepLargestBlobs(m, 2)), 66);
  EXPECT_EQ(Count(KeepLargestBlobs(m, 3)), 67);
  EXPECT_EQ(Count(KeepLargestBlobs(m, 2, 0.5)), 50);
  EXPECT_EQ(Count(KeepLargestBlobs(m, 0)), 0);

  Image<std::uint8_t> dot(21, 21, 0);
  dot(10, 10) = 1;
  const Image<std::uint8_t> disc = DilateDisc(dot, 5);
  EXPECT_EQ(disc(15, 10), 1);
  EXPECT_EQ(disc(10, 5), 1);
  EXPECT_EQ(disc(14, 14), 0);  // sqrt(32) > 5: outside the disc
  EXPECT_NEAR(Count(disc), 3.14159 * 25, 12);
  EXPECT_EQ(Count(DilateDisc(dot, 0)), 1);
}

// KeepLargestBlobs labels runs; OpenCV's labelling of pixels, which it replaced, is the
// reference (below, with the documented ties: equal areas in row-major order of their first
// pixel). Fresh random masks: scattered pixels (many one-pixel ties), blobs, dense noise with
// diagonal-only contacts, rows of every width down to 1 (no zero word to skip), counts 1-4.
Image<std::uint8_t> OpenCvLargestBlobs(const Image<std::uint8_t>& mask, int count, double min_fraction) {
  Image<std::uint8_t> out(mask.width(), mask.height(), 0);
  cv::Mat labels, stats, centroids;
  const cv::Mat binary = cv::Mat(mask.height(), mask.width(), CV_8UC1, const_cast<std::uint8_t*>(mask.row(0))) != 0;
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  std::vector<int> first(n, -1), order;  // each label's first pixel, row-major
  for (int i = 0; i < mask.width() * mask.height(); ++i) {
    const int l = labels.at<int>(i / mask.width(), i % mask.width());
    if (l > 0 && first[l] < 0) first[l] = i;
  }
  for (int l = 1; l < n; ++l) order.push_back(l);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const int area_a = stats.at<int>(a, cv::CC_STAT_AREA), area_b = stats.at<int>(b, cv::CC_STAT_AREA);
    return area_a != area_b ? area_a > area_b : first[a] < first[b];
  });
  if (order.empty()) return out;
  const double min_area = min_fraction * stats.at<int>(order[0], cv::CC_STAT_AREA);
  for (int k = 0; k < std::min<int>(count, order.size()); ++k) {
    if (stats.at<int>(order[k], cv::CC_STAT_AREA) < min_area) continue;
    for (int y = 0; y < mask.height(); ++y) {
      for (int x = 0; x < mask.width(); ++x) out(x, y) |= labels.at<int>(y, x) == order[k];
    }
  }
  return out;
}

TEST(SkinDetector, KeepLargestBlobsIsOpenCvsLabellingWithRowMajorTies) {
  Rng rng(static_cast<std::uint64_t>(::testing::UnitTest::GetInstance()->random_seed()) + 5);
  for (int trial = 0; trial < 400; ++trial) {
    const int w = 1 + static_cast<int>(rng.UniformInt(60)), h = 1 + static_cast<int>(rng.UniformInt(60));
    Image<std::uint8_t> m(w, h, 0);
    const int kind = trial % 4;
    if (kind == 3) {  // blobs: discs of random sizes
      for (int b = static_cast<int>(rng.UniformInt(6)); b > 0; --b) {
        const double cx = rng.Uniform(0, w), cy = rng.Uniform(0, h), r = rng.Uniform(0.5, 12);
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) m(x, y) = 200;
          }
        }
      }
    } else {
      const double density = kind == 0 ? 0.02 : kind == 1 ? 0.3 : 0.6;
      for (std::uint8_t& v : m.pixels()) {
        v = rng.Uniform() < density ? static_cast<std::uint8_t>(1 + rng.UniformInt(255)) : 0;
      }
    }
    const int count = 1 + static_cast<int>(rng.UniformInt(4));
    const double min_fraction = trial % 2 ? 0.0 : 0.3;
    const Image<std::uint8_t> ours = KeepLargestBlobs(m, count, min_fraction);
    const Image<std::uint8_t> reference = OpenCvLargestBlobs(m, count, min_fraction);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(ours(x, y), reference(x, y))
            << "pixel " << x << "," << y << " of " << w << "x" << h << ", count " << count << ", trial " << trial;
      }
    }
  }
}

// DilateDisc is our separable dilation; cv::dilate with OpenCV's elliptic element, which it
// replaced, is the reference: every pixel the same, on fresh random masks of every density,
// sizes down to a single pixel (smaller than the disc) and radii 0-9, blobs at the borders.
TEST(SkinDetector, DilateDiscIsOpenCvsDilationByItsEllipse) {
  Rng rng(static_cast<std::uint64_t>(::testing::UnitTest::GetInstance()->random_seed()) + 3);
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 1 + static_cast<int>(rng.UniformInt(70)), h = 1 + static_cast<int>(rng.UniformInt(70));
    const int r = static_cast<int>(rng.UniformInt(10));
    const double density = trial % 3 == 0 ? 0.002 : trial % 3 == 1 ? 0.05 : 0.5;
    Image<std::uint8_t> m(w, h, 0);
    for (std::uint8_t& v : m.pixels()) {
      v = rng.Uniform() < density ? static_cast<std::uint8_t>(1 + rng.UniformInt(255)) : 0;
    }
    cv::Mat binary = cv::Mat(h, w, CV_8UC1, m.row(0)) != 0, dilated;
    cv::dilate(binary, dilated, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    const Image<std::uint8_t> ours = DilateDisc(m, r);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(ours(x, y), dilated.at<std::uint8_t>(y, x) ? 1 : 0)
            << "pixel " << x << "," << y << " of " << w << "x" << h << ", radius " << r << ", trial " << trial;
      }
    }
  }
}

TEST(SkinDetector, DetectsASkinPatchOnAWall) {
  Image<Rgb8> img(60, 40, Rgb8{110, 120, 140});
  Image<std::uint8_t> truth(60, 40, 0);
  for (int y = 10; y < 30; ++y) {
    for (int x = 20; x < 45; ++x) {
      const double shade = 0.6 + 0.4 * (x - 20) / 25.0;
      img(x, y) = {static_cast<std::uint8_t>(224 * shade), static_cast<std::uint8_t>(172 * shade),
                   static_cast<std::uint8_t>(138 * shade)};
      truth(x, y) = 1;
    }
  }
  img(3, 3) = {224, 172, 138};  // an isolated skin-coloured pixel: removed as a small blob
  SkinDetectorOptions o;
  o.dilation_radius_px = 0;
  const MaskAgreement a = CompareMasks(DetectSkin(DefaultSkinModel(), img, o), truth);
  EXPECT_EQ(a.precision(), 1.0);
  EXPECT_EQ(a.recall(), 1.0);
  o.t_min = 0.9;
  EXPECT_FALSE(o.Validate().empty());
  EXPECT_THROW(DetectSkin(DefaultSkinModel(), img, o), std::invalid_argument);
  EXPECT_THROW(CompareMasks(truth, Image<std::uint8_t>(2, 2)), std::invalid_argument);
}

TEST(SkinDetector, DarkPixelsAreNeverSkin) {
  Image<Rgb8> img(2, 1, Rgb8{18, 12, 9});  // skin hue, luma 13
  const SkinModel m = DefaultSkinModel();
  EXPECT_EQ(SkinProbability(m, img, 20)(0, 0), 0.0f);
  EXPECT_EQ(SkinProbability(m, img, 0)(0, 0), m.Probability(img(0, 0)));
}

// The fused detector (levels + one labelling) against the reference chain it replaces, on fresh
// random blocky images: many regions, weak and strong pixels, dark pixels, equal areas (ties).
TEST(SkinDetector, FusedChainEqualsProbabilityHysteresisAndBlobs) {
  const SkinModel model = DefaultSkinModel();
  const Rgb8 palette[] = {{220, 165, 140}, {205, 150, 125}, {180, 140, 120}, {150, 120, 110}, {90, 120, 160},
                          {128, 128, 128}, {10, 8, 6},      {200, 190, 60},  {160, 110, 95}};
  Rng rng(20261218);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 8 + static_cast<int>(rng.Uniform(0, 40)), h = 8 + static_cast<int>(rng.Uniform(0, 30));
    const int block = 1 + static_cast<int>(rng.Uniform(0, 3));
    Image<Rgb8> img(w, h);
    for (int by = 0; by < h; by += block) {
      for (int bx = 0; bx < w; bx += block) {
        const Rgb8 c = palette[static_cast<int>(rng.Uniform(0, 9)) % 9];
        for (int y = by; y < std::min(h, by + block); ++y)
          for (int x = bx; x < std::min(w, bx + block); ++x) img(x, y) = c;
      }
    }
    SkinDetectorOptions o;
    o.t_max = rng.Uniform(0.2, 0.9);
    o.t_min = rng.Uniform(0.0, o.t_max);
    o.min_luma = static_cast<int>(rng.Uniform(0, 60));
    o.keep_largest_blob = rng.Uniform(0, 1) < 0.8;
    o.blobs = 1 + static_cast<int>(rng.Uniform(0, 4));
    o.min_blob_fraction = rng.Uniform(0, 1) < 0.5 ? 0.0 : rng.Uniform(0, 0.5);
    o.dilation_radius_px = static_cast<int>(rng.Uniform(0, 3));
    Image<std::uint8_t> reference = HysteresisThreshold(SkinProbability(model, img, o.min_luma), o.t_min, o.t_max);
    if (o.keep_largest_blob) reference = KeepLargestBlobs(reference, o.blobs, o.min_blob_fraction);
    if (o.dilation_radius_px > 0) reference = DilateDisc(reference, o.dilation_radius_px);
    const Image<std::uint8_t> fused = DetectSkin(model, img, o);
    ASSERT_EQ(fused.pixels().size(), reference.pixels().size());
    ASSERT_TRUE(std::equal(fused.pixels().begin(), fused.pixels().end(), reference.pixels().begin()))
        << "trial " << trial << ": " << w << "x" << h << " blobs " << o.blobs << " keep " << o.keep_largest_blob;
    compared += Count(reference) > 0;
  }
  EXPECT_GT(compared, 150);  // most trials found some skin
}

// Every one of the 2^24 colours: the vectorised levels (the clone this machine runs) against the
// scalar probability, thresholded.
TEST(SkinDetector, LevelsMatchTheProbabilityThresholdsForEveryColour) {
  const SkinModel model = DefaultSkinModel();
  std::vector<Rgb8> colours(1 << 16);
  std::vector<float> p(colours.size());
  std::vector<std::uint8_t> levels(colours.size());
  int mismatches = 0, skin = 0;
  for (int r = 0; r < 256; ++r) {
    for (size_t i = 0; i < colours.size(); ++i) {
      colours[i] = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(i >> 8), static_cast<std::uint8_t>(i)};
    }
    model.Probabilities(colours, 30, p);
    model.Levels(colours, 30, 0.15, 0.5, levels);
    for (size_t i = 0; i < colours.size(); ++i) {
      mismatches += levels[i] != (p[i] > 0.15) + (p[i] > 0.5);
      skin += levels[i] == 2;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(skin, 100000);  // the test sees skin colours
}

}  // namespace
}  // namespace mbtrack
