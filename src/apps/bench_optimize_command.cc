#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "mbtrack/apps/bench_optimize.h"
#include "mbtrack/apps/cli.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/optimize/particle_swarm.h"

namespace mbtrack {
namespace {

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

constexpr DeBoundPolicy kBoundPolicies[] = {DeBoundPolicy::kClamp, DeBoundPolicy::kReflect, DeBoundPolicy::kResample};

std::string BoundPolicyName(DeBoundPolicy policy) {
  switch (policy) {
    case DeBoundPolicy::kClamp:
      return "clamp";
    case DeBoundPolicy::kReflect:
      return "reflect";
    case DeBoundPolicy::kResample:
      return "resample";
  }
  return "unknown";
}

}  // namespace

std::optional<BenchAlgorithm> ParseBenchAlgorithm(std::string_view name) {
  if (name == "pso") return BenchAlgorithm::kPso;
  if (name == "de") return BenchAlgorithm::kDe;
  return std::nullopt;
}

std::string BenchOptimizeOptions::Validate() const {
  const bool pso = algorithm == BenchAlgorithm::kPso;
  const int min_dim = function == TestFunction::kRosenbrock ? 2 : 1;
  if (dim < min_dim) {
    return "--dim must be at least " + std::to_string(min_dim) + " for " + std::string(TestFunctionName(function)) +
           " (got " + std::to_string(dim) + ")";
  }
  const int min_population = pso ? 1 : 4;
  if (population && *population < min_population) {
    return std::string(pso ? "--particles" : "--population") + " must be at least " + std::to_string(min_population) +
           " for " + (pso ? "pso" : "de") + " (got " + std::to_string(*population) + ")";
  }
  if (generations && *generations < 1) {
    return "--generations must be at least 1 (got " + std::to_string(*generations) + ")";
  }
  if (seeds < 1) return "--seeds must be at least 1 (got " + std::to_string(seeds) + ")";
  if (!(de_dither >= 0.0) || !std::isfinite(de_dither)) {
    return "--dither must be finite and >= 0 (got " + std::to_string(de_dither) + ")";
  }
  if (threads < 0) return "--threads must be >= 0, 0 = all cores (got " + std::to_string(threads) + ")";
  return {};
}

std::string BenchOptimizeResult::Report() const {
  std::string report = "bench optimize: " + setup + "\n";
  report += "seeds: 1.." + std::to_string(finals.size()) + ", threads: " + std::to_string(threads) + "\n";
  report += "best: " + Format("%.6g", best) + "\n";
  report += "median: " + Format("%.6g", median) + "\n";
  report += "worst: " + Format("%.6g", worst) + "\n";
  report += "evaluations: " + std::to_string(evaluations_per_run) + " per run\n";
  report += "seconds: " + Format("%.3f", seconds) + " total, " +
            Format("%.4f", seconds / static_cast<double>(std::max<size_t>(1, finals.size()))) + " per run\n";
  report += "median_best: " + Format("%.6g", median) + "\n";
  return report;
}

BenchOptimizeResult RunBenchOptimize(const BenchOptimizeOptions& options) {
  if (std::string message = options.Validate(); !message.empty()) {
    throw std::invalid_argument(message);
  }
  const bool pso = options.algorithm == BenchAlgorithm::kPso;
  const int population = options.population.value_or(pso ? PsoOptions{}.particles : DeOptions{}.population);
  const int generations = options.generations.value_or(pso ? PsoOptions{}.generations : DeOptions{}.generations);
  ThreadTeam team(options.threads);
  TestFunctionObjective objective(options.function, options.dim, &team);
  const Bounds bounds = StandardBounds(options.function, options.dim);

  BenchOptimizeResult result;
  result.threads = team.num_threads();
  std::string method = "pso";
  if (!pso) {
    method = options.de_variant == DeVariant::kSerial ? "de serial" : "de parallel";
    method += " (dither " + Format("%g", options.de_dither) + ", " + BoundPolicyName(options.de_bound_policy) + ")";
  }
  result.setup = method + " " + std::to_string(population) + " x " + std::to_string(generations) + " on " +
                 std::string(TestFunctionName(options.function)) + ", dim " + std::to_string(options.dim);
  const auto start = std::chrono::steady_clock::now();
  for (int seed = 1; seed <= options.seeds; ++seed) {
    OptimizeSummary summary;
    if (pso) {
      PsoOptions pso_options;
      pso_options.particles = population;
      pso_options.generations = generations;
      pso_options.seed = static_cast<std::uint64_t>(seed);
      summary = MinimizeParticleSwarm(objective, bounds, pso_options);
    } else {
      DeOptions de_options;
      de_options.population = population;
      de_options.generations = generations;
      de_options.variant = options.de_variant;
      de_options.dither = options.de_dither;
      de_options.bound_policy = options.de_bound_policy;
      de_options.seed = static_cast<std::uint64_t>(seed);
      summary = MinimizeDifferentialEvolution(objective, bounds, de_options);
    }
    result.finals.push_back(summary.best_score);
    result.evaluations_per_run = summary.evaluations;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.best = *std::min_element(result.finals.begin(), result.finals.end());
  result.worst = *std::max_element(result.finals.begin(), result.finals.end());
  result.median = Median(result.finals);
  return result;
}

void RegisterBenchOptimizeCommand(CLI::App* bench) {
  struct Args {
    std::string algorithm = "pso";
    std::string function = "sphere";
    std::string variant = "serial";
    std::string bounds = "clamp";
    int population = 0;
    int generations = 0;
    BenchOptimizeOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      bench->add_subcommand("optimize", "PSO or DE from a uniform start on a test function, over seeds 1..K");
  cmd->add_option("--algorithm", args->algorithm, "pso or de")->capture_default_str();
  cmd->add_option("--function", args->function, "sphere, rosenbrock, rastrigin or ackley")->capture_default_str();
  cmd->add_option("--dim", args->options.dim, "Problem dimension")->capture_default_str();
  CLI::Option* particles = cmd->add_option("--particles", args->population, "PSO particles (default 64)");
  CLI::Option* population = cmd->add_option("--population", args->population, "DE population (default 72)");
  particles->excludes(population);
  population->excludes(particles);
  CLI::Option* generations = cmd->add_option("--generations", args->generations,
                                             "Generations, the initial one included (default 25 for PSO, 300 for DE)");
  cmd->add_option("--seeds", args->options.seeds, "Runs with seeds 1..K")->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "Threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--variant", args->variant, "DE only: serial (paper D) or parallel")->capture_default_str();
  cmd->add_option("--dither", args->options.de_dither, "DE only: half-width of the per-generation dither of F")
      ->capture_default_str();
  cmd->add_option("--bounds", args->bounds, "DE only: clamp, reflect or resample out-of-box trials")
      ->capture_default_str();
  cmd->callback([args, particles, population, generations] {
    BenchOptimizeOptions options = args->options;
    const std::optional<BenchAlgorithm> algorithm = ParseBenchAlgorithm(args->algorithm);
    if (!algorithm) {
      throw std::invalid_argument("--algorithm: unknown algorithm '" + args->algorithm + "' (expected pso or de)");
    }
    options.algorithm = *algorithm;
    const std::optional<TestFunction> function = ParseTestFunction(args->function);
    if (!function) {
      throw std::invalid_argument("--function: unknown test function '" + args->function +
                                  "' (expected sphere, rosenbrock, rastrigin or ackley)");
    }
    options.function = *function;
    if (args->variant == "serial" || args->variant == "parallel") {
      options.de_variant = args->variant == "serial" ? DeVariant::kSerial : DeVariant::kParallel;
    } else {
      throw std::invalid_argument("--variant: unknown DE variant '" + args->variant +
                                  "' (expected serial or parallel)");
    }
    const auto* policy = std::find_if(std::begin(kBoundPolicies), std::end(kBoundPolicies),
                                      [&](DeBoundPolicy p) { return BoundPolicyName(p) == args->bounds; });
    if (policy == std::end(kBoundPolicies)) {
      throw std::invalid_argument("--bounds: unknown bound policy '" + args->bounds +
                                  "' (expected clamp, reflect or resample)");
    }
    options.de_bound_policy = *policy;
    if (particles->count() + population->count() > 0) options.population = args->population;
    if (generations->count() > 0) options.generations = args->generations;
    std::fputs(RunBenchOptimize(options).Report().c_str(), stdout);
  });
}

}  // namespace mbtrack
