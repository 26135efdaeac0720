// Pixel-wise comparison of a rendered tile with an observation tile, reduced to a few sums: the
// "differentiation + reduction" stage of attachment E, fused behind the renderer.
//
// The sums are what attachment B's Eq. 2 needs:
//   D = sum min(|o_d - r_d|, d_M) / (sum(o_s OR r_m) + eps)
//       + lambda * (1 - 2 sum(o_s AND r_m) / (sum(o_s AND r_m) + sum(o_s OR r_m)))
// with r_m = rendered hand pixel whose depth matches the observation within d_m, or whose
// observation is missing. A pixel where the hand was seen (skin, not only the mask's dilation)
// but the sensor gave no depth is unknown, not background: it adds nothing to the depth sum
// (Kinect-style sensors lose depth along silhouettes, at grazing angles and in holes on the hand). Depths are compared
// in the renderer's fixed point (2^-10 mm), so the sums are exact integers: identical for any vectorisation, thread
// count or order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/core/image.h"
#include "mbtrack/render/tile.h"

namespace mbtrack {

/// One view's observation resampled to tile resolution.
struct ObservationTile {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> depth;          // o_d in key fixed point (mm * kKeyStepsPerMm), 0 = none
  std::vector<std::int32_t> skin;           // o_s: 1 = skin, 0 = not
  std::vector<std::int32_t> depth_unknown;  // 1 = the hand was seen here but has no depth

  /// From depth in mm (0 = missing) and a hand mask of the same size: nonzero = o_s;
  /// kHandMaskSeen (observe/hand_segmentation.h) or above = the hand itself was seen there.
  static ObservationTile FromImages(const Image<float>& depth_mm, const Image<std::uint8_t>& skin);
};

/// Thresholds of the depth comparison (attachment B: d_m = 10 mm, d_M = 40 mm).
struct TileComparisonOptions {
  double match_mm = 10.0;  // d_m
  double clamp_mm = 40.0;  // d_M
  /// A seen hand pixel without depth costs no depth difference (unknown); false = the paper's
  /// formula, where it counts as background (d_M under every rendered pixel).
  bool skin_without_depth_unknown = false;

  /// Empty when valid, else a message.
  std::string Validate() const;
};

/// Sums over one tile (or, added up, over several views).
struct TileSums {
  double depth_diff_mm = 0;           // sum min(|o_d - r_d|, d_M), mm
  std::int64_t skin_or_matched = 0;   // sum (o_s OR r_m)
  std::int64_t skin_and_matched = 0;  // sum (o_s AND r_m)
  std::int64_t rendered_skin = 0;     // pixels showing a skin (hand) label
  std::int64_t observed_skin = 0;     // sum o_s

  TileSums& operator+=(const TileSums& o);
};

/// What an observation tile's rows give under a rendered tile with nothing drawn there, summed
/// row by row, so that a comparison visits only the rows a hypothesis drew in (a hand covers
/// about 70% of a 64 x 64 tile's rows) and takes the others' sums from here: exactly the sums a
/// visit would give, since they are integers.
class BackgroundRows {
 public:
  BackgroundRows() = default;
  BackgroundRows(const ObservationTile& observed, const TileComparisonOptions& options);

  int height() const { return static_cast<int>(depth_.size()) - 1; }
  /// Over rows [0, y): sum min(o_d, d_M) (key fixed point; none for an unknown pixel) and sum o_s.
  std::int64_t depth_before(int y) const { return depth_[y]; }
  std::int64_t skin_before(int y) const { return skin_[y]; }

 private:
  std::vector<std::int64_t> depth_{0}, skin_{0};
};

/// Compares a rendered tile with an observation tile of the same size. With `background` (built
/// from `observed` and `options`) and a tile that says which rows it drew in, only those rows are
/// visited; the sums are the same.
TileSums CompareTile(const TileView& rendered, const ObservationTile& observed, const TileComparisonOptions& options,
                     const BackgroundRows* background = nullptr);

/// The first term of Eq. 2: clamped depth differences normalised by the union area, mm.
double DepthTerm(const TileSums& s, double epsilon = 1e-6);
/// The second term of Eq. 2 without lambda: 1 - Dice overlap of o_s and r_m, in [0, 1]. The
/// denominator sum(o_s AND r_m) + sum(o_s OR r_m) is the paper's and equals Dice's
/// |o_s| + |r_m| (inclusion-exclusion), so the term is 0 exactly when the maps coincide and 1
/// when they are disjoint; the OR sum is also the depth term's normaliser, so one pass counts both.
double SkinTerm(const TileSums& s, double epsilon = 1e-6);

}  // namespace mbtrack
