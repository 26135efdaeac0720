// Multi-view RGB-D sequences: several calibrated cameras seeing the same scene (hand-object
// tracking, attachment A "HOPE"), read and written with errors that name the file.
//
// Layout (../shared/realdata/hand-object/19 and 21 are the reference):
//   DIR/cameras.json          [{"name", "width", "height", "fx", "fy", "cx", "cy",
//                               "cam_from_world": [[4 x 4]] (rows, mm)}, ...] one per view
//   DIR/viewK/color/000000.png  8-bit RGB of camera K (K = the camera's index in cameras.json)
//   DIR/viewK/depth/000000.png  optional, 16-bit mm, 0 = no depth (all views or none)
//   DIR/viewK/label/000000.png  optional, 8-bit per-pixel owner (0 = background)
//   DIR/groundtruth.jsonl     optional, WORLD frame (io/pose_records.h, with "objects")
//   DIR/meta.json             optional, free-form description
// Frames are numbered consecutively from 0 in every view; all views hold the same frames.
// The world frame is the data's own (for the shared data and our synthetic sequences a
// camera-like frame: x right, y down, z forward). A camera's pose must be rigid: its rotation
// orthonormal within 1e-3 (it is re-orthonormalised on reading), det +1, last row 0 0 0 1.
// View folders are named after the camera's index ("view3"), not its "name", as in the data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"  // Rgb8
#include "mbtrack/track/multi_frame.h"

namespace mbtrack {

/// Calibrated cameras of a multi-view folder, in cameras.json order (or a selection of them).
struct CameraRig {
  std::vector<std::string> names;
  std::vector<Camera> cameras;  // intrinsics and cam_from_world (world frame, mm)
  int size() const { return static_cast<int>(cameras.size()); }
};

/// Reads a cameras.json. Throws std::runtime_error naming the file (and the camera's index and
/// name) for an unreadable file or invalid JSON, a value that is not a non-empty list, a missing
/// field, a missing or non-4x4 cam_from_world, a pose that is not rigid (see above) and invalid
/// intrinsics (Intrinsics::Validate).
CameraRig ReadCameraRig(const std::string& path);

/// Writes a cameras.json atomically (io/file_output.h). Throws std::invalid_argument for a rig
/// whose names and cameras differ in number or whose cameras are invalid, std::runtime_error
/// naming the file when writing fails.
void WriteCameraRig(const std::string& path, const CameraRig& rig);

/// Whether `dir` holds a cameras.json (a multi-view folder; single-view ones hold camera.json).
bool IsMultiViewFolder(const std::string& dir);

/// Parses a view selection "0,3,5" (indices into a rig of num_views cameras, in the given
/// order). Throws std::invalid_argument naming the text for an empty list or item, junk, an
/// index out of [0, num_views) or a repeated index.
std::vector<int> ParseViewList(const std::string& text, int num_views);

/// The images of one frame, one per selected view in the reader's view order.
struct MultiViewFrame {
  int index = 0;  // frame number (file name)
  std::vector<Image<Rgb8>> color;
  std::vector<Image<float>> depth_mm;  // empty when the folder has no depth; 0 = no depth
};

/// The frame as the tracker takes it (track/multi_frame.h): its images moved into one view each.
MultiFrame ToMultiFrame(MultiViewFrame frame);

/// Reads a multi-view folder. Open() checks the layout; Read() each frame's files. Thread-safe:
/// Read() is const and only reads files.
class MultiViewReader {
 public:
  /// `views`: indices into cameras.json, in the order wanted (empty = all, in file order).
  /// Throws std::runtime_error naming the file or folder for a missing or bad cameras.json, a
  /// view index out of range or repeated, a missing viewK/ or viewK/color/ folder, no frames, a
  /// gap in the numbering, a view missing a frame of view 0 (or holding one more), depth in some
  /// selected views but not in all, or a depth frame missing.
  static MultiViewReader Open(const std::string& dir, std::vector<int> views = {});

  int num_frames() const { return num_frames_; }
  int num_views() const { return rig_.size(); }
  /// The selected cameras, in the selection's order.
  const CameraRig& rig() const { return rig_; }
  /// Indices of the selected cameras in cameras.json.
  const std::vector<int>& view_indices() const { return view_indices_; }
  bool has_depth() const { return has_depth_; }
  const std::string& dir() const { return dir_; }
  /// DIR/groundtruth.jsonl, or empty when absent.
  std::string groundtruth_path() const;
  /// Path of frame i's colour / depth image in selected view v.
  std::string ColorPath(int v, int i) const;
  std::string DepthPath(int v, int i) const;

  /// Reads frame i in [0, num_frames()). Throws std::runtime_error naming the file for an
  /// unreadable PNG or one whose size is not its camera's (both sizes given), a colour image
  /// that is not 8-bit RGB, a depth image that is not single-channel; std::out_of_range for a
  /// bad i.
  MultiViewFrame Read(int i) const;

 private:
  MultiViewReader() = default;
  std::string dir_;
  CameraRig rig_;
  std::vector<int> view_indices_;
  int num_frames_ = 0;
  bool has_depth_ = false;
};

/// Folder of view `view` (its index in cameras.json): DIR/viewK.
std::string ViewFolder(const std::string& dir, int view);

/// Writes frame.color[k] (and depth_mm[k], (*labels)[k] when given) as DIR/viewK/color/,
/// depth/, label/ NNNNNN.png for every view k = 0, 1, ... of `frame` (all views of the rig, in
/// cameras.json order), creating the folders. Depth is rounded to mm (0 stays 0, clamped to
/// 65535). Throws std::invalid_argument when the numbers of colour, depth and label images
/// differ, std::runtime_error naming the file when writing fails. Safe to call from several
/// threads for different frames.
void WriteMultiViewFrame(const std::string& dir, const MultiViewFrame& frame,
                         const std::vector<Image<std::uint8_t>>* labels = nullptr);

}  // namespace mbtrack
