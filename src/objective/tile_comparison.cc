#include "mbtrack/objective/tile_comparison.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mbtrack/core/simd.h"
#include "mbtrack/observe/hand_segmentation.h"

namespace mbtrack {
namespace {

struct RunSums {
  std::int32_t diff = 0, or_ = 0, and_ = 0, rendered = 0, observed = 0;
};

// ComparePixels sums at most this many pixels in 32 bits: with the clamp at most 400 mm
// (TileComparisonOptions::Validate), 4096 clamped differences stay below 2^31.
constexpr size_t kMaxPixelsPerRun = 4096;

// A run of n <= kMaxPixelsPerRun consecutive pixels of a tile (rows are contiguous, so a whole
// 64 x 64 tile is one run: one call and one reduction of the vector sums instead of 64), all
// integer so that it vectorises and sums exactly.
MBTRACK_SIMD_CLONES
RunSums ComparePixels(const std::uint32_t* __restrict keys, const std::int32_t* __restrict od,
                      const std::int32_t* __restrict os, const std::int32_t* __restrict unknown_depth, int n,
                      std::int32_t match, std::int32_t clamp, std::int32_t skin_without_depth_unknown) {
  std::int32_t diff_sum = 0, or_sum = 0, and_sum = 0, rendered_sum = 0, observed_sum = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint32_t key = keys[i];
    const std::int32_t present = key != kBackgroundKey;
    const std::int32_t rd = present ? static_cast<std::int32_t>(key >> 8) : 0;
    const std::int32_t hand = present & ((key & 0x80u) == 0);
    const std::int32_t diff = std::abs(od[i] - rd);
    const std::int32_t matched = hand & ((od[i] == 0) | (diff < match));
    const std::int32_t unknown = skin_without_depth_unknown & unknown_depth[i];
    diff_sum += std::min(diff, clamp) * (1 - unknown);
    or_sum += os[i] | matched;
    and_sum += os[i] & matched;
    rendered_sum += hand;
    observed_sum += os[i];
  }
  return {diff_sum, or_sum, and_sum, rendered_sum, observed_sum};
}

// ComparePixels of n keys with the observation's pixels [offset, offset + n), with the
// options' thresholds in the keys' fixed point.
RunSums CompareRun(const std::uint32_t* keys, const ObservationTile& observed, size_t offset, int n,
                   const TileComparisonOptions& options) {
  return ComparePixels(
      keys, observed.depth.data() + offset, observed.skin.data() + offset, observed.depth_unknown.data() + offset, n,
      static_cast<std::int32_t>(options.match_mm * kKeyStepsPerMm),
      static_cast<std::int32_t>(options.clamp_mm * kKeyStepsPerMm), options.skin_without_depth_unknown ? 1 : 0);
}

}  // namespace

ObservationTile ObservationTile::FromImages(const Image<float>& depth_mm, const Image<std::uint8_t>& skin) {
  if (depth_mm.width() != skin.width() || depth_mm.height() != skin.height()) {
    throw std::invalid_argument("observation depth and skin images differ in size");
  }
  ObservationTile t;
  t.width = depth_mm.width();
  t.height = depth_mm.height();
  const auto d = depth_mm.pixels();
  const auto s = skin.pixels();
  t.depth.resize(d.size());
  t.skin.resize(s.size());
  t.depth_unknown.resize(s.size());
  for (size_t i = 0; i < d.size(); ++i) {
    const float z = d[i];
    t.depth[i] = std::isfinite(z) && z > 0
                     ? static_cast<std::int32_t>(std::lround(std::min(z, kMaxKeyDepthMm) * kKeyStepsPerMm))
                     : 0;
    t.skin[i] = s[i] != 0;
    t.depth_unknown[i] = t.depth[i] == 0 && s[i] >= kHandMaskSeen;
  }
  return t;
}

