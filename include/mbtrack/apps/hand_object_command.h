// `mbtrack track` on a multi-view folder (one with cameras.json, io/multiview.h): the hand and
// the object it manipulates (attachment A), or the hand alone (--object none), from the
// colour views; poses with objects out in world coordinates, optional overlay images per view.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mbtrack/io/pose_records.h"
#include "mbtrack/track/hand_object_mode.h"

namespace mbtrack {

struct HandObjectTrackOptions {
  std::string input_dir;
  std::string poses_path;
  std::string overlay_dir;       // optional: one folder of PNGs per view
  std::string views;             // e.g. "0,3,5"; empty = all
  std::string object;            // ellipsoid | cuboid | cylinder | auto | none; empty = the ground
                                 // truth's type when there is one, else auto
  std::string hand_spec_path;    // optional hand dimensions
  std::string skin_model_path;   // optional skin colour model
  bool init_groundtruth = true;  // false: found from the first multiframe (the automatic start)
  Side side = Side::kRight;      // of the hand when not starting from the ground truth
  int threads = 0;
  int max_frames = 0;
  HandObjectTrackerOptions tracker;
};

struct HandObjectTrackSummary {
  int frames = 0;
  int views = 0;
  int lost = 0;             // frames of the kept run whose fit the verdict rejects (status "lost")
  int reinitialized = 0;    // frames of the kept run where a lost fit was re-initialized
  std::string object_type;  // the kept type ("none" for the hand alone)
  /// Per type tried: the mean objective over the frames, and the share of frames it explained
  /// best (attachment A's Table 3); one entry without --object auto.
  std::map<std::string, double> mean_objective;
  std::map<std::string, double> frames_best_pct;
  double cues_seconds = 0;  // per kept type's run
  double search_seconds = 0;
  double seconds_per_frame = 0;  // tracking (cues + search) of the kept type's run
  /// Wall time of reading, tracking (every type tried) and writing the poses, per frame.
  double end_to_end_seconds_per_frame = 0;
  std::string keypoint_fit;  // when the start fitted the hand to keypoints: "mean X mm, max Y mm"
};

/// Tracks the folder and writes one record per frame. Throws std::invalid_argument /
/// std::runtime_error with a message naming the option or file.
HandObjectTrackSummary RunHandObjectTrack(const HandObjectTrackOptions& options,
                                          const std::function<void(int, int)>& progress = nullptr);

/// The start of one object type from a ground-truth object of possibly another type (sizes
/// converted: e.g. a cuboid of edges e is an ellipsoid of radii e/2): ObjectDecoder parameters.
std::vector<double> ObjectStartParams(const ObjectPoseRecord& truth, ObjectShape shape);

}  // namespace mbtrack
