#include "mbtrack/apps/demo_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/apps/data_commands.h"
#include "mbtrack/apps/render_commands.h"
#include "mbtrack/apps/track_command.h"
#include "mbtrack/io/file_output.h"

namespace mbtrack {

DemoOutputs RunDemo(const DemoOptions& o) {
  namespace fs = std::filesystem;
  DemoOutputs out;
  const fs::path root(o.out_dir);
  fs::create_directories(root);
  out.sequence_dir = (root / "sequence").string();
  out.poses = (root / "poses.jsonl").string();
  out.report = (root / "accuracy.txt").string();

  if (o.hands != 1 && o.hands != 2) throw std::invalid_argument("--hands must be 1 or 2");
  SynthCommandOptions synth;
  synth.out_dir = out.sequence_dir;
  synth.synth.frames = o.frames;
  synth.synth.seed = 1;
  synth.synth.threads = o.threads;
  synth.synth.hands = o.hands;
  if (o.hands == 2) synth.synth.distance_mm = 600;
  RunSynth(synth);

  TrackOptions track;
  track.input_dir = out.sequence_dir;
  track.poses_path = out.poses;
  track.threads = o.threads;
  track.init = TrackInit::kAuto;
  track.hands = o.hands;
  if (o.hands == 2) track.tracker = TwoHandTrackerOptions{}.search;
  // An MP4 (H.264, else MPEG-4 Part 2) when this OpenCV has an encoder, else a folder of PNG
  // frames.
  out.overlay = (root / "overlay.mp4").string();
  track.overlay_path = out.overlay;
  TrackSummary summary;
  try {
    summary = RunTrack(track);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("cannot open the video") == std::string::npos) throw;
    out.overlay = (root / "overlay").string();
    track.overlay_path = out.overlay;
    summary = RunTrack(track);
  }
  out.overlay_codec = summary.overlay_codec;
  char line[256];
  std::snprintf(line, sizeof line,
                "frames: %d, with a pose: %d, initializations: %d; %.1f frames/s pose estimation, "
                "%.1f frames/s end to end",
                summary.frames, summary.with_pose, summary.initializations, summary.frames_per_second(),
                summary.end_to_end_frames_per_second());
  out.tracking = line;

  EvalCommandOptions eval;
  eval.poses_path = out.poses;
  eval.groundtruth_path = (fs::path(out.sequence_dir) / "groundtruth.jsonl").string();
  out.accuracy = RunEval(eval);
  WriteTextFile(out.report, out.tracking + "\n" + out.accuracy + "\n");

  out.gallery = RunModelGallery((root / "model").string());
  return out;
}

void RegisterDemoCommand(CLI::App* app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* demo =
      app->add_subcommand("demo", "Built-in example: synthesize a sequence, track it, write overlay and accuracy");
  demo->add_option("--out", o->out_dir, "Output folder");
  demo->add_option("--frames", o->frames, "Frames to synthesize");
  demo->add_option("--threads", o->threads, "Threads (0 = all cores)");
  demo->add_option("--hands", o->hands, "1, or 2 (two interacting hands)");
  demo->callback([o] {
    const DemoOutputs d = RunDemo(*o);
    std::printf("%s\n\n%s\n\nsequence: %s\nposes:    %s\noverlay:  %s (%s)\nreport:   %s\nmodel renders: %s\n",
                d.tracking.c_str(), d.accuracy.c_str(), d.sequence_dir.c_str(), d.poses.c_str(), d.overlay.c_str(),
                d.overlay_codec.c_str(), d.report.c_str(),
                std::filesystem::path(d.gallery.front()).parent_path().c_str());
  });
}

}  // namespace mbtrack
