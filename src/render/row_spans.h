// The row spans of the rasterizers (internal to src/render): the pixels of each row of a
// primitive's box where the ray discriminant d2 u^2 + d1 u + d0 may be >= 0. RowSpans is the
// one-row reference; BlockRowSpans, what the rasterizers run, does the same for a block of rows
// at once, vectorised across rows.
#pragma once

#include <algorithm>
#include <cmath>

#include "mbtrack/render/tile_renderer.h"

namespace mbtrack::render_internal {

// Pixels u in [0, n) of one row where the discriminant d2 u^2 + d1 u + d0 may be >= 0, as at
// most two inclusive spans, widened by one pixel so float rounding never loses a pixel (the
// per-pixel test still decides). Returns the number of spans.
inline int RowSpans(float d2, float d1, float d0, int n, int spans[4]) {
  const float delta = d1 * d1 - 4.0f * d2 * d0;
  if (d2 == 0.0f || !(std::abs(delta) < 3.0e38f)) {  // degenerate: test the whole row
    spans[0] = 0;
    spans[1] = n - 1;
    return 1;
  }
  if (delta < 0.0f) {  // no root: all in or all out
    spans[0] = 0;
    spans[1] = n - 1;
    return d2 > 0.0f ? 1 : 0;
  }
  const float s = std::sqrt(delta);
  const float q = -0.5f * (d1 + std::copysign(s, d1));
  float r0 = q / d2, r1 = q != 0.0f ? d0 / q : r0;
  if (r0 > r1) std::swap(r0, r1);
  auto clamp = [n](float u) { return static_cast<int>(std::clamp(u, -1.0f, float(n))); };
  int count = 0;
  auto add = [&](int lo, int hi) {
    lo = std::max(lo, 0);
    hi = std::min(hi, n - 1);
    if (lo <= hi) {
      spans[2 * count] = lo;
      spans[2 * count + 1] = hi;
      ++count;
    }
  };
  if (d2 < 0.0f) {  // inside between the roots
    add(clamp(std::floor(r0)) - 1, clamp(std::ceil(r1)) + 1);
  } else {  // inside outside the roots
    add(0, clamp(std::ceil(r0)) + 1);
    add(clamp(std::floor(r1)) - 1, n - 1);
    if (count == 2 && spans[2] <= spans[1] + 1) {  // overlapping: merge
      spans[1] = spans[3];
      count = 1;
    }
  }
  return count;
}

// Rows whose spans one pass computes together (arrays on the stack; a full-image render has more).
constexpr int kSpanRows = 64;

// The spans of up to kSpanRows consecutive rows of a primitive.
struct RowSpanBlock {
  int count[kSpanRows];
  int lo0[kSpanRows], hi0[kSpanRows], lo1[kSpanRows], hi1[kSpanRows];
};

// RowSpans of rows v0 .. v0 + rows - 1 (box-relative; rows <= kSpanRows) of the discriminant
// `disc`, all at once. The loop is branch-free, so it vectorises across rows instead of
// paying RowSpans' scalar square root, divisions and branches row after row. Lane by lane it
// does RowSpans' float operations; only the compiler's multiply-add contraction may differ in
// the vector loop, which can move a root by a rounding and so a span end by one pixel, inside
// the spans' one-pixel margin (the tiles stay the same: the per-pixel test decides).
inline void BlockRowSpans(const PreparedPrimitive::Quadratic& disc, int v0, int rows, int n, RowSpanBlock* out) {
  const float d2 = disc.xx, width = float(n);
  const bool concave = d2 < 0.0f;        // inside between the roots (else outside them)
  const int padded = (rows + 15) & ~15;  // whole vectors
  for (int r = 0; r < padded; ++r) {
    const float v = float(v0 + r);
    const float d1 = disc.xy * v + disc.x, d0 = (disc.yy * v + disc.y) * v + disc.c;
    const float delta = d1 * d1 - 4.0f * d2 * d0;
    const bool whole = (d2 == 0.0f) | !(std::abs(delta) < 3.0e38f);  // degenerate: test the whole row
    const bool no_root = !whole & (delta < 0.0f);                    // all in or all out
    const bool roots = !whole & !no_root;
    const float s = std::sqrt(roots ? delta : 0.0f);
    const float q = -0.5f * (d1 + std::copysign(s, d1));
    const float r0 = q / (roots ? d2 : 1.0f), r1 = q != 0.0f ? d0 / q : r0;
    const bool swap = r0 > r1;
    const float a = swap ? r1 : r0, b = swap ? r0 : r1;
    // Lanes without roots convert 0, never a NaN or an infinity out of int range.
    auto clamp = [&](float u) { return static_cast<int>(std::clamp(roots ? u : 0.0f, -1.0f, width)); };
    const int floor_a = clamp(std::floor(a)), ceil_a = clamp(std::ceil(a));
    const int floor_b = clamp(std::floor(b)), ceil_b = clamp(std::ceil(b));
    const int between_lo = std::max(floor_a - 1, 0), between_hi = std::min(ceil_b + 1, n - 1);
    const int outside_hi0 = std::min(ceil_a + 1, n - 1), outside_lo1 = std::max(floor_b - 1, 0);
    const bool merged = outside_lo1 <= outside_hi0 + 1;
    const bool full_row = whole | no_root | (roots & !concave & merged);
    const int roots_count = concave ? (between_lo <= between_hi ? 1 : 0) : (merged ? 1 : 2);
    out->count[r] = whole ? 1 : no_root ? (concave ? 0 : 1) : roots_count;
    out->lo0[r] = (full_row | !concave) ? 0 : between_lo;
    out->hi0[r] = full_row ? n - 1 : concave ? between_hi : outside_hi0;
    out->lo1[r] = outside_lo1;
    out->hi1[r] = n - 1;
  }
}

}  // namespace mbtrack::render_internal
