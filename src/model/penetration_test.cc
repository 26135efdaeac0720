#include "mbtrack/model/penetration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mbtrack {
namespace {

// Dense samples of an object's surface, in the world.
std::vector<Eigen::Vector3d> SurfaceSamples(const ObjectGeometry& o, int n) {
  std::vector<Eigen::Vector3d> pts;
  const double pi = std::acos(-1.0);
  switch (o.shape) {
    case ObjectShape::kEllipsoid:
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
          const double th = pi * i / n, ph = pi * j / n;
          pts.push_back(o.size.cwiseProduct(
              Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))));
        }
      }
      break;
    case ObjectShape::kCuboid:
      for (int f = 0; f < 3; ++f) {
        for (int s : {-1, 1}) {
          for (int i = 0; i <= n; ++i) {
            for (int j = 0; j <= n; ++j) {
              Eigen::Vector3d u;
              u[f] = s;
              u[(f + 1) % 3] = 2.0 * i / n - 1;
              u[(f + 2) % 3] = 2.0 * j / n - 1;
              pts.push_back(0.5 * o.size.cwiseProduct(u));
            }
          }
        }
      }
      break;
    case ObjectShape::kCylinder: {
      const double r = o.size[0], h = o.size[1];
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j < 2 * n; ++j) {
          const double ph = pi * j / n;
          pts.push_back({r * std::cos(ph), r * std::sin(ph), h * (double(i) / n - 0.5)});
          for (int s : {-1, 1}) pts.push_back({r * i / n * std::cos(ph), r * i / n * std::sin(ph), s * 0.5 * h});
        }
      }
      break;
    }
  }
  for (auto& p : pts) p = o.world_from_object * p;
  return pts;
}

double SampledDistance(const std::vector<Eigen::Vector3d>& surface, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const auto& s : surface) best = std::min(best, (s - p).norm());
  return best;
}

TEST(Penetration, SignedDistancesMatchDenseSurfaceSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (ObjectShape shape : {ObjectShape::kEllipsoid, ObjectShape::kCuboid, ObjectShape::kCylinder}) {
    for (int trial = 0; trial < 4; ++trial) {
      const double params[10] = {u(rng) * 50, u(rng) * 50, 500 + u(rng) * 50, u(rng),           u(rng),
                                 u(rng),      u(rng),      30 + 20 * u(rng),  45 + 20 * u(rng), 60 + 20 * u(rng)};
      const ObjectGeometry o = ObjectGeometry::FromParams(shape, params);
      const auto surface = SurfaceSamples(o, 120);
      const double resolution = 2.0;  // ~ sampling step of the largest face
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector3d p = o.world_from_object * Eigen::Vector3d(u(rng) * 90, u(rng) * 90, u(rng) * 90);
        const double d = ObjectSignedDistanceMm(o, p);
        const double sampled = SampledDistance(surface, p);
        if (d >= 0) {
          EXPECT_NEAR(d, sampled, resolution) << ObjectShapeName(shape) << " outside";
          EXPECT_LE(d, sampled + 1e-9);  // the exact distance cannot exceed any sample's
        } else if (shape == ObjectShape::kEllipsoid) {
          EXPECT_LE(-d, sampled + 1e-9) << "inside: a lower bound of the depth";
        } else {
          EXPECT_NEAR(-d, sampled, resolution) << ObjectShapeName(shape) << " inside";
        }
      }
    }
  }
  // A sphere: exact inside too.
  const double ball[10] = {0, 0, 0, 1, 0, 0, 0, 20, 20, 20};
  const ObjectGeometry b = ObjectGeometry::FromParams(ObjectShape::kEllipsoid, ball);
  EXPECT_NEAR(ObjectSignedDistanceMm(b, {5, 0, 0}), -15, 1e-12);
  EXPECT_NEAR(ObjectSignedDistanceMm(b, {0, 30, 0}), 10, 1e-6);
  EXPECT_NEAR(SphereObjectPenetrationMm({{0, 25, 0}, 8}, b), 3, 1e-6);
  EXPECT_EQ(SphereObjectPenetrationMm({{0, 40, 0}, 8}, b), 0);
}

TEST(Penetration, NeutralHandHasNoSelfPenetrationAndACurledFingerIntoThePalmHas) {
  const HandModel model;
  const HandPenetration pen(model);
  EXPECT_GT(pen.pairs().size(), 200u);  // most of the 300 pairs count
  auto neutral = HandModel::OpenPalmPose({0, 0, 500});
  for (int i = 7; i < kHandParams; ++i) neutral[i] = 0;
  HandKinematics k;
  model.Compute(neutral, &k);
  EXPECT_EQ(pen.SelfMm(k.collision_spheres), 0);
  // Index and middle crossed by abduction: their spheres overlap.
  auto crossed = neutral;
  crossed[DigitParam(1)] = -0.26;
  crossed[DigitParam(2)] = 0.26;
  model.Compute(crossed, &k);
  EXPECT_GT(pen.SelfMm(k.collision_spheres), 2.0);
  // A single finger bent to 3/4 of its limits is free of self-penetration; fully bent (a fist)
  // its tip touches the palm by at most a millimetre.
  for (int d = 0; d < kNumDigits; ++d) {
    for (double f : {0.75, 1.0}) {
      auto bent = neutral;
      for (int j = 1; j < 4; ++j) bent[DigitParam(d) + j] = f * kHandAngleBoundsDeg[d][j][1] * M_PI / 180;
      model.Compute(bent, &k);
      EXPECT_LE(pen.SelfMm(k.collision_spheres), f < 1 ? 0.0 : 1.0) << DigitName(d) << " " << f;
    }
  }
  // An object through the palm: penetration about the palm sphere's radius + the object's.
  const double box[10] = {neutral[0], neutral[1], neutral[2], 1, 0, 0, 0, 40, 40, 40};
  model.Compute(neutral, &k);
  EXPECT_GT(pen.ObjectMm(k.collision_spheres, ObjectGeometry::FromParams(ObjectShape::kCuboid, box)), 10);
  const double far_box[10] = {neutral[0], neutral[1], neutral[2] - 200, 1, 0, 0, 0, 20, 20, 20};
  EXPECT_EQ(pen.ObjectMm(k.collision_spheres, ObjectGeometry::FromParams(ObjectShape::kCuboid, far_box)), 0);
}

}  // namespace
}  // namespace mbtrack
