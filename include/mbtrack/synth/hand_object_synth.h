// Synthetic multi-view hand-object sequences (attachment A, "HOPE"): our own hand model holds a
// parametric object (cuboid, ellipsoid, cylinder) in a power grasp and moves it, seen by a ring
// of calibrated cameras; written in the multi-view layout (io/multiview.h) with ground truth.
//
// World frame: camera-like, as the shared hand-object data (x right, y down, z forward, mm);
// the object's mean position is (0, 0, 500). Cameras: a ring of `views` cameras at
// `ring_radius_mm` from the object's mean position, `ring_elevation_deg` above it (towards -y),
// azimuths 0, 180, 90, 270, 45, 225, 135, 315 (then 22.5, 202.5, ...: the first 2 opposite, the
// first 4 at 90 degrees); azimuth 0 looks along +z, 90 along -x; image up = world -y.
// The grasp (in the hand frame: +y distal, +z palmar): the object's longest axis lies across
// the palm (hand x), its shortest along the fingers (hand y), its distal face near the MCP row;
// it is pushed out along the palm normal until no sample point of the palm's surface lies in it
// (plus 1 mm). Each digit then closes like GraspIt's autograsp: its three flexions grow together
// in 1-degree steps; when a link would come within 0.5 mm of the object, the joints proximal to
// that link stop. "Inside" is tested by a signed distance (exact for cuboid and cylinder, a
// lower bound of the depth inside an ellipsoid, model/penetration.h) at spheres sampled along the digit's segments (the
// radii of the model's joint spheres, interpolated). One finger (index or little, by seed) stays
// off the object and moves a little; in a middle phase the object turns by up to 12 degrees in
// the hand about the palm normal (the digits close again every frame). Hand and object move
// rigidly together: translation within +-60 mm, rotation within +-40 degrees about axes that
// change over time (sums of seeded sines). HandObjectPenetrationMm measures what the test checks.
// Colours as the shared data (meta.json "colors"): skin (212, 158, 128) shaded 0.72-1.0 by the
// angle between surface normal and viewing ray, object (70, 95, 190) shaded 0.5-1.0, background
// (25, 25, 28). Labels: 0 background, 1 right hand (2 left), 3 object. No sensor noise.
// Ground truth: world frame, hands [{side, keypoints_mm, params}] and objects [{type, name,
// world_from_object, size_mm}] (size_mm = ObjectDecoder's shape parameters: cuboid edge lengths,
// ellipsoid radii, cylinder radius and height; ObjectDecoder halves cuboid edges itself).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/io/multiview.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/object_model.h"

namespace mbtrack {

/// Label values of the label/ images of a synthetic hand-object sequence (as the shared data).
inline constexpr std::uint8_t kSynthRightHandLabel = 1;
inline constexpr std::uint8_t kSynthLeftHandLabel = 2;
inline constexpr std::uint8_t kSynthObjectLabel = 3;

struct HandObjectSynthOptions {
  ObjectShape shape = ObjectShape::kCuboid;
  /// ObjectDecoder's shape parameters (mm); empty = the shape's default: cuboid edges
  /// {60, 80, 100}, ellipsoid radii {30, 40, 55}, cylinder {35 radius, 120 height}.
  std::vector<double> size_mm;
  int views = 8;     // 1 to 16
  int frames = 100;  // at 30 fps
  std::uint64_t seed = 1;
  double ring_radius_mm = 600;
  double ring_elevation_deg = 30;
  int width = 640, height = 480;
  double focal_px = 525;  // fx = fy; the principal point is the image centre
  Side side = Side::kRight;
  bool depth = true;   // write viewK/depth/
  bool labels = true;  // write viewK/label/

  /// The sizes in effect: size_mm, or the shape's default.
  std::vector<double> EffectiveSize() const;
  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// The synthesized motion and cameras, before any rendering.
struct HandObjectScene {
  CameraRig rig;
  /// Per frame: the hand's kHandParams parameters and the object's ObjectDecoder parameters
  /// (7 pose + shape), world frame.
  std::vector<std::array<double, kHandParams>> hand_params;
  std::vector<std::vector<double>> object_params;
};

/// Cameras and motion of a sequence (deterministic in options.seed). Throws
/// std::invalid_argument for invalid options.
HandObjectScene SynthesizeHandObjectScene(const HandObjectSynthOptions& options);

/// The deepest intrusion (mm, 0 when none) of the hand into the object by the rule above:
/// spheres sampled along every digit segment and points on the palm's palmar surface.
double HandObjectPenetrationMm(const HandModel& model, std::span<const double> hand_params, ObjectShape shape,
                               std::span<const double> object_params);

/// What WriteHandObjectSequence did.
struct HandObjectSynthSummary {
  std::string dir;
  int frames = 0, views = 0;
  /// Share of (frame, view) pairs in which the object hides part of the hand (label images:
  /// pixels where the hand, rendered alone, would be visible but the object is in front).
  double occluded_view_fraction = 0;
  /// Frames in which the object hides part of the hand in at least one view.
  int frames_with_occlusion = 0;
  double max_penetration_mm = 0;
  double seconds = 0;
  /// Two lines: frames, views, path; occlusion and timing.
  std::string Report() const;
};

/// Renders options.frames frames into `dir` (created): cameras.json, viewK/color|depth|label/,
/// groundtruth.jsonl, meta.json. Throws std::invalid_argument for invalid options,
/// std::runtime_error naming the file when writing fails.
HandObjectSynthSummary WriteHandObjectSequence(const std::string& dir, const HandObjectSynthOptions& options);

}  // namespace mbtrack
