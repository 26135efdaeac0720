// Synthetic RGB-D hand sequences with ground truth (attachment B §3 and issue 3 §5): procedural
// everyday hand motions rendered by the analytic renderer at full resolution, seen by a
// Kinect-like sensor, written in the mbtrack sequence layout (io/sequence.h) with
// groundtruth.jsonl and true hand masks. With `hands = 2` (issue 4): two strongly interacting
// hands (crossing, one in front of the other, clasping, interleaved fingers, a finger on the
// other palm), rendered together so they occlude each other, kept from interpenetrating.
//
// The sensor model (docs/data.md, "Synthetic sequences"), applied in this order to the rendered
// scene depth: Gaussian depth noise; projector shadows (pixels the IR projector, `baseline_mm`
// to the right of the camera, cannot see); a band of missing depth along depth discontinuities;
// random dropouts; Kinect v1 disparity quantisation, z = f b / d with d rounded to
// `disparity_step_px` (a depth step of z^2 step / (f b) ~ 2.9e-6 z^2 mm for f = 575.8 px,
// b = 75 mm, step = 1/8 px); the working range. The colour image (registered to depth) shows
// the hand in a skin tone, shaded by its surface normals, over a textured wall and desk; the
// skin label flips of the paper are applied to it (flipped hand pixels take the background's
// colour, flipped others a skin colour), so the skin detector sees them.
//
// Everything is deterministic for a seed, whatever the thread count: the motion is drawn first,
// then each frame's noise comes from its own generator seeded in frame order.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/observe/skin_model.h"
#include "mbtrack/synth/hand_motion.h"
#include "mbtrack/synth/scene_composition.h"
#include "mbtrack/synth/sensor_model.h"

namespace mbtrack {
struct SynthOptions {
  int frames = 100;
  std::uint64_t seed = 1;
  double fps = 30.0;
  /// 1, or 2: a left and a right hand (in that order everywhere: parameters 0-26 are the left
  /// hand's, 27-53 the right hand's, as CompositeDecoder children {left, right}).
  int hands = 1;
  /// A one-hand motion for hands = 1, a two-hand motion for hands = 2 (DefaultMotion).
  HandMotion motion = HandMotion::kEveryday;
  Side side = Side::kRight;  // of the one hand; ignored for two hands
  /// Mean distance of the palm centre (two hands: of the pair's mean position) from the camera
  /// (0.5 to 2.5 m in the paper).
  double distance_mm = 500.0;
  /// Camera on the sphere of radius distance_mm around the hand's (the pair's) mean position:
  /// azimuth rotates it to the right about the vertical, elevation lifts it; (0, 0) looks at the
  /// palm (at a person facing the camera, right hand on the image's left).
  double view_azimuth_deg = 0.0;
  double view_elevation_deg = 0.0;
  Intrinsics intrinsics;  // Kinect v1 defaults (core/camera.h)
  SynthScene scene = SynthScene::kWallAndDesk;
  SkinTone skin_tone = SkinTone::kMedium;

  // The sensor.
  double depth_noise_mm = 0.0;       // Gaussian sigma, before quantisation
  double skin_flip_pct = 0.0;        // percentage of pixels whose skin label is flipped
  double disparity_step_px = 0.125;  // 0 = no quantisation
  double baseline_mm = 75.0;         // camera to IR projector, along +x
  bool projector_shadows = true;
  int silhouette_band_px = 1;  // missing depth within this of a > 30 mm depth edge
  /// Each pixel of the silhouette band loses its depth with this probability (1: all of them).
  double silhouette_drop_probability = 1.0;
  /// 0 = off. Else depth is lost where the angle between the surface normal and the viewing
  /// ray exceeds this, with a probability rising from 0 there to 1 at 90 degrees (linearly in
  /// the angle's cosine).
  double grazing_angle_deg = 0.0;
  /// Mean number of holes per frame (Poisson): discs of radius 1 to 4 px without depth.
  double holes_per_frame = 0.0;
  double dropout_pct = 0.2;     // random single-pixel dropouts
  double min_range_mm = 300.0;  // nearer or farther than these: no depth
  double max_range_mm = 8000.0;
  double color_noise = 3.0;  // sigma of the colour noise, 8-bit levels
  /// Depth PNG units in mm (camera.json's depth_scale_mm).
  double depth_scale_mm = 1.0;

