// Isolating the hand(s) in a depth frame (attachment B §2.1, C §2.1): a skin mask (when colour
// is available) or depth alone selects the hands' pixels; depth is kept only within a window
// around the hands (±25 cm of a previous position, or of the chosen region's median on the
// first frame). Without a previous position the hand is chosen among the frame's regions by
// what a hand is (observe/hand_selection.h: metric size, shape, in front of the body; a face or
// a torso is not a hand, a forearm is cut at the wrist), not by area. With one, the skin within
// `radius_mm` of a previous palm is kept. The mask is then dilated (r = 5 px, the paper's
// conservative extent). Output: the observation maps o_d (gated depth) and o_s (hand mask), one
// pair for all hands (two hands are explained jointly).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/observe/hand_selection.h"

namespace mbtrack {

/// Values of HandSegmentation::mask: where the hand itself was seen (skin, or a depth region),
/// and the dilation's rim around it (the paper's conservative extent, not seen as hand).
inline constexpr std::uint8_t kHandMaskRim = 1;
inline constexpr std::uint8_t kHandMaskSeen = 2;

struct HandSegmentationOptions {
  double depth_window_mm = 250.0;   // keep depth within this of the reference depth
  double radius_mm = 250.0;         // with a previous position: 3D radius around it
  int min_pixels = 30;              // fewer hand pixels than this = no hand in view
  int max_regions = 1;              // regions (hands) kept: 2 for two hands
  int dilation_radius_px = 5;       // of the skin mask (0 = none)
  double forearm_margin_mm = 25.0;  // with wrist planes: kept up to this beyond the wrist
  /// How the hand is chosen on a frame without a previous position (with or without skin).
  HandSelectionOptions selection;

  std::string Validate() const;
};

struct HandSegmentation {
  Image<float> depth_mm;       // o_d: depth on hand pixels, 0 elsewhere
  Image<std::uint8_t> mask;    // o_s: kHandMaskSeen / kHandMaskRim on hand pixels, 0 elsewhere
  int pixels = 0;              // number of hand pixels
  int valid_depth_pixels = 0;  // pixels with any depth in the frame
  double median_depth_mm = 0;  // of the hand pixels
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // of the hand's 3D points, camera frame
  double box[4] = {0, 0, 0, 0};                           // pixel box u0, v0, u1, v1 of the hand pixels

  bool found(const HandSegmentationOptions& o) const { return pixels >= o.min_pixels; }
};

/// Where a tracked hand's forearm begins: the wrist and the direction from it into the hand
/// (towards the middle finger's knuckle). Pixels more than `margin_mm` on the forearm's side of
/// the plane through the wrist are not the hand.
struct WristPlane {
  Eigen::Vector3d wrist_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d into_hand = Eigen::Vector3d::UnitY();
};

/// Segments the hand(s). `skin`, when given (same size as depth; nonzero = skin: the skin
/// detector's raw mask, every blob, undilated), holds the candidate pixels; otherwise depth
/// does. With previous palm positions (camera frame): the pixels within radius_mm of one, the
/// max_regions largest regions of them; else the max_regions best hand candidates
/// (SelectHandCandidates; none when nothing in view is hand-like). Depth is gated around the
/// nearest previous palm (or the chosen regions' depth). `previous_wrists`, when given (one per
/// previous palm), cuts each tracked hand's forearm at its wrist plane. Throws
/// std::invalid_argument on mismatched sizes.
HandSegmentation SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin, const Camera& camera,
                             std::span<const Eigen::Vector3d> previous_palms_mm, const HandSegmentationOptions& options,
                             std::span<const WristPlane> previous_wrists = {});
/// The same into *out, reusing its images when they have the frame's size (a tracker's
/// segmentation of every frame: fresh full-frame images would be fresh pages to fault in).
void SegmentHand(const Image<float>& depth_mm, const Image<std::uint8_t>* skin, const Camera& camera,
                 std::span<const Eigen::Vector3d> previous_palms_mm, const HandSegmentationOptions& options,
                 std::span<const WristPlane> previous_wrists, HandSegmentation* out);

/// A connected region of a segmentation's mask.
struct MaskRegion {
  int pixels = 0;
  double box[4] = {0, 0, 0, 0};                           // u0, v0, u1, v1
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // of its pixels with depth
  int with_depth = 0;                                     // pixels with depth
};
/// The `count` largest 8-connected regions of seg.mask, largest first.
std::vector<MaskRegion> LargestRegions(const HandSegmentation& seg, const Camera& camera, int count);

/// Nearest-neighbour resampling of the part `roi` of `image` into width x height pixels (the
/// tile grid of ZoomToRoi); pixels outside the image get `outside`.
template <typename T>
Image<T> ResampleNearest(const Image<T>& image, const Roi& roi, int width, int height, T outside = T{}) {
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
