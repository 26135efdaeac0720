// The edge cue of attachment A (§2.1): Canny edges of a colour image and their distance
// transform o_d, the map the hand-object objective samples under the model's rendered edges.
#pragma once

#include <cstdint>
#include <string>

#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"

namespace mbtrack {

struct EdgeCueOptions {
  double canny_low = 40;  // hysteresis thresholds of Canny on the grey image (L2 gradient)
  double canny_high = 100;
  double blur_sigma_px = 1.0;  // Gaussian smoothing before Canny (0 = none)

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// Canny edge map of `rgb` (1 = edge, 0 = not).
Image<std::uint8_t> DetectEdges(const Image<Rgb8>& rgb, const EdgeCueOptions& options);

/// Euclidean distance (pixels) from every pixel to the nearest nonzero pixel of `edges`;
/// `no_edge_px` everywhere when there is none.
Image<float> EdgeDistance(const Image<std::uint8_t>& edges, float no_edge_px = 1000.0f);

}  // namespace mbtrack
