#include "mbtrack/physics/ball_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mbtrack/core/random.h"

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// A scene without air: only gravity and the bounce act.
BallParams Vacuum() {
  BallParams p;
  p.scene.linear_damping_per_s = 0.0;
  p.scene.angular_damping_per_s = 0.0;
  p.scene.magnus_kg = 0.0;
  return p;
}

double TotalEnergy(const BallWorld& world, const BallScene& scene, const BallState& s) {
  return KineticEnergy(scene, s) + scene.mass_kg * world.gravity_m_s2 * s.position_m.z();
}

TEST(BallSimulator, NoDragFlightIsTheParabola) {
  BallWorld world;
  world.step_s = 0.01;
  BallParams p = Vacuum();
  p.start_time_s = 0.25;
  p.initial.position_m = {-0.5, 0.1, 1.0};
  p.initial.velocity_m_s = {2.0, -0.5, 1.5};
  p.initial.angular_velocity_rad_s = {0, 30, 0};
  const std::vector<double> times = UniformTimes(0.25, 0.55, 0.0037);
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  ASSERT_TRUE(traj.bounces.empty());
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i] - p.start_time_s;
    const Vector3d expected =
        p.initial.position_m + p.initial.velocity_m_s * t + 0.5 * t * t * Vector3d(0, 0, -world.gravity_m_s2);
    EXPECT_LT((traj.states[i].position_m - expected).norm(), 1e-12) << "t = " << t;
  }
}

TEST(BallSimulator, LinearDampingMatchesTheClosedForm) {
  BallWorld world;
  BallParams p = Vacuum();
  p.scene.linear_damping_per_s = 0.8;
  p.initial.position_m = {0, 0, 2.0};
  p.initial.velocity_m_s = {3.0, 1.0, 2.0};
  const std::vector<double> times = UniformTimes(0.0, 0.6, 0.01);
  std::vector<Vector3d> x(times.size());
  SimulateBallPositions(world, p, times, x);
  const double d = p.scene.linear_damping_per_s;
  const Vector3d g(0, 0, -world.gravity_m_s2);
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    // x(t) = x0 + (u0 - g/d)(1 - e^{-dt})/d + g t/d.
    const Vector3d expected =
        p.initial.position_m + (p.initial.velocity_m_s - g / d) * (1 - std::exp(-d * t)) / d + g * t / d;
    EXPECT_LT((x[i] - expected).norm(), 1e-8) << "t = " << t;
  }
}

TEST(BallSimulator, BounceApexesShrinkByRestitutionSquared) {
  BallWorld world;
  world.step_s = 0.05;  // Coarse on purpose: the events must still be exact.
  BallParams p = Vacuum();
  p.scene.restitution = 0.8;
  const double drop = 1.0;  // Height of the centre above its touching height.
  p.initial.position_m = {0, 0, world.radius_m + drop};
  const std::vector<double> times = UniformTimes(0.0, 2.5, 0.001);
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  ASSERT_GE(traj.bounces.size(), 4u);
  const double g = world.gravity_m_s2;
  double expected_time = std::sqrt(2 * drop / g);
  double speed = std::sqrt(2 * g * drop);
  for (size_t k = 0; k < 4; ++k) {
    const BallBounce& b = traj.bounces[k];
    EXPECT_NEAR(b.time_s, expected_time, 1e-9) << "bounce " << k;
    EXPECT_NEAR(b.before.velocity_m_s.z(), -speed, 1e-9);
    EXPECT_NEAR(b.after.velocity_m_s.z(), 0.8 * speed, 1e-9);
    EXPECT_NEAR(b.before.position_m.z(), world.radius_m, 1e-12);
    speed *= 0.8;
    expected_time += 2 * speed / g;
  }
  // The sampled apex heights after bounces 1 and 2 keep the ratio β².
  auto apex_between = [&](double t0, double t1) {
    double best = 0;
    for (size_t i = 0; i < times.size(); ++i) {
      if (times[i] > t0 && times[i] < t1) best = std::max(best, traj.states[i].position_m.z());
    }
    return best - world.radius_m;
  };
  const double a1 = apex_between(traj.bounces[0].time_s, traj.bounces[1].time_s);
  const double a2 = apex_between(traj.bounces[1].time_s, traj.bounces[2].time_s);
  EXPECT_NEAR(a1, 0.64 * drop, 1e-5);
  EXPECT_NEAR(a2 / a1, 0.64, 1e-4);
}

