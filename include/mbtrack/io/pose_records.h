// Per-frame hand poses as JSON lines: ground truth (`groundtruth.jsonl`) and tracker output
// (`poses.jsonl`), for one hand or two.
//
// One JSON object per line. The one-hand form:
//   {"frame": 12, "keypoints_mm": [[x, y, z] x 21], "params": [27 numbers],
//    "objective": 0.41, "ms": 31.2, "status": "lost", "side": "left"}
// where only "frame" and "keypoints_mm" are required ("side" defaults to right); the two-hand
// form puts the hands in a list:
//   {"frame": 12, "hands": [{"side": "left", "keypoints_mm": [...], "params": [...],
//                            "status": "tracking"}, {"side": "right", ...}],
//    "objective": ..., "ms": ..., "status": ...}
// A record with a "status" may carry no hand at all ({"frame": 3, "status": "no_hand"}).
// Statuses: "tracking" (from the previous frame), "reinitialized" (a fresh start, verified),
// "lost" (a pose was estimated but does not fit: written for inspection, not trustworthy),
// "no_hand", "no_depth"; "ok", "tracked" and "initialized" (older files) mean a pose too.
// Keypoints are in the camera frame (mm), in the common 21-point order (model/hand_model.h).
//
// Hand-object records (multi-view folders, world frame) add manipulated objects and always use
// the "hands" form:
//   {"frame": 12, "hands": [{"side": "right", "keypoints_mm": [...], "params": [...],
//    "status": "tracking"}], "objects": [{"type": "cuboid", "world_from_object": [[4 x 4]],
//    "size_mm": [a, b, c], "name": "Box"}]}
// `size_mm`: an ellipsoid's three radii, a cuboid's three edge lengths, a cylinder's radius and
// height (axis = object z); `world_from_object` maps the object frame (centred) to the world.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/io/file_output.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/track/track_result.h"

namespace mbtrack {

/// One hand in one frame.
struct HandPoseRecord {
  Side side = Side::kRight;
  std::array<Eigen::Vector3d, kHandKeypoints> keypoints_mm;  // camera frame
  std::vector<double> params;                                // kHandParams values, or empty when not known
  /// This hand's status in the two-hand form (empty: as the record's).
  std::string status;
  /// The tracker's fit verdict inputs ("fit": {"explained", "confirmed"}): the share of the
  /// observed hand pixels the pose explains (for the frame as a whole) and the share of this
  /// hand's rendered pixels the observation confirms.
  std::optional<double> fit_explained, fit_confirmed;
  std::optional<double> fit_unexplained_core;  // "fit": {"unexplained_core"}: FitQuality's

  /// False when the hand's status says its pose is not trustworthy.
  bool has_pose() const;
};

/// Whether a status names a trustworthy pose: empty, "ok", "tracking", "tracked",
/// "reinitialized" or "initialized".
bool IsPoseStatus(const std::string& status);

/// One manipulated object in one frame.
struct ObjectPoseRecord {
  std::string type;  // "ellipsoid", "cuboid", "cylinder" (others are kept but not evaluated)
  std::string name;  // optional
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  std::vector<double> size_mm;  // 3 (ellipsoid, cuboid) or 2 (cylinder) values
};

/// One frame: zero, one or two hands plus the tracker's bookkeeping.
struct PoseRecord {
  int frame = 0;
  /// Empty only when `status` says why (e.g. "no_hand"); two hands are written in the "hands"
  /// form, one hand in the one-hand form.
  std::vector<HandPoseRecord> hands;
  /// Manipulated objects (hand-object records); non-empty = the "hands" form is written.
  std::vector<ObjectPoseRecord> objects;
  std::optional<double> objective;  // final objective value of the search
  std::optional<double> ms;         // pose estimation time of this frame
  /// A pose status (IsPoseStatus) when tracked; otherwise why the pose is not trustworthy
  /// ("lost", "no_hand", "no_depth", ...). Evaluation counts such frames as failures.
  std::string status;

  /// True when the record claims a trustworthy pose (IsPoseStatus).
  bool tracked() const { return IsPoseStatus(status); }
};

/// Parses one record. `source` (e.g. "poses.jsonl:12") prefixes error messages. Throws
/// std::invalid_argument for a missing or malformed field, a non-finite number, a hand count
/// other than 0 (with a status), 1 or 2, two hands of the same side, or an object whose
/// `world_from_object` is not a rigid 4 x 4 transform or whose size is not positive.
PoseRecord ParsePoseRecord(const nlohmann::json& j, const std::string& source);

/// The JSON object of a record (the inverse of ParsePoseRecord).
nlohmann::json PoseRecordToJson(const PoseRecord& record);

/// Reads a JSON-lines file (blank lines are skipped) and returns its records sorted by frame.
/// Throws std::runtime_error naming the file and line for an unreadable file, invalid JSON
/// (NaN and Infinity are not JSON), a bad record, a repeated frame or a file without records.
std::vector<PoseRecord> ReadPoseRecords(const std::string& path);

/// Writes records one line at a time to a temporary file beside `path` (io/file_output.h),
/// flushing each, and renames it to `path` on Commit(): `path` is complete or absent, never
/// half-written. A killed run leaves its finished frames in the temporary file; an object
/// destroyed without Commit() (an error stopped the run) removes it. Not thread-safe.
class PoseRecordWriter {
 public:
  /// Opens the temporary file; throws std::runtime_error naming `path` if it cannot.
  explicit PoseRecordWriter(const std::string& path);
  /// Appends one line and flushes; throws std::runtime_error if the write fails.
  void Write(const PoseRecord& record);
  /// Closes and renames to `path`; throws std::runtime_error naming it on failure.
  void Commit();
  const std::string& path() const { return file_.path(); }
  /// Where the lines go until Commit().
  const std::string& temporary_path() const { return file_.temporary_path(); }

 private:
  AtomicFileWriter file_;
};

/// Writes all records (a convenience over PoseRecordWriter).
void WritePoseRecords(const std::string& path, const std::vector<PoseRecord>& records);

/// A one-hand record from a parameter vector: keypoints by forward kinematics of `model`
/// (whose world frame must be the camera frame).
PoseRecord MakePoseRecord(int frame, const HandModel& model, std::span<const double> params);
/// A record of one or two hands: `params` holds kHandParams values per model, in the models'
/// order (two hands: left then right, as CompositeDecoder's children).
PoseRecord MakePoseRecord(int frame, std::span<const HandModel> models, std::span<const double> params);

/// The record of a tracker's frame (track/tracker.h), the same for every mode and caller: its
/// status; every part with a pose (a lost one too, for inspection, with its status), hands
/// with their keypoints, parameters and, in the depth modes, the verdict's pixel shares
/// ("fit"), objects with their type, pose and sizes; the objective when there is a pose. `ms`
/// is left for the caller.
PoseRecord TrackRecord(const TrackResult& result, int frame);

}  // namespace mbtrack