std::string TileComparisonOptions::Validate() const {
  if (!(match_mm > 0 && std::isfinite(match_mm))) return "depth match threshold d_m must be > 0";
  // 400 mm keeps the fixed-point sum of a run of 4096 pixels (ComparePixels) inside 32 bits.
  if (!(clamp_mm >= match_mm && clamp_mm <= 400)) return "depth clamp d_M must be in [d_m, 400] mm";
  return {};
}

TileSums& TileSums::operator+=(const TileSums& o) {
  depth_diff_mm += o.depth_diff_mm;
  skin_or_matched += o.skin_or_matched;
  skin_and_matched += o.skin_and_matched;
  rendered_skin += o.rendered_skin;
  observed_skin += o.observed_skin;
  return *this;
}

BackgroundRows::BackgroundRows(const ObservationTile& observed, const TileComparisonOptions& options) {
  // Each row compared with a row of background keys, by the comparison's own kernel.
  const std::vector<std::uint32_t> background(std::min(static_cast<size_t>(observed.width), kMaxPixelsPerRun),
                                              kBackgroundKey);
  const size_t w = static_cast<size_t>(observed.width);
  depth_.assign(static_cast<size_t>(observed.height) + 1, 0);
  skin_.assign(depth_.size(), 0);
  for (int y = 0; y < observed.height; ++y) {
    std::int64_t depth = 0, skin = 0;
    for (size_t x = 0; x < w; x += kMaxPixelsPerRun) {
      const int n = static_cast<int>(std::min(kMaxPixelsPerRun, w - x));
      const RunSums r = CompareRun(background.data(), observed, y * w + x, n, options);
      depth += r.diff;
      skin += r.observed;
    }
    depth_[y + 1] = depth_[y] + depth;
    skin_[y + 1] = skin_[y] + skin;
  }
}

TileSums CompareTile(const TileView& rendered, const ObservationTile& observed, const TileComparisonOptions& options,
                     const BackgroundRows* background) {
  if (rendered.width != observed.width || rendered.height != observed.height) {
    throw std::invalid_argument("rendered tile and observation tile differ in size");
  }
  if (background && background->height() != observed.height) {
    throw std::invalid_argument("background rows were summed over a tile of another height");
  }
  TileSums sums;
  std::int64_t diff = 0;
  // Rows [first, end) are visited; the others' sums come from the background.
  int first = 0, end = rendered.height;
  if (background && rendered.drawn_rows) {
    first = std::max(0, rendered.drawn_rows->first);
    end = std::max(first, std::min(rendered.height, rendered.drawn_rows->last + 1));
    const int h = rendered.height;
    const std::int64_t skin =
        background->skin_before(first) + background->skin_before(h) - background->skin_before(end);
    diff = background->depth_before(first) + background->depth_before(h) - background->depth_before(end);
    sums.skin_or_matched = skin;
    sums.observed_skin = skin;
  }
  const size_t pixels = static_cast<size_t>(end) * rendered.width;
  for (size_t offset = static_cast<size_t>(first) * rendered.width; offset < pixels; offset += kMaxPixelsPerRun) {
    const int n = static_cast<int>(std::min(kMaxPixelsPerRun, pixels - offset));
    const RunSums r = CompareRun(rendered.keys.data() + offset, observed, offset, n, options);
    diff += r.diff;
    sums.skin_or_matched += r.or_;
    sums.skin_and_matched += r.and_;
    sums.rendered_skin += r.rendered;
    sums.observed_skin += r.observed;
  }
  sums.depth_diff_mm = static_cast<double>(diff) / kKeyStepsPerMm;
  return sums;
}

double DepthTerm(const TileSums& s, double epsilon) {
  return s.depth_diff_mm / (static_cast<double>(s.skin_or_matched) + epsilon);
}

double SkinTerm(const TileSums& s, double epsilon) {
  const double a = static_cast<double>(s.skin_and_matched);
  const double o = static_cast<double>(s.skin_or_matched);
  return 1.0 - 2.0 * a / (a + o + epsilon);
}

}  // namespace mbtrack
