#include "mbtrack/optimize/differential_evolution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "mbtrack/core/parallel.h"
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
    for (size_t i = 0; i < scores.size(); ++i) scores[i] = fn_(params.subspan(i * dim_, dim_));
  }
  std::vector<int> batch_sizes;

 private:
  int dim_;
  std::function<double(std::span<const double>)> fn_;
};

DeOptions Options(DeVariant variant, int population, int generations, std::uint64_t seed) {
  DeOptions options;
  options.variant = variant;
  options.population = population;
  options.generations = generations;
  options.seed = seed;
  return options;
}

TEST(DeOptionsTest, DefaultsArePaperD) {
  const DeOptions options;
  EXPECT_EQ(options.generations, 300);
  EXPECT_EQ(options.population, 72);
  EXPECT_DOUBLE_EQ(options.f, 0.9);
  EXPECT_DOUBLE_EQ(options.cr, 0.9);
  EXPECT_DOUBLE_EQ(options.dither, 1.5);
  EXPECT_EQ(options.variant, DeVariant::kSerial);
  EXPECT_EQ(options.Validate(), "");
}

TEST(DeOptionsTest, InvalidOptionsGiveClearMessages) {
  auto message = [](auto edit) {
    DeOptions options;
    edit(options);
    return options.Validate();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message([](DeOptions& o) { o.population = -1; }), "de: population must be at least 4 (got -1)");
  EXPECT_EQ(message([](DeOptions& o) { o.population = 3; }), "de: population must be at least 4 (got 3)");
  EXPECT_EQ(message([](DeOptions& o) { o.generations = 0; }), "de: generations must be at least 1 (got 0)");
  EXPECT_EQ(message([](DeOptions& o) { o.cr = 1.5; }), "de: cr must be in [0, 1] (got 1.500000)");
  EXPECT_EQ(message([](DeOptions& o) { o.cr = -0.1; }), "de: cr must be in [0, 1] (got -0.100000)");
  EXPECT_EQ(message([&](DeOptions& o) { o.cr = nan; }), "de: cr must be in [0, 1] (got nan)");
  EXPECT_EQ(message([&](DeOptions& o) { o.f = nan; }), "de: f must be finite (got nan)");
  EXPECT_EQ(message([](DeOptions& o) { o.dither = -1.0; }), "de: dither must be finite and >= 0 (got -1.000000)");
}