  /// false: the hands (and, in a person scene, their forearms) are not drawn; a person's arms
  /// hang at the sides. Ground truth then says {"frame": i, "status": "no_hand"}: the input for
  /// "no hand in view" and "a face only" checks.
  bool show_hands = true;
  bool write_masks = true;  // mask/000000.png: the true hand silhouette
  int threads = 0;          // 0 = all cores

  /// The clean setting of the paper: no quantisation, shadows, silhouette band or dropouts.
  void DisableSensorEffects();
  /// Sets every sensor field (noise, quantisation, shadows, band, dropouts, grazing angles,
  /// holes) to the preset's values; the scene, motion, camera and colour stay as they are.
  void ApplySensorPreset(SensorPreset preset);
  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// One synthesized frame.
struct SynthFrame {
  Image<float> depth_mm;  // as the sensor reports it (0 = none)
  Image<Rgb8> rgb;
  /// Where a hand is visible (before any sensor effect): 1 for the one hand; for two hands 1 for
  /// the left, 2 for the right. The mask PNGs are binary (WriteMaskPng: 0/255).
  Image<std::uint8_t> hand_mask;
  Image<float> clean_depth_mm;  // rendered scene depth, no sensor effects
  /// Person scenes: the SceneEntity of every pixel (before any sensor effect); empty otherwise.
  Image<std::uint8_t> scene_labels;
};

/// Reusable buffers of SequenceSynthesizer::Render, one per thread: rendering into the same
/// frame and scratch again allocates nothing (fresh pages cost more than the rendering).
struct SynthScratch {
  std::vector<std::uint32_t> keys;
  Image<std::uint8_t> labels, lost, edge, band;
};

/// The hands' parameters for each frame: kHandParams x options.hands values per frame (left hand
/// first for two), in the camera frame (the camera is the world), at realistic speeds; angles
/// within the anatomical bounds. Throws std::invalid_argument for invalid options.
std::vector<std::vector<double>> SynthesizeMotion(const SynthOptions& options);

/// Renders frames of one synthetic sequence. Immutable after construction; Render() is
/// thread-safe.
class SequenceSynthesizer {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit SequenceSynthesizer(const SynthOptions& options);

  const SynthOptions& options() const { return options_; }
  /// The depth (= colour) camera: the options' intrinsics at the origin.
  const Camera& camera() const { return camera_; }
  int num_hands() const { return static_cast<int>(models_.size()); }
  /// Hand `hand` (two hands: 0 = left, 1 = right).
  const HandModel& model(int hand = 0) const { return models_.at(hand); }
  std::span<const HandModel> models() const { return models_; }
  int num_frames() const { return static_cast<int>(params_.size()); }
  /// Ground-truth parameters of frame i (camera frame): kHandParams x num_hands() values.
  std::span<const double> params(int i) const { return params_.at(i); }
  /// The person of a kPerson scene (empty forearm_dir for other scenes).
  const PersonLayout& person() const { return person_; }
  SynthFrame Render(int i) const;
  /// Renders frame i into *frame, reusing its buffers and those of *scratch.
  void Render(int i, SynthFrame* frame, SynthScratch* scratch) const;

 private:
  SynthOptions options_;
  Camera camera_;
  std::vector<HandModel> models_;
  std::vector<HandDecoder> decoders_;  // labels 1-37 (left or the one hand), 38-74 (right)
  std::vector<std::vector<double>> params_;
  std::vector<std::uint64_t> frame_seeds_;
  Image<float> background_depth_mm_;  // the static scene, 0 where nothing
  Image<Rgb8> background_rgb_;
  /// Renders the person's static primitives over the wall into the background images.
  void RenderPersonBackground(std::span<const Primitive> statics);

  PersonLayout person_;
  Image<std::uint8_t> background_entities_;  // person scenes: SceneEntity of the static scene
};

/// What WriteSynthSequence did.
struct SynthSummary {
  std::string dir;
  int frames = 0;
  int width = 0, height = 0;
  double seconds = 0;
  double mean_hand_pixels = 0;   // visible hand area per frame
  double missing_depth_pct = 0;  // of the hand's pixels, from the sensor effects
  /// A few "key: value" lines, ending with frames_per_second.
  std::string Report() const;
};

/// Synthesizes options.frames frames into `dir` (created): camera.json, depth/, color/,
/// mask/ (when write_masks), label/ (person scenes: SceneEntity values, 8-bit) and
/// groundtruth.jsonl. Throws std::invalid_argument for invalid
/// options, std::runtime_error naming the file when writing fails.
SynthSummary WriteSynthSequence(const std::string& dir, const SynthOptions& options);

}  // namespace mbtrack
