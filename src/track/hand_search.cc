#include "mbtrack/track/hand_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "mbtrack/model/hand_model.h"
#include "mbtrack/optimize/population.h"
#include "mbtrack/track/hand_mode.h"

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
                       std::vector<double> initial_population, std::span<const bool> free_hands,
                       BatchObjective* coarse) {
  PsoOptions pso;
  pso.particles = o.particles;
  pso.generations = generations;
  pso.seed = seed;
  pso.c1 = o.c1;
  pso.c2 = o.c2;
  pso.randomize_every = o.randomize_every;
  pso.initial_population = std::move(initial_population);
  if (coarse != nullptr && o.coarse_generations > 0)
    pso.coarse = {coarse, std::min(o.coarse_generations, generations - 1)};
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
  Eigen::Quaterniond q =
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX());
  if (back) q = q * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY());
  return q;
}

std::vector<double> SearchHands(BatchObjective& objective, const Bounds& bounds, const HandTrackerOptions& options,
                                std::span<const double> center, std::span<const double> spread, int generations,
                                std::uint64_t population_seed, std::uint64_t pso_seed, std::span<const bool> free_hands,
                                double* score, BatchObjective* coarse) {
  Rng rng(population_seed);
  std::vector<double> population = PerturbedPopulation(center, spread, options.particles, bounds, &rng);
  const OptimizeSummary summary = MinimizeParticleSwarm(
      objective, bounds, TrackingPso(options, generations, pso_seed, std::move(population), free_hands, coarse));
  std::vector<double> best = summary.best;
  // A frozen hand (lower = upper) keeps its values bit for bit, so a result can seed the next
  // search under the same bounds.
  for (size_t h = 0; h < free_hands.size(); ++h) {
    if (free_hands[h]) NormalizeHandQuaternion(std::span<double>(best).subspan(h * kHandParams, kHandParams));
  }
  *score = summary.best_score;
  return best;
}

void ScreenHandStarts(BatchObjective& objective, const Bounds& bounds, const HandTrackerOptions& options,
                      std::span<const double> params, int hand, Side side, const Eigen::Vector3d& palm_centre_mm,
                      std::uint64_t seed, int search, int model, std::vector<HandStart>* starts,
                      const Eigen::Quaterniond& frame) {
  const int hands = static_cast<int>(params.size()) / kHandParams;
  std::vector<double> spread = HandSpreads(options, hands, 3.0);
  // One flag per hand (std::vector<bool> has no contiguous storage for a span).
  const std::unique_ptr<bool[]> free_flags(new bool[hands]());
  free_flags[hand] = true;
  for (int h = 0; h < hands; ++h) {
    if (h != hand) std::fill_n(spread.begin() + h * kHandParams, kHandParams, 0.0);
  }
  for (int k = 0; k < options.init_orientations; ++k) {
    std::vector<double> start(params.begin(), params.end());
    auto open = HandModel::OpenPalmPose(palm_centre_mm, side);
    const Eigen::Quaterniond q = frame * InitialOrientation(k, options.init_orientations);
    open[kHandQuaternion] = q.w();
    open[kHandQuaternion + 1] = q.x();
    open[kHandQuaternion + 2] = q.y();
    open[kHandQuaternion + 3] = q.z();
    std::copy(open.begin(), open.end(), start.begin() + hand * kHandParams);
    HandStart st;
    st.model = model;
    st.params = SearchHands(objective, bounds, options, start, spread, options.init_screen_generations,
                            SearchSeed(seed, search, k), SearchSeed(seed, search, 500 + k),
                            std::span<const bool>(free_flags.get(), hands), &st.score);
    starts->push_back(std::move(st));
  }
}

HandStart RefineHandStarts(std::vector<HandStart> starts, const std::function<BatchObjective&(int model)>& objective_of,
                           const Bounds& bounds, const HandTrackerOptions& options, std::uint64_t seed, int search,
                           std::span<const bool> free_hands) {
  std::stable_sort(starts.begin(), starts.end(),
                   [](const HandStart& a, const HandStart& b) { return a.score < b.score; });
  starts.resize(std::min<size_t>(starts.size(), options.init_refine));
  HandStart best;
  best.score = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < starts.size(); ++i) {
    const int hands = static_cast<int>(starts[i].params.size()) / kHandParams;
    std::vector<double> spread = HandSpreads(options, hands, 1.0);
    for (int h = 0; h < hands; ++h) {
      if (!free_hands[h]) std::fill_n(spread.begin() + h * kHandParams, kHandParams, 0.0);
    }
    HandStart st;
    st.model = starts[i].model;
    const int k = static_cast<int>(i);
    st.params = SearchHands(objective_of(st.model), bounds, options, starts[i].params, spread, options.init_generations,
                            SearchSeed(seed, search, k), SearchSeed(seed, search, 500 + k), free_hands, &st.score);
    if (st.score < best.score) best = std::move(st);
  }
  return best;
}

void ObjectiveTrend::RecordGood(double objective) {
  if (static_cast<int>(recent_.size()) == kWindow) recent_.erase(recent_.begin());
  recent_.push_back(objective);
}

bool ObjectiveTrend::Jumped(double objective) const {
  if (max_jump_ <= 0 || static_cast<int>(recent_.size()) < kMinFrames) return false;
  std::vector<double> v = recent_;
  const auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return objective > max_jump_ * *mid;
}

WristPlane WristPlaneOf(const HandModel& model, std::span<const double> params) {
  const auto kp = model.Keypoints(params);
  WristPlane w;
  w.wrist_mm = kp[0];
  const Eigen::Vector3d axis = kp[9] - kp[0];
  if (axis.norm() > 1e-9) w.into_hand = axis.normalized();
  return w;
}

void FreezeHand(Bounds* bounds, int hand, std::span<const double> params) {
  for (int i = 0; i < kHandParams; ++i) {
    bounds->lower[hand * kHandParams + i] = bounds->upper[hand * kHandParams + i] = params[i];
  }
}

}  // namespace mbtrack
