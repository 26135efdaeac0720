#include "mbtrack/track/hand_search.h"

#include <cmath>
#include <numbers>

#include "mbtrack/model/hand_model.h"
#include "mbtrack/track/hand_tracker.h"

namespace mbtrack {

std::uint64_t SearchSeed(std::uint64_t seed, std::int64_t frame, int search) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(frame) * 0xbf58476d1ce4e5b9ULL +
                    static_cast<std::uint64_t>(search) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return z;
}

void NormalizeHandQuaternion(std::span<double> p) {
  double n = 0;
  for (int i = 0; i < 4; ++i) n += p[kHandQuaternion + i] * p[kHandQuaternion + i];
  n = std::sqrt(n);
  if (!(n > 1e-12)) {
    p[kHandQuaternion] = 1;
    p[kHandQuaternion + 1] = p[kHandQuaternion + 2] = p[kHandQuaternion + 3] = 0;
    return;
  }
  const double s = (p[kHandQuaternion] < 0 ? -1.0 : 1.0) / n;
  for (int i = 0; i < 4; ++i) p[kHandQuaternion + i] *= s;
}

std::vector<double> HandSpreads(const HandTrackerOptions& o, int hands, double scale) {
  std::vector<double> s(static_cast<size_t>(hands) * kHandParams);
  for (int h = 0; h < hands; ++h) {
    double* d = s.data() + h * kHandParams;
    for (int i = 0; i < 3; ++i) d[kHandPosition + i] = o.spread_position_mm * scale;
    for (int i = 0; i < 4; ++i) d[kHandQuaternion + i] = o.spread_quaternion * scale;
    for (int i = DigitParam(0); i < kHandParams; ++i) d[i] = o.spread_angle_rad * scale;
  }
  return s;
}

PsoOptions TrackingPso(const HandTrackerOptions& o, int generations, std::uint64_t seed,
                       std::vector<double> initial_population, std::span<const bool> free_hands) {
  PsoOptions pso;
  pso.particles = o.particles;
  pso.generations = generations;
  pso.seed = seed;
  pso.c1 = o.c1;
  pso.c2 = o.c2;
  pso.randomize_every = o.randomize_every;
  pso.initial_population = std::move(initial_population);
  for (size_t h = 0; h < free_hands.size(); ++h) {
    if (!free_hands[h]) continue;
    for (int i = DigitParam(0); i < kHandParams; ++i) {
      pso.randomize_dims.push_back(static_cast<int>(h) * kHandParams + i);
    }
  }
  return pso;
}

Eigen::Quaterniond InitialOrientation(int k, int count) {
  const int half = (count + 1) / 2;
  const bool back = k >= half;
  const double roll = 2 * std::numbers::pi * (k % half) / half;
  Eigen::Quaterniond q = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  if (back) q = q * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY());
  return q;
}

void FreezeHand(Bounds* bounds, int hand, std::span<const double> params) {
  for (int i = 0; i < kHandParams; ++i) {
    bounds->lower[hand * kHandParams + i] = bounds->upper[hand * kHandParams + i] = params[i];
  }
}

}  // namespace mbtrack
