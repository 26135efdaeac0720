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

namespace mbtrack {

/// Procedural motions. One hand: kWaving .. kGrasp; kEveryday strings those four together with
/// smooth transitions. Two hands (left and right together): kCrossing .. kPalmTouch;
/// kInteraction strings those five together likewise.
enum class HandMotion {
  kWaving,
  kPalmRotation,
  kFingers,
  kGrasp,
  kEveryday,
  kCrossing,     // the hands swap sides, one passing ~70 mm in front of the other
  kOneInFront,   // one hand moves in front of the other, hiding most of it, and back
  kClasping,     // palms together, each hand's fingers wrapped around the other hand
  kInterleaved,  // palms facing, fingers spread and flexed into the other hand's gaps
  kPalmTouch,    // the right index finger (others curled) touches the left palm
  kInteraction,
};
/// "waving", "palm_rotation", "fingers", "grasp", "everyday", "crossing", "one_in_front",
/// "clasping", "interleaved_fingers", "palm_touch", "interaction".
const char* HandMotionName(HandMotion motion);
/// Inverse of HandMotionName; throws std::invalid_argument naming the choices.
HandMotion ParseHandMotion(const std::string& name);
/// Whether `motion` moves two hands.
bool IsTwoHandMotion(HandMotion motion);
/// The default motion for a hand count: kEveryday for 1, kInteraction for 2.
HandMotion DefaultMotion(int hands);

/// What surrounds the hand: a wall 700 mm behind the hand's mean position and a desk 300 mm
/// below it (both seen in depth and colour), or nothing (depth 0, a dark grey colour), or a
/// person facing the camera (kPerson: head with hair, neck, clothed torso and upper arms, a
/// skin-coloured forearm joined at each hand's wrist, a wall behind; the hand in front of the
/// body or beside the face, drawn per seed; docs/data.md).
enum class SynthScene { kWallAndDesk, kNone, kPerson };
/// "wall_desk", "none", "person" and back (throws std::invalid_argument naming the choices).
const char* SynthSceneName(SynthScene scene);
SynthScene ParseSynthScene(const std::string& name);

/// Named settings of the sensor model (docs/data.md, "Sensor presets"). kDefault: what the
/// project's recorded synthetic results use (1 px silhouette band, 0.2 % dropouts, shadows,
/// 1/8 px disparity steps, no noise); kKinect1: a Kinect v1 as in ../shared/realdata/hand/*-kinect
/// (sigma 1.5 mm noise, depth dropped with p = 0.6 within 2 px of silhouettes, at grazing angles
/// and in small holes, 0.5 % dropouts, shadows, 1/8 px disparity steps); kClean: the paper's
/// clean setting (no sensor effect at all).
enum class SensorPreset { kDefault, kKinect1, kClean };
/// "default", "kinect1", "clean" and back (throws std::invalid_argument naming the choices).
const char* SensorPresetName(SensorPreset preset);
SensorPreset ParseSensorPreset(const std::string& name);

/// Skin tones of the rendered hand, light to dark.
enum class SkinTone { kLight, kMedium, kTan, kBrown, kDark };
/// "light", "medium", "tan", "brown", "dark" and back (throws std::invalid_argument).
const char* SkinToneName(SkinTone tone);
SkinTone ParseSkinTone(const std::string& name);
/// The tone's colour under full light.
Rgb8 SkinToneColor(SkinTone tone);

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
  double depth_noise_mm = 0.0;      // Gaussian sigma, before quantisation
  double skin_flip_pct = 0.0;       // percentage of pixels whose skin label is flipped
  double disparity_step_px = 0.125; // 0 = no quantisation
  double baseline_mm = 75.0;        // camera to IR projector, along +x
  bool projector_shadows = true;
  int silhouette_band_px = 1;       // missing depth within this of a > 30 mm depth edge
  /// Each pixel of the silhouette band loses its depth with this probability (1: all of them).
  double silhouette_drop_probability = 1.0;
  /// 0 = off. Else depth is lost where the angle between the surface normal and the viewing
  /// ray exceeds this, with a probability rising from 0 there to 1 at 90 degrees (linearly in
  /// the angle's cosine).
  double grazing_angle_deg = 0.0;
  /// Mean number of holes per frame (Poisson): discs of radius 1 to 4 px without depth.
  double holes_per_frame = 0.0;
  double dropout_pct = 0.2;         // random single-pixel dropouts
  double min_range_mm = 300.0;      // nearer or farther than these: no depth
  double max_range_mm = 8000.0;
  double color_noise = 3.0;         // sigma of the colour noise, 8-bit levels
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

/// What a pixel of a person scene shows (SynthFrame::scene_labels, the label/ PNGs).
enum class SceneEntity : std::uint8_t {
  kNothing = 0,
  kHand = 1,        // the one hand; with two hands the left one
  kSecondHand = 2,  // the right hand of two
  kForearm = 10,    // skin, from a wrist towards its elbow (also the other, hanging arm's)
  kSleeve = 11,     // elbow and upper arm, clothing
  kHead = 12,       // face and head, skin
  kHair = 13,
  kNeck = 14,       // skin
  kTorso = 15,      // clothing
  kWall = 16,       // behind the person (and the wall/desk of the other scenes)
};

/// The person of a kPerson scene, drawn per seed (camera frame, mm). Plain data for tests and
/// experiments: where the face is, and how the hands relate to it.
struct PersonLayout {
  /// The hand is beside the face at a similar depth (else in front of the body, the face
  /// 150-400 mm behind it). Two hands are always in front of the body.
  bool beside_face = false;
  Eigen::Vector3d head_mm = Eigen::Vector3d::Zero();     // centre of the head ellipsoid
  Eigen::Vector3d head_radii_mm = Eigen::Vector3d::Zero();
  /// Per hand: unit direction from the wrist to its elbow, and the forearm's length (mm) and
  /// half-widths at the wrist and the elbow (its cross-section is 0.72 as thick as wide).
  std::vector<Eigen::Vector3d> forearm_dir;
  std::vector<Eigen::Vector3d> shoulder_mm;  // per hand: where its upper arm ends
  double forearm_length_mm = 250;
  double wrist_half_width_mm = 30;
  double elbow_half_width_mm = 42;
  Rgb8 clothing{}, hair{};
  double wall_depth_mm = 0;  // of the wall behind the person, on the optical axis (view 0,0)
};

/// One synthesized frame.
struct SynthFrame {
  Image<float> depth_mm;            // as the sensor reports it (0 = none)
  Image<Rgb8> rgb;
  /// Where a hand is visible (before any sensor effect): 1 for the one hand; for two hands 1 for
  /// the left, 2 for the right. The mask PNGs are binary (WriteMaskPng: 0/255).
  Image<std::uint8_t> hand_mask;
  Image<float> clean_depth_mm;      // rendered scene depth, no sensor effects
  /// Person scenes: the SceneEntity of every pixel (before any sensor effect); empty otherwise.
  Image<std::uint8_t> scene_labels;
};

/// Reusable buffers of SequenceSynthesizer::Render, one per thread: rendering into the same
/// frame and scratch again allocates nothing (fresh pages cost more than the rendering).
struct SynthScratch {
  std::vector<std::uint32_t> keys;
  Image<std::uint8_t> labels, lost, edge, band;
};

/// Maximum interpenetration of the two hands' collision spheres (HandInterpenetrationMm, a sum
/// over sphere pairs) left in two-hand ground truth; larger overlaps are pushed apart.
inline constexpr double kSynthInterpenetrationToleranceMm = 3.0;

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
