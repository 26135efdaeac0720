#include "mbtrack/render/tile_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "mbtrack/core/simd.h"
#include "row_spans.h"

// The set-up's Lanes pass by value between helpers that flatten inlines into the cloned
// callers, so the baseline ABI for 64-byte vectors, which GCC warns about (at the end of the
// file, where the templates are instantiated), is never used.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace mbtrack {
namespace {

using render_internal::BlockRowSpans;
using render_internal::kSpanRows;
using render_internal::RowSpanBlock;

// Pixel-coordinate extent [lo, hi] of the projection of the (possibly flat) ellipsoid
// centre + linear * unit ball, from its dual conic: the lines u = const tangent to it satisfy
// C00 - 2 u C02 + u^2 C22 = 0 (likewise for v).
struct Extent {
  double u0, u1, v0, v1;
};

Extent ProjectedEllipsoidExtent(const Eigen::Matrix3d& linear, const Eigen::Vector3d& centre, const Intrinsics& k) {
  // Only five entries of the dual conic K (L L^T - c c^T) K^T are needed; K is upper triangular.
  auto m = [&](int i, int j) { return linear.row(i).dot(linear.row(j)) - centre[i] * centre[j]; };
  const double m00 = m(0, 0), m11 = m(1, 1), m22 = m(2, 2), m02 = m(0, 2), m12 = m(1, 2);
  const double c22 = m22;
  const double c02 = k.fx * m02 + k.cx * m22, c12 = k.fy * m12 + k.cy * m22;
  const double c00 = k.fx * k.fx * m00 + 2 * k.fx * k.cx * m02 + k.cx * k.cx * m22;
  const double c11 = k.fy * k.fy * m11 + 2 * k.fy * k.cy * m12 + k.cy * k.cy * m22;
  auto roots = [c22](double b, double c, double* lo, double* hi) {
    const double s = std::sqrt(std::max(b * b - c22 * c, 0.0));
    const double r0 = (b - s) / c22, r1 = (b + s) / c22;
    *lo = std::min(r0, r1);
    *hi = std::max(r0, r1);
  };
  Extent e;
  roots(c02, c00, &e.u0, &e.u1);
  roots(c12, c11, &e.v0, &e.v1);
  return e;
}

Extent Union(const Extent& a, const Extent& b) {
  return {std::min(a.u0, b.u0), std::max(a.u1, b.u1), std::min(a.v0, b.v0), std::max(a.v1, b.v1)};
}

// Key of a hit at depth t, or background. Selects, not branches, so loops vectorise.
inline std::uint32_t HitKey(bool hit, float t, std::uint32_t label) {
  const std::uint32_t key = PackDepthLabel(t, label);
  return hit ? key : kBackgroundKey;
}

// Applies key(u) to box-relative pixels [lo, hi] of one tile row (box origin x0) in whole
// chunks of kLanes pixels (one vector register of floats: 8 for AVX2, 16 for AVX-512), so every
// pixel goes through the vector loop (spans are short: a scalar remainder loop would cost more
// than the vector body). The last chunk is shifted left to end inside the row; pixels it
// repeats get the same key again, which min() ignores. Pixels a chunk tests beyond the span
// get their exact key too, so the chunk width changes the work, never the tile.
// Returns the number of pixel tests.
template <int kLanes, typename KeyFn>
inline int DrawSpan(std::uint32_t* __restrict tile_row, int tile_width, int x0, int lo, int hi, const KeyFn& key) {
  if (tile_width < kLanes) {
    for (int i = lo; i <= hi; ++i) tile_row[x0 + i] = std::min(tile_row[x0 + i], key(float(i)));
    return hi - lo + 1;
  }
  int tests = 0;
  for (int x = x0 + lo; x <= x0 + hi; x += kLanes, tests += kLanes) {
    const int start = std::min(x, tile_width - kLanes);
    const float u0 = float(start - x0);
    std::uint32_t* __restrict out = tile_row + start;
    for (int j = 0; j < kLanes; ++j) out[j] = std::min(out[j], key(u0 + float(j)));
  }
  return tests;
}

// Consecutive rows drawn together. A chunk's operations form one chain of about 90 cycles of
// latency (roots, divisions, compares, packing, the min) and a row has one or two chunks, so a
// chunk's chain must overlap the next rows' chains; a branch and a row's set-up between them
// kept them apart. The drawers below compute every chunk of two or four rows before merging
// any (the tile's rows are disjoint, so the order of the merges does not matter), which made
// `RenderHandTile` at 64 x 64 about 8% faster (docs/performance.md, "Session 15"). Each lane
// computes what DrawSpan computes for its pixel, so the tiles stay the same bit for bit.

using Keys8 = std::uint32_t __attribute__((vector_size(32)));
using Keys16 = std::uint32_t __attribute__((vector_size(64)));

// out[0 .. kLanes) = min(out, drawn), in one vector (written as a loop, GCC stores pixel by
// pixel).
template <typename Keys>
inline void MergeKeys(std::uint32_t* out, const Keys& drawn) {
  Keys old;
  std::memcpy(&old, out, sizeof old);
  old = drawn < old ? drawn : old;
  std::memcpy(out, &old, sizeof old);
}

// The keys of a chunk of 16 pixels of one row from box-relative u0, and of a chunk holding two
// rows' 8-pixel halves (from u_a in lanes 0-7, u_b in lanes 8-15). key(u, coefficients) takes
// the row's coefficients per lane.
template <typename Row, typename KeyFn>
inline Keys16 ChunkKeys(float u0, const Row& w, const KeyFn& key) {
  Keys16 hit;
  for (int j = 0; j < 16; ++j) hit[j] = key(u0 + float(j), w);
  return hit;
}
template <typename Row, typename KeyFn>
inline Keys16 PairKeys(float u_a, float u_b, const Row& a, const Row& b, const KeyFn& key) {
  Keys16 hit;
  for (int j = 0; j < 16; ++j) {
    const bool first = j < 8;
    hit[j] = key(first ? u_a + float(j) : u_b + float(j - 8), Row::Select(first, a, b));
  }
  return hit;
}

// A pair's chunk merged into its two rows: lanes 0-7 at `a`, lanes 8-15 at `b`.
inline void MergePair(std::uint32_t* a, std::uint32_t* b, const Keys16& hit) {
  MergeKeys(a, Keys8(__builtin_shufflevector(hit, hit, 0, 1, 2, 3, 4, 5, 6, 7)));
  MergeKeys(b, Keys8(__builtin_shufflevector(hit, hit, 8, 9, 10, 11, 12, 13, 14, 15)));
}

// kPairs (1 or 2) pairs of consecutive rows with narrow spans, from row `row`: lo[i] is row i's
// first pixel (box-relative, origin x0; each span at most 8 pixels wide; tile_width >= 8), w[i]
// its coefficients. Each half is shifted left to end inside its row, as in DrawSpan. Returns
// the number of pixel tests.
template <int kPairs, typename Row, typename KeyFn>
inline int DrawNarrowPairs(std::uint32_t* row, int tile_width, int x0, const int* lo, const Row* w, const KeyFn& key) {
  const auto start = [&](int i) { return std::min(x0 + lo[i], tile_width - 8); };
  const int s0 = start(0), s1 = start(1);
  const Keys16 h0 = PairKeys(float(s0 - x0), float(s1 - x0), w[0], w[1], key);
  if constexpr (kPairs == 2) {
    const int s2 = start(2), s3 = start(3);
    const Keys16 h1 = PairKeys(float(s2 - x0), float(s3 - x0), w[2], w[3], key);
    MergePair(row + 2 * tile_width + s2, row + 3 * tile_width + s3, h1);
  }
  MergePair(row + s0, row + tile_width + s1, h0);
  return 16 * kPairs;
}

// Rows `row` and the next, each one span of kChunks (1 or 2) 16-pixel chunks from lo[i]
// (box-relative, origin x0; tile_width >= 16), the chunks placed as DrawSpan places them.
// Returns the number of pixel tests.
template <int kChunks, typename Row, typename KeyFn>
inline int DrawTwoRows(std::uint32_t* row, int tile_width, int x0, const int* lo, const Row* w, const KeyFn& key) {
  const auto start = [&](int i, int k) { return std::min(x0 + lo[i] + 16 * k, tile_width - 16); };
  const int s0 = start(0, 0), s1 = start(1, 0);
  const Keys16 h0 = ChunkKeys(float(s0 - x0), w[0], key), h1 = ChunkKeys(float(s1 - x0), w[1], key);
  if constexpr (kChunks == 2) {
    const int s2 = start(0, 1), s3 = start(1, 1);
    const Keys16 h2 = ChunkKeys(float(s2 - x0), w[0], key), h3 = ChunkKeys(float(s3 - x0), w[1], key);
    MergeKeys(row + s2, h2);
    MergeKeys(row + tile_width + s3, h3);
  }
  MergeKeys(row + s0, h0);
  MergeKeys(row + tile_width + s1, h1);
  return 32 * kChunks;
}

// How rows r, r + 1, ... of a block are drawn (by DrawRows).
enum class RowGroup {
  kOne,               // row r alone, by DrawSpan
  kNarrowPair,        // rows r, r + 1: single spans of at most 8 pixels, one chunk
  kTwoNarrowPairs,    // rows r .. r + 3: two such pairs
  kTwoRowsOneChunk,   // rows r, r + 1: single spans of at most 16 pixels (not both narrow)
  kTwoRowsTwoChunks,  // rows r, r + 1: single spans of 17-32 pixels
};

// 47% of one hand's row spans at 64 x 64 (77% for two hands in one tile; docs/performance.md,
// "Session 13") are at most 8 pixels wide and would fill half a chunk each, so two of them
// share one. Only with 16-pixel chunks.
template <int kLanes>
inline RowGroup GroupAt(const RowSpanBlock& spans, int r, int rows, int tile_width) {
  if (kLanes != 16 || tile_width < 8 || r + 1 >= rows || spans.count[r] != 1 || spans.count[r + 1] != 1) {
    return RowGroup::kOne;
  }
  const int a = spans.hi0[r] - spans.lo0[r], b = spans.hi0[r + 1] - spans.lo0[r + 1];  // widths - 1
  if (a < 8 && b < 8) {
    const bool four = r + 3 < rows && spans.count[r + 2] == 1 && spans.count[r + 3] == 1 &&
                      spans.hi0[r + 2] - spans.lo0[r + 2] < 8 && spans.hi0[r + 3] - spans.lo0[r + 3] < 8;
    return four ? RowGroup::kTwoNarrowPairs : RowGroup::kNarrowPair;
  }
  if (tile_width < 16) return RowGroup::kOne;
  if (a < 16 && b < 16) return RowGroup::kTwoRowsOneChunk;
  if (a >= 16 && a < 32 && b >= 16 && b < 32) return RowGroup::kTwoRowsTwoChunks;
  return RowGroup::kOne;
}

// Draws row r's spans (the second only if kTwoSpans: an ellipse has one), or the group of rows
// GroupAt gives; returns the rows drawn and adds the pixel tests to *tests. row_at(y) gives a
// row's coefficients, key(u, row) a pixel's key.
template <int kLanes, bool kTwoSpans, typename RowAt, typename KeyFn>
inline int DrawRows(const PreparedPrimitive& p, const RowSpanBlock& spans, int first, int r, int rows, int tile_width,
                    std::uint32_t* keys, const RowAt& row_at, const KeyFn& key, int* tests) {
  const int y = first + r;
  std::uint32_t* row = keys + y * tile_width;
  const RowGroup group = GroupAt<kLanes>(spans, r, rows, tile_width);
  if (group == RowGroup::kOne) {
    const auto w = row_at(y);
    const auto row_key = [&](float u) { return key(u, w); };
    *tests += DrawSpan<kLanes>(row, tile_width, p.x0, spans.lo0[r], spans.hi0[r], row_key);
    if (kTwoSpans && spans.count[r] == 2) {
      *tests += DrawSpan<kLanes>(row, tile_width, p.x0, spans.lo1[r], spans.hi1[r], row_key);
    }
    return 1;
  }
  if (group == RowGroup::kTwoNarrowPairs) {
    const decltype(row_at(y)) w[4] = {row_at(y), row_at(y + 1), row_at(y + 2), row_at(y + 3)};
    *tests += DrawNarrowPairs<2>(row, tile_width, p.x0, spans.lo0 + r, w, key);
    return 4;
  }
  const decltype(row_at(y)) w[2] = {row_at(y), row_at(y + 1)};
  switch (group) {
    case RowGroup::kNarrowPair:
      *tests += DrawNarrowPairs<1>(row, tile_width, p.x0, spans.lo0 + r, w, key);
      break;
    case RowGroup::kTwoRowsOneChunk:
      *tests += DrawTwoRows<1>(row, tile_width, p.x0, spans.lo0 + r, w, key);
      break;
    default:  // kTwoRowsTwoChunks
      *tests += DrawTwoRows<2>(row, tile_width, p.x0, spans.lo0 + r, w, key);
  }
  return 2;
}

// Every row of a primitive's box, its spans computed kSpanRows rows at a time (BlockRowSpans;
// the first block's given as `first_spans` when not null), each row or group of rows drawn by
// DrawRows. Returns the number of pixel tests.
template <int kLanes, bool kTwoSpans, typename RowAt, typename KeyFn>
inline int DrawPrimitiveRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys, const RowAt& row_at,
                             const KeyFn& key, const RowSpanBlock* first_spans) {
  int tests = 0;
  const int n = p.x1 - p.x0 + 1;
  RowSpanBlock block;
  for (int first = p.y0; first <= p.y1; first += kSpanRows) {
    const int rows = std::min(kSpanRows, p.y1 - first + 1);
    const RowSpanBlock* spans = &block;
    if (first == p.y0 && first_spans) {
      spans = first_spans;
    } else {
      BlockRowSpans(p.disc, first - p.y0, rows, n, &block);
    }
    for (int r = 0; r < rows;) {
      r += spans->count[r] == 0
               ? 1
               : DrawRows<kLanes, kTwoSpans>(p, *spans, first, r, rows, tile_width, keys, row_at, key, &tests);
    }
  }
  return tests;
}

