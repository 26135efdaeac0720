// Box bounds of a parameter space: what every model declares and every search respects.
#pragma once

#include <string>
#include <vector>

namespace mbtrack {

/// Per-dimension box bounds, lower[i] <= upper[i].
struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;

  int dim() const { return static_cast<int>(lower.size()); }
  /// Empty when valid, else a message naming the first bad dimension.
  std::string Validate() const;
  /// Same bounds in every one of `dim` dimensions.
  static Bounds Uniform(int dim, double lo, double hi);
  /// Concatenation: this block followed by `other`'s dimensions.
  void Append(const Bounds& other);
};

}  // namespace mbtrack
