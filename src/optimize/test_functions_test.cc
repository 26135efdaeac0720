#include "mbtrack/optimize/test_functions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mbtrack {
namespace {

constexpr TestFunction kAll[] = {TestFunction::kSphere, TestFunction::kRosenbrock, TestFunction::kRastrigin,
                                 TestFunction::kAckley};

TEST(TestFunctionsTest, ZeroAtTheKnownMinimizerPositiveElsewhere) {
  for (TestFunction function : kAll) {
    for (int dim : {2, 5, 27}) {
      EXPECT_NEAR(EvaluateTestFunction(function, KnownMinimizer(function, dim)), 0.0, 1e-12)
          << TestFunctionName(function) << " dim " << dim;
      std::vector<double> x = KnownMinimizer(function, dim);
      x[1] += 0.3;
      EXPECT_GT(EvaluateTestFunction(function, x), 0.01) << TestFunctionName(function);
    }
  }
}

TEST(TestFunctionsTest, ReferenceValues) {
  const std::vector<double> x = {1.0, 2.0};
  EXPECT_DOUBLE_EQ(EvaluateTestFunction(TestFunction::kSphere, x), 5.0);
  // 100 (2 - 1)^2 + (1 - 1)^2
  EXPECT_DOUBLE_EQ(EvaluateTestFunction(TestFunction::kRosenbrock, x), 100.0);
  // Integers are minima of the cosine term: 20 + 1 + 4 - 10 - 10.
  EXPECT_NEAR(EvaluateTestFunction(TestFunction::kRastrigin, x), 5.0, 1e-12);
  // -20 exp(-0.2 sqrt(2.5)) - exp(1) + 20 + e
  EXPECT_NEAR(EvaluateTestFunction(TestFunction::kAckley, x), -20.0 * std::exp(-0.2 * std::sqrt(2.5)) + 20.0, 1e-12);
}

TEST(TestFunctionsTest, NamesBoundsAndErrors) {
  for (TestFunction function : kAll) {
    EXPECT_EQ(ParseTestFunction(TestFunctionName(function)), function);
  }
  EXPECT_EQ(ParseTestFunction("griewank"), std::nullopt);
  EXPECT_EQ(StandardBounds(TestFunction::kSphere, 3).upper, std::vector<double>(3, 5.12));
  EXPECT_EQ(StandardBounds(TestFunction::kRosenbrock, 2).lower, std::vector<double>(2, -5.0));
  EXPECT_EQ(StandardBounds(TestFunction::kRosenbrock, 2).upper, std::vector<double>(2, 10.0));
  EXPECT_EQ(StandardBounds(TestFunction::kAckley, 1).lower, std::vector<double>(1, -32.768));
  EXPECT_THROW(TestFunctionObjective(TestFunction::kSphere, 0), std::invalid_argument);
  EXPECT_THROW(TestFunctionObjective(TestFunction::kRosenbrock, 1), std::invalid_argument);
}

TEST(TestFunctionsTest, BatchScoresMatchSingleScoresForAnyThreadCount) {
  const int dim = 5, n = 100;
  std::vector<double> params(static_cast<size_t>(n) * dim);
  for (size_t k = 0; k < params.size(); ++k) params[k] = std::sin(0.37 * static_cast<double>(k));
  for (TestFunction function : kAll) {
    ThreadTeam team(2);
    TestFunctionObjective serial(function, dim);
    TestFunctionObjective parallel(function, dim, &team);
    std::vector<double> a(n), b(n);
    serial.Evaluate(params, a);
    parallel.Evaluate(params, b);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a[7], EvaluateTestFunction(function, std::span<const double>(params).subspan(35, 5)));
  }
  TestFunctionObjective sphere(TestFunction::kSphere, dim);
  std::vector<double> scores(3);
  EXPECT_THROW(sphere.Evaluate(params, scores), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
