#include "mbtrack/io/hand_object_records.h"

#include <utility>

namespace mbtrack {

PoseRecord HandObjectPoseRecord(const HandObjectTracker& tracker, const HandObjectTrackResult& result, int frame) {
  PoseRecord rec;
  rec.frame = frame;
  rec.status = result.lost ? "lost" : result.reinitialized ? "reinitialized" : "tracking";
  HandPoseRecord hand;
  hand.side = tracker.hand_model().side();
  hand.keypoints_mm = result.keypoints_mm;
  hand.params.assign(result.params.begin(), result.params.begin() + kHandParams);
  hand.status = rec.status;
  rec.hands.push_back(std::move(hand));
  if (result.object) {
    ObjectPoseRecord object;
    object.type = ObjectShapeName(*tracker.object_shape());
    object.world_from_object = result.object->world_from_object;
    object.size_mm.assign(result.params.begin() + kHandParams + 7, result.params.end());
    rec.objects.push_back(std::move(object));
  }
  rec.objective = result.terms.total;
  rec.ms = result.cues_ms + result.search_ms;
  return rec;
}

}  // namespace mbtrack
