#include "mbtrack/apps/hand_object_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "mbtrack/io/image_io.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/io/multiview.h"
#include "mbtrack/io/overlay.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/read_ahead.h"
#include "mbtrack/io/skin_model_io.h"
#include "mbtrack/model/keypoint_fit.h"
#include "mbtrack/synth/hand_object_synth.h"

namespace mbtrack {
namespace {

ObjectShape ParseObjectShape(const std::string& name, const std::string& what) {
  try {
    return mbtrack::ParseObjectShape(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

// One full run of the sequence with one model (a type, or the hand alone).
struct Run {
  std::string type;
  std::vector<PoseRecord> records;
  std::vector<double> objective;                   // per frame
  std::vector<std::vector<Primitive>> primitives;  // per frame, for overlays
  std::vector<LabelInfo> labels;                   // of the model, for overlays
  double cues_seconds = 0, search_seconds = 0;
  int lost = 0;
  int reinitialized = 0;  // lost fits replaced by the automatic start (frame 0's start aside)
};

}  // namespace

std::vector<double> ObjectStartParams(const ObjectPoseRecord& truth, ObjectShape shape) {
  const ObjectShape from = ParseObjectShape(truth.type, "ground truth object");
  const std::vector<double>& s = truth.size_mm;
  if (s.size() != (from == ObjectShape::kCylinder ? 2u : 3u)) {
    throw std::invalid_argument("ground truth " + truth.type + " has " + std::to_string(s.size()) + " sizes");
  }
  // Half-extents along the object's x, y, z.
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (from) {
    case ObjectShape::kEllipsoid:
      half = {s[0], s[1], s[2]};
      break;
    case ObjectShape::kCuboid:
      half = {s[0] / 2, s[1] / 2, s[2] / 2};
      break;
    case ObjectShape::kCylinder:
      half = {s[0], s[0], s[1] / 2};
      break;
  }
  std::vector<double> size;
  switch (shape) {
    case ObjectShape::kEllipsoid:
      size = {half.x(), half.y(), half.z()};
      break;
    case ObjectShape::kCuboid:
      size = {2 * half.x(), 2 * half.y(), 2 * half.z()};
      break;
    case ObjectShape::kCylinder:
      size = {0.5 * (half.x() + half.y()), 2 * half.z()};
      break;
  }
  return ObjectParams(truth.world_from_object, size);
}

HandObjectTrackSummary RunHandObjectTrack(const HandObjectTrackOptions& o,
                                          const std::function<void(int, int)>& progress) {
  if (o.poses_path.empty()) throw std::invalid_argument("--out is required");
  if (auto m = o.tracker.Validate(); !m.empty()) throw std::invalid_argument(m);
  std::vector<int> views;
  {
    const CameraRig all = ReadCameraRig((std::filesystem::path(o.input_dir) / "cameras.json").string());
    if (!o.views.empty()) views = ParseViewList(o.views, static_cast<int>(all.cameras.size()));
  }
  const MultiViewReader reader = MultiViewReader::Open(o.input_dir, views);
  const std::string gt_path = reader.groundtruth_path();
  if (o.init_groundtruth && gt_path.empty()) {
    throw std::runtime_error(o.input_dir + ": --init groundtruth needs groundtruth.jsonl");
  }
  PoseRecord first;
  if (!gt_path.empty()) first = ReadPoseRecords(gt_path).front();
  if (o.init_groundtruth && first.hands.size() != 1) {
    throw std::runtime_error(gt_path + ": the first record must hold one hand (it has " +
                             std::to_string(first.hands.size()) + ")");
  }
  const HandSpec spec =
      o.hand_spec_path.empty() ? HandSpec::Default() : ParseHandSpec(ReadJsonFile(o.hand_spec_path), o.hand_spec_path);
  const HandModel hand(spec, o.init_groundtruth ? first.hands[0].side : o.side);

  HandObjectTrackSummary summary;
  std::vector<double> hand_start;
  if (o.init_groundtruth) {
    const HandPoseRecord& hand_truth = first.hands[0];
    if (hand_truth.params.size() == kHandParams) {
      hand_start = hand_truth.params;
    } else {
      const KeypointFit fit = FitHandToKeypoints(hand, hand_truth.keypoints_mm);
      hand_start.assign(fit.params.begin(), fit.params.end());
      char text[96];
      std::snprintf(text, sizeof text, "mean %.2f mm, max %.2f mm", fit.mean_error_mm, fit.max_error_mm);
      summary.keypoint_fit = text;
    }
  }

  // The types to run.
  std::vector<std::optional<ObjectShape>> types;
  std::string object = o.object;
  if (object.empty()) object = !first.objects.empty() ? first.objects[0].type : gt_path.empty() ? "auto" : "none";
  if (object == "none") {
    types.push_back(std::nullopt);
  } else if (object == "auto") {
    types = {ObjectShape::kEllipsoid, ObjectShape::kCuboid, ObjectShape::kCylinder};
  } else {
    types.push_back(ParseObjectShape(object, "--object"));
  }
  if (types.front() && o.init_groundtruth && first.objects.empty()) {
    throw std::runtime_error(gt_path + ": the first record has no object to start from (use --object none)");
  }
  if (o.tracker.cues != HandObjectCues::kColor && !reader.has_depth()) {
    throw std::invalid_argument(o.input_dir + ": --cues " + HandObjectCuesName(o.tracker.cues) +
                                " needs depth/ folders in the views");
  }
  const SkinModel skin = o.skin_model_path.empty() ? DefaultSkinModel() : ReadSkinModel(o.skin_model_path);
  const int n = o.max_frames > 0 ? std::min(o.max_frames, reader.num_frames()) : reader.num_frames();
  const std::vector<Camera>& cameras = reader.rig().cameras;
  summary.views = static_cast<int>(cameras.size());

  const auto loop_start = std::chrono::steady_clock::now();
  // One team for the search and the reading ahead: its workers, not the OS, share the cores.
  const auto team = std::make_shared<ThreadTeam>(o.threads);
  std::vector<Run> runs;
  for (size_t t = 0; t < types.size(); ++t) {
    Run run;
    run.type = types[t] ? ObjectShapeName(*types[t]) : "none";
    Tracker tracker(std::make_unique<HandObjectMode>(cameras, hand, types[t], o.tracker, skin, team));
    run.labels = tracker.Labels();
    std::vector<double> start = hand_start;
    if (types[t] && o.init_groundtruth) {
      const auto object_start = ObjectStartParams(first.objects[0], *types[t]);
      start.insert(start.end(), object_start.begin(), object_start.end());
    }
    if (o.init_groundtruth) tracker.SetPose(start);  // else the first frame is the automatic start
    // The next multiframe's PNGs are decoded on the team while this one is tracked
    // (io/read_ahead.h); a read error surfaces at its frame.
    ReadAhead<MultiViewFrame> frames(
        n, [&reader](int i) { return reader.Read(i); }, team);
    for (int i = 0; i < n; ++i) {
      MultiViewFrame frame = frames.Next();
      const int index = frame.index;
      const TrackResult r = tracker.Track(ToMultiFrame(std::move(frame)));
      run.cues_seconds += r.observe_ms / 1000;
      run.search_seconds += r.search_ms / 1000;
      run.records.push_back(TrackRecord(r, index));
      run.records.back().ms = r.observe_ms + r.search_ms;
      run.lost += r.lost();
      run.reinitialized += r.started && !(i == 0 && !o.init_groundtruth);  // not the automatic start
      run.objective.push_back(r.objective);
      if (!o.overlay_dir.empty())
        run.primitives.push_back(r.has_pose() ? tracker.Primitives(r.params) : std::vector<Primitive>{});
      if (progress) progress(static_cast<int>(t) * n + i + 1, static_cast<int>(types.size()) * n);
    }
    runs.push_back(std::move(run));
  }

  // Keep the type with the lowest mean objective; count the frames each type explains best.
  size_t best = 0;
  for (size_t t = 0; t < runs.size(); ++t) {
    double sum = 0;
    for (double e : runs[t].objective) sum += e;
    summary.mean_objective[runs[t].type] = sum / std::max(n, 1);
    summary.frames_best_pct[runs[t].type] = 0;
    if (summary.mean_objective[runs[t].type] < summary.mean_objective[runs[best].type]) best = t;
  }
  for (int i = 0; i < n; ++i) {
    size_t b = 0;
    for (size_t t = 1; t < runs.size(); ++t) {
      if (runs[t].objective[i] < runs[b].objective[i]) b = t;
    }
    summary.frames_best_pct[runs[b].type] += 100.0 / std::max(n, 1);
  }
  const Run& kept = runs[best];
  summary.object_type = kept.type;
  summary.frames = n;
  summary.lost = kept.lost;
  summary.reinitialized = kept.reinitialized;
  summary.cues_seconds = kept.cues_seconds;
  summary.search_seconds = kept.search_seconds;
  summary.seconds_per_frame = (kept.cues_seconds + kept.search_seconds) / std::max(n, 1);
  WritePoseRecords(o.poses_path, kept.records);
  summary.end_to_end_seconds_per_frame =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count() / std::max(n, 1);

  if (!o.overlay_dir.empty()) {
    // One writer per view; each multiframe read once.
    const std::vector<Rgb> palette = LabelPalette(kept.labels);
    std::vector<std::unique_ptr<OverlayWriter>> overlays;
    for (size_t v = 0; v < cameras.size(); ++v) {
      const std::string dir = (std::filesystem::path(o.overlay_dir) / reader.rig().names[v]).string();
      overlays.push_back(std::make_unique<OverlayWriter>(dir, cameras[v], palette));
    }
    for (int i = 0; i < n; ++i) {
      const MultiViewFrame frame = reader.Read(i);
      for (size_t v = 0; v < cameras.size(); ++v) {
        std::vector<Eigen::Vector3d> kp;  // none for a frame without a pose
        for (const HandPoseRecord& fitted : kept.records[i].hands) {
          for (const Eigen::Vector3d& k : fitted.keypoints_mm) kp.push_back(cameras[v].cam_from_world * k);
        }
        char caption[128];
        std::snprintf(caption, sizeof caption, "frame %d  %s  %s  O=%.3f", frame.index, reader.rig().names[v].c_str(),
                      kept.type.c_str(), kept.objective[i]);
        overlays[v]->Write({&frame.color[v], nullptr, kept.primitives[i], kp, caption});
      }
    }
    for (auto& overlay : overlays) overlay->Finish();
  }
  return summary;
}

}  // namespace mbtrack
