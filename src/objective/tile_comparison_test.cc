#include "mbtrack/objective/tile_comparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mbtrack/core/random.h"
#include "mbtrack/model/primitive.h"
#include "mbtrack/observe/hand_segmentation.h"

namespace mbtrack {
namespace {

ObservationTile MakeObservation(int w, int h, std::vector<float> depth, std::vector<int> skin) {
  Image<float> d(w, h);
  Image<std::uint8_t> s(w, h);
  for (int i = 0; i < w * h; ++i) {
    d.pixels()[i] = depth[i];
    s.pixels()[i] = static_cast<std::uint8_t>(skin[i]);
  }
  return ObservationTile::FromImages(d, s);
}

// A tile that does not say which rows it drew in.
TileView Tile(int w, int h, std::span<const std::uint32_t> keys) { return {w, h, keys, std::nullopt}; }

TEST(CompareTile, HandMadeTileGivesKnownSums) {
  // 4 pixels: [hand at 500 vs obs 505 skin] [hand at 500 vs obs 600 skin]
  //           [background vs obs 700, no skin] [hand at 800 vs missing obs, no skin]
  const std::vector<std::uint32_t> keys = {PackDepthLabel(500, 3), PackDepthLabel(500, 3), kBackgroundKey,
                                           PackDepthLabel(800, 5)};
  const ObservationTile obs = MakeObservation(2, 2, {505, 600, 700, 0}, {1, 1, 0, 0});
  const TileSums s = CompareTile(Tile(2, 2, keys), obs, {});
  // min(|diff|, 40): 5 + 40 + 40 (obs only) + 40 (render only)
  EXPECT_NEAR(s.depth_diff_mm, 125.0, 1e-3);
  // r_m: pixel 0 (within 10 mm) and pixel 3 (observation missing); o_s: pixels 0, 1.
  EXPECT_EQ(s.skin_and_matched, 1);
  EXPECT_EQ(s.skin_or_matched, 3);
  EXPECT_EQ(s.rendered_skin, 3);
  EXPECT_EQ(s.observed_skin, 2);
  EXPECT_NEAR(DepthTerm(s), 125.0 / 3, 1e-4);  // epsilon in the denominator
  EXPECT_NEAR(SkinTerm(s), 1.0 - 2.0 / 4, 1e-6);
}

TEST(CompareTile, ObjectPixelsAreNotSkin) {
  const std::vector<std::uint32_t> keys = {PackDepthLabel(500, kNonSkinLabelBit | 1)};
  const TileSums s = CompareTile(Tile(1, 1, keys), MakeObservation(1, 1, {500}, {1}), {});
  EXPECT_EQ(s.rendered_skin, 0);
  EXPECT_EQ(s.skin_and_matched, 0);
  EXPECT_NEAR(s.depth_diff_mm, 0.0, 1e-3);
}

// The vectorised integer kernel against a plain double-precision formula on random tiles.
TEST(CompareTile, MatchesAScalarReferenceOnRandomTiles) {
  Rng rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + static_cast<int>(rng.UniformInt(80)), h = 1 + static_cast<int>(rng.UniformInt(80));
    std::vector<std::uint32_t> keys(w * h);
    std::vector<float> depth(w * h);
    std::vector<int> skin(w * h);
    for (int i = 0; i < w * h; ++i) {
      const double z = rng.Uniform(400, 600);
      keys[i] = rng.Uniform() < 0.3 ? kBackgroundKey : PackDepthLabel(float(z), rng.Uniform() < 0.9 ? 7 : 0x85);
      depth[i] = rng.Uniform() < 0.2 ? 0.0f : float(z + rng.Normal(0, 20));
      skin[i] = static_cast<int>(rng.UniformInt(3));  // 0 none, 1 the dilation's rim, 2 seen
    }
    TileComparisonOptions opt{10, 40};
    opt.skin_without_depth_unknown = trial % 2 == 0;
    const ObservationTile obs = MakeObservation(w, h, depth, skin);
    const TileSums s = CompareTile(Tile(w, h, keys), obs, opt);
    double diff = 0;
    std::int64_t or_sum = 0, and_sum = 0;
    for (int i = 0; i < w * h; ++i) {
      const double rd = KeyDepth(keys[i]);
      const double od = obs.depth[i] / double(kKeyStepsPerMm);
      const bool hand = keys[i] != kBackgroundKey && !(KeyLabel(keys[i]) & kNonSkinLabelBit);
      const bool matched = hand && (od == 0 || std::abs(od - rd) < opt.match_mm);
      const bool unknown = opt.skin_without_depth_unknown && od == 0 && skin[i] == kHandMaskSeen;
      if (!unknown) diff += std::min(std::abs(od - rd), opt.clamp_mm);
      or_sum += skin[i] != 0 || matched;
      and_sum += skin[i] != 0 && matched;
    }
    EXPECT_NEAR(s.depth_diff_mm, diff, 1e-3 * w * h / 1000 + 1e-2);
    EXPECT_EQ(s.skin_or_matched, or_sum);
    EXPECT_EQ(s.skin_and_matched, and_sum);
  }
}

// A tile that says which rows it drew in is compared on those rows only, the others' sums
// taken from the observation's BackgroundRows: the sums must be those of the whole tile, for
// rows at the edges, inside, a single row and none.
TEST(CompareTile, DrawnRowsGiveTheSumsOfTheWholeTile) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng.UniformInt(70)), h = 1 + static_cast<int>(rng.UniformInt(70));
    TileRows rows;
    rows.first = static_cast<int>(rng.UniformInt(h));
    rows.last = trial % 8 == 0 ? rows.first - 1 : rows.first + static_cast<int>(rng.UniformInt(h - rows.first));
    std::vector<std::uint32_t> keys(w * h, kBackgroundKey);
    std::vector<float> depth(w * h);
    std::vector<int> skin(w * h);
    for (int i = 0; i < w * h; ++i) {
      const double z = rng.Uniform(400, 600);
      const int y = i / w;
      if (y >= rows.first && y <= rows.last && rng.Uniform() < 0.7) {
        keys[i] = PackDepthLabel(float(z), rng.Uniform() < 0.9 ? 7 : 0x85);
      }
      depth[i] = rng.Uniform() < 0.2 ? 0.0f : float(z + rng.Normal(0, 30));
      skin[i] = static_cast<int>(rng.UniformInt(3));
    }
    TileComparisonOptions opt{10, 40};
    opt.skin_without_depth_unknown = trial % 2 == 0;
    const ObservationTile obs = MakeObservation(w, h, depth, skin);
    const BackgroundRows background(obs, opt);
    const TileSums whole = CompareTile(Tile(w, h, keys), obs, opt, &background);
    const TileSums drawn = CompareTile({w, h, keys, rows}, obs, opt, &background);
    EXPECT_EQ(drawn.depth_diff_mm, whole.depth_diff_mm) << trial;
    EXPECT_EQ(drawn.skin_or_matched, whole.skin_or_matched) << trial;
    EXPECT_EQ(drawn.skin_and_matched, whole.skin_and_matched) << trial;
    EXPECT_EQ(drawn.rendered_skin, whole.rendered_skin) << trial;
    EXPECT_EQ(drawn.observed_skin, whole.observed_skin) << trial;
  }
  // A background summed over another tile is refused.
  const std::vector<std::uint32_t> keys(4, kBackgroundKey);
  const ObservationTile obs = MakeObservation(2, 2, {0, 0, 0, 0}, {0, 0, 0, 0});
  const BackgroundRows other(MakeObservation(2, 3, std::vector<float>(6, 0.0f), std::vector<int>(6, 0)), {});
  EXPECT_THROW(CompareTile({2, 2, keys, TileRows{0, 1}}, obs, {}, &other), std::invalid_argument);
}