// The spans of a primitive's first kSpanRows rows, as DrawPrimitiveRows computes them (a box
// has none), so that a tile's next primitive's can be computed while this one is drawn.
inline void FirstSpans(const PreparedPrimitive& p, RowSpanBlock* out) {
  if (p.kind == PrimitiveKind::kBox) return;
  BlockRowSpans(p.disc, 0, std::min(kSpanRows, p.y1 - p.y0 + 1), p.x1 - p.x0 + 1, out);
}

// The row-dependent coefficients of an ellipsoid's ray-hit test at row v (box-relative).
struct EllipsoidRow {
  float d1, d0, b0;
  static EllipsoidRow At(const PreparedPrimitive& p, float v) {
    return {p.disc.xy * v + p.disc.x, (p.disc.yy * v + p.disc.y) * v + p.disc.c, p.b.y * v + p.b.c};
  }
  static EllipsoidRow Select(bool first, const EllipsoidRow& a, const EllipsoidRow& b) {
    return {first ? a.d1 : b.d1, first ? a.d0 : b.d0, first ? a.b0 : b.b0};
  }
};

template <int kLanes>
inline int RasterizeEllipsoidRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys,
                                  const RowSpanBlock* first_spans) {
  const std::uint32_t label = p.label;
  const float c = p.c, d2 = p.disc.xx, b1 = p.b.x;
  const auto key = [&](float u, const EllipsoidRow& w) {
    const float disc = (d2 * u + w.d1) * u + w.d0;
    const float b = b1 * u + w.b0;
    // Near root c / (sqrt(disc) - b): b < 0 for a primitive in front, so no cancellation.
    const float t = c / (std::sqrt(std::max(disc, 0.0f)) - b);
    return HitKey(disc >= 0.0f, t, label);
  };
  const auto row_at = [&](int y) { return EllipsoidRow::At(p, float(y - p.y0)); };
  return DrawPrimitiveRows<kLanes, false>(p, tile_width, keys, row_at, key, first_spans);
}

