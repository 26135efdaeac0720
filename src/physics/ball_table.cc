#include "mbtrack/physics/ball_table.h"

#include <algorithm>
#include <cmath>

namespace mbtrack {
namespace {

// Least-squares line h(τ) = a + b τ through (τ_i, h_i).
struct Line {
  double a = 0.0;
  double b = 0.0;
};

Line FitLine(const std::vector<double>& tau, const std::vector<double>& h) {
  const double n = static_cast<double>(tau.size());
  double st = 0, sh = 0, stt = 0, sth = 0;
  for (size_t i = 0; i < tau.size(); ++i) {
    st += tau[i];
    sh += h[i];
    stt += tau[i] * tau[i];
    sth += tau[i] * h[i];
  }
  const double det = n * stt - st * st;
  Line line;
  if (std::abs(det) < 1e-300) return line;
  line.b = (n * sth - st * sh) / det;
  line.a = (sh - line.b * st) / n;
  return line;
}

}  // namespace

std::vector<BallObservedBounce> FindObservedBounces(const BallWorld& world, const BallObservations3d& obs,
                                                    const BallBounceSearch& search) {
  std::vector<BallObservedBounce> found;
  const int n = static_cast<int>(obs.times_s.size());
  const double g = world.gravity_m_s2;
  for (int i = 1; i + 1 < n; ++i) {
    const double z = obs.positions_m[i].z();
    if (!(z <= obs.positions_m[i - 1].z() && z <= obs.positions_m[i + 1].z())) continue;
    if (!found.empty() && found.back().index == i - 1) continue;  // A flat minimum, seen twice.
    const double ti = obs.times_s[i];
    // Heights with gravity removed, h = z + g τ²/2 (τ = t - t_i), linear on each arc.
    std::vector<double> tb, hb, ta, ha;
    for (int k = i - 1; k >= 0 && ti - obs.times_s[k] <= search.window_s; --k) {
      const double tau = obs.times_s[k] - ti;
      tb.push_back(tau);
      hb.push_back(obs.positions_m[k].z() + 0.5 * g * tau * tau);
    }
    for (int k = i + 1; k < n && obs.times_s[k] - ti <= search.window_s; ++k) {
      const double tau = obs.times_s[k] - ti;
      ta.push_back(tau);
      ha.push_back(obs.positions_m[k].z() + 0.5 * g * tau * tau);
    }
    if (static_cast<int>(tb.size()) < search.min_samples || static_cast<int>(ta.size()) < search.min_samples) {
      continue;
    }
    const Line before = FitLine(tb, hb);
    const Line after = FitLine(ta, ha);
    if (!(before.b < -search.min_vertical_speed_m_s && after.b > search.min_vertical_speed_m_s)) {
      continue;
    }
    // a_b + b_b τ = a_a + b_a τ, kept between the neighbouring samples.
    double tau = (after.a - before.a) / (before.b - after.b);
    tau = std::clamp(tau, obs.times_s[i - 1] - ti, obs.times_s[i + 1] - ti);
    BallObservedBounce b;
    b.index = i;
    b.time_s = ti + tau;
    const Line& arc = tau <= 0 ? before : after;
    const double zc = arc.a + arc.b * tau - 0.5 * g * tau * tau;
    // Horizontal position interpolated between the neighbours of the contact.
    const int k0 = tau <= 0 ? i - 1 : i;
    const double s = (b.time_s - obs.times_s[k0]) / (obs.times_s[k0 + 1] - obs.times_s[k0]);
    b.contact_m = obs.positions_m[k0] + s * (obs.positions_m[k0 + 1] - obs.positions_m[k0]);
    b.contact_m.z() = zc;
    b.speed_in_m_s = -(before.b - g * tau);
    b.speed_out_m_s = after.b - g * tau;
    found.push_back(b);
  }
  return found;
}

std::optional<double> EstimateTableZ(const BallWorld& world, const std::vector<BallObservedBounce>& bounces) {
  if (bounces.empty()) return std::nullopt;
  double lowest = bounces[0].contact_m.z();
  for (const BallObservedBounce& b : bounces) lowest = std::min(lowest, b.contact_m.z());
  std::vector<double> z;
  for (const BallObservedBounce& b : bounces) {
    if (b.contact_m.z() <= lowest + 0.05) z.push_back(b.contact_m.z());
  }
  std::sort(z.begin(), z.end());
  const size_t m = z.size();
  const double median = m % 2 == 1 ? z[m / 2] : 0.5 * (z[m / 2 - 1] + z[m / 2]);
  return median - world.radius_m;
}

}  // namespace mbtrack

namespace mbtrack {

int FindNonTableImpact(const BallWorld& world, const BallObservations3d& obs, const BallImpactSearch& search) {
  const int n = static_cast<int>(obs.times_s.size());
  const int w = search.window;
  // Horizontal velocity of samples [a, b) by least squares.
  auto velocity = [&](int a, int b) {
    std::vector<double> tau, h;
    Eigen::Vector2d v;
    for (int axis = 0; axis < 2; ++axis) {
      tau.clear();
      h.clear();
      for (int k = a; k < b; ++k) {
        tau.push_back(obs.times_s[k] - obs.times_s[a]);
        h.push_back(obs.positions_m[k][axis]);
      }
      v[axis] = FitLine(tau, h).b;
    }
    return v;
  };
  const std::vector<BallObservedBounce> bounces = FindObservedBounces(world, obs);
  if (bounces.empty()) return -1;
  // Searched after the first table bounce only: before it, recordings are the stroke's flight
  // onto the table, and their first samples are often the noisiest.
  for (int i = std::max(w, bounces[0].index + 1); i + 2 * w < n; ++i) {
    if (obs.positions_m[i].z() < world.ContactZ() + search.min_height_m) continue;
    // Windows across a table bounce see its friction, not an impact.
    bool across_bounce = false;
    for (const BallObservedBounce& b : bounces) {
      across_bounce = across_bounce || (b.time_s >= obs.times_s[i - w] && b.time_s <= obs.times_s[i + w]);
    }
    if (across_bounce) continue;
    const Eigen::Vector2d before = velocity(i - w, i);
    const Eigen::Vector2d after = velocity(i + 1, i + 1 + w);
    const double change = (after - before).norm();
    const double threshold = std::max(search.min_change_m_s, search.relative_change * before.norm());
    // An impact lasts: the next window moves like the first after it, not like before.
    const Eigen::Vector2d later = velocity(i + 1 + w, i + 1 + 2 * w);
    if (change > threshold && (later - before).norm() > threshold) return i;
  }
  return -1;
}

void SetIttfTable(BallWorld* world) {
  world->table_min_xy_m = {-1.525 / 2, -2.74 / 2};
  world->table_max_xy_m = {1.525 / 2, 2.74 / 2};
}

}  // namespace mbtrack
