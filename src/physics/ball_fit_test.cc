#include "mbtrack/physics/ball_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "mbtrack/core/random.h"
#include "mbtrack/physics/ball_synth.h"

namespace mbtrack {
namespace {

// A short noise-free scene keeps the fits of these tests well under a second.
BallSynthScene ShortScene(std::uint64_t seed, double duration_s) {
  BallSynthOptions o;
  o.seed = seed;
  o.duration_s = duration_s;
  return SynthesizeBallScene(o);
}

BallFitOptions SmallBudget(int population, int generations) {
  BallFitOptions o;
  o.de.population = population;
  o.de.generations = generations;
  o.threads = 1;
  return o;
}

TEST(BallFitObjective, ScoresDoNotDependOnTheThreadCount) {
  const BallSynthScene scene = ShortScene(3, 2.0);
  const BallFitOptions options;
  ThreadTeam one(1), two(2);
  BallFitObjective a(scene.observations3d, options, &one);
  BallFitObjective b(scene.observations3d, options, &two);
  ASSERT_EQ(a.dim(), kBallFitDim);
  Rng rng(5);
  const int n = 37;
  std::vector<double> population(n * a.dim());
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < a.dim(); ++d) {
      population[i * a.dim() + d] = rng.Uniform(a.bounds().lower[d], a.bounds().upper[d]);
    }
  }
  std::vector<double> sa(n), sb(n);
  a.Evaluate(population, sa);
  b.Evaluate(population, sb);
  EXPECT_EQ(sa, sb);
}

TEST(BallFitObjective, TruthScoresZeroOnCleanDataAndTheBoundsHoldIt) {
  const BallSynthScene scene = ShortScene(4, 2.0);
  ThreadTeam team(1);
  BallFitObjective objective(scene.observations3d, BallFitOptions{}, &team);
  EXPECT_LT(objective.MeanError(scene.truth), 1e-12);
  // The start box comes from the data; the true initial state must be inside it.
  const Bounds& b = objective.bounds();
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(scene.truth.initial.position_m[a], b.lower[kFitPosition + a]);
    EXPECT_LE(scene.truth.initial.position_m[a], b.upper[kFitPosition + a]);
    EXPECT_GE(scene.truth.initial.velocity_m_s[a], b.lower[kFitVelocity + a]);
    EXPECT_LE(scene.truth.initial.velocity_m_s[a], b.upper[kFitVelocity + a]);
  }
}

TEST(BallFitObjective, TwoDimensionalDecodingRoundTrips) {
  const BallSynthScene scene = ShortScene(6, 2.0);
  ThreadTeam team(1);
  const std::vector<BallObservations2d> cam0 = {scene.observations2d[0]};
  BallFitObjective objective(cam0, scene.cameras, BallFitOptions{}, &team);
  EXPECT_STREQ(objective.error_unit(), "px");
  // Encode the truth by hand: pixel, depth and their rates in camera 0.
  const Camera& cam = scene.cameras[0].camera;
  const Eigen::Vector3d p = cam.cam_from_world * scene.truth.initial.position_m;
  const Eigen::Vector3d v = cam.cam_from_world.linear() * scene.truth.initial.velocity_m_s;
  const Intrinsics& k = cam.intrinsics;
  const double u = k.fx * p.x() / p.z() + k.cx;
  const double w = k.fy * p.y() / p.z() + k.cy;
  const double du = k.fx * (v.x() * p.z() - p.x() * v.z()) / (p.z() * p.z());
  const double dv = k.fy * (v.y() * p.z() - p.y() * v.z()) / (p.z() * p.z());
  std::vector<double> x = {u, w, p.z(), du, dv, v.z()};
  const BallScene& s = scene.truth.scene;
  const double r = scene.world.radius_m;
  const Eigen::Vector3d& spin = scene.truth.initial.angular_velocity_rad_s;
  x.insert(x.end(), {spin.x(), spin.y(), spin.z(), s.restitution, s.friction, s.linear_damping_per_s,
                     s.angular_damping_per_s, s.magnus_kg / s.mass_kg, s.inertia_kg_m2 / (s.mass_kg * r * r)});
  const BallParams decoded = objective.Decode(x);
  EXPECT_LT((decoded.initial.position_m - scene.truth.initial.position_m).norm(), 1e-12);
  EXPECT_LT((decoded.initial.velocity_m_s - scene.truth.initial.velocity_m_s).norm(), 1e-12);
  EXPECT_LT(objective.MeanError(decoded), 1e-6);
}