// The row-dependent coefficients of a cone's ray-hit test at row v (box-relative).
struct ConeRow {
  float d1, d0, a1, a0, b0, dx0, dy0, dz0;
  static ConeRow At(const PreparedPrimitive& p, float v) {
    return {p.disc.xy * v + p.disc.x,    (p.disc.yy * v + p.disc.y) * v + p.disc.c,
            p.a.xy * v + p.a.x,          (p.a.yy * v + p.a.y) * v + p.a.c,
            p.b.y * v + p.b.c,           p.dir[0].y * v + p.dir[0].c,
            p.dir[1].y * v + p.dir[1].c, p.dir[2].y * v + p.dir[2].c};
  }
  static ConeRow Select(bool first, const ConeRow& a, const ConeRow& b) {
    return {first ? a.d1 : b.d1, first ? a.d0 : b.d0,   first ? a.a1 : b.a1,   first ? a.a0 : b.a0,
            first ? a.b0 : b.b0, first ? a.dx0 : b.dx0, first ? a.dy0 : b.dy0, first ? a.dz0 : b.dz0};
  }
};

// Lateral surface (and, if kCapped, end disks) of a unit truncated cone. Boolean logic uses
// & and | rather than && and ||: no branches, so the loop vectorises.
template <int kLanes, bool kCapped>
inline int RasterizeConeRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys,
                             const RowSpanBlock* first_spans) {
  const std::uint32_t label = p.label;
  const float c = p.c, ox = p.origin[0], oy = p.origin[1], oz = p.origin[2];
  const float taper_sq = p.taper_sq;
  const float d2 = p.disc.xx, a2 = p.a.xx, b1 = p.b.x, dx1 = p.dir[0].x, dy1 = p.dir[1].x, dz1 = p.dir[2].x;
  const auto key = [&](float u, const ConeRow& w) {
    const float disc = (d2 * u + w.d1) * u + w.d0;
    const float a = (a2 * u + w.a1) * u + w.a0;
    const float b = b1 * u + w.b0;
    const float dz = dz1 * u + w.dz0;
    // Stable roots of a t^2 + 2 b t + c: q = -(b + sign(b) sqrt(disc)), t = q / a, c / q.
    const float s = std::sqrt(std::max(disc, 0.0f));
    const float q = -(b + std::copysign(s, b));
    const float t1 = q / a, t2 = c / q;
    const float z1 = oz + t1 * dz, z2 = oz + t2 * dz;
    const bool real = disc >= 0.0f;
    const bool v1 = real & (t1 > 0.0f) & (z1 >= 0.0f) & (z1 <= 1.0f);
    const bool v2 = real & (t2 > 0.0f) & (z2 >= 0.0f) & (z2 <= 1.0f);
    const float big = 3.0e38f;
    float t = std::min(v1 ? t1 : big, v2 ? t2 : big);
    if constexpr (kCapped) {
      const float dx = dx1 * u + w.dx0, dy = dy1 * u + w.dy0;
      const float tc0 = -oz / dz, tc1 = (1.0f - oz) / dz;
      const float x0 = ox + tc0 * dx, y0 = oy + tc0 * dy;
      const float x1 = ox + tc1 * dx, y1 = oy + tc1 * dy;
      const bool h0 = (tc0 > 0.0f) & (x0 * x0 + y0 * y0 <= 1.0f);
      const bool h1 = (tc1 > 0.0f) & (x1 * x1 + y1 * y1 <= taper_sq);
      t = std::min(t, std::min(h0 ? tc0 : big, h1 ? tc1 : big));
    }
    return HitKey(t < big, t, label);
  };
  const auto row_at = [&](int y) { return ConeRow::At(p, float(y - p.y0)); };
  return DrawPrimitiveRows<kLanes, true>(p, tile_width, keys, row_at, key, first_spans);
}