TEST(DeTest, InvalidProblemThrowsWithMessage) {
  TestFunctionObjective sphere(TestFunction::kSphere, 2);
  auto error = [&](const Bounds& bounds, const DeOptions& options) -> std::string {
    try {
      MinimizeDifferentialEvolution(sphere, bounds, options);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  const DeOptions good = Options(DeVariant::kSerial, 8, 2, 1);
  EXPECT_EQ(error(Bounds{}, good), "bounds: dimension must be at least 1");
  EXPECT_EQ(error(Bounds{{0.0, 2.0}, {1.0, 1.0}}, good),
            "bounds: dimension 1 has an invalid range [2.000000, 1.000000]");
  EXPECT_EQ(error(Bounds{{0.0, std::nan("")}, {1.0, 1.0}}, good),
            "bounds: dimension 1 has an invalid range [nan, 1.000000]");
  EXPECT_EQ(error(Bounds::Uniform(3, -1.0, 1.0), good), "objective has dimension 2 but bounds have 3");
  DeOptions bad = good;
  bad.population = -5;
  EXPECT_EQ(error(Bounds::Uniform(2, -1.0, 1.0), bad), "de: population must be at least 4 (got -5)");
  bad = good;
  bad.initial_population = {0.0, 0.0};
  EXPECT_EQ(error(Bounds::Uniform(2, -1.0, 1.0), bad), "de: initial_population has 2 values, expected 8 x 2");
  bad.initial_population.assign(16, 0.0);
  bad.initial_population[5] = 3.0;
  EXPECT_EQ(error(Bounds::Uniform(2, -1.0, 1.0), bad),
            "de: initial_population: candidate 2, dimension 1: value 3.000000 is outside "
            "[-1.000000, 1.000000]");
}

// The four test functions in 5-D at 40 x 300, a third of paper D's budget, over ten seeds: the
// median run must be near the optimum (for Rastrigin: at most one coordinate one cell away), and
// every run at worst in a nearby local minimum (Rosenbrock's at about 3.9, Rastrigin's within
// two cells).
struct ConvergenceCase {
  TestFunction function;
  DeVariant variant;
  double median_tolerance;
  double worst_tolerance;
};

class DeConvergenceTest : public ::testing::TestWithParam<ConvergenceCase> {};

TEST_P(DeConvergenceTest, ReachesNearTheOptimumForSeveralSeeds) {
  const ConvergenceCase& c = GetParam();
  const int dim = 5;
  TestFunctionObjective objective(c.function, dim);
  std::vector<double> finals;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const OptimizeSummary summary =
        MinimizeDifferentialEvolution(objective, StandardBounds(c.function, dim), Options(c.variant, 40, 300, seed));
    EXPECT_LT(summary.best_score, c.worst_tolerance)
        << TestFunctionName(c.function) << " seed " << seed << ": " << summary.OneLine();
    finals.push_back(summary.best_score);
  }
  std::sort(finals.begin(), finals.end());
  EXPECT_LT(finals[finals.size() / 2], c.median_tolerance) << TestFunctionName(c.function);
}

INSTANTIATE_TEST_SUITE_P(Functions, DeConvergenceTest,
                         ::testing::Values(ConvergenceCase{TestFunction::kSphere, DeVariant::kSerial, 1e-12, 1e-12},
                                           ConvergenceCase{TestFunction::kSphere, DeVariant::kParallel, 1e-12, 1e-12},
                                           ConvergenceCase{TestFunction::kRosenbrock, DeVariant::kSerial, 1e-3, 4.5},
                                           ConvergenceCase{TestFunction::kRosenbrock, DeVariant::kParallel, 1e-3, 4.5},
                                           ConvergenceCase{TestFunction::kRastrigin, DeVariant::kSerial, 1.5, 3.0},
                                           ConvergenceCase{TestFunction::kRastrigin, DeVariant::kParallel, 1.5, 3.0},
                                           ConvergenceCase{TestFunction::kAckley, DeVariant::kSerial, 1e-5, 1e-5},
                                           ConvergenceCase{TestFunction::kAckley, DeVariant::kParallel, 1e-5, 1e-5}),
                         [](const ::testing::TestParamInfo<ConvergenceCase>& param) {
                           return std::string(TestFunctionName(param.param.function)) +
                                  (param.param.variant == DeVariant::kSerial ? "_serial" : "_parallel");
                         });

TEST(DeTest, SummaryAndEvaluationCounts) {
  for (DeVariant variant : {DeVariant::kSerial, DeVariant::kParallel}) {
    CountingObjective objective(3, [](std::span<const double> x) { return x[0] * x[0]; });
    const OptimizeSummary summary =
        MinimizeDifferentialEvolution(objective, Bounds::Uniform(3, -1.0, 1.0), Options(variant, 10, 7, 3));
    EXPECT_EQ(summary.evaluations, 70);
    EXPECT_EQ(summary.generations, 7);
    ASSERT_EQ(summary.best_per_generation.size(), 7u);
    for (size_t g = 1; g < summary.best_per_generation.size(); ++g) {
      EXPECT_LE(summary.best_per_generation[g], summary.best_per_generation[g - 1]);
    }
    EXPECT_EQ(summary.best_per_generation.back(), summary.best_score);
    EXPECT_EQ(summary.best_score, summary.best[0] * summary.best[0]);
    // The initial population is one batch; serial trials come one at a time, parallel ones as
    // a generation.
    const std::vector<int> expected = variant == DeVariant::kSerial
                                          ? [] {
                                              std::vector<int> sizes(1 + 6 * 10, 1);
                                              sizes[0] = 10;
                                              return sizes;
                                            }()
                                          : std::vector<int>(7, 10);
    EXPECT_EQ(objective.batch_sizes, expected);
    EXPECT_NE(summary.OneLine().find("after 70 evaluations (7 generations"), std::string::npos) << summary.OneLine();
  }
}

TEST(DeTest, SameSeedSameLogAnyThreadCount) {
  const int dim = 8;
  auto run = [&](DeVariant variant, std::uint64_t seed, int threads) {
    ThreadTeam team(threads);
    TestFunctionObjective objective(TestFunction::kRastrigin, dim, &team);
    std::vector<double> log;
    DeOptions options = Options(variant, 72, 30, seed);
    options.on_generation = [&](const GenerationReport& report) {
      log.push_back(report.best_score);
      log.insert(log.end(), report.positions.begin(), report.positions.end());
    };
    const OptimizeSummary summary =
        MinimizeDifferentialEvolution(objective, StandardBounds(TestFunction::kRastrigin, dim), options);
    log.insert(log.end(), summary.best.begin(), summary.best.end());
    return log;
  };
  for (DeVariant variant : {DeVariant::kSerial, DeVariant::kParallel}) {
    const std::vector<double> one_thread = run(variant, 7, 1);
    EXPECT_EQ(one_thread, run(variant, 7, 1));
    EXPECT_EQ(one_thread, run(variant, 7, 2));
    EXPECT_NE(one_thread, run(variant, 8, 1));
  }
}

TEST(DeTest, SerialAndParallelDiffer) {
  TestFunctionObjective objective(TestFunction::kSphere, 4);
  const Bounds bounds = StandardBounds(TestFunction::kSphere, 4);
  const OptimizeSummary serial =
      MinimizeDifferentialEvolution(objective, bounds, Options(DeVariant::kSerial, 12, 10, 1));
  const OptimizeSummary parallel =
      MinimizeDifferentialEvolution(objective, bounds, Options(DeVariant::kParallel, 12, 10, 1));
  // Same start (same seed, same draws for generation 0), different mixing afterwards.
  EXPECT_EQ(serial.best_per_generation[0], parallel.best_per_generation[0]);
  EXPECT_NE(serial.best_per_generation, parallel.best_per_generation);
  EXPECT_EQ(serial.method, "de/rand/1/bin serial");
  EXPECT_EQ(parallel.method, "de/rand/1/bin parallel");
}

TEST(DeTest, InitialPopulationIsUsedAndItsBestKept) {
  const int dim = 3, n = 6;
  TestFunctionObjective objective(TestFunction::kSphere, dim);
  DeOptions options = Options(DeVariant::kSerial, n, 5, 1);
  options.initial_population.assign(static_cast<size_t>(n) * dim, 0.5);
  for (int j = 0; j < dim; ++j) options.initial_population[2 * dim + j] = 0.0;  // the optimum
  std::vector<double> first_positions;
  options.on_generation = [&](const GenerationReport& report) {
    if (report.generation == 0) first_positions.assign(report.positions.begin(), report.positions.end());
  };
  const OptimizeSummary summary = MinimizeDifferentialEvolution(objective, Bounds::Uniform(dim, -1.0, 1.0), options);
  EXPECT_EQ(first_positions, options.initial_population);
  EXPECT_EQ(summary.best_per_generation[0], 0.0);
  EXPECT_EQ(summary.best_score, 0.0);
  EXPECT_EQ(summary.best, std::vector<double>(dim, 0.0));
}

TEST(DeTest, EveryBoundPolicyStaysInTheBox) {
  // The unconstrained minimum (3, 3) lies outside the box, so mutation keeps pushing out.
  const Bounds bounds{{-1.0, 0.0}, {1.0, 2.0}};
  for (DeBoundPolicy policy : {DeBoundPolicy::kClamp, DeBoundPolicy::kReflect, DeBoundPolicy::kResample}) {
    CountingObjective objective(
        2, [](std::span<const double> x) { return (x[0] - 3.0) * (x[0] - 3.0) + (x[1] - 3.0) * (x[1] - 3.0); });
    DeOptions options = Options(DeVariant::kParallel, 16, 60, 2);
    options.bound_policy = policy;
    bool inside = true;
    options.on_generation = [&](const GenerationReport& report) {
      for (size_t k = 0; k < report.positions.size(); ++k) {
        const int j = static_cast<int>(k % 2);
        inside = inside && report.positions[k] >= bounds.lower[j] && report.positions[k] <= bounds.upper[j];
      }
    };
    const OptimizeSummary summary = MinimizeDifferentialEvolution(objective, bounds, options);
    EXPECT_TRUE(inside);
    // The constrained minimum is the corner (1, 2).
    EXPECT_NEAR(summary.best[0], 1.0, 1e-3);
    EXPECT_NEAR(summary.best[1], 2.0, 1e-3);
    if (policy == DeBoundPolicy::kClamp) {
      EXPECT_EQ(summary.best, (std::vector<double>{1.0, 2.0}));  // clamping lands on the corner
    }
  }
}

TEST(DeTest, NanScoresNeverWin) {
  CountingObjective objective(2, [](std::span<const double> x) {
    return x[0] < 0.5 ? std::numeric_limits<double>::quiet_NaN() : x[0] * x[0] + x[1] * x[1];
  });
  const OptimizeSummary summary =
      MinimizeDifferentialEvolution(objective, Bounds::Uniform(2, -1.0, 1.0), Options(DeVariant::kSerial, 12, 40, 4));
  EXPECT_GE(summary.best[0], 0.5);
  EXPECT_NEAR(summary.best_score, 0.25, 0.01);
}

TEST(DeTest, WithoutDitherFIsUsedAsIs) {
  // With F = 0 and CR = 1 every trial equals its base vector r1, so no new point ever appears:
  // every final position is one of the initial ones.
  const int dim = 2, n = 8;
  TestFunctionObjective objective(TestFunction::kSphere, dim);
  DeOptions options = Options(DeVariant::kParallel, n, 10, 5);
  options.f = 0.0;
  options.dither = 0.0;
  options.cr = 1.0;
  std::vector<double> initial, final_positions;
  options.on_generation = [&](const GenerationReport& report) {
    if (report.generation == 0) initial.assign(report.positions.begin(), report.positions.end());
    final_positions.assign(report.positions.begin(), report.positions.end());
  };
  MinimizeDifferentialEvolution(objective, Bounds::Uniform(dim, -1.0, 1.0), options);
  for (int i = 0; i < n; ++i) {
    bool found = false;
    for (int k = 0; k < n; ++k) {
      const auto a = Candidate(final_positions, i, dim), b = Candidate(initial, k, dim);
      found = found || std::equal(a.begin(), a.end(), b.begin());
    }
    EXPECT_TRUE(found) << "candidate " << i;
  }
}

}  // namespace
}  // namespace mbtrack