TEST(BallFit, RecoversAThrowInAKnownWorldFrom3d) {
  const BallSynthScene scene = ShortScene(2, 1.5);
  BallFitOptions options = SmallBudget(40, 150);
  options.known_scene = scene.truth.scene;
  const BallFitResult fit = FitBall3d(scene.observations3d, options);
  EXPECT_GT(fit.summary.evaluations, 40 * 150 / 2);  // The refinement may stop early.
  EXPECT_LE(fit.summary.evaluations, 40 * 150);
  EXPECT_EQ(fit.error_unit, "m");
  EXPECT_LT(fit.mean_observation_error, 0.005);
  EXPECT_LT(MeanTrajectoryError(scene.world, scene.truth, fit.params, scene.truth_trajectory.times_s), 0.005);
}

TEST(BallFit, RecoversSceneAndThrowFromClean3d) {
  const BallSynthScene scene = ShortScene(3, 2.0);
  BallFitOptions options;  // The default budget, 36 x 600 (paper D's 21,600 simulations).
  options.threads = 1;
  const BallFitResult fit = FitBall3d(scene.observations3d, options);
  EXPECT_LT(fit.mean_observation_error, 0.01);
  EXPECT_LT(MeanTrajectoryError(scene.world, scene.truth, fit.params, scene.truth_trajectory.times_s), 0.01);
  EXPECT_NEAR(fit.params.scene.restitution, scene.truth.scene.restitution, 0.05);
}

TEST(BallFit, RecoversThe3dThrowFromOneCameraInAKnownWorld) {
  const BallSynthScene scene = ShortScene(6, 4.0);
  BallFitOptions options = SmallBudget(72, 300);
  options.known_scene = scene.truth.scene;
  const std::vector<BallObservations2d> cam0 = {scene.observations2d[0]};
  const BallFitResult fit = FitBall2d(cam0, scene.cameras, options);
  EXPECT_EQ(fit.error_unit, "px");
  EXPECT_LT(fit.mean_observation_error, 0.5);
  EXPECT_LT(MeanTrajectoryError(scene.world, scene.truth, fit.params, scene.truth_trajectory.times_s), 0.02);
}

TEST(BallFit, SameSeedSameRunForAnyThreadCount) {
  const BallSynthScene scene = ShortScene(1, 1.0);
  BallFitOptions options = SmallBudget(24, 40);
  options.de.variant = DeVariant::kParallel;
  const BallFitResult a = FitBall3d(scene.observations3d, options);
  options.threads = 2;
  const BallFitResult b = FitBall3d(scene.observations3d, options);
  EXPECT_EQ(a.summary.best_per_generation, b.summary.best_per_generation);
  EXPECT_EQ(a.summary.best, b.summary.best);
  options.de.seed = 2;
  const BallFitResult c = FitBall3d(scene.observations3d, options);
  EXPECT_NE(a.summary.best, c.summary.best);
}

TEST(BallFit, SplitsTheGenerationsOverTheHorizonStages) {
  const BallSynthScene scene = ShortScene(1, 1.0);
  BallFitOptions options = SmallBudget(8, 23);
  options.restarts = 1;
  options.refine_simulations = 0;
  options.horizon_stages = 4;
  const BallFitResult fit = FitBall3d(scene.observations3d, options);
  EXPECT_EQ(fit.summary.generations, 23);
  EXPECT_EQ(fit.summary.evaluations, 8 * 23);
  EXPECT_EQ(fit.summary.best_per_generation.size(), 23u);
  options.horizon_stages = 7;  // Its first stage would get no generation.
  EXPECT_THROW(FitBall3d(scene.observations3d, options), std::invalid_argument);
}

