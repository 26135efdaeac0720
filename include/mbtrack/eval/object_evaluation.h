// Accuracy of estimated manipulated objects (position, orientation, size, type) against ground
// truth, as the hand-object papers report it (HOPE, Table 1: estimated vs true object sizes).
//
// Orientation is symmetry-aware: the same solid can be described with its axes relabelled (a
// box with edges (b, a, c) turned by 90° is the box (a, b, c)), and a shape's own symmetries
// (a sphere's every rotation, a cube's 24, a cylinder's spin about its axis) must not count as
// errors. CompareObject therefore takes the minimum of the rotation angle between R_truth and
// R_estimate·P over the proper signed axis permutations P (det P = +1) that map the truth's
// axes onto estimate axes of the same size class:
//   - the truth's three sizes are grouped into classes of equal sizes (two sizes are equal when
//     they differ by at most 1% of the larger or 0.5 mm); the estimate's axes are assigned to
//     the classes by size rank (the estimate's smallest sizes go to the truth's smallest class);
//   - cuboid: the minimum over the allowed P (3 distinct edges: 4 rotations, a square prism: 8,
//     a cube: all 24);
//   - ellipsoid: 3 distinct radii as a cuboid; a spheroid (2 equal radii): only the angle
//     between the truth's distinct axis and the estimate axis assigned to it, sign-free (the
//     spin about that axis is a continuous symmetry); a sphere (3 equal radii): 0;
//   - cylinder (size_mm = radius, height; axis = object z): the sign-free angle between the
//     axes.
// The size error is the mean absolute difference of the sizes matched by the chosen
// permutation (for a cylinder: of the radii and of the heights). Position error: the distance
// between the centres (the translations of world_from_object).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "mbtrack/io/pose_records.h"

namespace mbtrack {

/// Errors of one estimated object against its ground truth.
struct ObjectError {
  /// False when the types differ; then every error is NaN.
  bool type_matches = false;
  double position_mm = 0;      // distance between the centres
  double orientation_deg = 0;  // symmetry-aware (see the file comment); NaN for unknown types
  double size_mm = 0;          // mean absolute size difference; NaN for unknown types
  /// The estimate's sizes in the truth's axis order (as the chosen permutation matches them):
  /// 3 values (ellipsoid, cuboid) or 2 (cylinder); empty for a type mismatch or unknown type.
  std::vector<double> estimated_size_mm;
};

/// Compares one object with its ground truth (both in the same frame, e.g. world). A type other
/// than "ellipsoid", "cuboid" and "cylinder" (matching in both) gets a position error only.
/// Throws std::invalid_argument naming the object when a known type has the wrong number of
/// sizes (3 for an ellipsoid or a cuboid, 2 for a cylinder).
ObjectError CompareObject(const ObjectPoseRecord& estimate, const ObjectPoseRecord& truth);

/// Errors of one object slot (the i-th object of every ground-truth frame).
struct ObjectSlotEvaluation {
  std::string name;        // the ground truth's (first frame with this slot)
  std::string truth_type;  // the ground truth's
  int frames = 0;          // ground-truth frames with this object
  int compared = 0;        // of them, frames whose estimate has a pose and this object
  int type_matches = 0;    // of the compared, how many had the truth's type
  double position_mean_mm = 0, orientation_mean_deg = 0, size_mean_mm = 0;  // over type_matches
  double worst_position_mm = 0;
  std::vector<double> mean_estimated_size_mm;        // over type_matches, in the truth's axis order
  std::vector<double> mean_true_size_mm;             // over the same frames
  std::map<std::string, int> estimated_type_counts;  // over the compared frames
};

/// Object accuracy of a sequence. Frames are matched by number, objects by their order in the
/// records. A ground-truth frame with objects fails when the estimates lack it or its status
/// is not a pose status (IsPoseStatus: "lost", "no_hand", ...); a failed frame adds nothing to
/// the means and is counted in `frames_failed`. An estimate with fewer objects than its ground
/// truth leaves the missing slots uncompared. Means are over the compared objects with the
/// right type (NaN when there are none); ground-truth frames without objects are skipped.
struct ObjectEvaluationSummary {
  int frames = 0;         // ground-truth frames with at least one object
  int frames_failed = 0;  // of them, missing from the estimates or with a non-pose status
  int compared = 0;       // object comparisons made (every slot of every non-failed frame)
  int type_matches = 0;   // of them, with the truth's type
  double position_mean_mm = 0, orientation_mean_deg = 0, size_mean_mm = 0;
  double worst_position_mm = 0;
  /// The first object slot's mean estimated and true sizes (truth's axis order); the other
  /// slots' are in `objects`.
  std::vector<double> mean_estimated_size_mm, mean_true_size_mm;
  std::vector<ObjectSlotEvaluation> objects;  // per slot

  /// Lines "key: value"; includes exactly "object_position_error_mm: X",
  /// "object_orientation_error_deg: Y" and "object_size_error_mm: Z", the estimated and true
  /// mean sizes per object, and the estimated type counts.
  std::string Report() const;
};

/// Compares the objects of estimates and ground truth (records sorted by frame, as
/// ReadPoseRecords returns them). Throws std::invalid_argument if the ground truth has no
/// frame with an object, or from CompareObject.
ObjectEvaluationSummary EvaluateObjects(const std::vector<PoseRecord>& estimates,
                                        const std::vector<PoseRecord>& groundtruth);

}  // namespace mbtrack
