#include "mbtrack/optimize/test_functions.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Sphere(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return sum;
}

double Rosenbrock(std::span<const double> x) {
  double sum = 0.0;
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    const double valley = x[i + 1] - x[i] * x[i];
    const double offset = 1.0 - x[i];
    sum += 100.0 * valley * valley + offset * offset;
  }
  return sum;
}

double Rastrigin(std::span<const double> x) {
  double sum = 10.0 * static_cast<double>(x.size());
  for (double v : x) sum += v * v - 10.0 * std::cos(kTwoPi * v);
  return sum;
}

double Ackley(std::span<const double> x) {
  double squares = 0.0, cosines = 0.0;
  for (double v : x) {
    squares += v * v;
    cosines += std::cos(kTwoPi * v);
  }
  const double d = static_cast<double>(x.size());
  return -20.0 * std::exp(-0.2 * std::sqrt(squares / d)) - std::exp(cosines / d) + 20.0 + std::numbers::e;
}

}  // namespace

std::string_view TestFunctionName(TestFunction function) {
  switch (function) {
    case TestFunction::kSphere:
      return "sphere";
    case TestFunction::kRosenbrock:
      return "rosenbrock";
    case TestFunction::kRastrigin:
      return "rastrigin";
    case TestFunction::kAckley:
      return "ackley";
  }
  return "unknown";
}

std::optional<TestFunction> ParseTestFunction(std::string_view name) {
  for (TestFunction function :
       {TestFunction::kSphere, TestFunction::kRosenbrock, TestFunction::kRastrigin, TestFunction::kAckley}) {
    if (name == TestFunctionName(function)) return function;
  }
  return std::nullopt;
}

Bounds StandardBounds(TestFunction function, int dim) {
  switch (function) {
    case TestFunction::kSphere:
    case TestFunction::kRastrigin:
      return Bounds::Uniform(dim, -5.12, 5.12);
    case TestFunction::kRosenbrock:
      return Bounds::Uniform(dim, -5.0, 10.0);
    case TestFunction::kAckley:
      return Bounds::Uniform(dim, -32.768, 32.768);
  }
  return {};
}

std::vector<double> KnownMinimizer(TestFunction function, int dim) {
  return std::vector<double>(dim, function == TestFunction::kRosenbrock ? 1.0 : 0.0);
}

double EvaluateTestFunction(TestFunction function, std::span<const double> x) {
  switch (function) {
    case TestFunction::kSphere:
      return Sphere(x);
    case TestFunction::kRosenbrock:
      return Rosenbrock(x);
    case TestFunction::kRastrigin:
      return Rastrigin(x);
    case TestFunction::kAckley:
      return Ackley(x);
  }
  return std::nan("");
}

TestFunctionObjective::TestFunctionObjective(TestFunction function, int dim, ThreadTeam* team)
    : function_(function), dim_(dim), team_(team) {
  const int min_dim = function == TestFunction::kRosenbrock ? 2 : 1;
  if (dim < min_dim) {
    throw std::invalid_argument(std::string(TestFunctionName(function)) + ": dimension must be at least " +
                                std::to_string(min_dim) + " (got " + std::to_string(dim) + ")");
  }
}

void TestFunctionObjective::Evaluate(std::span<const double> params, std::span<double> scores) {
  if (params.size() != scores.size() * dim_) {
    throw std::invalid_argument("TestFunctionObjective: " + std::to_string(params.size()) + " parameters for " +
                                std::to_string(scores.size()) + " candidates of dimension " + std::to_string(dim_));
  }
  auto score_range = [&](int begin, int end, int /*slot*/) {
    for (int i = begin; i < end; ++i) {
      const size_t d = dim_;
      scores[i] = EvaluateTestFunction(function_, params.subspan(static_cast<size_t>(i) * d, d));
    }
  };
  const int n = static_cast<int>(scores.size());
  if (team_ == nullptr) {
    score_range(0, n, 0);
  } else {
    // A candidate costs tens of nanoseconds; chunks of 16 keep scheduling overhead small.
    team_->ParallelFor(n, 16, score_range);
  }
}

}  // namespace mbtrack
