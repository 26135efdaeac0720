#include "mbtrack/model/primitive.h"

namespace mbtrack {

void SetSegmentCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb, const Eigen::Vector3d& e1,
                    const Eigen::Vector3d& e2, Primitive* out) {
  out->kind = PrimitiveKind::kCone;
  out->capped = false;
  out->label = 1;
  out->taper = rb / ra;
  Eigen::Matrix4d& m = out->world_from_unit.matrix();
  m.col(0) << ra * e1, 0.0;
  m.col(1) << ra * e2, 0.0;
  m.col(2) << b - a, 0.0;
  m.col(3) << a, 1.0;
}

Primitive MakeSegmentCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
                          const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Primitive p;
  SetSegmentCone(a, b, ra, rb, e1, e2, &p);
  return p;
}

}  // namespace mbtrack
