#include "mbtrack/model/penetration.h"

#include <algorithm>
#include <cmath>

namespace mbtrack {
namespace {

// Distance from p (first octant, axes a) to the ellipsoid surface for a point outside it: the
// closest point is x_i = a_i^2 p_i / (t + a_i^2) with t > 0 the root of
// sum (a_i p_i / (t + a_i^2))^2 = 1, which decreases in t; bisection is robust for any p.
double OutsideEllipsoidDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a) {
  auto g = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = a[i] * p[i] / (t + a[i] * a[i]);
      s += q * q;
    }
    return s - 1.0;
  };
  double lo = 0, hi = p.norm() * a.maxCoeff();  // g(hi) <= 0: t + a_i^2 >= a_i |p|
  for (int it = 0; it < 60 && hi - lo > 1e-9 * (1 + hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = a[i] * a[i] * p[i] / (t + a[i] * a[i]);
  return (p - x).norm();
}

}  // namespace

ObjectGeometry ObjectGeometry::FromParams(ObjectShape shape, std::span<const double> params) {
  ObjectGeometry o;
  o.shape = shape;
  o.world_from_object.translation() << params[0], params[1], params[2];
  Eigen::Quaterniond q(params[3], params[4], params[5], params[6]);
  o.world_from_object.linear() = q.norm() > 1e-12 ? q.normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
  o.size << params[7], params[8], shape == ObjectShape::kCylinder ? 0.0 : params[9];
  return o;
}

double ObjectSignedDistanceMm(const ObjectGeometry& object, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = object.world_from_object.inverse() * point;
  switch (object.shape) {
    case ObjectShape::kCuboid: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * object.size;
      const double outside = q.cwiseMax(0.0).norm();
      return outside > 0 ? outside : q.maxCoeff();
    }
    case ObjectShape::kCylinder: {
      const double dr = std::hypot(p.x(), p.y()) - object.size[0];
      const double dz = std::abs(p.z()) - 0.5 * object.size[1];
      const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
      return outside > 0 ? outside : std::max(dr, dz);
    }
    case ObjectShape::kEllipsoid: {
      const Eigen::Vector3d a = object.size;
      const Eigen::Vector3d ap = p.cwiseAbs();
      const double rho = ap.cwiseQuotient(a).norm();
      if (rho >= 1.0) return OutsideEllipsoidDistance(ap, a);
      // Inside: every point within (1 - rho) min(a) of p is inside too, so the depth is at
      // least that; exact on a sphere.
      return -(1.0 - rho) * a.minCoeff();
    }
  }
  return 0;
}

double SphereObjectPenetrationMm(const Sphere& sphere, const ObjectGeometry& object) {
  return std::max(0.0, sphere.radius - ObjectSignedDistanceMm(object, sphere.centre));
}

namespace {

// Which part of the hand collision sphere i belongs to: 0 palm, then one per digit (the
// collision model's order: palm 0-4, index..little 5-20, thumb 21-24), and whether it is the
// digit's first (the one next to the palm).
int SpherePart(int i) { return i < 5 ? 0 : i < 21 ? 1 + (i - 5) / 4 : 5; }
bool FirstOfDigit(int i) { return i == 21 || (i >= 5 && i < 21 && (i - 5) % 4 == 0); }

}  // namespace

HandPenetration::HandPenetration(const HandModel& model) {
  std::array<double, kHandParams> neutral = HandModel::OpenPalmPose({0, 0, 500}, model.side());
  for (int i = 7; i < kHandParams; ++i) neutral[i] = 0;
  HandKinematics k;
  model.Compute(neutral, &k);
  for (int i = 0; i < kHandCollisionSpheres; ++i) {
    for (int j = i + 1; j < kHandCollisionSpheres; ++j) {
      const Sphere& a = k.collision_spheres[i];
      const Sphere& b = k.collision_spheres[j];
      // Links of one chain touch whenever their joint bends, and a digit's first link rests
      // against the palm; a margin of 1 mm keeps pairs that merely touch at rest out too.
      if (SpherePart(i) == SpherePart(j)) continue;
      if (SpherePart(i) == 0 && FirstOfDigit(j)) continue;
      if ((a.centre - b.centre).norm() < a.radius + b.radius + 1.0) continue;
      pairs_.emplace_back(i, j);
    }
  }
}

double HandPenetration::SelfMm(HandSpheres hand) const {
  double worst = 0;
  for (const auto& [i, j] : pairs_) {
    const Sphere& a = hand[i];
    const Sphere& b = hand[j];
    worst = std::max(worst, a.radius + b.radius - (a.centre - b.centre).norm());
  }
  return worst;
}

double HandPenetration::ObjectMm(HandSpheres hand, const ObjectGeometry& object) const {
  double worst = 0;
  for (const Sphere& s : hand) worst = std::max(worst, SphereObjectPenetrationMm(s, object));
  return worst;
}

}  // namespace mbtrack