// The sums are 32-bit per run of pixels: a large tile with every difference at the largest
// clamp (400 mm) must still sum exactly.
TEST(CompareTile, LargeTilesAtTheLargestClampSumExactly) {
  const int w = 128, h = 96;
  const std::vector<std::uint32_t> keys(w * h, PackDepthLabel(100, 3));
  const ObservationTile obs = MakeObservation(w, h, std::vector<float>(w * h, 2000.0f), std::vector<int>(w * h, 2));
  const TileSums s = CompareTile(Tile(w, h, keys), obs, TileComparisonOptions{10, 400});
  EXPECT_DOUBLE_EQ(s.depth_diff_mm, 400.0 * w * h);
  EXPECT_EQ(s.rendered_skin, w * h);
  EXPECT_EQ(s.observed_skin, w * h);
}

// A seen hand pixel without depth is unknown: no depth difference under a rendered pixel (the
// paper's formula, kept as an option, counts it as background: d_M). Missing depth on the mask's
// dilated rim, or without skin, stays background.
TEST(CompareTile, SkinWithoutDepthIsUnknownNotBackground) {
  const std::vector<std::uint32_t> keys = {PackDepthLabel(500, 3), PackDepthLabel(500, 3), PackDepthLabel(500, 3)};
  const ObservationTile obs = MakeObservation(3, 1, {0, 0, 0}, {kHandMaskSeen, kHandMaskRim, 0});
  TileComparisonOptions seen_unknown;
  seen_unknown.skin_without_depth_unknown = true;
  const TileSums unknown = CompareTile(Tile(3, 1, keys), obs, seen_unknown);
  EXPECT_NEAR(unknown.depth_diff_mm, 80.0, 1e-3);  // the rim and the pixel without skin
  TileComparisonOptions paper;
  paper.skin_without_depth_unknown = false;
  const TileSums background = CompareTile(Tile(3, 1, keys), obs, paper);
  EXPECT_NEAR(background.depth_diff_mm, 120.0, 1e-3);
  // The matched-pixel counts do not change: a rendered pixel over missing depth is matched.
  EXPECT_EQ(unknown.skin_and_matched, background.skin_and_matched);
  EXPECT_EQ(unknown.skin_or_matched, background.skin_or_matched);
}

TEST(CompareTile, RejectsMismatchedSizesAndBadOptions) {
  const std::vector<std::uint32_t> keys(4, kBackgroundKey);
  EXPECT_THROW(CompareTile(Tile(2, 2, keys), MakeObservation(1, 1, {0}, {0}), {}), std::invalid_argument);
  EXPECT_FALSE((TileComparisonOptions{10, 5}.Validate().empty()));
  EXPECT_FALSE((TileComparisonOptions{-1, 40}.Validate().empty()));
  EXPECT_FALSE((TileComparisonOptions{std::nan(""), 40}.Validate().empty()));
}

}  // namespace
}  // namespace mbtrack