TEST(BallSimulator, CoarseStepsMissNoBounce) {
  BallParams p;
  p.scene.restitution = 0.85;
  p.scene.friction = 0.3;
  p.scene.magnus_kg = -2e-5;
  p.initial.position_m = {-0.8, 0.0, 0.3};
  p.initial.velocity_m_s = {2.5, 0.3, 1.0};
  p.initial.angular_velocity_rad_s = {10, -80, 40};
  const std::vector<double> times = UniformTimes(0.0, 3.0, 1.0 / 150);
  BallWorld fine;
  fine.step_s = 0.0002;
  BallWorld coarse;
  coarse.step_s = 0.04;  // Longer than the last short flights between bounces.
  const BallTrajectory a = SimulateBallTrajectory(fine, p, times);
  const BallTrajectory b = SimulateBallTrajectory(coarse, p, times);
  ASSERT_GE(a.bounces.size(), 5u);
  ASSERT_EQ(a.bounces.size(), b.bounces.size());
  for (size_t k = 0; k < a.bounces.size(); ++k) {
    EXPECT_NEAR(a.bounces[k].time_s, b.bounces[k].time_s, 1e-5) << "bounce " << k;
  }
  double worst = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    worst = std::max(worst, (a.states[i].position_m - b.states[i].position_m).norm());
    EXPECT_GE(b.states[i].position_m.z(), coarse.radius_m - 1e-12);
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(BallSimulator, FastAndDetailedPositionsAgree) {
  BallWorld world;
  BallParams p;
  p.scene.friction = -0.4;
  p.initial.position_m = {0, 0, 0.5};
  p.initial.velocity_m_s = {1.0, -1.0, 0.0};
  p.initial.angular_velocity_rad_s = {50, 50, 50};
  const std::vector<double> times = UniformTimes(0.0, 4.0, 1.0 / 60);
  std::vector<Vector3d> x(times.size());
  const int bounces = SimulateBallPositions(world, p, times, x);
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  EXPECT_EQ(bounces, static_cast<int>(traj.bounces.size()));
  for (size_t i = 0; i < times.size(); ++i) EXPECT_EQ(x[i], traj.states[i].position_m);
}

TEST(BallBounce, GlassBallKeepsItsSpinAndHorizontalVelocity) {
  BallWorld world;
  BallScene scene;
  scene.friction = 1.0;
  scene.restitution = 0.7;
  BallState s{{0, 0, world.radius_m}, {1.5, -0.5, -3.0}, {20, -40, 10}};
  BallState after = s;
  ApplyBounce(world, scene, &after);
  EXPECT_DOUBLE_EQ(after.velocity_m_s.z(), 2.1);
  EXPECT_LT((after.velocity_m_s.head<2>() - s.velocity_m_s.head<2>()).norm(), 1e-15);
  EXPECT_LT((after.angular_velocity_rad_s - s.angular_velocity_rad_s).norm(), 1e-12);
}

TEST(BallBounce, StickingSolidBallRollsAtFiveSevenths) {
  BallWorld world;
  BallScene scene;
  scene.friction = 0.0;
  scene.inertia_kg_m2 = 0.4 * scene.mass_kg * world.radius_m * world.radius_m;  // Solid.
  BallState s{{0, 0, world.radius_m}, {2.0, 0, -1.0}, {0, 0, 5}};
  ApplyBounce(world, scene, &s);
  EXPECT_NEAR(s.velocity_m_s.x(), 2.0 * 5.0 / 7.0, 1e-12);
  EXPECT_NEAR(s.velocity_m_s.y(), 0.0, 1e-15);
  // Rolling: the contact point is at rest, u_x = r ω_y; the vertical spin is unchanged.
  EXPECT_NEAR(s.velocity_m_s.x() - world.radius_m * s.angular_velocity_rad_s.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.angular_velocity_rad_s.z(), 5.0);
}

TEST(BallBounce, EnergyBookkeeping) {
  BallWorld world;
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    BallScene scene;
    scene.restitution = rng.Uniform(0, 1);
    scene.friction = rng.Uniform(-1, 1);
    scene.inertia_kg_m2 = rng.Uniform(0.3, 0.8) * scene.mass_kg * world.radius_m * world.radius_m;
    BallState s{{0, 0, world.radius_m},
                {rng.Uniform(-3, 3), rng.Uniform(-3, 3), -rng.Uniform(0.1, 5)},
                {rng.Uniform(-200, 200), rng.Uniform(-200, 200), rng.Uniform(-200, 200)}};
    BallState after = s;
    ApplyBounce(world, scene, &after);
    // Lost: the vertical (1 - β²) share and, on the contact's effective mass, (1 - α²) of the
    // slip energy.
    const double r = world.radius_m;
    const double m = scene.mass_kg;
    const double effective_mass = 1 / (1 / m + r * r / scene.inertia_kg_m2);
    const Eigen::Vector2d slip(s.velocity_m_s.x() - r * s.angular_velocity_rad_s.y(),
                               s.velocity_m_s.y() + r * s.angular_velocity_rad_s.x());
    const double lost = 0.5 * m * (1 - scene.restitution * scene.restitution) * std::pow(s.velocity_m_s.z(), 2) +
                        0.5 * effective_mass * (1 - scene.friction * scene.friction) * slip.squaredNorm();
    const double before = KineticEnergy(scene, s);
    EXPECT_NEAR(before - KineticEnergy(scene, after), lost, 1e-12 * before) << trial;
    EXPECT_LE(KineticEnergy(scene, after), before * (1 + 1e-12));
  }
}