template <int kLanes>
inline int RasterizeBoxRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  int tests = 0;
  const int n = p.x1 - p.x0 + 1;
  const std::uint32_t label = p.label;
  const float o[3] = {p.origin[0], p.origin[1], p.origin[2]};
  for (int y = p.y0; y <= p.y1; ++y) {
    const float v = float(y - p.y0);
    float dir1[3], dir0[3];
    for (int k = 0; k < 3; ++k) {
      dir1[k] = p.dir[k].x;
      dir0[k] = p.dir[k].y * v + p.dir[k].c;
    }
    tests += DrawSpan<kLanes>(keys + y * tile_width, tile_width, p.x0, 0, n - 1, [&](float u) {
      float enter = 0.0f, exit = 3.0e38f;
      for (int k = 0; k < 3; ++k) {  // slab test against -1 <= x_k <= 1
        const float inv = 1.0f / (dir1[k] * u + dir0[k]);
        const float ta = (-1.0f - o[k]) * inv, tb = (1.0f - o[k]) * inv;
        enter = std::max(enter, std::min(ta, tb));
        exit = std::min(exit, std::max(ta, tb));
      }
      return HitKey((enter > 0.0f) & (enter <= exit), enter, label);
    });
  }
  return tests;
}

template <int kLanes>
inline int RasterizeRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys,
                         const RowSpanBlock* first_spans = nullptr) {
  switch (p.kind) {
    case PrimitiveKind::kEllipsoid:
      return RasterizeEllipsoidRows<kLanes>(p, tile_width, keys, first_spans);
    case PrimitiveKind::kCone:
      return p.capped ? RasterizeConeRows<kLanes, true>(p, tile_width, keys, first_spans)
                      : RasterizeConeRows<kLanes, false>(p, tile_width, keys, first_spans);
    case PrimitiveKind::kBox:
      return RasterizeBoxRows<kLanes>(p, tile_width, keys);
  }
  return 0;
}

// A tile's primitives, each one's first spans computed before the previous one is drawn: the
// spans' square roots and divisions then overlap the drawing instead of delaying the rows that
// need them.
template <int kLanes>
inline std::int64_t RasterizePipelined(const PreparedPrimitive* p, int n, int tile_width, std::uint32_t* keys) {
  std::int64_t tests = 0;
  RowSpanBlock spans[2];
  if (n > 0) FirstSpans(p[0], &spans[0]);
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n) FirstSpans(p[i + 1], &spans[(i + 1) & 1]);
    tests += RasterizeRows<kLanes>(p[i], tile_width, keys, &spans[i & 1]);
  }
  return tests;
}

MBTRACK_SIMD_CLONES
int Rasterize8(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  return RasterizeRows<8>(p, tile_width, keys);
}

// A tile's primitives in one call (no dispatch per primitive).
MBTRACK_SIMD_CLONES
std::int64_t RasterizeAll8(const PreparedPrimitive* p, int n, int tile_width, std::uint32_t* keys) {
  return RasterizePipelined<8>(p, n, tile_width, keys);
}

#if MBTRACK_HAS_WIDE_SIMD
// 16-pixel chunks in one AVX-512 register: a finger's row span (5-20 pixels) takes one or two
// vector operations instead of two or three. +16% hypotheses/s on a Zen 5 host (full-width
// 512-bit units), against +6% for the 8-pixel kernels' own AVX-512 clone (docs/performance.md).
MBTRACK_WIDE_SIMD
int Rasterize16(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  return RasterizeRows<16>(p, tile_width, keys);
}

MBTRACK_WIDE_SIMD
std::int64_t RasterizeAll16(const PreparedPrimitive* p, int n, int tile_width, std::uint32_t* keys) {
  return RasterizePipelined<16>(p, n, tile_width, keys);
}
#endif

}  // namespace

namespace {

// Smallest camera depth over the primitive, given cam_from_unit.
double MinDepth(const Primitive& primitive, const Eigen::Affine3d& cam_from_unit) {
  const Eigen::RowVector3d r = cam_from_unit.linear().row(2);
  const double z = cam_from_unit.translation().z();
  switch (primitive.kind) {
    case PrimitiveKind::kEllipsoid:
      return z - r.norm();
    case PrimitiveKind::kCone: {
      const double lateral = r.head<2>().norm();
      return std::min(z - lateral, z + r.z() - primitive.taper * lateral);
    }
    case PrimitiveKind::kBox:
      return z - r.cwiseAbs().sum();
  }
  return 0;
}

// Exact extent of the projection (the primitive must be entirely in front of the camera).
Extent ExtentInFront(const Primitive& primitive, const Eigen::Affine3d& cam_from_unit, const Camera& camera) {
  const Intrinsics& k = camera.intrinsics;
  const Eigen::Matrix3d& lc = cam_from_unit.linear();
  const Eigen::Vector3d& pc = cam_from_unit.translation();
  switch (primitive.kind) {
    case PrimitiveKind::kEllipsoid:
      return ProjectedEllipsoidExtent(lc, pc, k);
    case PrimitiveKind::kCone: {
      // The truncated cone is the convex hull of its two end disks: union of their extents.
      Eigen::Matrix3d disk = lc;
      disk.col(2).setZero();
      return Union(ProjectedEllipsoidExtent(disk, pc, k),
                   ProjectedEllipsoidExtent(disk * primitive.taper, pc + lc.col(2), k));
    }
    case PrimitiveKind::kBox: {
      Extent e{1e300, -1e300, 1e300, -1e300};
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
        const Eigen::Vector2d px = camera.ProjectCam(lc * corner + pc);
        e = Union(e, {px.x(), px.x(), px.y(), px.y()});
      }
      return e;
    }
  }
  return {};
}

}  // namespace

