// What every tracking mode takes per frame (track/tracker.h): one image set per camera, in the
// order of the mode's cameras. One RGB-D camera (one or two hands) is the one-view case.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"  // Rgb8

namespace mbtrack {

struct FrameView {
  /// Depth in mm, 0 = none. The depth modes need it; calibrated colour views only with depth cues.
  Image<float> depth_mm;
  /// The colour image, registered to the depth when both are given. Calibrated views need it.
  Image<Rgb8> colour;
  /// The depth modes' skin map (nonzero = skin; the skin detector's raw mask, every blob,
  /// undilated: the segmentation chooses the hands and dilates), computed ahead by the reader
  /// (io/frame_tracker.h). Empty = depth only.
  Image<std::uint8_t> skin;
};

struct MultiFrame {
  std::vector<FrameView> views;
};

/// The one-view frame of the depth modes: depth (mm, 0 = none) and the skin map (empty = none).
inline MultiFrame DepthFrame(Image<float> depth_mm, Image<std::uint8_t> skin = {}) {
  MultiFrame frame;
  frame.views.push_back({std::move(depth_mm), {}, std::move(skin)});
  return frame;
}

}  // namespace mbtrack
