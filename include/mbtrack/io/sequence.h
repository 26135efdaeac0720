// RGB-D sequences on disk: mbtrack's own folder layout (read and write) and the NYU Hand Pose
// dataset's layout (read), with errors that name the offending file.
//
// mbtrack layout (docs/data.md):
//   DIR/camera.json        {"width", "height", "fx", "fy", "cx", "cy"[, "depth_scale_mm"]}
//   DIR/depth/000000.png   16-bit single channel; depth in mm = value * depth_scale_mm
//                          (default 1); 0 = no measurement
//   DIR/color/000000.png   optional, 8-bit RGB, registered to depth, same size
//   DIR/groundtruth.jsonl  optional (io/pose_records.h)
// Frames are numbered consecutively from any start; the number is the frame index.
// NYU layout: DIR/depth_1_0000001.png (8-bit RGB PNG, depth mm = G * 256 + B, 640x480) and
// optionally DIR/rgb_1_0000001.png, numbered from 1; the intrinsics are NYU's fixed ones.
#pragma once

#include <cstdint>
#include <string>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"  // Rgb8

namespace mbtrack {

enum class SequenceFormat { kMbtrack, kNyu };

/// Parses "mbtrack" / "nyu"; throws std::invalid_argument otherwise.
SequenceFormat ParseSequenceFormat(const std::string& name);

/// One frame of a sequence.
struct SequenceFrame {
  int index = 0;          // frame number as in the file names
  Image<float> depth_mm;  // 0 = no depth
  Image<Rgb8> rgb;        // empty when the sequence has no colour
  /// Filled only by a frame source's prepare step (io/frame_source.h): the frame's skin map and
  /// the milliseconds it took; empty otherwise.
  Image<std::uint8_t> skin;
  double skin_ms = 0;
};

/// NYU Hand Pose dataset's depth camera (Kinect 1 of the dataset).
Camera NyuCamera();

/// Reads a sequence folder. Open() checks the layout (camera, frame numbering, colour frames for
/// every depth frame); Read() checks each frame's files. Thread-safe: Read() is const and only
/// reads files.
class SequenceReader {
 public:
  /// Throws std::runtime_error naming the file for a missing folder or camera.json, an invalid
  /// camera, no frames, a gap in the numbering or a colour frame missing.
  static SequenceReader Open(const std::string& dir, SequenceFormat format);

  const Camera& camera() const { return camera_; }
  int num_frames() const { return num_frames_; }
  /// Index (file number) of the first frame; frame i has index first_index() + i.
  int first_index() const { return first_index_; }
  bool has_color() const { return has_color_; }
  /// mm per depth unit (mbtrack: camera.json's depth_scale_mm; NYU: 1).
  double depth_scale_mm() const { return depth_scale_mm_; }
  /// The folder's groundtruth.jsonl, or empty when it has none.
  std::string groundtruth_path() const;

  /// Reads frame i in [0, num_frames()). Throws std::runtime_error naming the file for a corrupt
  /// PNG, a size other than the camera's, 8-bit mbtrack depth or a colour image that is not
  /// 8-bit RGB; std::out_of_range for a bad i.
  SequenceFrame Read(int i) const;

  /// Paths of frame i's depth and colour files (colour empty without colour).
  std::string DepthPath(int i) const;
  std::string ColorPath(int i) const;

 private:
  SequenceReader() = default;
  std::string dir_;
  SequenceFormat format_ = SequenceFormat::kMbtrack;
  Camera camera_;
  double depth_scale_mm_ = 1.0;
  int first_index_ = 0;
  int num_frames_ = 0;
  bool has_color_ = false;
};

/// Writes DIR/camera.json (creating DIR and DIR/depth; DIR/color appears with the first colour
/// frame). Only the intrinsics are
/// written: sequences are in the depth camera's frame. Throws std::runtime_error on failure.
void WriteSequenceCamera(const std::string& dir, const Intrinsics& intrinsics, double depth_scale_mm = 1.0);

/// Writes frame.depth_mm (and frame.rgb when not empty) under DIR in the mbtrack layout; depth
/// is divided by depth_scale_mm and rounded (0 stays 0; clamped to 65535). Throws
/// std::runtime_error naming the file on failure. Safe to call from several threads for
/// different frames.
void WriteSequenceFrame(const std::string& dir, const SequenceFrame& frame, double depth_scale_mm = 1.0);

/// 8-bit colour PNG (RGB or RGBA, alpha ignored). Throws std::runtime_error naming the file if it
/// is missing, corrupt, grey or not 8-bit.
Image<Rgb8> ReadRgbPng(const std::string& path);
void WriteRgbPng(const std::string& path, const Image<Rgb8>& rgb);

/// A binary mask PNG (8-bit, any channel count; a pixel is set when its first channel is
/// >= 128) as 0/1. Throws std::runtime_error naming the file.
Image<std::uint8_t> ReadMaskPng(const std::string& path);
/// Writes a 0/1 (or 0/nonzero) mask as an 8-bit 0/255 PNG.
void WriteMaskPng(const std::string& path, const Image<std::uint8_t>& mask);

/// Path of frame `index` in a subfolder of an mbtrack sequence: DIR/SUB/000042.png.
std::string SequenceFramePath(const std::string& dir, const std::string& sub, int index);

}  // namespace mbtrack