TEST(BallFitObjective, ResidualsAgreeWithTheScoreAndEncodeInvertsDecode) {
  const BallSynthScene scene = ShortScene(5, 1.5);
  ThreadTeam team(2);
  const std::vector<BallObservations2d> cam1 = {scene.observations2d[1]};
  BallFitObjective three_d(scene.observations3d, BallFitOptions{}, &team);
  BallFitObjective two_d(cam1, scene.cameras, BallFitOptions{}, &team);
  BallParams off = scene.truth;
  off.initial.position_m.x() += 0.03;
  off.scene.restitution -= 0.05;
  for (BallFitObjective* objective : {&three_d, &two_d}) {
    const std::vector<double> x = objective->Encode(off);
    const BallParams decoded = objective->Decode(x);
    EXPECT_LT((decoded.initial.position_m - off.initial.position_m).norm(), 1e-9);
    EXPECT_LT((decoded.initial.velocity_m_s - off.initial.velocity_m_s).norm(), 1e-9);
    EXPECT_NEAR(decoded.scene.restitution, off.scene.restitution, 1e-12);
    std::vector<double> r(objective->num_residuals());
    objective->Residuals(x, r);
    const int k = objective->residuals_per_observation();
    double sum = 0.0;
    for (size_t i = 0; i < r.size(); i += k) {
      double q = 0.0;
      for (int j = 0; j < k; ++j) q += r[i + j] * r[i + j];
      sum += std::sqrt(q);
    }
    EXPECT_NEAR(sum / (r.size() / k), objective->MeanError(decoded), 1e-12);
    EXPECT_GT(sum, 0.0);
  }
}

TEST(BallFit, RefinementAndRestartsBeatPlainDeAtTheSameBudget) {
  const BallSynthScene scene = ShortScene(3, 1.5);
  BallFitOptions plain = SmallBudget(24, 120);
  plain.restarts = 1;
  plain.refine_simulations = 0;
  BallFitOptions refined = SmallBudget(24, 120);
  refined.refine_simulations = 300;
  const BallFitResult a = FitBall3d(scene.observations3d, plain);
  const BallFitResult b = FitBall3d(scene.observations3d, refined);
  EXPECT_LE(b.summary.evaluations, 24 * 120);
  EXPECT_LT(b.mean_observation_error, 0.5 * a.mean_observation_error);
  EXPECT_NE(b.summary.method.find("best of 2 restarts"), std::string::npos) << b.summary.method;
  // Restarts run in parallel one thread each: the same fit for any thread count.
  refined.threads = 2;
  const BallFitResult c = FitBall3d(scene.observations3d, refined);
  EXPECT_EQ(b.summary.best, c.summary.best);
  EXPECT_EQ(b.restart, c.restart);
}

TEST(BallFit, OneCameraMemeticStagesStayInTheBudgetAndDoNotDependOnThreads) {
  const BallSynthScene scene = ShortScene(5, 2.0);
  const std::vector<BallObservations2d> cam0 = {scene.observations2d[0]};
  BallFitOptions options = SmallBudget(24, 160);
  options.refine_simulations = 150;
  const BallFitResult a = FitBall2d(cam0, scene.cameras, options);
  EXPECT_LE(a.summary.evaluations, 24 * 160);
  options.stage_refine_simulations = 0;
  const BallFitResult plain = FitBall2d(cam0, scene.cameras, options);
  EXPECT_NE(a.summary.best, plain.summary.best);  // The stage refinements ran.
  options.stage_refine_simulations = BallFitOptions{}.stage_refine_simulations;
  options.threads = 2;
  const BallFitResult b = FitBall2d(cam0, scene.cameras, options);
  EXPECT_EQ(a.summary.best, b.summary.best);
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
}

