#include "mbtrack/physics/ball_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "mbtrack/core/random.h"
#include "mbtrack/physics/ball_fit.h"
#include "mbtrack/physics/ball_simulator.h"

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// A vacuum throw (no drag, no spin) so that flights are parabolas with closed forms.
BallParams VacuumThrow(const Vector3d& position, const Vector3d& velocity) {
  BallParams p;
  p.scene.linear_damping_per_s = 0.0;
  p.scene.angular_damping_per_s = 0.0;
  p.scene.magnus_kg = 0.0;
  p.scene.restitution = 0.8;
  p.initial.position_m = position;
  p.initial.velocity_m_s = velocity;
  return p;
}

TEST(BallTable, BouncesOnARaisedOrLoweredPlaneAtTheClosedFormTime) {
  for (double table_z : {-0.3, 0.0, 0.25}) {
    BallWorld world;
    world.table_z_m = table_z;
    const double h = 0.5;  // Drop height of the centre above its contact height.
    const BallParams p = VacuumThrow({0, 0, world.ContactZ() + h}, {1, 0, 0});
    const BallTrajectory tr = SimulateBallTrajectory(world, p, UniformTimes(0, 0.5, 0.01));
    ASSERT_EQ(tr.bounces.size(), 1u) << table_z;
    EXPECT_NEAR(tr.bounces[0].time_s, std::sqrt(2 * h / world.gravity_m_s2), 1e-9);
    EXPECT_NEAR(tr.bounces[0].before.position_m.z(), table_z + world.radius_m, 1e-12);
  }
}

TEST(BallTable, AThrowThatMissesAFiniteTableFallsPastIt) {
  BallWorld world;
  world.table_min_xy_m = {-1.0, -0.5};
  world.table_max_xy_m = {1.0, 0.5};
  // Lands at x = 0.5 + 2 sqrt(2 * 0.5 / g) ≈ 1.14 m: beyond the edge at x = 1.
  const BallParams p = VacuumThrow({0.5, 0, world.ContactZ() + 0.5}, {2, 0, 0});
  const std::vector<double> times = UniformTimes(0, 0.8, 0.01);
  const BallTrajectory tr = SimulateBallTrajectory(world, p, times);
  EXPECT_TRUE(tr.bounces.empty());
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    EXPECT_NEAR(tr.states[i].position_m.z(), world.ContactZ() + 0.5 - 0.5 * world.gravity_m_s2 * t * t, 1e-9);
  }
  // The same throw slower lands on the table and bounces; unbounded, the fast one bounces too.
  const BallParams slow = VacuumThrow({0.5, 0, world.ContactZ() + 0.5}, {1, 0, 0});
  EXPECT_EQ(SimulateBallTrajectory(world, slow, times).bounces.size(), 1u);
  EXPECT_EQ(SimulateBallTrajectory(BallWorld{}, p, times).bounces.size(), 1u);
}

TEST(BallTable, ABallRollingOffTheEdgeFalls) {
  BallWorld world;
  world.table_max_xy_m = {0.3, 1.0};
  BallParams p = VacuumThrow({0, 0, world.ContactZ()}, {1, 0, 0});
  p.scene.friction = 1.0;
  const std::vector<double> times = UniformTimes(0, 0.6, 0.01);
  std::vector<Vector3d> x(times.size());
  SimulateBallPositions(world, p, times, x);
  // On the table until x = 0.3 (t = 0.3 s), then falling.
  EXPECT_NEAR(x[20].z(), world.ContactZ(), 1e-12);
  EXPECT_LT(x.back().z(), world.ContactZ() - 0.1);
}

TEST(BallTable, TheTableHeightIsEstimatedFromTheObservedBounces) {
  // A SpinDOE-like recording: 144 Hz, table 2.5 cm below the frame's z = 0, 1.5 mm noise.
  BallWorld world;
  world.table_z_m = -0.025;
  BallParams p;
  p.initial.position_m = {0, 1.0, 0.3};
  p.initial.velocity_m_s = {0.2, -5.0, 0.5};
  p.initial.angular_velocity_rad_s = {-150, 20, 10};
  Rng rng(7);
  for (double noise : {0.0, 0.0015}) {
    for (double phase : {0.0, 0.002, 0.0045}) {
      const std::vector<double> times = UniformTimes(phase, 0.8, 1.0 / 144);
      std::vector<Vector3d> x(times.size());
      p.start_time_s = 0.0;
      const int bounces = SimulateBallPositions(world, p, times, x);
      BallObservations3d obs;
      obs.times_s = times;
      for (Vector3d& v : x) v += noise * Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
      obs.positions_m = x;
      const std::vector<BallObservedBounce> seen = FindObservedBounces(world, obs);
      ASSERT_EQ(static_cast<int>(seen.size()), bounces) << noise << " " << phase;
      const std::optional<double> z = EstimateTableZ(world, seen);
      ASSERT_TRUE(z.has_value());
      EXPECT_NEAR(*z, world.table_z_m, noise > 0 ? 0.004 : 0.001) << noise << " " << phase;
    }
  }
  BallObservations3d flat;
  flat.times_s = {0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08};
  flat.positions_m.assign(flat.times_s.size(), Vector3d(0, 0, 0.3));
  EXPECT_TRUE(FindObservedBounces(world, flat).empty());
  EXPECT_FALSE(EstimateTableZ(world, {}).has_value());
}

TEST(BallMagnus, ThePhysicalRangeComesFromRadiusMassAndAir) {
  BallFitOptions o;
  EXPECT_EQ(BallMagnusPerMassRange(o).first, -0.02);  // The paper's unsigned search.
  ApplyTableTennisPresets(&o);
  const auto [lo, hi] = BallMagnusPerMassRange(o);
  // c ρ π r³ / (2 m) with c in [0.2, 1.5], ρ = 1.204, r = 0.02, m = 0.0027.
  const double per = 1.204 * M_PI * 8e-6 / (2 * 0.0027);
  EXPECT_NEAR(lo, -1.5 * per, 1e-12);
  EXPECT_NEAR(hi, -0.2 * per, 1e-12);
  EXPECT_LT(hi, 0.0);  // Physically signed: back-spin lifts.
  o.magnus_per_mass_range = std::make_pair(-0.02, 0.02);
  EXPECT_EQ(BallMagnusPerMassRange(o).second, 0.02);
  o.world.radius_m = 0.04;  // A ball twice the size and the same mass: 8 x the coefficient.
  o.magnus_per_mass_range.reset();
  EXPECT_NEAR(BallMagnusPerMassRange(o).first, -1.5 * per * 8, 1e-12);
}

}  // namespace
}  // namespace mbtrack
