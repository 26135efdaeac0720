// The fast renderer: primitives -> one tile of depth + label keys, by analytic ray casting.
//
// Every primitive is an affine image of a unit quadric (or cube), so along the ray of pixel
// (x, y) its intersection is a quadratic whose coefficients are low-degree polynomials in x and
// y. Per primitive (once per tile) we compute, in double precision, those polynomials relative
// to the primitive's exact screen bounding box; per pixel, inside that box only, a few
// vectorised float operations evaluate them, take the near root, depth-test and write. Depth is
// the camera z in mm (rays are scaled so that z = 1 along them).
//
// Numerics: the discriminant is evaluated in the cancellation-free form |D|^2 - |o x D|^2
// (Lagrange's identity) rather than b^2 - ac, so silhouettes stay exact to ~1e-5 pixel even for
// a 10 mm sphere 2.5 m away.
//
// Primitives not entirely in front of the camera (closer than kNearPlaneMm at any point) are
// not drawn; the brute-force reference renderer follows the same rule.
#pragma once

#include <cstdint>
#include <span>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/model/primitive.h"
#include "mbtrack/render/tile.h"

namespace mbtrack {

inline constexpr double kNearPlaneMm = 1.0;

/// A primitive set up for one tile camera: its pixel box and per-pixel polynomials. Plain data.
struct PreparedPrimitive {
  /// Quadratic q(u, v) = ((xx u + xy v + x) u + (yy v + y) v + c) in box-relative pixels.
  struct Quadratic {
    float xx, xy, yy, x, y, c;
  };
  /// Affine l(u, v) = x u + y v + c in box-relative pixels.
  struct Affine {
    float x, y, c;
  };
  PrimitiveKind kind;
  bool capped;
  std::uint8_t label;
  int x0, y0, x1, y1;  // inclusive pixel box, clipped to the tile
  Quadratic disc;      // discriminant (>= 0 on the silhouette of the unbounded quadric)
  Quadratic a;         // kCone: quadratic coefficient of the ray equation
  Affine b;            // half linear coefficient of the ray equation
  Affine dir[3];       // ray direction in unit-shape coordinates (kCone: z; kBox: x, y, z)
  float c;             // constant coefficient of the ray equation
  float origin[3];     // camera centre in unit-shape coordinates
  float taper_sq;      // kCone: taper^2 (end-cap radius test)
};

/// Sets up `primitive` for `tile_camera` (whose intrinsics size is the tile). Returns false
/// when it covers no pixel or is not entirely in front of the camera.
bool PreparePrimitive(const Primitive& primitive, const Camera& tile_camera, PreparedPrimitive* out);

/// PreparePrimitive over all `primitives`, the ellipsoids and the cones set up several at a time
/// in vector registers (bit-identical to PreparePrimitive on each). Writes those that cover a
/// pixel to `out`, grouped by kind rather than in input order (the order a tile's primitives
/// are drawn in does not change it), and returns their number. std::invalid_argument when `out`
/// is smaller than `primitives`.
int PreparePrimitives(std::span<const Primitive> primitives, const Camera& tile_camera,
                      std::span<PreparedPrimitive> out);

/// Pixels per chunk of the rasterizers' vector loops: 8 (an AVX2 register of floats) or 16 (an
/// AVX-512 register; only where WideSimdAvailable(), core/simd.h). Both draw the same keys, bit
/// for bit; they differ in the pixel tests done. kAuto takes the widest this CPU runs.
enum class RasterChunk { kAuto, k8, k16 };

/// Whether `chunk` runs on this CPU with this build.
bool RasterChunkAvailable(RasterChunk chunk);

/// Draws a prepared primitive into `keys` (tile_width x tile_height, row-major), keeping the
/// nearer of old and new at each pixel. Returns the number of pixel tests.
/// std::invalid_argument for a chunk that is not available.
int RasterizePrimitive(const PreparedPrimitive& p, int tile_width, std::uint32_t* keys,
                       RasterChunk chunk = RasterChunk::kAuto);

/// Pixel box [u0, u1] x [v0, v1] (continuous pixel coordinates) of a primitive's projection;
/// false when it is not entirely in front of the camera.
bool ProjectedBox(const Primitive& primitive, const Camera& camera, double box[4]);

/// Union of ProjectedBox over primitives in front of the camera; false if none is.
bool ProjectedBox(std::span<const Primitive> primitives, const Camera& camera, double box[4]);

/// True when every point of `primitive` lies at camera depth >= kNearPlaneMm.
bool EntirelyInFront(const Primitive& primitive, const Camera& camera);

/// Clears `keys` (tile_camera width x height) to background and draws all primitives. Returns
/// the number of pixel-primitive tests (the work done; benchmarks report it). Allocates nothing.
/// `drawn_rows`, when given, gets the rows drawn in (the union of the primitives' boxes' rows:
/// no key outside them is written).
std::int64_t RenderTile(std::span<const Primitive> primitives, const Camera& tile_camera, std::span<std::uint32_t> keys,
                        RasterChunk chunk = RasterChunk::kAuto, TileRows* drawn_rows = nullptr);

/// Depth (mm, 0 = background) and label (0 = background) images of a rendering.
struct RenderedImages {
  Image<float> depth_mm;
  Image<std::uint8_t> labels;
};

/// Renders `primitives` at the camera's full size into images (allocates: for outputs and
/// observations, not for the inner loop, which keeps keys).
RenderedImages RenderImages(std::span<const Primitive> primitives, const Camera& camera);

}  // namespace mbtrack