TEST(BallSimulator, EnergyIsConservedInVacuumFlightAndLostOnlyAtBounces) {
  BallWorld world;
  BallParams p = Vacuum();
  p.scene.restitution = 0.9;
  p.scene.friction = 0.5;
  p.initial.position_m = {0, 0, 0.6};
  p.initial.velocity_m_s = {1, 0.5, 0.5};
  p.initial.angular_velocity_rad_s = {30, -60, 10};
  const std::vector<double> times = UniformTimes(0.0, 1.5, 0.002);
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  ASSERT_GE(traj.bounces.size(), 2u);
  size_t next_bounce = 0;
  double energy = TotalEnergy(world, p.scene, p.initial);
  for (size_t i = 0; i < times.size(); ++i) {
    while (next_bounce < traj.bounces.size() && traj.bounces[next_bounce].time_s <= times[i]) {
      const BallBounce& b = traj.bounces[next_bounce++];
      EXPECT_NEAR(TotalEnergy(world, p.scene, b.before), energy, 1e-12);
      energy = TotalEnergy(world, p.scene, b.after);
    }
    EXPECT_NEAR(TotalEnergy(world, p.scene, traj.states[i]), energy, 1e-12) << times[i];
  }
}

TEST(BallSimulator, MagnusForceCurvesAlongVelocityCrossSpin) {
  BallWorld world;
  BallParams p = Vacuum();
  p.initial.position_m = {0, 0, 1.5};
  p.initial.velocity_m_s = {4, 0, 0};
  const std::vector<double> times = {0.0, 0.3};
  std::vector<Vector3d> plain(2), spun(2);
  SimulateBallPositions(world, p, times, plain);
  // Spin about +z with K > 0: u × ω = (4, 0, 0) × (0, 0, 50) points to -y.
  p.scene.magnus_kg = 1e-5;
  p.initial.angular_velocity_rad_s = {0, 0, 50};
  SimulateBallPositions(world, p, times, spun);
  EXPECT_LT(spun[1].y(), -0.01);
  EXPECT_NEAR(spun[1].z(), plain[1].z(), 1e-3);
  // With a physical (negative) K, back-spin (top of the ball moving backwards) lifts the ball.
  p.scene.magnus_kg = -1e-5;
  p.initial.angular_velocity_rad_s = {0, -50, 0};
  SimulateBallPositions(world, p, times, spun);
  EXPECT_GT(spun[1].z(), plain[1].z() + 0.01);
  // Without damping the Magnus force, perpendicular to the velocity, does no work.
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  EXPECT_NEAR(TotalEnergy(world, p.scene, traj.states[1]), TotalEnergy(world, p.scene, traj.states[0]), 1e-9);
}

TEST(BallSimulator, SlowBouncesEndOnTheTable) {
  BallWorld world;
  BallParams p = Vacuum();
  p.scene.restitution = 0.6;
  p.initial.position_m = {0, 0, 0.3};
  p.initial.velocity_m_s = {0.5, 0, 0};
  const std::vector<double> times = UniformTimes(0.0, 2.0, 0.01);
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  ASSERT_FALSE(traj.bounces.empty());
  const BallBounce& last = traj.bounces.back();
  EXPECT_TRUE(last.comes_to_rest);
  for (size_t i = 0; i < times.size(); ++i) {
    if (times[i] <= last.time_s) continue;
    EXPECT_DOUBLE_EQ(traj.states[i].position_m.z(), world.radius_m);
    EXPECT_DOUBLE_EQ(traj.states[i].velocity_m_s.z(), 0.0);
  }
}

TEST(BallSimulator, StartBelowTheTableIsLiftedOntoIt) {
  BallWorld world;
  BallParams p = Vacuum();
  p.initial.position_m = {0, 0, -0.5};
  p.initial.velocity_m_s = {0, 0, -2.0};
  const std::vector<double> times = {0.0, 0.1};
  const BallTrajectory traj = SimulateBallTrajectory(world, p, times);
  ASSERT_EQ(traj.bounces.size(), 1u);
  EXPECT_DOUBLE_EQ(traj.states[0].position_m.z(), world.radius_m);
  EXPECT_GT(traj.states[1].position_m.z(), world.radius_m);
}

TEST(BallModel, ValidateNamesTheBadField) {
  BallWorld world;
  world.step_s = 0;
  EXPECT_NE(world.Validate().find("step_s"), std::string::npos);
  BallScene scene;
  scene.friction = 1.5;
  EXPECT_NE(scene.Validate().find("friction"), std::string::npos);
  BallParams p;
  p.initial.velocity_m_s.x() = std::nan("");
  EXPECT_NE(p.Validate().find("finite"), std::string::npos);
  EXPECT_EQ(BallParams().Validate(), "");
  EXPECT_EQ(BallWorld().Validate(), "");
}

TEST(UniformTimes, IncludesBothEnds) {
  const std::vector<double> t = UniformTimes(0.5, 1.5, 0.1);
  ASSERT_EQ(t.size(), 11u);
  EXPECT_DOUBLE_EQ(t.front(), 0.5);
  EXPECT_NEAR(t.back(), 1.5, 1e-12);
}

}  // namespace
}  // namespace mbtrack
