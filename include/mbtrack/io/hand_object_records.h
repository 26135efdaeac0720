// A frame of the hand-object tracker (track/hand_object_tracker.h) as a poses.jsonl record, the
// same for `mbtrack track` on a multi-view folder and the Python module.
#pragma once

#include <string>

#include "mbtrack/io/pose_records.h"
#include "mbtrack/track/hand_object_tracker.h"

namespace mbtrack {

/// The record of frame `frame` (world frame): the hand (keypoints, its 27 parameters) and, when
/// the tracker has an object, the object (type, pose, sizes); the objective and the time. Status
/// "lost" for a lost verdict, else "reinitialized" when the pose comes from the automatic start
/// (Initialize, or a lost fit re-initialized), else "tracking"; the hand carries the record's
/// status.
PoseRecord HandObjectPoseRecord(const HandObjectTracker& tracker, const HandObjectTrackResult& result, int frame);

}  // namespace mbtrack