bool EntirelyInFront(const Primitive& primitive, const Camera& camera) {
  return MinDepth(primitive, camera.cam_from_world * primitive.world_from_unit) >= kNearPlaneMm;
}

bool ProjectedBox(const Primitive& primitive, const Camera& camera, double box[4]) {
  const Eigen::Affine3d cam_from_unit = camera.cam_from_world * primitive.world_from_unit;
  if (MinDepth(primitive, cam_from_unit) < kNearPlaneMm) return false;
  const Extent e = ExtentInFront(primitive, cam_from_unit, camera);
  box[0] = e.u0;
  box[1] = e.v0;
  box[2] = e.u1;
  box[3] = e.v1;
  return e.u1 >= e.u0 && e.v1 >= e.v0;
}

bool ProjectedBox(std::span<const Primitive> primitives, const Camera& camera, double box[4]) {
  bool any = false;
  for (const Primitive& p : primitives) {
    double b[4];
    if (!ProjectedBox(p, camera, b)) continue;
    if (!any) {
      std::copy(b, b + 4, box);
      any = true;
    } else {
      box[0] = std::min(box[0], b[0]);
      box[1] = std::min(box[1], b[1]);
      box[2] = std::max(box[2], b[2]);
      box[3] = std::max(box[3], b[3]);
    }
  }
  return any;
}

namespace {

// The per-primitive set-up of ellipsoids and cones, written once for a scalar T (double: one
// primitive) and for Lanes (kSetUpLanes primitives of one kind, one per lane; GCC's vector
// extension, which the clones compile to AVX-512, AVX2 or SSE2 registers). Both run the same
// operations in the same order, so each lane is bit-identical to the scalar set-up of its
// primitive; lanes that cover no pixel are masked out at the end, not branched around.
constexpr int kSetUpLanes = 8;
// Primitives grouped by kind at a time: a two-hand hypothesis (74 primitives) in one group.
constexpr size_t kSetUpBatch = 96;
using Lanes = double __attribute__((vector_size(kSetUpLanes * sizeof(double))));

template <class T>
inline T Min(T a, T b) {
  return b < a ? b : a;
}
template <class T>
inline T Max(T a, T b) {
  return a < b ? b : a;
}
inline double Sqrt(double x) { return std::sqrt(x); }
inline double Ceil(double x) { return std::ceil(x); }
inline double Floor(double x) { return std::floor(x); }
inline Lanes Sqrt(Lanes x) {
  for (int i = 0; i < kSetUpLanes; ++i) x[i] = std::sqrt(x[i]);
  return x;
}
inline Lanes Ceil(Lanes x) {
  for (int i = 0; i < kSetUpLanes; ++i) x[i] = std::ceil(x[i]);
  return x;
}
inline Lanes Floor(Lanes x) {
  for (int i = 0; i < kSetUpLanes; ++i) x[i] = std::floor(x[i]);
  return x;
}

// Lane `lane` of a set-up value (a scalar has just the one).
inline void SetLane(double& to, int /*lane*/, double v) { to = v; }
inline void SetLane(Lanes& to, int lane, double v) { to[lane] = v; }
inline double GetLane(double v, int /*lane*/) { return v; }
inline double GetLane(const Lanes& v, int lane) { return v[lane]; }

// The tile camera, as the set-up uses it.
struct SetUpCamera {
  double r[3][3], t[3];  // cam_from_world
  double fx, fy, cx, cy, inv_fx, inv_fy, max_x, max_y;
  explicit SetUpCamera(const Camera& camera) {
    const Eigen::Matrix3d r_ = camera.cam_from_world.linear();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r[i][j] = r_(i, j);
      t[i] = camera.cam_from_world.translation()[i];
    }
    const Intrinsics& k = camera.intrinsics;
    fx = k.fx;
    fy = k.fy;
    cx = k.cx;
    cy = k.cy;
    inv_fx = 1.0 / k.fx;
    inv_fy = 1.0 / k.fy;
    max_x = k.width - 1.0;
    max_y = k.height - 1.0;
  }
};

// One primitive (or one per lane): world_from_unit and the cone's taper.
template <class T>
struct SetUpInput {
  T linear[3][3], translation[3], taper;
};

// Everything PreparedPrimitive holds but the kind, cap and label, in double precision.
template <class T>
struct SetUpOutput {
  T box[4];  // x0, y0, x1, y1
  T disc[6], a[6], b[3], dir[3][3], c, origin[3], taper_sq;
};

