// Standard test functions of global optimization (sphere, Rosenbrock, Rastrigin, Ackley) in any
// dimension, as BatchObjectives with their usual search boxes. Every one has minimum 0; they
// exercise PSO and DE in tests and in `mbtrack bench optimize`.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mbtrack/core/parallel.h"
#include "mbtrack/optimize/batch_objective.h"

namespace mbtrack {

/// The available test functions.
enum class TestFunction {
  /// sum x_i^2: convex, separable; minimum 0 at the origin; box [-5.12, 5.12].
  kSphere,
  /// sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2: a curved valley; minimum 0 at (1, ..., 1);
  /// box [-5, 10]; needs dim >= 2.
  kRosenbrock,
  /// 10 d + sum x_i^2 - 10 cos(2 pi x_i): many regular local minima; minimum 0 at the origin;
  /// box [-5.12, 5.12].
  kRastrigin,
  /// -20 exp(-0.2 sqrt(mean x_i^2)) - exp(mean cos(2 pi x_i)) + 20 + e: a nearly flat outer
  /// region around a deep hole; minimum 0 at the origin; box [-32.768, 32.768].
  kAckley,
};

/// Lower-case name: "sphere", "rosenbrock", "rastrigin", "ackley".
std::string_view TestFunctionName(TestFunction function);
/// Inverse of TestFunctionName; nullopt for an unknown name.
std::optional<TestFunction> ParseTestFunction(std::string_view name);
/// The usual search box of `function` in `dim` dimensions.
Bounds StandardBounds(TestFunction function, int dim);
/// The global minimizer (its value is 0).
std::vector<double> KnownMinimizer(TestFunction function, int dim);
/// Value of `function` at x (any size; Rosenbrock needs at least 2).
double EvaluateTestFunction(TestFunction function, std::span<const double> x);

/// A test function as a BatchObjective. Thread safety: Evaluate may be called from one thread
/// at a time; it spreads the candidates over `team` when given (the scores are the same for
/// any number of threads because each candidate is scored independently).
class TestFunctionObjective : public BatchObjective {
 public:
  /// Throws std::invalid_argument if dim < 1, or dim < 2 for Rosenbrock. `team` (optional,
  /// not owned) must outlive this object.
  TestFunctionObjective(TestFunction function, int dim, ThreadTeam* team = nullptr);

  int dim() const override { return dim_; }
  void Evaluate(std::span<const double> params, std::span<double> scores) override;

 private:
  TestFunction function_;
  int dim_;
  ThreadTeam* team_;
};

}  // namespace mbtrack
