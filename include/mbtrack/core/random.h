// Seeded pseudo-random numbers whose streams are identical on every platform and compiler.
//
// std::uniform_real_distribution and friends are implementation-defined, so results would differ
// between standard libraries; these helpers are not. All stochastic components of mbtrack draw
// from a Rng created from a user seed, in one place (never inside parallel loops), which is what
// makes results identical for any thread count.
#pragma once

#include <cstdint>

namespace mbtrack {

/// xoshiro256++ generator (Blackman & Vigna), seeded through splitmix64.
/// Not thread-safe: use one per thread or draw everything on one thread.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// Next raw 64-bit value.
  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n), n > 0 (Lemire's unbiased method).
  std::uint64_t UniformInt(std::uint64_t n);
  /// Standard normal (Marsaglia polar method; caches the second value).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace mbtrack
