// A rendered tile: per pixel, depth (mm) and label packed in one 32-bit key.
//
// key = (depth in fixed point, 2^-10 mm steps, 24 bits) << 8 | label. Unsigned keys order like
// depths, so one unsigned min does the depth test and the label travels with the depth (the
// depth buffer *is* the label buffer; one load, min and store per pixel). Steps of 0.001 mm are
// finer than float arithmetic at 2.5 m (0.00024 mm ulp), so where two surfaces meet the label
// is decided by the geometry, not by the packing. Depth range: [0, 16383] mm (farther surfaces
// are clamped). Background is kBackgroundKey.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>

namespace mbtrack {

inline constexpr std::uint32_t kBackgroundKey = 0xFFFFFFFFu;
inline constexpr float kKeyStepsPerMm = 1024.0f;
inline constexpr float kMaxKeyDepthMm = 16383.0f;

/// Packs a positive depth (mm) and a label (1..254) into a key.
inline std::uint32_t PackDepthLabel(float depth_mm, std::uint32_t label) {
  const auto fixed = static_cast<std::int32_t>(std::min(depth_mm, kMaxKeyDepthMm) * kKeyStepsPerMm);
  return (static_cast<std::uint32_t>(fixed) << 8) | label;
}
/// Depth in mm of a key (0 for background).
inline float KeyDepth(std::uint32_t key) {
  return key == kBackgroundKey ? 0.0f : static_cast<float>(key >> 8) * (1.0f / kKeyStepsPerMm);
}
/// Label of a key (0 for background).
inline std::uint8_t KeyLabel(std::uint32_t key) {
  return key == kBackgroundKey ? 0 : static_cast<std::uint8_t>(key & 0xFFu);
}

/// Rows [first, last] of a tile; none when last < first.
struct TileRows {
  int first = 0;
  int last = -1;
  bool empty() const { return last < first; }
};

/// Keys of one width x height tile, row-major.
struct TileView {
  int width = 0;
  int height = 0;
  std::span<const std::uint32_t> keys;
  /// When set, every key outside these rows is background (the rows the renderer drew in), so
  /// a comparison may take the other rows' sums from its observation alone. Unset: any row.
  std::optional<TileRows> drawn_rows;
};

}  // namespace mbtrack
