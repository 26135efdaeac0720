#include "mbtrack/render/tile_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "mbtrack/core/simd.h"

namespace mbtrack {
namespace {

using Quadratic = PreparedPrimitive::Quadratic;
using Affine = PreparedPrimitive::Affine;

// An affine vector field f(u, v) = c + du * u + dv * v over box-relative pixels.
struct AffineField {
  Eigen::Vector3d c, du, dv;
};

// Sum over components i of sign[i] * f_i(u, v)^2, as a Quadratic.
Quadratic SignedSquares(const AffineField& f, const Eigen::Vector3d& sign) {
  double xx = 0, xy = 0, yy = 0, x = 0, y = 0, c = 0;
  for (int i = 0; i < 3; ++i) {
    const double s = sign[i], a = f.c[i], bu = f.du[i], bv = f.dv[i];
    xx += s * bu * bu;
    xy += 2 * s * bu * bv;
    yy += s * bv * bv;
    x += 2 * s * a * bu;
    y += 2 * s * a * bv;
    c += s * a * a;
  }
  return {float(xx), float(xy), float(yy), float(x), float(y), float(c)};
}

Quadratic Add(const Quadratic& p, const Quadratic& q) {
  return {p.xx + q.xx, p.xy + q.xy, p.yy + q.yy, p.x + q.x, p.y + q.y, p.c + q.c};
}

// Dot product of a constant vector with an affine field, weighted by sign.
Affine SignedDot(const Eigen::Vector3d& w, const AffineField& f, const Eigen::Vector3d& sign) {
  const Eigen::Vector3d ws = w.cwiseProduct(sign);
  return {float(ws.dot(f.du)), float(ws.dot(f.dv)), float(ws.dot(f.c))};
}

Affine Component(const AffineField& f, int i) { return {float(f.du[i]), float(f.dv[i]), float(f.c[i])}; }

AffineField Cross(const Eigen::Vector3d& w, const AffineField& f) {
  return {w.cross(f.c), w.cross(f.du), w.cross(f.dv)};
}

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

template <int kLanes>
inline int RasterizeEllipsoidRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  int tests = 0;
  const int n = p.x1 - p.x0 + 1;
  const std::uint32_t label = p.label;
  const float c = p.c;
  for (int y = p.y0; y <= p.y1; ++y) {
    const float v = float(y - p.y0);
    const float d2 = p.disc.xx, d1 = p.disc.xy * v + p.disc.x, d0 = (p.disc.yy * v + p.disc.y) * v + p.disc.c;
    const float b1 = p.b.x, b0 = p.b.y * v + p.b.c;
    int spans[4];
    if (RowSpans(d2, d1, d0, n, spans) == 0) continue;  // an ellipse: at most one span
    tests += DrawSpan<kLanes>(keys + y * tile_width, tile_width, p.x0, spans[0], spans[1], [&](float u) {
      const float disc = (d2 * u + d1) * u + d0;
      const float b = b1 * u + b0;
      // Near root c / (sqrt(disc) - b): b < 0 for a primitive in front, so no cancellation.
      const float t = c / (std::sqrt(std::max(disc, 0.0f)) - b);
      return HitKey(disc >= 0.0f, t, label);
    });
  }
  return tests;
}

// Lateral surface (and, if kCapped, end disks) of a unit truncated cone. Boolean logic uses
// & and | rather than && and ||: no branches, so the loop vectorises.
template <int kLanes, bool kCapped>
inline int RasterizeConeRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  int tests = 0;
  const int n = p.x1 - p.x0 + 1;
  const std::uint32_t label = p.label;
  const float c = p.c, ox = p.origin[0], oy = p.origin[1], oz = p.origin[2];
  const float taper_sq = p.taper_sq;
  for (int y = p.y0; y <= p.y1; ++y) {
    const float v = float(y - p.y0);
    const float d2 = p.disc.xx, d1 = p.disc.xy * v + p.disc.x, d0 = (p.disc.yy * v + p.disc.y) * v + p.disc.c;
    const float a2 = p.a.xx, a1 = p.a.xy * v + p.a.x, a0 = (p.a.yy * v + p.a.y) * v + p.a.c;
    const float b1 = p.b.x, b0 = p.b.y * v + p.b.c;
    const float dx1 = p.dir[0].x, dx0 = p.dir[0].y * v + p.dir[0].c;
    const float dy1 = p.dir[1].x, dy0 = p.dir[1].y * v + p.dir[1].c;
    const float dz1 = p.dir[2].x, dz0 = p.dir[2].y * v + p.dir[2].c;
    auto key = [&](float u) {
      const float disc = (d2 * u + d1) * u + d0;
      const float a = (a2 * u + a1) * u + a0;
      const float b = b1 * u + b0;
      const float dz = dz1 * u + dz0;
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
        const float dx = dx1 * u + dx0, dy = dy1 * u + dy0;
        const float tc0 = -oz / dz, tc1 = (1.0f - oz) / dz;
        const float x0 = ox + tc0 * dx, y0 = oy + tc0 * dy;
        const float x1 = ox + tc1 * dx, y1 = oy + tc1 * dy;
        const bool h0 = (tc0 > 0.0f) & (x0 * x0 + y0 * y0 <= 1.0f);
        const bool h1 = (tc1 > 0.0f) & (x1 * x1 + y1 * y1 <= taper_sq);
        t = std::min(t, std::min(h0 ? tc0 : big, h1 ? tc1 : big));
      }
      return HitKey(t < big, t, label);
    };
    int spans[4];
    const int num_spans = RowSpans(d2, d1, d0, n, spans);
    for (int span = 0; span < num_spans; ++span) {
      tests += DrawSpan<kLanes>(keys + y * tile_width, tile_width, p.x0, spans[2 * span], spans[2 * span + 1], key);
    }
  }
  return tests;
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
inline int RasterizeRows(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  switch (p.kind) {
    case PrimitiveKind::kEllipsoid:
      return RasterizeEllipsoidRows<kLanes>(p, tile_width, keys);
    case PrimitiveKind::kCone:
      return p.capped ? RasterizeConeRows<kLanes, true>(p, tile_width, keys)
                      : RasterizeConeRows<kLanes, false>(p, tile_width, keys);
    case PrimitiveKind::kBox:
      return RasterizeBoxRows<kLanes>(p, tile_width, keys);
  }
  return 0;
}

