// The renderable geometry every model decodes into: affine images of three unit shapes.
//
//   kEllipsoid: the unit ball |p| <= 1 (spheres and ellipsoids).
//   kCone:      the unit truncated cone x^2 + y^2 <= (1 + (taper - 1) z)^2, 0 <= z <= 1, i.e.
//               radius 1 at z = 0 and `taper` at z = 1 (taper = 1: cylinder). Its end disks are
//               drawn only when `capped`; hand cones end inside joint spheres, which hide them.
//   kBox:       the cube [-1, 1]^3 (cuboids).
// `world_from_unit` maps the unit shape into the world (millimetres); any invertible affine map
// (scaled, sheared or mirrored) is allowed.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

namespace mbtrack {

enum class PrimitiveKind : std::uint8_t { kEllipsoid, kCone, kBox };

/// Pixel labels: 0 is background in label images; primitives carry labels 1..254. Labels with
/// kNonSkinLabelBit set belong to non-skin entities (objects), which the skin term treats as
/// "not hand".
inline constexpr std::uint8_t kNonSkinLabelBit = 0x80;
inline constexpr int kMaxLabel = 254;

/// One renderable primitive instance.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kEllipsoid;
  bool capped = false;     // kCone only.
  std::uint8_t label = 1;  // 1..kMaxLabel.
  double taper = 1.0;      // kCone only: end radius at z = 1 over radius at z = 0, > 0.
  Eigen::Affine3d world_from_unit = Eigen::Affine3d::Identity();
};

/// A sphere of a collision model (a model's coarse volume, for interpenetration penalties).
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// What a label stands for: the entity (hand, object) and the part.
struct LabelInfo {
  std::uint8_t label = 1;
  std::string entity;  // e.g. "right_hand", "object".
  std::string part;    // e.g. "index_proximal".
  bool skin() const { return (label & kNonSkinLabelBit) == 0; }
};

/// Sets `out` to the truncated cone from point a (radius ra) to point b (radius rb), with
/// cross-section axes along unit vectors e1, e2 (orthogonal to b - a): the affine map taking the
/// unit cone onto it, uncapped, label 1. Written in place (a model's decoder fills its
/// primitives where they are), every field set.
void SetSegmentCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb, const Eigen::Vector3d& e1,
                    const Eigen::Vector3d& e2, Primitive* out);
/// The same cone, returned (for building scenes; decoders write in place).
Primitive MakeSegmentCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
                          const Eigen::Vector3d& e1, const Eigen::Vector3d& e2);

}  // namespace mbtrack