template <class T>
inline T Dot3(const T a[3], const T b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The pixel extent [u0, u1] x [v0, v1] of the (possibly flat) ellipsoid centre + linear * unit
// ball, from its dual conic: the lines u = const tangent to it satisfy C00 - 2 u C02 + u^2 C22
// = 0 (likewise for v). Only five entries of K (L L^T - c c^T) K^T are needed.
template <class T>
inline void ConicExtent(const T linear[3][3], const T centre[3], const SetUpCamera& k, T extent[4]) {
  auto m = [&](int i, int j) { return Dot3(linear[i], linear[j]) - centre[i] * centre[j]; };
  const T m00 = m(0, 0), m11 = m(1, 1), m22 = m(2, 2), m02 = m(0, 2), m12 = m(1, 2);
  const T c02 = k.fx * m02 + k.cx * m22, c12 = k.fy * m12 + k.cy * m22;
  const T c00 = (k.fx * k.fx) * m00 + (2 * k.fx * k.cx) * m02 + (k.cx * k.cx) * m22;
  const T c11 = (k.fy * k.fy) * m11 + (2 * k.fy * k.cy) * m12 + (k.cy * k.cy) * m22;
  const T inv_c22 = 1.0 / m22;
  auto roots = [&](T b, T c, T* lo, T* hi) {
    const T s = Sqrt(Max(b * b - m22 * c, T{} + 0.0));
    const T r0 = (b - s) * inv_c22, r1 = (b + s) * inv_c22;
    *lo = Min(r0, r1);
    *hi = Max(r0, r1);
  };
  roots(c02, c00, &extent[0], &extent[1]);
  roots(c12, c11, &extent[2], &extent[3]);
}

// Sum over components i of sign[i] * f_i(u, v)^2 as a quadratic (xx, xy, yy, x, y, c) in
// box-relative pixels, for the affine field f = c + du u + dv v.
template <class T>
inline void SignedSquares(const T c[3], const T du[3], const T dv[3], const double sign[3], T q[6]) {
  for (int j = 0; j < 6; ++j) q[j] = T{} + 0.0;
  for (int i = 0; i < 3; ++i) {
    q[0] += sign[i] * du[i] * du[i];
    q[1] += 2 * sign[i] * du[i] * dv[i];
    q[2] += sign[i] * dv[i] * dv[i];
    q[3] += 2 * sign[i] * c[i] * du[i];
    q[4] += 2 * sign[i] * c[i] * dv[i];
    q[5] += sign[i] * c[i] * c[i];
  }
}

template <class T>
inline void Cross(const T a[3], const T b[3], T out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

// Sets up ellipsoids (kCone false) or cones; the mask says which lanes cover a pixel and lie
// entirely in front of the camera.
template <bool kCone, class T>
inline auto SetUp(const SetUpInput<T>& in, const SetUpCamera& k, SetUpOutput<T>* out) {
  const T zero = T{} + 0.0;
  // cam_from_unit = cam_from_world * world_from_unit.
  T lc[3][3], pc[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      lc[i][j] = k.r[i][0] * in.linear[0][j] + k.r[i][1] * in.linear[1][j] + k.r[i][2] * in.linear[2][j];
    }
    pc[i] = k.r[i][0] * in.translation[0] + k.r[i][1] * in.translation[1] + k.r[i][2] * in.translation[2] + k.t[i];
  }
  // The smallest camera depth, and the exact extent of the projection (valid when in front).
  T min_depth, e[4];
  if constexpr (kCone) {
    // The truncated cone is the convex hull of its two end disks: the union of their extents.
    const T lateral = Sqrt(lc[2][0] * lc[2][0] + lc[2][1] * lc[2][1]);
    min_depth = Min(pc[2] - lateral, pc[2] + lc[2][2] - in.taper * lateral);
    T disk[3][3], end_centre[3], e1[4];
    for (int i = 0; i < 3; ++i) {
      disk[i][0] = lc[i][0];
      disk[i][1] = lc[i][1];
      disk[i][2] = zero;
    }
    ConicExtent(disk, pc, k, e);
    for (int i = 0; i < 3; ++i) {
      disk[i][0] = lc[i][0] * in.taper;
      disk[i][1] = lc[i][1] * in.taper;
      end_centre[i] = pc[i] + lc[i][2];
    }
    ConicExtent(disk, end_centre, k, e1);
    e[0] = Min(e[0], e1[0]);
    e[1] = Max(e[1], e1[1]);
    e[2] = Min(e[2], e1[2]);
    e[3] = Max(e[3], e1[3]);
  } else {
    min_depth = pc[2] - Sqrt(lc[2][0] * lc[2][0] + lc[2][1] * lc[2][1] + lc[2][2] * lc[2][2]);
    ConicExtent(lc, pc, k, e);
  }
  const T lo_x = Max(Ceil(e[0]), zero), hi_x = Min(Floor(e[1]), zero + k.max_x);
  const T lo_y = Max(Ceil(e[2]), zero), hi_y = Min(Floor(e[3]), zero + k.max_y);
  // (u1 >= u0 also rejects NaN.)
  const auto drawn = (min_depth >= kNearPlaneMm) & (e[1] >= e[0]) & (e[3] >= e[2]) & (lo_x <= hi_x) & (lo_y <= hi_y);
  out->box[0] = lo_x;
  out->box[1] = lo_y;
  out->box[2] = hi_x;
  out->box[3] = hi_y;

  // unit_from_cam: the inverse of lc by cofactors.
  T li[3][3];
  li[0][0] = lc[1][1] * lc[2][2] - lc[1][2] * lc[2][1];
  li[1][0] = lc[1][2] * lc[2][0] - lc[1][0] * lc[2][2];
  li[2][0] = lc[1][0] * lc[2][1] - lc[1][1] * lc[2][0];
  const T inv_det = 1.0 / (lc[0][0] * li[0][0] + lc[0][1] * li[1][0] + lc[0][2] * li[2][0]);
  li[0][1] = (lc[0][2] * lc[2][1] - lc[0][1] * lc[2][2]) * inv_det;
  li[1][1] = (lc[0][0] * lc[2][2] - lc[0][2] * lc[2][0]) * inv_det;
  li[2][1] = (lc[0][1] * lc[2][0] - lc[0][0] * lc[2][1]) * inv_det;
  li[0][2] = (lc[0][1] * lc[1][2] - lc[0][2] * lc[1][1]) * inv_det;
  li[1][2] = (lc[0][2] * lc[1][0] - lc[0][0] * lc[1][2]) * inv_det;
  li[2][2] = (lc[0][0] * lc[1][1] - lc[0][1] * lc[1][0]) * inv_det;
  for (int i = 0; i < 3; ++i) li[i][0] *= inv_det;

  // Rays in unit-shape coordinates: origin o (the camera centre) plus t * D(u, v), where
  // D = unit_from_cam * ((x - cx) / fx, (y - cy) / fy, 1) is affine in box-relative pixels.
  T o[3], dc[3], du[3], dv[3];
  const T u0 = (lo_x - k.cx) * k.inv_fx, v0 = (lo_y - k.cy) * k.inv_fy;
  for (int i = 0; i < 3; ++i) {
    o[i] = -(li[i][0] * pc[0] + li[i][1] * pc[1] + li[i][2] * pc[2]);
    du[i] = li[i][0] * k.inv_fx;
    dv[i] = li[i][1] * k.inv_fy;
    dc[i] = li[i][0] * u0 + li[i][1] * v0 + li[i][2];
    out->origin[i] = o[i];
    out->dir[i][0] = du[i];
    out->dir[i][1] = dv[i];
    out->dir[i][2] = dc[i];
  }
  out->taper_sq = in.taper * in.taper;
  if constexpr (kCone) {
    // x^2 + y^2 - (1 + k z)^2 = 0 with k = taper - 1 is a Minkowski form <w, w> with
    // signature (+, +, -) on w = (x, y, 1 + k z). Along the ray w = e + t f with
    // e = (ox, oy, 1 + k oz), f = (Dx, Dy, k Dz):  a = <f, f>, b = <e, f>, c = <e, e>, and
    // b^2 - ac = g_x^2 + g_y^2 - g_z^2 with g = e x f (Euclidean cross product).
    static constexpr double kSig[3] = {1, 1, -1};
    const T kk = in.taper - 1.0;
    const T e3[3] = {o[0], o[1], 1.0 + kk * o[2]};
    const T fc[3] = {dc[0], dc[1], kk * dc[2]}, fu[3] = {du[0], du[1], kk * du[2]}, fv[3] = {dv[0], dv[1], kk * dv[2]};
    SignedSquares(fc, fu, fv, kSig, out->a);
    out->b[0] = e3[0] * fu[0] + e3[1] * fu[1] - e3[2] * fu[2];
    out->b[1] = e3[0] * fv[0] + e3[1] * fv[1] - e3[2] * fv[2];
    out->b[2] = e3[0] * fc[0] + e3[1] * fc[1] - e3[2] * fc[2];
    out->c = e3[0] * e3[0] + e3[1] * e3[1] - e3[2] * e3[2];
    T gc[3], gu[3], gv[3];
    Cross(e3, fc, gc);
    Cross(e3, fu, gu);
    Cross(e3, fv, gv);
    SignedSquares(gc, gu, gv, kSig, out->disc);
  } else {
    // |o + t D|^2 = 1: b = o.D, c = |o|^2 - 1, disc = b^2 - |D|^2 c = |D|^2 - |o x D|^2.
    static constexpr double kPlus[3] = {1, 1, 1}, kMinus[3] = {-1, -1, -1};
    out->b[0] = Dot3(o, du);
    out->b[1] = Dot3(o, dv);
    out->b[2] = Dot3(o, dc);
    out->c = Dot3(o, o) - 1.0;
    T dd[6], gg[6], gc[3], gu[3], gv[3];
    SignedSquares(dc, du, dv, kPlus, dd);
    Cross(o, dc, gc);
    Cross(o, du, gu);
    Cross(o, dv, gv);
    SignedSquares(gc, gu, gv, kMinus, gg);
    for (int j = 0; j < 6; ++j) {
      out->disc[j] = dd[j] + gg[j];
      out->a[j] = zero;
    }
  }
  return drawn;
}

// The set-up's input of a primitive (lane `lane` of `in`, or the scalar `in`).
template <class T>
inline void Load(const Primitive& p, SetUpInput<T>* in, int lane) {
  const Eigen::Matrix4d& m = p.world_from_unit.matrix();
  auto put = [lane](T& to, double v) { SetLane(to, lane, v); };
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) put(in->linear[i][j], m(i, j));
    put(in->translation[i], m(i, 3));
  }
  put(in->taper, p.taper);
}