TEST(BallFit, BadInputIsRejectedWithAMessage) {
  const BallSynthScene scene = ShortScene(1, 1.0);
  const BallFitOptions options;
  BallObservations3d one_row;
  one_row.times_s = {0.0};
  one_row.positions_m = {Eigen::Vector3d(0, 0, 1)};
  try {
    FitBall3d(one_row, options);
    ADD_FAILURE() << "one row accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
  }
  BallObservations3d unsorted = scene.observations3d;
  std::swap(unsorted.times_s[3], unsorted.times_s[4]);
  EXPECT_THROW(FitBall3d(unsorted, options), std::invalid_argument);
  BallObservations2d unknown = scene.observations2d[0];
  unknown.camera = 9;
  try {
    FitBall2d(std::vector<BallObservations2d>{unknown}, scene.cameras, options);
    ADD_FAILURE() << "unknown camera accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown camera index 9"), std::string::npos);
  }
  BallFitOptions bad = options;
  bad.min_depth_m = 5;
  bad.max_depth_m = 1;
  EXPECT_NE(bad.Validate().find("depth"), std::string::npos);
  BallFitOptions no_restart = options;
  no_restart.restarts = 0;
  EXPECT_NE(no_restart.Validate().find("restarts"), std::string::npos);
  BallFitOptions no_candidate = options;
  no_candidate.stage_refine_candidates = 0;
  EXPECT_NE(no_candidate.Validate().find("stage_refine_candidates"), std::string::npos);
}

// A table-tennis throw recorded like SpinDOE (144 Hz, 3D, table below the frame's z = 0): fast,
// strong spin, one bounce, `duration_s` long.
BallObservations3d RealLikeThrow(const BallParams& truth, const BallWorld& world, double duration_s, double noise_m,
                                 std::uint64_t seed) {
  const std::vector<double> times = UniformTimes(0.0, duration_s, 1.0 / 144);
  std::vector<Eigen::Vector3d> x(times.size());
  SimulateBallPositions(world, truth, times, x);
  Rng rng(seed);
  BallObservations3d obs;
  obs.times_s = times;
  for (Eigen::Vector3d& v : x) v += noise_m * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  obs.positions_m = x;
  return obs;
}

BallParams SpinningThrow(const Eigen::Vector3d& spin) {
  BallParams p;
  p.scene.restitution = 0.88;
  p.scene.friction = 0.2;
  p.scene.linear_damping_per_s = 1.0;
  p.scene.angular_damping_per_s = 0.5;
  p.scene.magnus_kg = -0.003 * p.scene.mass_kg;
  p.initial.position_m = {0.1, 1.2, 0.35};
  p.initial.velocity_m_s = {-0.3, -6.0, 0.8};
  p.initial.angular_velocity_rad_s = spin;
  return p;
}

TEST(BallFit, ThePhysicallySignedMagnusTermFindsTheSpinDirection) {
  BallWorld world;
  world.table_z_m = -0.02;
  // Back-spin, top-spin and side-spin, each with some spin along the flight: the
  // perpendicular part must point the right way (with K of either sign, (K, ω) and (-K, -ω)
  // explained the flight equally).
  const Eigen::Vector3d spins[] = {{-200, 10, 30}, {220, -20, 10}, {20, 40, 180}};
  for (const Eigen::Vector3d& spin : spins) {
    const BallParams truth = SpinningThrow(spin);
    const BallObservations3d obs = RealLikeThrow(truth, world, 0.45, 0.001, 3);
    BallFitOptions o;
    o.world = world;
    o.threads = 1;
    ApplyTableTennisPresets(&o);
    const BallFitResult fit = FitBall3d(obs, o);
    EXPECT_LT(fit.params.scene.magnus_kg, 0.0);
    const Eigen::Vector3d e = ObservableSpin(fit.params.initial);
    const Eigen::Vector3d m = ObservableSpin({truth.initial.position_m, fit.params.initial.velocity_m_s, spin});
    EXPECT_GT(e.dot(m) / (e.norm() * m.norm()), 0.95) << spin.transpose() << " vs " << e.transpose();
    // The flight shows K |ω⊥|; the bounce separates the two for spin about a horizontal axis
    // (side-spin about the vertical does not change the contact velocity).
    if (std::abs(spin.z()) < 100) {
      EXPECT_NEAR(e.norm() / m.norm(), 1.0, 0.35) << spin.transpose() << " vs " << e.transpose();
    }
    EXPECT_LT(fit.mean_observation_error, 0.002);
  }
}

