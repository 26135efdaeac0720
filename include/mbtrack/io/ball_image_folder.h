// Ball image folders of a camera rig: DIR/cam<k>/<frame>.png (frame = 0, 1, ... as a
// zero-padded number); frame f of camera k was taken at cameras[k].FrameTime(f). Every image goes
// through the detector (observe/ball_detector.h); synchronised rigs are also triangulated.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "mbtrack/observe/ball_detector.h"
#include "mbtrack/physics/ball_observations.h"

namespace mbtrack {

/// Detections of a whole image folder.
struct BallFolderDetections {
  std::vector<BallObservations2d> per_camera;  // One per camera (possibly empty).
  /// Frames where >= 2 cameras saw the ball, triangulated, at camera 0's frame time; only for
  /// rigs whose cameras share frame rate and phase (synchronised, like the paper's).
  BallObservations3d triangulated;
  int images = 0;
  int detections = 0;
  int rejected_by_shape = 0;
};

/// Runs DetectBall on DIR/cam<k>/*.png for every camera. Throws std::runtime_error naming the
/// folder or file if a camera folder is missing or an image cannot be read.
BallFolderDetections DetectBallInFolder(const std::string& dir, std::span<const BallCamera> cameras,
                                        const BallDetectOptions& options);

}  // namespace mbtrack