// PreparedPrimitive from lane `lane` of the set-up's output (or the scalar output).
template <class T>
inline void Store(const Primitive& primitive, const SetUpOutput<T>& o, int lane, PreparedPrimitive* out) {
  auto get = [lane](const T& v) { return GetLane(v, lane); };
  PreparedPrimitive& p = *out;
  p.kind = primitive.kind;
  p.capped = primitive.capped;
  p.label = primitive.label;
  p.x0 = int(get(o.box[0]));
  p.y0 = int(get(o.box[1]));
  p.x1 = int(get(o.box[2]));
  p.y1 = int(get(o.box[3]));
  p.disc = {float(get(o.disc[0])), float(get(o.disc[1])), float(get(o.disc[2])),
            float(get(o.disc[3])), float(get(o.disc[4])), float(get(o.disc[5]))};
  p.a = {float(get(o.a[0])), float(get(o.a[1])), float(get(o.a[2])),
         float(get(o.a[3])), float(get(o.a[4])), float(get(o.a[5]))};
  p.b = {float(get(o.b[0])), float(get(o.b[1])), float(get(o.b[2]))};
  for (int i = 0; i < 3; ++i) {
    p.dir[i] = {float(get(o.dir[i][0])), float(get(o.dir[i][1])), float(get(o.dir[i][2]))};
    p.origin[i] = float(get(o.origin[i]));
  }
  p.c = float(get(o.c));
  p.taper_sq = float(get(o.taper_sq));
}

// A box: its pixel extent from the eight projected corners; the rays as for the others.
bool PrepareBox(const Primitive& primitive, const Camera& tile_camera, PreparedPrimitive* out) {
  const Intrinsics& k = tile_camera.intrinsics;
  const Eigen::Affine3d cam_from_unit = tile_camera.cam_from_world * primitive.world_from_unit;
  if (MinDepth(primitive, cam_from_unit) < kNearPlaneMm) return false;
  const Extent e = ExtentInFront(primitive, cam_from_unit, tile_camera);
  if (!(e.u1 >= e.u0 && e.v1 >= e.v0)) return false;  // also rejects NaN
  const double lo_x = std::max(std::ceil(e.u0), 0.0), hi_x = std::min(std::floor(e.u1), k.width - 1.0);
  const double lo_y = std::max(std::ceil(e.v0), 0.0), hi_y = std::min(std::floor(e.v1), k.height - 1.0);
  if (lo_x > hi_x || lo_y > hi_y) return false;
  PreparedPrimitive& p = *out;
  p = {};
  p.kind = primitive.kind;
  p.capped = primitive.capped;
  p.label = primitive.label;
  p.x0 = int(lo_x);
  p.x1 = int(hi_x);
  p.y0 = int(lo_y);
  p.y1 = int(hi_y);
  const Eigen::Matrix3d li = cam_from_unit.linear().inverse();
  const Eigen::Vector3d o = -li * cam_from_unit.translation();
  const Eigen::Vector3d du = li.col(0) / k.fx, dv = li.col(1) / k.fy;
  const Eigen::Vector3d dc = li * Eigen::Vector3d((p.x0 - k.cx) / k.fx, (p.y0 - k.cy) / k.fy, 1.0);
  for (int i = 0; i < 3; ++i) {
    p.origin[i] = float(o[i]);
    p.dir[i] = {float(du[i]), float(dv[i]), float(dc[i])};
  }
  p.taper_sq = float(primitive.taper * primitive.taper);
  return true;
}

