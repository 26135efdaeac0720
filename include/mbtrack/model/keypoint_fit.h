// Fitting the 27 hand parameters to 21 keypoints (model/hand_model.h order): to start tracking
// from a ground truth that gives keypoints but no model parameters, and to measure how well
// the model can represent a captured hand.
//
// The start is a rigid alignment (Kabsch, no scale) of the open hand's palm keypoints (wrist
// and the four finger MCPs, which no finger angle moves) onto the target's: that gives the
// position and orientation. Levenberg-Marquardt then refines all parameters on the weighted
// keypoint residuals, with central-difference Jacobians: the position in mm, the orientation as
// a rotation increment (so the quaternion stays a unit quaternion) and the 20 angles within
// HandModel::ParamBounds (an angle at a bound that the gradient pushes outward is held there).
// The fit runs from a second start too (the fingers half flexed) and keeps the better result.
// The hand's size is not fitted: a differently sized real hand leaves a residual.
//
// Keypoints 0 (wrist) and 1 (thumb CMC) are placed differently by different hand models, so
// they get a small weight; the reported errors are over keypoints 2-20. Deterministic; about
// 10 ms per fit (two starts; measured on the real hand sequences); thread-safe.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "mbtrack/model/hand_model.h"

namespace mbtrack {

struct KeypointFitOptions {
  /// Weight of the wrist and thumb CMC residuals (keypoints 2-20 weigh 1), in [0, 1].
  double wrist_cmc_weight = 0.1;
  /// Levenberg-Marquardt iterations per start, >= 1.
  int max_iterations = 200;
  /// Stop when an accepted step lowers the cost by less than this fraction, in (0, 1).
  double relative_tolerance = 1e-12;
  /// Also start from half-flexed fingers and keep the better fit.
  bool second_start = true;

  /// Empty when valid, else a message naming the bad field.
  std::string Validate() const;
};

/// The fitted parameters and their residuals.
struct KeypointFit {
  std::array<double, kHandParams> params{};
  double mean_error_mm = 0;      // mean distance over keypoints 2-20
  double max_error_mm = 0;       // worst distance over keypoints 2-20
  double mean_error_all_mm = 0;  // mean distance over all 21 keypoints
  int iterations = 0;            // Levenberg-Marquardt iterations of the kept start
};

/// Fits `model` (its side and size as they are) to keypoints in the world frame (mm).
/// Throws std::invalid_argument if the options are invalid or a keypoint is not finite.
KeypointFit FitHandToKeypoints(const HandModel& model, const std::array<Eigen::Vector3d, kHandKeypoints>& keypoints_mm,
                               const KeypointFitOptions& options = {});

}  // namespace mbtrack
