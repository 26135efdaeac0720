// Isolating the hand(s) in a depth frame (attachment B §2.1, C §2.1): a skin mask (when colour
// is available) or depth alone selects the hands' pixels; depth is kept only within a window
// around the hands (±25 cm of a previous position, or of the region's median on the first
// frame). Output: the observation maps o_d (gated depth) and o_s (hand mask), one pair for all
// hands (two hands are explained jointly).
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"

namespace mbtrack {

struct HandSegmentationOptions {
  double depth_window_mm = 250.0;  // keep depth within this of the reference depth
  double radius_mm = 250.0;        // depth-only with a previous position: 3D radius around it
  double near_band_mm = 200.0;     // depth-only, no previous position: band behind the nearest surface
  int min_pixels = 30;             // fewer hand pixels than this = no hand in view
  int max_regions = 1;             // depth only: connected regions kept (2 for two hands)

  std::string Validate() const;
};

struct HandSegmentation {
  Image<float> depth_mm;          // o_d: depth on hand pixels, 0 elsewhere
  Image<std::uint8_t> mask;       // o_s: 1 on hand pixels
  int pixels = 0;                 // number of hand pixels
  int valid_depth_pixels = 0;     // pixels with any depth in the frame
  double median_depth_mm = 0;     // of the hand pixels
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // of the hand's 3D points, camera frame
  double box[4] = {0, 0, 0, 0};   // pixel box u0, v0, u1, v1 of the hand pixels

  bool found(const HandSegmentationOptions& o) const { return pixels >= o.min_pixels; }
};

/// Segments the hand(s). `skin`, when given (same size as depth; nonzero = skin, typically the
/// skin detector's largest dilated blobs), selects candidate pixels; otherwise depth does: near
/// the previous palm positions (camera frame) when known, else the max_regions largest regions
/// within near_band_mm of the nearest surface. Depth is gated around the nearest previous palm
/// (or the median). Throws std::invalid_argument on mismatched sizes.
HandSegmentation SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin,
                             const Camera& camera, std::span<const Eigen::Vector3d> previous_palms_mm,
                             const HandSegmentationOptions& options);

/// A connected region of a segmentation's mask.
struct MaskRegion {
  int pixels = 0;
  double box[4] = {0, 0, 0, 0};  // u0, v0, u1, v1
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // of its pixels with depth
  int with_depth = 0;            // pixels with depth
};
/// The `count` largest 8-connected regions of seg.mask, largest first.
std::vector<MaskRegion> LargestRegions(const HandSegmentation& seg, const Camera& camera, int count);

/// Nearest-neighbour resampling of the part `roi` of `image` into width x height pixels (the
/// tile grid of ZoomToRoi); pixels outside the image get `outside`.
template <typename T>
Image<T> ResampleNearest(const Image<T>& image, const Roi& roi, int width, int height,
                         T outside = T{}) {
  Image<T> out(width, height, outside);
  const double sx = roi.width / width, sy = roi.height / height;
  for (int j = 0; j < height; ++j) {
    const long v = std::lround(roi.y0 + (j + 0.5) * sy);  // as ZoomToRoi
    if (v < 0 || v >= image.height()) continue;
    for (int i = 0; i < width; ++i) {
      const long u = std::lround(roi.x0 + (i + 0.5) * sx);
      if (u >= 0 && u < image.width()) out(i, j) = image(static_cast<int>(u), static_cast<int>(v));
    }
  }
  return out;
}

}  // namespace mbtrack
