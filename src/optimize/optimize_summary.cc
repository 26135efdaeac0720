#include "mbtrack/optimize/optimize_summary.h"

#include <cstdio>

namespace mbtrack {
namespace {

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace

std::string OptimizeSummary::OneLine() const {
  return method + ": best " + Format("%.6g", best_score) + " after " + std::to_string(evaluations) + " evaluations (" +
         std::to_string(generations) + " generations, " + Format("%.3f", seconds) + " s)";
}

std::string OptimizeSummary::FullReport() const {
  std::string report = OneLine() + "\n";
  report += "best parameters (" + std::to_string(best.size()) + "):";
  for (double value : best) {
    report += ' ';
    report += Format("%.9g", value);
  }
  report += "\nbest score per generation:\n";
  // About twenty rows keep a 300-generation curve readable; the last generation always shows.
  const int n = static_cast<int>(best_per_generation.size());
  const int stride = n > 20 ? (n + 19) / 20 : 1;
  for (int g = 0; g < n; ++g) {
    if (g % stride != 0 && g != n - 1) continue;
    report += "  ";
    report += std::to_string(g);
    report += '\t';
    report += Format("%.9g", best_per_generation[g]);
    report += '\n';
  }
  return report;
}

}  // namespace mbtrack
