// Scene composition of the synthetic sequences (synth/sequence_synthesizer.h): what surrounds
// the hands (a wall and a desk, nothing, or a person facing the camera), what each pixel of a
// person scene shows, and the hands' skin tone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mbtrack/observe/skin_model.h"

namespace mbtrack {

/// What surrounds the hand: a wall 700 mm behind the hand's mean position and a desk 300 mm
/// below it (both seen in depth and colour), or nothing (depth 0, a dark grey colour), or a
/// person facing the camera (kPerson: head with hair, neck, clothed torso and upper arms, a
/// skin-coloured forearm joined at each hand's wrist, a wall behind; the hand in front of the
/// body or beside the face, drawn per seed; docs/data.md).
enum class SynthScene { kWallAndDesk, kNone, kPerson };
/// "wall_desk", "none", "person" and back (throws std::invalid_argument naming the choices).
const char* SynthSceneName(SynthScene scene);
SynthScene ParseSynthScene(const std::string& name);

/// Skin tones of the rendered hand, light to dark.
enum class SkinTone { kLight, kMedium, kTan, kBrown, kDark };
/// "light", "medium", "tan", "brown", "dark" and back (throws std::invalid_argument).
const char* SkinToneName(SkinTone tone);
SkinTone ParseSkinTone(const std::string& name);
/// The tone's colour under full light.
Rgb8 SkinToneColor(SkinTone tone);

/// What a pixel of a person scene shows (SynthFrame::scene_labels, the label/ PNGs).
enum class SceneEntity : std::uint8_t {
  kNothing = 0,
  kHand = 1,        // the one hand; with two hands the left one
  kSecondHand = 2,  // the right hand of two
  kForearm = 10,    // skin, from a wrist towards its elbow (also the other, hanging arm's)
  kSleeve = 11,     // elbow and upper arm, clothing
  kHead = 12,       // face and head, skin
  kHair = 13,
  kNeck = 14,   // skin
  kTorso = 15,  // clothing
  kWall = 16,   // behind the person (and the wall/desk of the other scenes)
};

/// The person of a kPerson scene, drawn per seed (camera frame, mm). Plain data for tests and
/// experiments: where the face is, and how the hands relate to it.
struct PersonLayout {
  /// The hand is beside the face at a similar depth (else in front of the body, the face
  /// 150-400 mm behind it). Two hands are always in front of the body.
  bool beside_face = false;
  Eigen::Vector3d head_mm = Eigen::Vector3d::Zero();  // centre of the head ellipsoid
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

}  // namespace mbtrack