MBTRACK_SIMD_CLONES
int Rasterize8(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  return RasterizeRows<8>(p, tile_width, keys);
}

#if MBTRACK_HAS_WIDE_SIMD
// 16-pixel chunks in one AVX-512 register: a finger's row span (5-20 pixels) takes one or two
// vector operations instead of two or three. +16% hypotheses/s on a Zen 5 host (full-width
// 512-bit units), against +6% for the 8-pixel kernels' own AVX-512 clone (docs/performance.md).
MBTRACK_WIDE_SIMD
int Rasterize16(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys) {
  return RasterizeRows<16>(p, tile_width, keys);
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

// Cloned like the pixel kernels: the per-primitive set-up (double-precision 3x3 algebra, the
// projected extents) is about a seventh of a hypothesis's time, and FMA and AVX help it too.
MBTRACK_SIMD_CLONES
bool PreparePrimitive(const Primitive& primitive, const Camera& tile_camera, PreparedPrimitive* out) {
  const Intrinsics& k = tile_camera.intrinsics;
  const Eigen::Affine3d cam_from_unit = tile_camera.cam_from_world * primitive.world_from_unit;
  if (MinDepth(primitive, cam_from_unit) < kNearPlaneMm) return false;
  const Eigen::Matrix3d& lc = cam_from_unit.linear();
  const Eigen::Vector3d& pc = cam_from_unit.translation();
  const Extent e = ExtentInFront(primitive, cam_from_unit, tile_camera);
  if (!(e.u1 >= e.u0 && e.v1 >= e.v0)) return false;  // also rejects NaN
  const double lo_x = std::max(std::ceil(e.u0), 0.0), hi_x = std::min(std::floor(e.u1), k.width - 1.0);
  const double lo_y = std::max(std::ceil(e.v0), 0.0), hi_y = std::min(std::floor(e.v1), k.height - 1.0);
  if (lo_x > hi_x || lo_y > hi_y) return false;

  PreparedPrimitive& p = *out;
  p.kind = primitive.kind;
  p.capped = primitive.capped;
  p.label = primitive.label;
  p.x0 = int(lo_x);
  p.x1 = int(hi_x);
  p.y0 = int(lo_y);
  p.y1 = int(hi_y);

  // Rays in unit-shape coordinates: origin o (the camera centre) plus t * D(u, v), where
  // D = unit_from_cam * ((x - cx) / fx, (y - cy) / fy, 1) is affine in box-relative pixels.
  const Eigen::Matrix3d li = lc.inverse();
  const Eigen::Vector3d o = -li * pc;
  AffineField d;
  d.du = li.col(0) / k.fx;
  d.dv = li.col(1) / k.fy;
  d.c = li * Eigen::Vector3d((p.x0 - k.cx) / k.fx, (p.y0 - k.cy) / k.fy, 1.0);
  for (int i = 0; i < 3; ++i) {
    p.origin[i] = float(o[i]);
    p.dir[i] = Component(d, i);
  }
  p.taper_sq = float(primitive.taper * primitive.taper);
  const Eigen::Vector3d plus(1, 1, 1), minus(-1, -1, -1);
  switch (primitive.kind) {
    case PrimitiveKind::kEllipsoid:
      // |o + t D|^2 = 1: b = o.D, c = |o|^2 - 1, disc = b^2 - |D|^2 c = |D|^2 - |o x D|^2.
      p.b = SignedDot(o, d, plus);
      p.c = float(o.squaredNorm() - 1.0);
      p.disc = Add(SignedSquares(d, plus), SignedSquares(Cross(o, d), minus));
      p.a = {};
      break;
    case PrimitiveKind::kCone: {
      // x^2 + y^2 - (1 + k z)^2 = 0 with k = taper - 1 is a Minkowski form <w, w> with
      // signature (+, +, -) on w = (x, y, 1 + k z). Along the ray w = e + t f with
      // e = (ox, oy, 1 + k oz), f = (Dx, Dy, k Dz):  a = <f, f>, b = <e, f>, c = <e, e>, and
      // b^2 - ac = g_x^2 + g_y^2 - g_z^2 with g = e x f (Euclidean cross product).
      const double kk = primitive.taper - 1.0;
      const Eigen::Vector3d e3(o.x(), o.y(), 1.0 + kk * o.z());
      const Eigen::Vector3d scale(1, 1, kk), sig(1, 1, -1);
      AffineField f{d.c.cwiseProduct(scale), d.du.cwiseProduct(scale), d.dv.cwiseProduct(scale)};
      p.a = SignedSquares(f, sig);
      p.b = SignedDot(e3, f, sig);
      p.c = float(e3.x() * e3.x() + e3.y() * e3.y() - e3.z() * e3.z());
      p.disc = SignedSquares(Cross(e3, f), sig);
      break;
    }
    case PrimitiveKind::kBox:
      p.a = p.disc = {};
      p.b = {};
      p.c = 0;
      break;
  }
  return true;
}

bool RasterChunkAvailable(RasterChunk chunk) { return chunk != RasterChunk::k16 || WideSimdAvailable(); }

int RasterizePrimitive(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys, RasterChunk chunk) {
  if (chunk == RasterChunk::kAuto) chunk = RasterChunkAvailable(RasterChunk::k16) ? RasterChunk::k16 : RasterChunk::k8;
  if (!RasterChunkAvailable(chunk)) throw std::invalid_argument("16-pixel raster chunks need AVX-512 (x86-64-v4)");
#if MBTRACK_HAS_WIDE_SIMD
  if (chunk == RasterChunk::k16) return Rasterize16(p, tile_width, keys);
#endif
  return Rasterize8(p, tile_width, keys);
}

std::int64_t RenderTile(std::span<const Primitive> primitives, const Camera& tile_camera, std::span<std::uint32_t> keys,
                        RasterChunk chunk) {
  std::fill(keys.begin(), keys.end(), kBackgroundKey);
  std::int64_t tests = 0;
  PreparedPrimitive prepared;
  for (const Primitive& primitive : primitives) {
    if (!PreparePrimitive(primitive, tile_camera, &prepared)) continue;
    tests += RasterizePrimitive(prepared, tile_camera.intrinsics.width, keys.data(), chunk);
  }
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
