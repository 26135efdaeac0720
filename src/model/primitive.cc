#include "mbtrack/model/primitive.h"

namespace mbtrack {

Primitive MakeSegmentCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
                          const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Primitive p;
  p.kind = PrimitiveKind::kCone;
  p.taper = rb / ra;
  Eigen::Matrix3d linear;
  linear.col(0) = ra * e1;
  linear.col(1) = ra * e2;
  linear.col(2) = b - a;
  p.world_from_unit.linear() = linear;
  p.world_from_unit.translation() = a;
  return p;
}

}  // namespace mbtrack
