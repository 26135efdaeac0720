// `mbtrack synth`, `mbtrack eval`, `mbtrack skin train` and `mbtrack skin detect`: making
// synthetic sequences, scoring pose estimates, building and trying skin-colour models. Each
// command is a Run* function (tested on its own) behind a thin CLI11 registration.
#pragma once

#include <string>
#include <vector>

#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/synth/sequence_synthesizer.h"

namespace CLI {
class App;
}

namespace mbtrack {

struct SynthCommandOptions {
  std::string out_dir;
  SynthOptions synth;
  std::string motion;  // empty = DefaultMotion(synth.hands)
  std::string view;    // "AZ,EL" in degrees; empty = 0,0
  std::string side = "right";
  std::string skin_tone = "medium";
  std::string scene = "wall_desk";  // or "none", "person"
  bool clean = false;               // SynthOptions::DisableSensorEffects (= sensor "clean")
  std::string sensor = "default";   // SensorPreset: "default", "kinect1" or "clean"
  /// Set when --depth-noise-mm / --dropout-pct were given: they then override the preset's.
  bool depth_noise_given = false;
  bool dropout_given = false;
  /// Non-empty ("cuboid", "ellipsoid", "cylinder"): a multi-view hand-object sequence
  /// (synth/hand_object_synth.h) with synth.frames, synth.seed and synth.side; the single-view
  /// options do not apply.
  std::string object;
  std::string object_size;  // "a,b,c" (cylinder: "radius,height") in mm; empty = default
  int views = 8;            // cameras of the hand-object ring
  bool views_given = false;
};
/// Writes a synthetic sequence; returns SynthSummary::Report(). Throws std::invalid_argument for
/// bad options (naming the option), std::runtime_error for files that cannot be written.
std::string RunSynth(const SynthCommandOptions& options);

/// Parses "a,b,c" (positive finite numbers, mm) for --object-size; throws std::invalid_argument.
std::vector<double> ParseSizeList(const std::string& text);

/// Parses "AZ,EL" (degrees) into options->view_azimuth_deg / view_elevation_deg.
void ParseView(const std::string& text, SynthOptions* options);

struct EvalCommandOptions {
  std::string poses_path;
  std::string groundtruth_path;
  std::string per_frame_csv;  // optional: frame,failed,mean_mm,max_mm per line
};
/// Evaluates estimates against ground truth; returns EvaluationSummary::Report(), followed by
/// ObjectEvaluationSummary::Report() when the ground truth has objects (only the latter when it
/// has objects but no hand).
std::string RunEval(const EvalCommandOptions& options);

struct SkinTrainCommandOptions {
  std::vector<std::string> images;  // 8-bit RGB PNGs
  std::vector<std::string> masks;   // binary PNGs, one per image
  std::string out_path;
  SkinTrainOptions train;
  /// No images: write the model of the published prior alone (with --bins and --prior; the
  /// defaults reproduce data/skin/default_skin_model.json).
  bool prior_only = false;
};
/// Trains and writes a skin model; returns a summary.
std::string RunSkinTrain(const SkinTrainCommandOptions& options);

struct SkinDetectCommandOptions {
  std::string image_path;
  std::string out_path;    // the detected 0/255 mask PNG
  std::string model_path;  // empty = the default model
  std::string truth_path;  // optional true mask: report precision and recall
  SkinDetectorOptions detector;
};
/// Runs the skin detector on one image; returns "skin_pixels: N" (and precision/recall lines).
std::string RunSkinDetect(const SkinDetectCommandOptions& options);

}  // namespace mbtrack
