// Interpenetration of attachment A (§2.3): P(p_i, p_j), the smallest translation that separates
// two solids, for the hand's 25 collision spheres against each other and against the
// manipulated object, and W(m) = max(P_hh, P_ho).
//
// Distances are analytic, not from a physics library: sphere-sphere and sphere-box/cylinder
// exactly; sphere-ellipsoid through the exact point-to-ellipsoid distance (the root of the
// closest-point equation, found by bisection) outside the ellipsoid and a guaranteed lower
// bound of the depth inside it (tests compare all of them with dense surface sampling).
//
// Self-penetration: pairs within one digit (links of a chain touch when a joint bends), a
// digit's first sphere with the palm's, and pairs that overlap in the model's neutral pose (all
// angles 0) are structural and never count, so W is 0 for the neutral hand and for any flexion
// of a single finger, and measures fingers entering each other or the palm.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <utility>
#include <vector>

#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/object_model.h"

namespace mbtrack {

/// The object of ObjectDecoder's parameters (centre, quaternion w x y z, sizes: ellipsoid
/// semi-axes, cylinder radius and height, cuboid edge lengths).
struct ObjectGeometry {
  ObjectShape shape = ObjectShape::kEllipsoid;
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // cylinder: radius, height, unused

  static ObjectGeometry FromParams(ObjectShape shape, std::span<const double> params);
};

/// Signed distance (mm) from a world point to the object's surface: positive outside, negative
/// inside (for an ellipsoid, inside values are a lower bound of the true depth's magnitude).
double ObjectSignedDistanceMm(const ObjectGeometry& object, const Eigen::Vector3d& point);

/// P(sphere, object): 0 when apart, else radius - signed distance of the centre.
double SphereObjectPenetrationMm(const Sphere& sphere, const ObjectGeometry& object);

/// P_hh and P_ho of one hand model; thread-safe after construction.
class HandPenetration {
 public:
  explicit HandPenetration(const HandModel& model);

  /// max over non-structural sphere pairs of max(0, r_i + r_j - |c_i - c_j|), mm.
  double SelfMm(HandSpheres hand) const;
  /// max over the collision spheres of SphereObjectPenetrationMm, mm.
  double ObjectMm(HandSpheres hand, const ObjectGeometry& object) const;
  /// The sphere pairs that count for SelfMm.
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }

 private:
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace mbtrack
