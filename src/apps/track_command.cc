#include "mbtrack/apps/track_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/apps/hand_object_command.h"
#include "mbtrack/apps/manifest_track.h"
#include "mbtrack/io/frame_tracker.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/io/multiview.h"
#include "mbtrack/io/overlay.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/io/skin_model_io.h"

namespace mbtrack {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// printf into a string.
[[gnu::format(printf, 2, 3)]] void Appendf(std::string* out, const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  *out += buffer;
}

// The settled options of one `mbtrack track` invocation, for any sequence folder.
struct TrackCommand {
  TrackOptions single;           // one or two hands on a depth (+ colour) sequence
  HandObjectTrackOptions multi;  // a multi-view folder (its input, poses and overlay left empty)
  bool multiview_flags = false;  // --views, --object or --cues given
  std::string cues_name;
};

// Tracks one sequence folder with the command's options; returns the lines `track` prints.
std::string TrackSequence(const TrackCommand& c, const std::string& input, const std::string& poses,
                          const std::string& overlay, bool progress_bar) {
  std::string report;
  if (IsMultiViewFolder(input)) {
    HandObjectTrackOptions h = c.multi;
    h.input_dir = input;
    h.poses_path = poses;
    h.overlay_dir = overlay;
    const HandObjectTrackSummary s = RunHandObjectTrack(h);
    Appendf(&report, "frames: %d\nviews: %d\ncues: %s\nobject_type: %s\nlost: %d\nreinitialized: %d\nposes: %s\n",
            s.frames, s.views, c.cues_name.c_str(), s.object_type.c_str(), s.lost, s.reinitialized, poses.c_str());
    if (!s.keypoint_fit.empty()) Appendf(&report, "start_keypoint_fit: %s\n", s.keypoint_fit.c_str());
    for (const auto& [type, e] : s.mean_objective) {
      Appendf(&report, "mean_objective_%s: %.4f\nframes_best_explained_pct_%s: %.1f\n", type.c_str(), e, type.c_str(),
              s.frames_best_pct.at(type));
    }
    const double per_frame = 1000.0 / std::max(s.frames, 1);
    Appendf(&report,
            "ms_per_frame_cues: %.1f\nms_per_frame_search: %.1f\nend_to_end_seconds_per_frame: %.3f\n"
            "seconds_per_frame: %.3f\n",
            s.cues_seconds * per_frame, s.search_seconds * per_frame, s.end_to_end_seconds_per_frame,
            s.seconds_per_frame);
    if (!overlay.empty()) Appendf(&report, "overlay: %s\n", overlay.c_str());
    return report;
  }
  if (c.multiview_flags) {
    throw std::invalid_argument("--views, --object and --cues need a multi-view folder (one with cameras.json)");
  }
  TrackOptions o = c.single;
  o.input_dir = input;
  o.poses_path = poses;
  o.overlay_path = overlay;
  const TrackSummary s = RunTrack(o, [progress_bar](int done, int total) {
    if (!progress_bar) return;
    const int width = 30, filled = width * done / std::max(total, 1);
    std::fprintf(stderr, "\r[%.*s%*s] %d/%d", filled, "##############################", width - filled, "", done,
                 total);
    if (done == total) std::fprintf(stderr, "\n");
  });
  for (const std::string& w : s.unreadable_frames) {
    std::fprintf(stderr, "mbtrack: warning: %s (skipped)\n", w.c_str());
  }
  Appendf(&report, "frames: %d\nframes_with_pose: %d\nlost: %d\ninitializations: %d\nposes: %s\n", s.frames,
          s.with_pose, s.lost, s.initializations, poses.c_str());
  if (!s.unreadable_frames.empty()) Appendf(&report, "unreadable_frames: %zu\n", s.unreadable_frames.size());
  if (!overlay.empty()) Appendf(&report, "overlay: %s\noverlay_codec: %s\n", overlay.c_str(), s.overlay_codec.c_str());
  if (s.hand_size) {
    Appendf(&report, "hand_size_scale: %.3f\nhand_size_palm_width: %.3f\nhand_size_finger_length: %.3f\n",
            s.hand_size->scale, s.hand_size->palm_width, s.hand_size->finger_length);
  }
  const double per_frame = 1000.0 / std::max(s.frames, 1);
  Appendf(&report, "ms_per_frame_skin: %.1f\nms_per_frame_segmentation: %.1f\nms_per_frame_search: %.1f\n",
          s.skin_seconds * per_frame, s.segmentation_seconds * per_frame, s.search_seconds * per_frame);
  Appendf(&report, "end_to_end_frames_per_second: %.1f\nframes_per_second: %.1f\n", s.end_to_end_frames_per_second(),
          s.frames_per_second());
  return report;
}

// The options given that shape the results, as "--name value" in a fixed order: not where the
// inputs and outputs are, nor the thread count (results do not depend on it), nor how a dataset
// run is split.
std::string ResultSettings(const CLI::App& track) {
  static const std::set<std::string> kPlacement = {"--input",    "--out",   "--overlay", "--threads",
                                                   "--manifest", "--shard", "--resume"};
  std::string settings;
  for (const CLI::Option* opt : track.get_options()) {
    const std::string name = opt->get_name();
    if (opt->count() == 0 || kPlacement.count(name) || name.rfind("--", 0) != 0) continue;
    settings += (settings.empty() ? "" : " ") + name;
    for (const std::string& v : opt->results()) settings += " " + v;
  }
  return settings.empty() ? "defaults" : settings;
}

}  // namespace

