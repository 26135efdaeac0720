// The 26-DOF hand of attachment B: 27 parameters -> 21 keypoints, 37 rendering primitives and
// 25 collision spheres (forward kinematics).
//
// Parameter layout (units: mm and radians; quaternion w, x, y, z, normalised on use):
//   0-2   position of the palm centre in the world          [-5000, 5000] mm
//   3-6   orientation quaternion (w, x, y, z)                 [-1, 1] each
//   7-10  thumb:  CMC abduction, CMC flexion, MCP flexion, IP flexion
//   11-14 index:  MCP abduction, MCP flexion, PIP flexion, DIP flexion
//   15-18 middle, 19-22 ring, 23-26 little: as index
// Abduction is positive towards the thumb (radial), flexion positive towards the palm. The
// anatomical bounds of every angle are in kHandAngleBoundsDeg (README, "Hand model").
#pragma once

#include <array>
#include <span>

#include "mbtrack/model/decoder.h"
#include "mbtrack/model/hand_spec.h"

namespace mbtrack {

inline constexpr int kHandParams = 27;
inline constexpr int kHandPrimitives = 37;
inline constexpr int kHandKeypoints = 21;
inline constexpr int kHandCollisionSpheres = 25;
inline constexpr int kHandPosition = 0;    // index of x; y, z follow
inline constexpr int kHandQuaternion = 3;  // index of w; x, y, z follow
/// Index of the first of digit d's four angles.
constexpr int DigitParam(int digit) { return 7 + 4 * digit; }

/// Anatomical bounds in degrees, per digit (thumb first) and per angle (abduction, three
/// flexions). Abduction is relative to the digit's rest spread.
inline constexpr double kHandAngleBoundsDeg[kNumDigits][4][2] = {
    {{-25, 35}, {-20, 45}, {-15, 65}, {-15, 85}},  // thumb: CMC abd, CMC flex, MCP, IP
    {{-15, 15}, {-20, 90}, {0, 110}, {-5, 90}},    // index: MCP abd, MCP flex, PIP, DIP
    {{-15, 15}, {-20, 90}, {0, 110}, {-5, 90}},    // middle
    {{-15, 15}, {-20, 90}, {0, 110}, {-5, 90}},    // ring
    {{-15, 15}, {-20, 90}, {0, 110}, {-5, 90}},    // little
};

/// The 25 collision spheres: palm (5), then per finger index..little (4 each), then thumb (4).
using CollisionSpheres = std::array<Sphere, kHandCollisionSpheres>;
/// A hand's collision spheres wherever they are (a CollisionSpheres, or a decoder's output).
using HandSpheres = std::span<const Sphere, kHandCollisionSpheres>;

/// Everything forward kinematics computes for one parameter vector (fixed size, no heap).
struct HandKinematics {
  Eigen::Affine3d world_from_hand = Eigen::Affine3d::Identity();
  /// The common 21-keypoint order: 0 wrist; 1-4 thumb CMC, MCP, IP, TIP; 5-8 index MCP, PIP,
  /// DIP, TIP; 9-12 middle; 13-16 ring; 17-20 little. World frame, mm.
  std::array<Eigen::Vector3d, kHandKeypoints> keypoints;
  /// Palm (cylinder, distal cap, proximal cap), thumb (metacarpal ellipsoid, MCP, IP and TIP
  /// spheres, proximal and distal cones), then each finger (MCP, PIP, DIP, TIP spheres,
  /// proximal, middle, distal cones). Labels 1..37 in this order.
  std::array<Primitive, kHandPrimitives> primitives;
  CollisionSpheres collision_spheres;
};

/// An immutable hand model built from a spec and a side; thread-safe.
class HandModel {
 public:
  /// Throws std::invalid_argument if spec.Validate() fails.
  explicit HandModel(const HandSpec& spec = HandSpec::Default(), Side side = Side::kRight);

  Side side() const { return side_; }
  /// The spec with `scale` applied to every length (scale is then 1).
  const HandSpec& scaled_spec() const { return spec_; }

  /// Forward kinematics. params: kHandParams values (finite; not checked here).
  void Compute(std::span<const double> params, HandKinematics* out) const;
  /// Only the primitives (kHandPrimitives of them, labels 1..37) and, unless `spheres` is empty,
  /// the collision spheres (room for kHandCollisionSpheres), as Compute writes them: the
  /// decoders' inner loop, without a HandKinematics to fill and copy.
  void ComputePrimitives(std::span<const double> params, std::span<Primitive> out,
                         std::span<Sphere> spheres = {}) const;
  /// Only the collision spheres, as Compute writes them (the collision penalties' inner loop).
  CollisionSpheres ComputeCollisionSpheres(std::span<const double> params) const;
  /// Only the keypoints (world frame, mm).
  std::array<Eigen::Vector3d, kHandKeypoints> Keypoints(std::span<const double> params) const;

  /// A natural open hand, palm facing a camera looking down +z from the origin, with the palm
  /// centre at `position_mm`, fingers pointing to -y in the camera (up in the image).
  static std::array<double, kHandParams> OpenPalmPose(const Eigen::Vector3d& position_mm, Side side = Side::kRight);
  /// Bounds: kHandAngleBoundsDeg for the angles, wide limits for position and quaternion.
  static Bounds ParamBounds();
  static std::vector<std::string> ParamNames();
  /// Absolute abduction (rest spread + parameter) of digit d, radians; used by the adjacent
  /// finger interpenetration penalty.
  double AbductionAngle(std::span<const double> params, int digit) const;

 private:
  // Forward kinematics into whichever outputs are not null.
  void Kinematics(std::span<const double> params, Eigen::Affine3d* world_from_hand, Primitive* primitives,
                  Eigen::Vector3d* keypoints, Sphere* spheres) const;

  HandSpec spec_;
  Side side_;
  std::array<Eigen::Matrix3d, kNumDigits> rest_rotation_;  // digit base frame in the hand frame
};

/// The hand as a Decoder (37 primitives with labels label_base .. label_base + 36).
class HandDecoder final : public Decoder {
 public:
  explicit HandDecoder(HandModel model, std::uint8_t label_base = 1);

  const HandModel& model() const { return model_; }
  int num_params() const override { return kHandParams; }
  int num_primitives() const override { return kHandPrimitives; }
  Bounds ParamBounds() const override { return HandModel::ParamBounds(); }
  std::vector<std::string> ParamNames() const override { return HandModel::ParamNames(); }
  std::vector<LabelInfo> Labels() const override;
  void Decode(std::span<const double> params, std::span<Primitive> out) const override;
  int num_spheres() const override { return kHandCollisionSpheres; }
  void DecodeWithSpheres(std::span<const double> params, std::span<Primitive> out,
                         std::span<Sphere> spheres) const override;

 private:
  HandModel model_;
  std::uint8_t label_base_;
};

/// Name of hand primitive i (0..36), e.g. "index_proximal".
const char* HandPrimitiveName(int i);

}  // namespace mbtrack