// Sets up the primitives `group` (all ellipsoids, or all cones) kSetUpLanes at a time, the last
// lanes of a partial batch repeating its last primitive; appends the drawn ones to `out`.
template <bool kCone>
inline int SetUpGroup(std::span<const Primitive* const> group, const SetUpCamera& camera, PreparedPrimitive* out) {
  int count = 0;
  for (size_t first = 0; first < group.size(); first += kSetUpLanes) {
    const int n = static_cast<int>(std::min<size_t>(kSetUpLanes, group.size() - first));
    SetUpInput<Lanes> in;
    for (int lane = 0; lane < kSetUpLanes; ++lane) Load(*group[first + std::min(lane, n - 1)], &in, lane);
    SetUpOutput<Lanes> set_up;
    const auto drawn = SetUp<kCone>(in, camera, &set_up);
    for (int lane = 0; lane < n; ++lane) {
      if (drawn[lane]) Store(*group[first + lane], set_up, lane, &out[count++]);
    }
  }
  return count;
}

}  // namespace

// Cloned like the pixel kernels (and flattened, so the helpers are compiled for each clone too).
MBTRACK_SIMD_CLONES
bool PreparePrimitive(const Primitive& primitive, const Camera& tile_camera, PreparedPrimitive* out) {
  if (primitive.kind == PrimitiveKind::kBox) return PrepareBox(primitive, tile_camera, out);
  const SetUpCamera camera(tile_camera);
  SetUpInput<double> in;
  Load(primitive, &in, 0);
  SetUpOutput<double> set_up;
  const bool drawn =
      primitive.kind == PrimitiveKind::kCone ? SetUp<true>(in, camera, &set_up) : SetUp<false>(in, camera, &set_up);
  if (drawn) Store(primitive, set_up, 0, out);
  return drawn;
}

MBTRACK_SIMD_CLONES
int PreparePrimitives(std::span<const Primitive> primitives, const Camera& tile_camera,
                      std::span<PreparedPrimitive> out) {
  if (out.size() < primitives.size()) throw std::invalid_argument("PreparePrimitives: output too small");
  const SetUpCamera camera(tile_camera);
  int count = 0;
  for (size_t first = 0; first < primitives.size(); first += kSetUpBatch) {
    const Primitive* ellipsoids[kSetUpBatch];
    const Primitive* cones[kSetUpBatch];
    size_t num_ellipsoids = 0, num_cones = 0;
    for (size_t i = first; i < std::min(primitives.size(), first + kSetUpBatch); ++i) {
      const Primitive& p = primitives[i];
      if (p.kind == PrimitiveKind::kEllipsoid) {
        ellipsoids[num_ellipsoids++] = &p;
      } else if (p.kind == PrimitiveKind::kCone) {
        cones[num_cones++] = &p;
      } else {
        count += PrepareBox(p, tile_camera, &out[count]);
      }
    }
    count += SetUpGroup<false>({ellipsoids, num_ellipsoids}, camera, &out[count]);
    count += SetUpGroup<true>({cones, num_cones}, camera, &out[count]);
  }
  return count;
}

bool RasterChunkAvailable(RasterChunk chunk) { return chunk != RasterChunk::k16 || WideSimdAvailable(); }

namespace {

// kAuto as the widest chunk this CPU runs; std::invalid_argument for one it does not run.
RasterChunk ResolveChunk(RasterChunk chunk) {
  if (chunk == RasterChunk::kAuto) chunk = RasterChunkAvailable(RasterChunk::k16) ? RasterChunk::k16 : RasterChunk::k8;
  if (!RasterChunkAvailable(chunk)) throw std::invalid_argument("16-pixel raster chunks need AVX-512 (x86-64-v4)");
  return chunk;
}

}  // namespace

int RasterizePrimitive(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys, RasterChunk chunk) {
  chunk = ResolveChunk(chunk);
#if MBTRACK_HAS_WIDE_SIMD
  if (chunk == RasterChunk::k16) return Rasterize16(p, tile_width, keys);
#endif
  return Rasterize8(p, tile_width, keys);
}

std::int64_t RenderTile(std::span<const Primitive> primitives, const Camera& tile_camera, std::span<std::uint32_t> keys,
                        RasterChunk chunk, TileRows* drawn_rows) {
  chunk = ResolveChunk(chunk);
  std::fill(keys.begin(), keys.end(), kBackgroundKey);
  std::int64_t tests = 0;
  const int width = tile_camera.intrinsics.width;
  TileRows rows{tile_camera.intrinsics.height, -1};
  PreparedPrimitive prepared[kSetUpBatch];
  for (size_t first = 0; first < primitives.size(); first += kSetUpBatch) {
    const int n = PreparePrimitives(primitives.subspan(first, std::min(kSetUpBatch, primitives.size() - first)),
                                    tile_camera, prepared);
    for (int i = 0; i < n; ++i) {  // every rasterizer writes only its box's rows
      rows.first = std::min(rows.first, prepared[i].y0);
      rows.last = std::max(rows.last, prepared[i].y1);
    }
#if MBTRACK_HAS_WIDE_SIMD
    if (chunk == RasterChunk::k16) {
      tests += RasterizeAll16(prepared, n, width, keys.data());
      continue;
    }
#endif
    tests += RasterizeAll8(prepared, n, width, keys.data());
  }
  if (drawn_rows) *drawn_rows = rows;
  return tests;
}

RenderedImages RenderImages(std::span<const Primitive> primitives, const Camera& camera) {
  const Intrinsics& k = camera.intrinsics;
  std::vector<std::uint32_t> keys(static_cast<size_t>(k.width) * k.height);
  RenderTile(primitives, camera, keys);
  RenderedImages out{Image<float>(k.width, k.height), Image<std::uint8_t>(k.width, k.height)};
  for (size_t i = 0; i < keys.size(); ++i) {
    out.depth_mm.pixels()[i] = KeyDepth(keys[i]);
    out.labels.pixels()[i] = KeyLabel(keys[i]);
  }
  return out;
}

}  // namespace mbtrack
