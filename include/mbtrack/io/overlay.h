// Overlay output: the fitted model drawn over the colour (or depth) image, so a user sees the
// fit, written as a video (.mp4 / .avi through OpenCV's FFmpeg backend) or a folder of PNGs.
// An .mp4 is H.264 (FFmpeg's libx264, which browsers and players open) when this OpenCV's FFmpeg
// has the encoder, else MPEG-4 Part 2; an .avi is Motion JPEG.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/model/primitive.h"

namespace mbtrack {

/// One frame to draw.
struct OverlayFrame {
  const Image<std::array<std::uint8_t, 3>>* rgb = nullptr;  // background; null: depth shown
  const Image<float>* depth_mm = nullptr;                   // used when rgb is null
  std::span<const Primitive> primitives;                    // the fitted model (empty: none)
  std::span<const Eigen::Vector3d> keypoints_mm;            // 21 keypoints per hand, camera frame
  std::string caption;                                      // e.g. "frame 12  tracked  E=3.2"
};

/// Writes overlay frames. Throws std::runtime_error naming the path if it cannot be opened.
class OverlayWriter {
 public:
  /// `path` ending in .mp4 or .avi: a video at `fps`; anything else: a folder of
  /// overlay_000000.png files (created). Throws when no encoder opens the video.
  OverlayWriter(const std::string& path, const Camera& camera, std::vector<Rgb> palette, double fps = 30.0);
  ~OverlayWriter();
  OverlayWriter(const OverlayWriter&) = delete;
  OverlayWriter& operator=(const OverlayWriter&) = delete;

  void Write(const OverlayFrame& frame);
  /// A video is encoded under a temporary name and appears under `path` only here; destroyed
  /// unfinished (an error stopped the run), the writer removes it. PNG frames are each written
  /// atomically, so a folder needs no Finish(). Throws std::runtime_error naming the path.
  void Finish();
  const std::string& path() const { return path_; }
  /// What is written: "h264", "mpeg4" (MPEG-4 Part 2), "mjpeg" or "png" (frames).
  const char* codec() const;

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mbtrack
