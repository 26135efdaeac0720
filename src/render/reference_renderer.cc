#include "mbtrack/render/reference_renderer.h"

#include <cmath>
#include <limits>

#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Smallest t > 0 with |o + t d| = 1.
double IntersectUnitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = d.dot(d), b = 2 * o.dot(d), c = o.dot(o) - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kNoHit;
  const double s = std::sqrt(disc);
  for (double t : {(-b - s) / (2 * a), (-b + s) / (2 * a)}) {
    if (t > 0) return t;
  }
  return kNoHit;
}

// Smallest t > 0 on the unit truncated cone's lateral surface (0 <= z <= 1) or, if capped, on
// its end disks.
double IntersectUnitCone(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double taper, bool capped) {
  const double k = taper - 1;
  // (ox + t dx)^2 + (oy + t dy)^2 - (1 + k (oz + t dz))^2 = 0
  const double e = 1 + k * o.z(), f = k * d.z();
  const double a = d.x() * d.x() + d.y() * d.y() - f * f;
  const double b = 2 * (o.x() * d.x() + o.y() * d.y() - e * f);
  const double c = o.x() * o.x() + o.y() * o.y() - e * e;
  double best = kNoHit;
  auto consider = [&](double t, bool on_surface) {
    if (on_surface && t > 0 && t < best) best = t;
  };
  const double disc = b * b - 4 * a * c;
  if (disc >= 0 && a != 0) {
    const double s = std::sqrt(disc);
    for (double t : {(-b - s) / (2 * a), (-b + s) / (2 * a)}) {
      const double z = o.z() + t * d.z();
      consider(t, z >= 0 && z <= 1);
    }
  }
  if (capped && d.z() != 0) {
    for (double z0 : {0.0, 1.0}) {
      const double t = (z0 - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      const double r = z0 == 0 ? 1.0 : taper;
      consider(t, p.head<2>().squaredNorm() <= r * r);
    }
  }
  return best;
}

// Smallest t > 0 inside the cube [-1, 1]^3 (entry point), by the slab method.
double IntersectUnitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double enter = 0, exit = kNoHit;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (std::abs(o[i]) > 1) return kNoHit;
      continue;
    }
    double t0 = (-1 - o[i]) / d[i], t1 = (1 - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    exit = std::min(exit, t1);
  }
  return enter > 0 && enter <= exit ? enter : kNoHit;
}

}  // namespace

ReferenceRendering RenderReference(std::span<const Primitive> primitives, const Camera& camera) {
  const Intrinsics& k = camera.intrinsics;
  ReferenceRendering out{Image<double>(k.width, k.height, 0.0), Image<std::uint8_t>(k.width, k.height, 0)};
  for (const Primitive& prim : primitives) {
    if (!EntirelyInFront(prim, camera)) continue;
    const Eigen::Affine3d unit_from_cam = (camera.cam_from_world * prim.world_from_unit).inverse();
    const Eigen::Vector3d o = unit_from_cam.translation();
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        // Ray X = t * r in the camera with r_z = 1, so t is the camera depth.
        const Eigen::Vector3d r((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d d = unit_from_cam.linear() * r;
        double t = kNoHit;
        switch (prim.kind) {
          case PrimitiveKind::kEllipsoid:
            t = IntersectUnitSphere(o, d);
            break;
          case PrimitiveKind::kCone:
            t = IntersectUnitCone(o, d, prim.taper, prim.capped);
            break;
          case PrimitiveKind::kBox:
            t = IntersectUnitBox(o, d);
            break;
        }
        double& depth = out.depth(x, y);
        if (t < kNoHit && (depth == 0 || t < depth)) {
          depth = t;
          out.label(x, y) = prim.label;
        }
      }
    }
  }
  return out;
}

}  // namespace mbtrack
