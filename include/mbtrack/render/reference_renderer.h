// The brute-force reference renderer: one ray per pixel against every primitive, solved in
// double precision in each primitive's own unit-shape coordinates. Slow and simple on purpose:
// tests compare the fast renderer with it.
#pragma once

#include <span>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/model/primitive.h"

namespace mbtrack {

/// Per pixel: camera depth in mm (0 = background) and label (0 = background).
struct ReferenceRendering {
  Image<double> depth;
  Image<std::uint8_t> label;
};

/// Renders `primitives` with `camera` (image size = its intrinsics). Primitives that are not
/// entirely in front of the camera are skipped, as in the fast renderer.
ReferenceRendering RenderReference(std::span<const Primitive> primitives, const Camera& camera);

}  // namespace mbtrack