TrackSummary RunTrack(const TrackOptions& o, const std::function<void(int, int)>& progress) {
  FrameTrackerOptions fo;
  fo.hands = o.hands;
  fo.side = o.side;
  fo.view = o.view;
  fo.collision_weight = o.collision_weight;
  fo.tracker = o.tracker;
  fo.skin = o.skin;
  fo.depth_only = o.depth_only;
  fo.threads = o.threads;
  if (auto msg = fo.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (o.poses_path.empty()) throw std::invalid_argument("--out is required");
  const auto start = Clock::now();
  if (!o.hand_spec_path.empty()) fo.spec = ParseHandSpec(ReadJsonFile(o.hand_spec_path), o.hand_spec_path);
  if (!o.skin_model_path.empty()) fo.skin_model = ReadSkinModel(o.skin_model_path);
  // A folder, a recording or a live camera (io/frame_source.h); Ctrl-C ends a live run with
  // the poses so far committed. The skin map depends on the frame alone: the source computes it
  // where it reads the frame (a folder: ahead, beside the search of the previous frame).
  // One team for the search and the reading ahead: its workers, not the OS, share the cores.
  const auto team = std::make_shared<ThreadTeam>(fo.threads);
  FrameSourceOptions source_options;
  source_options.end_live_on_interrupt = true;
  source_options.team = team;
  source_options.prepare = [fo](SequenceFrame& frame) {
    TimedSkinMap skin = FrameSkinMap(fo, frame.rgb, frame.depth_mm.width(), frame.depth_mm.height());
    frame.skin = std::move(skin.mask);
    frame.skin_ms = skin.ms;
  };
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(o.input_dir, ParseSequenceFormat(o.format), source_options);
  std::vector<double> start_pose;
  if (o.init == TrackInit::kGroundTruth) {
    const std::string gt = source->groundtruth_path();
    if (gt.empty()) throw std::runtime_error(o.input_dir + ": --init groundtruth needs groundtruth.jsonl");
    const std::vector<PoseRecord> records = ReadPoseRecords(gt);
    const PoseRecord& first = records.front();
    if (static_cast<int>(first.hands.size()) != o.hands) {
      throw std::runtime_error(gt + ": the first record has " + std::to_string(first.hands.size()) +
                               " hand(s), --hands is " + std::to_string(o.hands));
    }
    for (Side side : {Side::kLeft, Side::kRight}) {  // the trackers' order: left, right
      for (const HandPoseRecord& h : first.hands) {
        if (o.hands == 2 && h.side != side) continue;
        if (h.params.size() != kHandParams) {
          throw std::runtime_error(gt + ": the first record has no 27 hand parameters to start from");
        }
        start_pose.insert(start_pose.end(), h.params.begin(), h.params.end());
      }
      if (o.hands == 1) break;
    }
  }
  FrameTracker tracker(source->camera(), fo, team);
  if (!start_pose.empty()) tracker.SetPose(start_pose);
  PoseRecordWriter writer(o.poses_path);
  std::unique_ptr<OverlayWriter> overlay;
  if (!o.overlay_path.empty()) {
    overlay = std::make_unique<OverlayWriter>(o.overlay_path, source->camera(), LabelPalette(tracker.Labels()));
  }

  TrackSummary summary;
  if (overlay) summary.overlay_codec = overlay->codec();
  // A live camera (num_frames -1) runs until --max-frames, its end or Ctrl-C; without
  // --max-frames there is no total, and no progress to report.
  const int available = source->num_frames();
  const bool bounded = available >= 0 || o.max_frames > 0;
  const int n = available < 0 ? o.max_frames : o.max_frames > 0 ? std::min(o.max_frames, available) : available;
  for (int i = 0; !bounded || i < n; ++i) {
    SequenceFrame frame;
    try {
      if (!source->Next(&frame)) break;
    } catch (const UnreadableFrameError& e) {
      // One bad file in a long recording should not end the run: the frame is reported and
      // skipped, and the tracker goes on from its last pose.
      PoseRecord skipped;
      skipped.frame = e.index();
      skipped.status = "unreadable";
      writer.Write(skipped);
      summary.unreadable_frames.push_back("frame " + std::to_string(skipped.frame) + ": " + e.what());
      ++summary.frames;
      if (progress && bounded) progress(i + 1, n);
      continue;
    }
    const auto t0 = Clock::now();
    FrameOutcome r = tracker.Track(frame.index, frame.depth_mm, std::move(frame.skin), frame.skin_ms);
    const double ms = 1000 * Seconds(t0, Clock::now());
    summary.skin_seconds += r.skin_ms / 1000;
    summary.estimation_seconds += ms / 1000;
    summary.segmentation_seconds += r.segmentation_ms / 1000;
    summary.search_seconds += r.search_ms / 1000;
    ++summary.frames;
    summary.with_pose += r.has_pose;
    r.record.ms = ms;
    if (r.status == TrackStatus::kInitialized) ++summary.initializations;
    if (r.status == TrackStatus::kLost) ++summary.lost;
    writer.Write(r.record);

    if (overlay) {
      char caption[128];
      std::snprintf(caption, sizeof caption, "frame %d  %s  E=%.2f  %.0f ms", frame.index, TrackStatusName(r.status),
                    r.objective, ms);
      overlay->Write({frame.rgb.empty() ? nullptr : &frame.rgb, &frame.depth_mm, r.primitives, r.keypoints, caption});
    }
    if (progress && bounded) progress(i + 1, n);
  }
  // A stream that ended early (a recording's first depth frames without colour are skipped,
  // Ctrl-C): the progress ends where the run did.
  if (progress && bounded && summary.frames < n) progress(summary.frames, summary.frames);
  summary.hand_size = tracker.HandSizeEstimate();
  writer.Commit();
  if (overlay) overlay->Finish();
  summary.total_seconds = Seconds(start, Clock::now());
  return summary;
}

void RegisterTrackCommands(CLI::App* app) {
  auto o = std::make_shared<TrackOptions>();
  auto init = std::make_shared<std::string>("auto");
  auto calibrate = std::make_shared<std::string>(HandTrackerOptions{}.calibrate_size ? "on" : "off");
  auto skin_without_depth =
      std::make_shared<std::string>(TileComparisonOptions{}.skin_without_depth_unknown ? "unknown" : "background");
  CLI::App* track =
      app->add_subcommand("track", "Track one hand, or two interacting hands, through a depth (+ colour) sequence");
  track->add_option("--input", o->input_dir,
                    "Sequence folder (depth + colour, NYU, or multi-view with cameras.json), FILE.oni, openni: (the "
                    "first camera) or openni:URI");
  track->add_option("--out", o->poses_path, "Output poses, JSON lines (with --manifest: the output folder)")
      ->required();
  track->add_option("--format", o->format, "mbtrack | nyu");
  track->add_option("--overlay", o->overlay_path,
                    "Overlay video (.mp4/.avi) or folder of PNGs (with --manifest: its name in each output folder)");
  track->add_option("--particles", o->tracker.particles, "PSO particles");
  track->add_option("--generations", o->tracker.generations, "PSO generations");
  track->add_option("--threads", o->threads, "Threads (0 = all cores)");
  track->add_option("--seed", o->tracker.seed, "Random seed");
  track->add_option("--init", *init, "auto | groundtruth");
  auto init_box = std::make_shared<std::vector<double>>();
  track
      ->add_option("--init-box", *init_box,
                   "Automatic start: look for the hand only inside this pixel box x,y,w,h (hard scenes)")
      ->delimiter(',')
      ->expected(4);
  auto nearest = std::make_shared<bool>(false);
  track->add_flag("--init-nearest", *nearest, "Automatic start: the nearest hand-like region, not the most hand-like");
  track->add_option("--tile", o->tracker.tile, "Observation tile side, pixels");
  track->add_option("--coarse-generations", o->tracker.coarse_generations,
                    "The first N generations of every tracking search on the coarse tile (depth sequences) or on "
                    "--coarse-views of the cameras (multi-view); 0 = off");
  track->add_option("--coarse-tile", o->tracker.coarse_tile, "Depth sequences: coarse tile side, pixels");
  track->add_option("--side", o->side, "right | left | auto (one hand; auto: the start tries both)");
  track->add_option("--hands", o->hands, "1, or 2 (a left and a right hand, tracked jointly)");
  track->add_option("--collision-weight", o->collision_weight,
                    "Two hands: weight of their collision-sphere interpenetration (per mm; 0 = off, the paper)");
  track
      ->add_option("--view", o->view,
                   "Two hands: facing (the camera faces the person: right hand on the image's left) | egocentric")
      ->check(CLI::IsMember({"facing", "egocentric"}));
  track->add_option("--hand-spec", o->hand_spec_path, "Hand dimensions JSON");
  track->add_option("--calibrate-size", *calibrate,
                    "on | off: estimate the hand's size (scale, palm width, finger length) from the first "
                    "verified frames (one hand)");
  track->add_option("--skin-without-depth", *skin_without_depth,
                    "unknown | background: how the depth term counts skin the sensor gave no depth for");
  track->add_option("--max-frames", o->max_frames, "Track only the first N frames");
  track->add_option("--skin-model", o->skin_model_path, "Skin colour model JSON (default: built-in)");
  track->add_flag("--depth-only", o->depth_only, "Ignore colour: segment the hand by depth");
  track->add_option("--c1", o->tracker.c1, "PSO cognitive component");
  track->add_option("--c2", o->tracker.c2, "PSO social component");
  track->add_option("--randomize-every", o->tracker.randomize_every,
                    "Partial randomization period, generations (0 = off)");
  track->add_option("--lambda", o->tracker.objective.lambda, "Weight of the skin term (Eq. 2)");
  track->add_option("--lambda-k", o->tracker.objective.lambda_k, "Weight of the finger penalty (Eq. 1)");
  track->add_option("--dm", o->tracker.objective.depth.match_mm, "Depth match threshold d_m, mm");
  track->add_option("--dM", o->tracker.objective.depth.clamp_mm, "Depth clamp d_M, mm");
  track->add_option("--spread-position-mm", o->tracker.spread_position_mm, "Per-frame position spread");
  track->add_option("--spread-quaternion", o->tracker.spread_quaternion, "Per-frame quaternion spread");
  track->add_option("--spread-angle", o->tracker.spread_angle_rad, "Per-frame finger angle spread, rad");
  track->add_option("--lost-objective", o->tracker.lost_objective, "Objective above which the hand is lost");
  track->add_option("--init-orientations", o->tracker.init_orientations,
                    "Automatic start: starting orientations (half palm towards the camera, half away)");
  track->add_option("--init-screen-generations", o->tracker.init_screen_generations,
                    "Automatic start: PSO generations screening each orientation");
  track->add_option("--init-refine", o->tracker.init_refine, "Automatic start: best screened starts refined");
  track->add_option("--init-generations", o->tracker.init_generations,
                    "Automatic start: PSO generations per refined start");
  track->add_option("--reinit-after", o->tracker.reinit_after,
                    "Unverified frames (hand in view; multi-view folders: doubtful frames, mean skin term above 0.12) "
                    "before a re-initialization; 0 = never");
  track->add_option("--min-explained", o->tracker.verdict.min_explained,
                    "Verdict: least share of the observed hand pixels the fit must explain");
  track->add_option("--max-unexplained-core", o->tracker.verdict.max_unexplained_core,
                    "Verdict: most share of the observed hand pixels left unexplained as a core (a missed finger)");
  track->add_option("--max-objective-jump", o->tracker.verdict.max_objective_jump,
                    "Verdict: a fit whose E exceeds this many times the recent good frames' median is "
                    "doubtful (0 = off; two hands: on by default)");
  track->add_option("--min-confirmed", o->tracker.verdict.min_precision,
                    "Verdict: least share of each hand's rendered pixels the observation must confirm");
  auto views = std::make_shared<std::string>();
  auto object = std::make_shared<std::string>();
  auto hand_object = std::make_shared<HandObjectTrackerOptions>();
  auto cues = std::make_shared<std::string>("color");
  track->add_option("--views", *views, "Multi-view folders: the cameras to use, e.g. 0,3,5 (default: all)");
  track->add_option("--object", *object,
                    "Multi-view folders: ellipsoid | cuboid | cylinder | auto (all three, the best kept) | none "
                    "(the hand alone); default: the ground truth's type");
  track->add_option("--cues", *cues,
                    "Multi-view folders: color (skin + edges, attachment A) | depth (skin + depth) | both");
  track->add_option("--depth-weight", hand_object->objective.depth_weight,
                    "Multi-view folders, depth cues: weight of the depth term, per mm");
  track->add_option("--edge-weight", hand_object->objective.lambda,
                    "Multi-view folders: weight of the edge term (attachment A: 0.02)");
  track->add_option("--penetration-weight", hand_object->objective.lambda_k,
                    "Multi-view folders: weight of the interpenetration W, per mm (attachment A: 0.1)");
  track->add_option("--coarse-views", hand_object->coarse_views,
                    "Multi-view folders: cameras of the coarse generations (--coarse-generations), the ones whose "
                    "viewing axes are nearest orthogonal");
  auto manifest = std::make_shared<ManifestTrackOptions>();
  auto shard = std::make_shared<std::string>("1/1");
  track->add_option("--manifest", manifest->manifest_path,
                    "Dataset manifest: one sequence folder per line, each tracked into OUT/<its name>/ "
                    "(--out is then a folder; docs/datasets.md)");
  track->add_option("--shard", *shard, "With --manifest: track only shard I of N, e.g. 3/8 (a job array's task)");
  track->add_flag("--resume", manifest->resume,
                  "With --manifest: skip the sequences already finished with the same settings");
  track->callback([o, init, track, init_box, nearest, calibrate, skin_without_depth, views, object, hand_object, cues,
                   manifest, shard] {
    if (manifest->manifest_path.empty() == o->input_dir.empty()) {
      throw std::invalid_argument("track needs --input (one sequence) or --manifest (a dataset), not both");
    }
    if (manifest->manifest_path.empty() && (track->count("--shard") || manifest->resume)) {
      throw std::invalid_argument("--shard and --resume go with --manifest");
    }
    TrackCommand c;
    c.multiview_flags = track->count("--views") || track->count("--object") || track->count("--cues");
    c.cues_name = *cues;
    // Multi-view folders (attachment A).
    HandObjectTrackOptions& h = c.multi;
    h.views = *views;
    h.object = *object;
    h.hand_spec_path = o->hand_spec_path;
    h.skin_model_path = o->skin_model_path;
    h.threads = o->threads;
    h.max_frames = o->max_frames;
    h.tracker = *hand_object;
    h.tracker.cues = ParseHandObjectCues(*cues);
    if (track->count("--particles")) h.tracker.particles = o->tracker.particles;
    if (track->count("--generations")) h.tracker.generations = o->tracker.generations;
    if (track->count("--coarse-generations")) h.tracker.coarse_generations = o->tracker.coarse_generations;
    if (track->count("--tile")) h.tracker.tile = o->tracker.tile;
    if (track->count("--seed")) h.tracker.seed = o->tracker.seed;
    if (track->count("--reinit-after")) h.tracker.reinit_after = o->tracker.reinit_after;
    if (*init != "groundtruth" && *init != "auto") {
      throw std::invalid_argument("--init must be auto or groundtruth, got \"" + *init + "\"");
    }
    // Multi-view folders start from the ground truth unless --init auto asks otherwise.
    h.init_groundtruth = track->count("--init") == 0 || *init == "groundtruth";
    if (o->side == "left" || o->side == "right") h.side = ParseSideName(o->side, "--side");
    // Depth sequences (attachments B and C).
    if (*calibrate != "on" && *calibrate != "off") {
      throw std::invalid_argument("--calibrate-size must be on or off, got \"" + *calibrate + "\"");
    }
    o->tracker.calibrate_size = *calibrate == "on";
    if (o->hands == 2 && o->tracker.calibrate_size) {
      if (track->count("--calibrate-size") > 0) {
        throw std::invalid_argument("--calibrate-size on: only one hand's size is estimated (--hands 1)");
      }
      o->tracker.calibrate_size = false;
    }
    if (*skin_without_depth != "unknown" && *skin_without_depth != "background") {
      throw std::invalid_argument("--skin-without-depth must be unknown or background, got \"" + *skin_without_depth +
                                  "\"");
    }
    o->tracker.objective.depth.skin_without_depth_unknown = *skin_without_depth == "unknown";
    if (o->hands == 2 && track->count("--generations") == 0) {
      o->tracker.generations = DefaultTrackerOptions(2).generations;  // attachment C: 45
    }
    if (o->hands == 2 && track->count("--min-confirmed") == 0) {
      o->tracker.verdict.min_precision = DefaultTrackerOptions(2).verdict.min_precision;
    }
    if (o->hands == 2 && track->count("--max-objective-jump") == 0) {
      o->tracker.verdict.max_objective_jump = DefaultTrackerOptions(2).verdict.max_objective_jump;
    }
    if (!init_box->empty()) {
      const std::vector<double>& b = *init_box;
      o->tracker.segmentation.selection.init_box = std::array<double, 4>{b[0], b[1], b[2], b[3]};
    }
    if (*nearest) o->tracker.segmentation.selection.mode = HandSelectionMode::kNearest;
    o->init = *init == "auto" ? TrackInit::kAuto : TrackInit::kGroundTruth;
    c.single = *o;

    if (manifest->manifest_path.empty()) {
      std::fputs(TrackSequence(c, o->input_dir, o->poses_path, o->overlay_path, isatty(fileno(stderr))).c_str(),
                 stdout);
      return;
    }
    ManifestTrackOptions m = *manifest;
    m.out_dir = o->poses_path;
    m.overlay_name = o->overlay_path;
    m.shard = ParseShard(*shard);
    m.settings = ResultSettings(*track);
    const ManifestSummary summary = RunManifestTrack(
        m,
        [&c](const std::string& input, const std::string& poses, const std::string& overlay) {
          return TrackSequence(c, input, poses, overlay, false);
        },
        [](const ManifestRow& row, int done, int total) {
          std::printf("[%d/%d] %s: %s%s%s\n", done, total, row.name.c_str(), ManifestOutcomeName(row.outcome),
                      row.error.empty() ? "" : ": ", row.error.c_str());
          std::fflush(stdout);
        });
    std::fputs(FormatManifestSummary(summary).c_str(), stdout);
    if (summary.Count(ManifestOutcome::kFailed) > 0) {
      throw std::runtime_error(std::to_string(summary.Count(ManifestOutcome::kFailed)) + " of " +
                               std::to_string(summary.rows.size()) + " sequences failed (see the table above)");
    }
  });
}

}  // namespace mbtrack