TEST(BallFit, PriorsFixWhatTheObservationsDoNotShow) {
  // Seen only before its bounce, a throw shows nothing of restitution and friction: with the
  // priors they take the prior's values, and the flight is explained as well as without.
  BallWorld world;
  const BallParams truth = SpinningThrow({-150, 0, 0});
  BallObservations3d obs = RealLikeThrow(truth, world, 0.12, 0.0, 1);
  BallFitOptions o;
  o.world = world;
  o.threads = 1;
  o.de.generations = 200;
  o.priors = BallTableTennisPriors(o);
  const BallFitResult fit = FitBall3d(obs, o);
  EXPECT_EQ(fit.bounces, 0);
  EXPECT_NEAR(fit.params.scene.restitution, 0.96, 0.01);
  EXPECT_NEAR(fit.params.scene.friction, 0.5, 0.03);
  EXPECT_LT(fit.mean_observation_error, 0.001);
  EXPECT_GE(fit.objective, fit.mean_observation_error);
  BallFitOptions bad = o;
  bad.priors = {{kFitPosition, 0.0, 1.0}};
  EXPECT_NE(bad.Validate().find("scene properties"), std::string::npos);
  bad.priors = {{kFitRestitution, 0.9, 0.0}};
  EXPECT_NE(bad.Validate().find("sigma"), std::string::npos);
}

TEST(BallFit, AShortThrowWithoutBounceStaysInTheBudget) {
  // SpinDOE's short throws (about 30 samples, no bounce) once made a fit run for minutes.
  BallWorld world;
  world.table_z_m = -0.02;
  BallParams truth = SpinningThrow({300, -20, 60});
  truth.initial.velocity_m_s = {0.05, -12.0, 0.9};
  const BallObservations3d obs = RealLikeThrow(truth, world, 0.2, 0.001, 2);
  BallFitOptions o;
  o.world = world;
  o.threads = 1;
  ApplyTableTennisPresets(&o);
  const BallFitResult fit = FitBall3d(obs, o);
  EXPECT_LE(fit.summary.evaluations, 21600);
  EXPECT_LT(fit.mean_observation_error, 0.003);
}

TEST(BallFit, RealShortSpinDoeThrowsStayInTheBudget) {
  const std::string dir = std::string(MBTRACK_SOURCE_DIR) + "/../shared/realdata/ball/spindoe";
  if (!std::filesystem::exists(dir + "/125.csv")) GTEST_SKIP() << dir << " not present";
  for (const char* name : {"125", "171"}) {
    BallObservations3d obs;
    std::ifstream in(dir + "/" + name + ".csv");
    std::string line;
    while (std::getline(in, line)) {
      double t, x, y, z;
      if (std::sscanf(line.c_str(), "%lf;%lf;%lf;%lf", &t, &x, &y, &z) != 4) continue;
      if (!obs.times_s.empty() && t <= obs.times_s.back()) continue;
      obs.times_s.push_back(t);
      obs.positions_m.emplace_back(x, y, z);
    }
    ASSERT_GE(obs.times_s.size(), 20u) << name;
    BallFitOptions o;
    o.world.table_z_m = -0.02;
    o.threads = 1;
    ApplyTableTennisPresets(&o);
    const BallFitResult fit = FitBall3d(obs, o);
    EXPECT_LE(fit.summary.evaluations, 21600) << name;
    // SpinDOE's times are rounded to 1 ms: at 11 m/s that alone is up to 5.5 mm.
    EXPECT_LT(fit.mean_observation_error, 0.012) << name;
  }
}

TEST(BallFit, ATimeLimitEndsAFitWithItsBestSoFarAndLongSpansAreRefused) {
  const BallSynthScene scene = ShortScene(2, 1.0);
  BallFitOptions o = SmallBudget(24, 120);
  o.time_limit_s = 1e-9;  // Passed before the first generation.
  const BallFitResult fit = FitBall3d(scene.observations3d, o);
  EXPECT_TRUE(fit.timed_out);
  EXPECT_TRUE(fit.params.Validate().empty()) << fit.params.Validate();
  EXPECT_TRUE(std::isfinite(fit.mean_observation_error));
  o.time_limit_s = 0.0;
  EXPECT_FALSE(FitBall3d(scene.observations3d, o).timed_out);
  BallObservations3d minutes;
  for (int i = 0; i < 10; ++i) {
    minutes.times_s.push_back(20.0 * i);
    minutes.positions_m.emplace_back(0, 0, 0.3);
  }
  try {
    FitBall3d(minutes, o);
    ADD_FAILURE() << "a 180 s span accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_span_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mbtrack
