#include "mbtrack/optimize/particle_swarm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "mbtrack/core/parallel.h"
#include "mbtrack/core/random.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/optimize/test_functions.h"

namespace mbtrack {
namespace {

// Scores each candidate with `fn` and records the batch sizes it was asked for.
class CountingObjective : public BatchObjective {
 public:
  CountingObjective(int dim, std::function<double(std::span<const double>)> fn) : dim_(dim), fn_(std::move(fn)) {}
  int dim() const override { return dim_; }
  void Evaluate(std::span<const double> params, std::span<double> scores) override {
    batch_sizes.push_back(static_cast<int>(scores.size()));
    for (size_t i = 0; i < scores.size(); ++i) {
      scores[i] = fn_(Candidate(params, static_cast<int>(i), dim_));
    }
  }
  std::vector<int> batch_sizes;

 private:
  size_t dim_;
  std::function<double(std::span<const double>)> fn_;
};

PsoOptions Options(int particles, int generations, std::uint64_t seed) {
  PsoOptions options;
  options.particles = particles;
  options.generations = generations;
  options.seed = seed;
  return options;
}

TEST(PsoOptionsTest, DefaultsArePaperB) {
  const PsoOptions options;
  EXPECT_EQ(options.particles, 64);
  EXPECT_EQ(options.generations, 25);
  EXPECT_DOUBLE_EQ(options.c1, 2.8);
  EXPECT_DOUBLE_EQ(options.c2, 1.3);
  EXPECT_EQ(options.bound_policy, PsoBoundPolicy::kNearestPoint);
  EXPECT_EQ(options.randomize_every, 3);
  EXPECT_DOUBLE_EQ(options.randomize_fraction, 0.5);
  EXPECT_EQ(options.Validate(), "");
}

TEST(PsoOptionsTest, ConstrictionFactor) {
  EXPECT_NEAR(ConstrictionFactor(2.8, 1.3), 0.729844, 1e-6);
  EXPECT_DOUBLE_EQ(ConstrictionFactor(2.05, 2.05), ConstrictionFactor(2.8, 1.3));
  EXPECT_LT(ConstrictionFactor(3.0, 3.0), ConstrictionFactor(2.8, 1.3));
}

TEST(PsoOptionsTest, InvalidOptionsGiveClearMessages) {
  auto message = [](auto edit) {
    PsoOptions options;
    edit(options);
    return options.Validate();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message([](PsoOptions& o) { o.particles = -3; }), "pso: particles must be at least 1 (got -3)");
  EXPECT_EQ(message([](PsoOptions& o) { o.generations = 0; }), "pso: generations must be at least 1 (got 0)");
  EXPECT_EQ(message([](PsoOptions& o) { o.c1 = 2.0, o.c2 = 2.0; }),
            "pso: c1 + c2 must exceed 4 for the constriction factor (got 4.000000)");
  EXPECT_EQ(message([&](PsoOptions& o) { o.c1 = nan; }), "pso: c1 and c2 must be finite and >= 0 (got nan, 1.300000)");
  EXPECT_EQ(message([](PsoOptions& o) { o.randomize_every = -1; }), "pso: randomize_every must be >= 0 (got -1)");
  EXPECT_EQ(message([](PsoOptions& o) { o.randomize_fraction = 1.5; }),
            "pso: randomize_fraction must be in [0, 1] (got 1.500000)");
  EXPECT_EQ(message([](PsoOptions& o) { o.randomize_dims = {2, -1}; }), "pso: randomize_dims must be >= 0 (got -1)");
  TestFunctionObjective coarse(TestFunction::kSphere, 2);
  EXPECT_EQ(message([&](PsoOptions& o) {
              o.coarse = {&coarse, 25};
            }),
            "pso: coarse generations must be in [0, generations) (got 25 of 25)");
  EXPECT_EQ(message([&](PsoOptions& o) {
              o.coarse = {&coarse, -1};
            }),
            "pso: coarse generations must be in [0, generations) (got -1 of 25)");
  EXPECT_EQ(message([](PsoOptions& o) { o.coarse = {nullptr, 40}; }), "");  // no coarse stage
}

TEST(PsoTest, InvalidProblemThrowsWithMessage) {
  TestFunctionObjective sphere(TestFunction::kSphere, 2);
  auto error = [&](const Bounds& bounds, const PsoOptions& options) -> std::string {
    try {
      MinimizeParticleSwarm(sphere, bounds, options);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const Bounds box = Bounds::Uniform(2, -1.0, 1.0);
  const PsoOptions good = Options(4, 2, 1);
  EXPECT_EQ(error(Bounds{}, good), "bounds: dimension must be at least 1");
  EXPECT_EQ(error(Bounds{{1.0, 0.0}, {0.0, 1.0}}, good),
            "bounds: dimension 0 has an invalid range [1.000000, 0.000000]");
  PsoOptions bad = good;
  bad.particles = 0;
  EXPECT_EQ(error(box, bad), "pso: particles must be at least 1 (got 0)");
  bad = good;
  bad.randomize_dims = {0, 2};
  EXPECT_EQ(error(box, bad), "pso: randomize_dims holds 2, but the problem has 2 dimensions");
  bad = good;
  bad.initial_population.assign(7, 0.0);
  EXPECT_EQ(error(box, bad), "pso: initial_population has 7 values, expected 4 x 2");
  TestFunctionObjective coarse3(TestFunction::kSphere, 3);
  bad = good;
  bad.coarse = {&coarse3, 1};
  EXPECT_EQ(error(box, bad), "pso: the coarse objective has dimension 3, the problem 2");
}

// The four test functions in 5-D at 40 x 300 over ten seeds, for both bound policies: the
// median run near the optimum (Rosenbrock: inside its curved valley; Rastrigin: at most one
// coordinate one cell away), and every run at worst in a nearby local minimum.
struct ConvergenceCase {
  TestFunction function;
  PsoBoundPolicy policy;
  double median_tolerance;
  double worst_tolerance;
};

class PsoConvergenceTest : public ::testing::TestWithParam<ConvergenceCase> {};

TEST_P(PsoConvergenceTest, ReachesNearTheOptimumForSeveralSeeds) {
  const ConvergenceCase& c = GetParam();
  const int dim = 5;
  TestFunctionObjective objective(c.function, dim);
  std::vector<double> finals;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PsoOptions options = Options(40, 300, seed);
    options.bound_policy = c.policy;
    const OptimizeSummary summary = MinimizeParticleSwarm(objective, StandardBounds(c.function, dim), options);
    EXPECT_LT(summary.best_score, c.worst_tolerance)
        << TestFunctionName(c.function) << " seed " << seed << ": " << summary.OneLine();
    finals.push_back(summary.best_score);
  }
  std::sort(finals.begin(), finals.end());
  EXPECT_LT(finals[finals.size() / 2], c.median_tolerance) << TestFunctionName(c.function);
}

INSTANTIATE_TEST_SUITE_P(
    Functions, PsoConvergenceTest,
    ::testing::Values(ConvergenceCase{TestFunction::kSphere, PsoBoundPolicy::kNearestPoint, 1e-12, 1e-12},
                      ConvergenceCase{TestFunction::kSphere, PsoBoundPolicy::kZeroVelocity, 1e-12, 1e-12},
                      ConvergenceCase{TestFunction::kRosenbrock, PsoBoundPolicy::kNearestPoint, 1.0, 5.0},
                      ConvergenceCase{TestFunction::kRosenbrock, PsoBoundPolicy::kZeroVelocity, 1.0, 5.0},
                      ConvergenceCase{TestFunction::kRastrigin, PsoBoundPolicy::kNearestPoint, 1.5, 2.0},
                      ConvergenceCase{TestFunction::kRastrigin, PsoBoundPolicy::kZeroVelocity, 1.5, 2.0},
                      ConvergenceCase{TestFunction::kAckley, PsoBoundPolicy::kNearestPoint, 1e-6, 1e-6},
                      ConvergenceCase{TestFunction::kAckley, PsoBoundPolicy::kZeroVelocity, 1e-6, 1e-6}),
    [](const ::testing::TestParamInfo<ConvergenceCase>& param) {
      return std::string(TestFunctionName(param.param.function)) +
             (param.param.policy == PsoBoundPolicy::kNearestPoint ? "_nearest_point" : "_zero_velocity");
    });

TEST(PsoTest, OneGenerationFollowsTheUpdateEquations) {
  // Two particles in 1-D with a given start: the first generation's draws are r1, r2 for
  // particle 0, then r1, r2 for particle 1, from Rng(seed).
  CountingObjective objective(1, [](std::span<const double> x) { return x[0] * x[0]; });
  PsoOptions options = Options(2, 2, 9);
  options.initial_population = {0.5, -2.0};
  std::vector<double> positions, velocities;
  options.on_generation = [&](const GenerationReport& report) {
    positions.assign(report.positions.begin(), report.positions.end());
    velocities.assign(report.velocities.begin(), report.velocities.end());
  };
  MinimizeParticleSwarm(objective, Bounds::Uniform(1, -10.0, 10.0), options);

  Rng rng(9);
  const double w = ConstrictionFactor(2.8, 1.3);
  rng.Uniform();  // particle 0's r1
  rng.Uniform();  // particle 0's r2; it sits on the swarm's best, so it has nowhere to go
  rng.Uniform();  // particle 1's r1; its own best is where it is
  const double v1 = w * 1.3 * rng.Uniform() * (0.5 - -2.0);
  EXPECT_EQ(positions[0], 0.5);
  EXPECT_EQ(velocities[0], 0.0);
  EXPECT_EQ(velocities[1], v1);
  EXPECT_EQ(positions[1], -2.0 + v1);
}

// Checks, after every generation, that every particle is inside the box and that each velocity
// component is the move that produced the new position.
struct MoveChecker {
  explicit MoveChecker(const Bounds& box) : bounds(box) {}
  void operator()(const GenerationReport& report) {
    const size_t d = bounds.lower.size();
    for (size_t k = 0; k < report.positions.size(); ++k) {
      const double x = report.positions[k];
      inside = inside && x >= bounds.lower[k % d] && x <= bounds.upper[k % d];
      if (!previous.empty()) {
        max_move_error = std::max(max_move_error, std::abs(x - previous[k] - report.velocities[k]));
      }
    }
    previous.assign(report.positions.begin(), report.positions.end());
  }
  Bounds bounds;
  std::vector<double> previous;
  bool inside = true;
  double max_move_error = 0.0;
};

TEST(PsoTest, BoundPoliciesNeverLeaveTheBox) {
  // The unconstrained minimum (3, 3) lies outside the box, so the swarm keeps pushing out.
  const Bounds box{{-1.0, 0.0}, {1.0, 2.0}};
  auto outside_minimum = [](std::span<const double> x) {
    return (x[0] - 3.0) * (x[0] - 3.0) + (x[1] - 3.0) * (x[1] - 3.0);
  };
  for (PsoBoundPolicy policy : {PsoBoundPolicy::kNearestPoint, PsoBoundPolicy::kZeroVelocity}) {
    CountingObjective objective(2, outside_minimum);
    PsoOptions options = Options(16, 60, 3);
    options.bound_policy = policy;
    MoveChecker checker(box);
    options.on_generation = std::ref(checker);
    const OptimizeSummary summary = MinimizeParticleSwarm(objective, box, options);
    EXPECT_TRUE(checker.inside);
    EXPECT_LT(checker.max_move_error, 1e-12);  // x_new = x + v in both policies
    EXPECT_NEAR(summary.best[0], 1.0, 1e-3);
    EXPECT_NEAR(summary.best[1], 2.0, 1e-3);
    if (policy == PsoBoundPolicy::kNearestPoint) {
      EXPECT_EQ(summary.best, (std::vector<double>{1.0, 2.0}));  // clamping lands on the corner
    } else {
      EXPECT_LT(summary.best[0], 1.0);  // a move that would cross the bound is not made
    }
  }
}

TEST(PsoTest, ZeroVelocityStopsOnlyTheOffendingComponent) {
  // Particle 0 is the swarm's best at the upper bound of dimension 0; a strong social pull
  // (w c2 = 2.9) makes particle 1 overshoot it there, while dimension 1 has room to spare.
  CountingObjective objective(2, [](std::span<const double> x) { return -x[0] - x[1]; });
  PsoOptions options = Options(2, 2, 5);
  options.c1 = 0.1;
  options.c2 = 4.0;
  options.bound_policy = PsoBoundPolicy::kZeroVelocity;
  options.initial_population = {1.0, 0.5,     // particle 0, score -1.5
                                -1.0, -1.0};  // particle 1, score 2
  std::vector<double> positions, velocities;
  options.on_generation = [&](const GenerationReport& report) {
    positions.assign(report.positions.begin(), report.positions.end());
    velocities.assign(report.velocities.begin(), report.velocities.end());
  };
  MinimizeParticleSwarm(objective, Bounds{{-1.0, -1.0}, {1.0, 10.0}}, options);

  Rng rng(5);
  const double w = ConstrictionFactor(0.1, 4.0);
  for (int k = 0; k < 4; ++k) rng.Uniform();  // particle 0's r1, r2 in both dimensions
  rng.Uniform();                              // particle 1, dimension 0: r1
  const double step0 = w * 4.0 * rng.Uniform() * (1.0 - -1.0);
  rng.Uniform();  // dimension 1: r1
  const double step1 = w * 4.0 * rng.Uniform() * (0.5 - -1.0);
  ASSERT_GT(-1.0 + step0, 1.0) << "this seed must overshoot; pick another";
  EXPECT_EQ(positions[2], -1.0);  // not moved in dimension 0
  EXPECT_EQ(velocities[2], 0.0);
  EXPECT_EQ(positions[3], -1.0 + step1);  // moved in dimension 1
  EXPECT_EQ(velocities[3], step1);
}

TEST(PsoTest, PartialRandomizationTouchesOnlyTheListedDimensions) {
  // All particles start at the same point with zero velocity and the score is constant, so the
  // swarm would never move: every change comes from randomization.
  const int n = 8, dim = 6;
  CountingObjective objective(dim, [](std::span<const double>) { return 1.0; });
  PsoOptions options = Options(n, 10, 11);
  options.randomize_dims = {1, 4};
  options.initial_population.assign(static_cast<size_t>(n) * dim, 0.25);
  std::vector<int> changed_per_generation;
  bool only_listed = true;
  std::vector<double> previous;
  options.on_generation = [&](const GenerationReport& report) {
    int changed_particles = 0;
    for (int i = 0; i < n; ++i) {
      int changed_dims = 0;
      for (int j = 0; j < dim; ++j) {
        const double x = report.positions[i * dim + j];
        if (x != 0.25) only_listed = only_listed && (j == 1 || j == 4);
        if (!previous.empty() && x != previous[i * dim + j]) ++changed_dims;
      }
      changed_particles += changed_dims > 0;
    }
    changed_per_generation.push_back(changed_particles);
    previous.assign(report.positions.begin(), report.positions.end());
  };
  MinimizeParticleSwarm(objective, Bounds::Uniform(dim, -1.0, 1.0), options);
  EXPECT_TRUE(only_listed);
  // Nothing moves before generation 3; then exactly half of the particles are disturbed.
  ASSERT_EQ(changed_per_generation.size(), 10u);
  EXPECT_EQ(changed_per_generation[1], 0);
  EXPECT_EQ(changed_per_generation[2], 0);
  EXPECT_EQ(changed_per_generation[3], n / 2);
}

TEST(PsoTest, NoRandomizationWhenDisabled) {
  const int n = 6, dim = 3;
  for (int every : {0, 3}) {
    CountingObjective objective(dim, [](std::span<const double>) { return 1.0; });
    PsoOptions options = Options(n, 8, 2);
    options.randomize_every = every;
    options.randomize_dims = every == 0 ? std::vector<int>{0, 1, 2} : std::vector<int>{};
    options.initial_population.assign(static_cast<size_t>(n) * dim, -0.5);
    bool moved = false;
    options.on_generation = [&](const GenerationReport& report) {
      for (double x : report.positions) moved = moved || x != -0.5;
    };
    MinimizeParticleSwarm(objective, Bounds::Uniform(dim, -1.0, 1.0), options);
    EXPECT_FALSE(moved) << "randomize_every " << every;
  }
}

TEST(PsoTest, InitialPopulationKeepsParticleZeroExactly) {
  const int n = 16, dim = 4;
  TestFunctionObjective objective(TestFunction::kSphere, dim);
  const Bounds box = Bounds::Uniform(dim, -2.0, 2.0);
  const std::vector<double> previous_solution = {0.0, 0.0, 0.0, 0.0};
  Rng rng(4);
  PsoOptions options = Options(n, 5, 4);
  options.initial_population = PerturbedPopulation(previous_solution, std::vector<double>(dim, 0.3), n, box, &rng);
  std::vector<double> start;
  options.on_generation = [&](const GenerationReport& report) {
    if (report.generation == 0) start.assign(report.positions.begin(), report.positions.end());
  };
  const OptimizeSummary summary = MinimizeParticleSwarm(objective, box, options);
  EXPECT_EQ(start, options.initial_population);
  EXPECT_EQ(summary.best_per_generation[0], 0.0);
  EXPECT_EQ(summary.best, previous_solution);
  EXPECT_EQ(summary.best_score, 0.0);
}

TEST(PsoTest, SummaryAndEvaluationCounts) {
  CountingObjective objective(3, [](std::span<const double> x) { return std::abs(x[2]); });
  const OptimizeSummary summary = MinimizeParticleSwarm(objective, Bounds::Uniform(3, -1.0, 1.0), Options(12, 9, 1));
  EXPECT_EQ(objective.batch_sizes, std::vector<int>(9, 12));  // one batch per generation
  EXPECT_EQ(summary.evaluations, 108);
  EXPECT_EQ(summary.generations, 9);
  EXPECT_EQ(summary.method, "pso");
  ASSERT_EQ(summary.best_per_generation.size(), 9u);
  EXPECT_TRUE(std::is_sorted(summary.best_per_generation.rbegin(), summary.best_per_generation.rend()));
  EXPECT_EQ(summary.best_per_generation.back(), summary.best_score);
  EXPECT_EQ(summary.best_score, std::abs(summary.best[2]));
  const std::string report = summary.FullReport();
  EXPECT_NE(report.find("pso: best"), std::string::npos) << report;
  EXPECT_NE(report.find("best parameters (3):"), std::string::npos) << report;
}

TEST(PsoTest, SameSeedSameLogAnyThreadCount) {
  const int dim = 27;
  auto run = [&](std::uint64_t seed, int threads) {
    ThreadTeam team(threads);
    TestFunctionObjective objective(TestFunction::kRastrigin, dim, &team);
    std::vector<double> log;
    PsoOptions options = Options(64, 25, seed);
    options.randomize_dims = {6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21};
    options.on_generation = [&](const GenerationReport& report) {
      log.push_back(report.best_score);
      log.insert(log.end(), report.positions.begin(), report.positions.end());
    };
    const OptimizeSummary summary =
        MinimizeParticleSwarm(objective, StandardBounds(TestFunction::kRastrigin, dim), options);
    log.insert(log.end(), summary.best.begin(), summary.best.end());
    return log;
  };
  const std::vector<double> one_thread = run(3, 1);
  EXPECT_EQ(one_thread, run(3, 1));
  EXPECT_EQ(one_thread, run(3, 2));
  EXPECT_NE(one_thread, run(4, 1));
}

// The coarse objective scores the first generations, then the personal bests are rescored by
// the objective in one extra batch, and the result is the objective's.
TEST(PsoTest, CoarseStageScoresTheFirstGenerationsThenRescoresTheBests) {
  auto fine_fn = [](std::span<const double> x) { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; };
  // A coarse scale that rounds the fine one and is offset from it: its scores never compare
  // with the fine ones.
  auto coarse_fn = [&](std::span<const double> x) { return std::round(fine_fn(x) * 10) / 10 - 5; };
  CountingObjective fine(3, fine_fn), coarse(3, coarse_fn);
  PsoOptions options = Options(12, 9, 5);
  options.coarse = {&coarse, 4};
  std::vector<double> reported;
  options.on_generation = [&](const GenerationReport& r) { reported.push_back(r.best_score); };
  const OptimizeSummary summary = MinimizeParticleSwarm(fine, Bounds::Uniform(3, -1.0, 1.0), options);
  EXPECT_EQ(coarse.batch_sizes, std::vector<int>(4, 12));
  EXPECT_EQ(fine.batch_sizes, std::vector<int>(6, 12));  // the rescoring, then generations 4-8
  EXPECT_EQ(summary.evaluations, 120);
  ASSERT_EQ(reported.size(), 9u);
  EXPECT_LT(reported[3], 0.0);  // coarse scores
  EXPECT_GE(reported[4], 0.0);  // fine from the switch on
  EXPECT_TRUE(std::is_sorted(reported.begin() + 4, reported.end(), std::greater<>()));
  EXPECT_EQ(summary.best_score, fine_fn(summary.best));
}

// With the objective as its own coarse stage, the rescoring changes no score: the run is the
// plain run's, one batch longer.
TEST(PsoTest, CoarseStageOfTheSameObjectiveChangesNothing) {
  TestFunctionObjective plain_objective(TestFunction::kRastrigin, 4), coarse(TestFunction::kRastrigin, 4);
  const Bounds bounds = StandardBounds(TestFunction::kRastrigin, 4);
  PsoOptions options = Options(16, 20, 9);
  options.randomize_dims = {1, 3};
  const OptimizeSummary plain = MinimizeParticleSwarm(plain_objective, bounds, options);
  options.coarse = {&coarse, 7};
  const OptimizeSummary staged = MinimizeParticleSwarm(plain_objective, bounds, options);
  EXPECT_EQ(staged.best, plain.best);
  EXPECT_EQ(staged.best_per_generation, plain.best_per_generation);
  EXPECT_EQ(staged.evaluations, plain.evaluations + 16);
}

TEST(PsoTest, NanScoresNeverWin) {
  CountingObjective objective(2, [](std::span<const double> x) {
    return x[0] < 0.5 ? std::numeric_limits<double>::quiet_NaN() : x[0] * x[0] + x[1] * x[1];
  });
  const OptimizeSummary summary = MinimizeParticleSwarm(objective, Bounds::Uniform(2, -1.0, 1.0), Options(16, 40, 4));
  EXPECT_GE(summary.best[0], 0.5);
  EXPECT_NEAR(summary.best_score, 0.25, 0.01);
}

}  // namespace
}  // namespace mbtrack
