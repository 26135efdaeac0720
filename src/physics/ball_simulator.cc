#include "mbtrack/physics/ball_simulator.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// The ball between two events: state at the start of a segment of the step grid.
struct Segment {
  double t = 0.0;
  Vector3d x = Vector3d::Zero();
  Vector3d u = Vector3d::Zero();
  Vector3d w = Vector3d::Zero();
};

// Bounces within one integration step after which the ball is put to rest on the table.
constexpr int kMaxBouncesPerStep = 64;

// Constants of the flight equations, computed once per simulation.
class Flight {
 public:
  Flight(const BallWorld& world, const BallParams& params)
      : gravity_(0.0, 0.0, -world.gravity_m_s2),
        linear_damping_(params.scene.linear_damping_per_s),
        angular_damping_(params.scene.angular_damping_per_s),
        magnus_per_mass_(params.scene.magnus_kg / params.scene.mass_kg),
        step_(world.step_s),
        half_step_decay_(std::exp(-0.5 * world.step_s * angular_damping_)),
        step_decay_(half_step_decay_ * half_step_decay_) {}

  // Advances (x, u) by dt from `s`; w(t) = w exp(-d_a t) is exact. On the table (`rolling`) the
  // normal force cancels the vertical acceleration.
  void Rk4(const Segment& s, double dt, bool rolling, Vector3d* x1, Vector3d* u1, Vector3d* w1) const {
    double half_decay = half_step_decay_;
    double decay = step_decay_;
    if (dt != step_) {  // Only sub-steps at events and samples pay for the exponentials.
      half_decay = std::exp(-0.5 * dt * angular_damping_);
      decay = half_decay * half_decay;
    }
    const Vector3d wm = s.w * half_decay;
    *w1 = s.w * decay;
    const Vector3d k1 = Acceleration(s.u, s.w, rolling);
    const Vector3d u2 = s.u + 0.5 * dt * k1;
    const Vector3d k2 = Acceleration(u2, wm, rolling);
    const Vector3d u3 = s.u + 0.5 * dt * k2;
    const Vector3d k3 = Acceleration(u3, wm, rolling);
    const Vector3d u4 = s.u + dt * k3;
    const Vector3d k4 = Acceleration(u4, *w1, rolling);
    *x1 = s.x + (dt / 6.0) * (s.u + 2.0 * u2 + 2.0 * u3 + u4);
    *u1 = s.u + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

 private:
  Vector3d Acceleration(const Vector3d& u, const Vector3d& w, bool rolling) const {
    Vector3d a = gravity_ - linear_damping_ * u + magnus_per_mass_ * u.cross(w);
    if (rolling) a.z() = 0.0;
    return a;
  }

  Vector3d gravity_;
  double linear_damping_;
  double angular_damping_;
  double magnus_per_mass_;
  double step_;
  double half_step_decay_;
  double step_decay_;
};

// Cubic Hermite interpolation on [0, 1] of a quantity with values p0, p1 and derivatives
// (scaled by the interval length) d0, d1.
template <typename T>
T Hermite(const T& p0, const T& d0, const T& p1, const T& d1, double s) {
  const double s2 = s * s;
  const double s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * d1;
}

// First s in (0, 1] where the Hermite height over a step goes below `floor`, or -1 when it stays
// above. The cubic has at most two critical points, so its minima are found exactly.
double FirstCrossing(double z0, double dz0, double z1, double dz1, double floor) {
  // Coefficients of z(s) = a s³ + b s² + c s + z0.
  const double a = 2 * z0 + dz0 - 2 * z1 + dz1;
  const double b = -3 * z0 - 2 * dz0 + 3 * z1 - dz1;
  const double c = dz0;
  auto z = [&](double s) { return ((a * s + b) * s + c) * s + z0; };
  // Candidate points where z may dip below the floor: interior critical points, then s = 1.
  double candidates[3];
  int count = 0;
  const double qa = 3 * a;
  const double qb = 2 * b;
  if (std::abs(qa) > 1e-300) {
    const double disc = qb * qb - 4 * qa * c;
    if (disc >= 0) {
      const double root = std::sqrt(disc);
      double s1 = (-qb - root) / (2 * qa);
      double s2 = (-qb + root) / (2 * qa);
      if (s1 > s2) std::swap(s1, s2);
      for (double s : {s1, s2}) {
        if (s > 0 && s < 1) candidates[count++] = s;
      }
    }
  } else if (std::abs(qb) > 1e-300) {
    const double s = -c / qb;
    if (s > 0 && s < 1) candidates[count++] = s;
  }
  candidates[count++] = 1.0;
  for (int i = 0; i < count; ++i) {
    if (z(candidates[i]) >= floor) continue;
    double lo = 0.0;  // z(lo) >= floor (the segment starts on or above the table).
    double hi = candidates[i];
    for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      (z(mid) < floor ? hi : lo) = mid;
    }
    return hi;
  }
  return -1.0;
}

// The integration loop shared by the fast and the detailed simulation. `sample(i, segment,
// dt, x1, u1, rolling)` is called for each sample i inside the segment [segment.t, segment.t +
// dt] whose end state is (x1, u1); `bounce(bounce)` at each bounce.
template <typename SampleFn, typename BounceFn>
int Integrate(const BallWorld& world, const BallParams& params, std::span<const double> times, SampleFn&& sample,
              BounceFn&& bounce) {
  const int n = static_cast<int>(times.size());
  if (n == 0) return 0;
  if (!params.initial.position_m.allFinite() || !params.initial.velocity_m_s.allFinite() ||
      !params.initial.angular_velocity_rad_s.allFinite() || !std::isfinite(params.start_time_s)) {
    // No motion to integrate (and a NaN time would never reach the samples): every sample
    // takes the (non-finite) start, which scores as the worst explanation.
    const Segment start{params.start_time_s, params.initial.position_m, params.initial.velocity_m_s,
                        params.initial.angular_velocity_rad_s};
    for (int i = 0; i < n; ++i) sample(i, start, 0.0, start.x, start.u, false);
    return 0;
  }
  const double floor = world.ContactZ();
  const Flight flight(world, params);
  Segment s{params.start_time_s, params.initial.position_m, params.initial.velocity_m_s,
            params.initial.angular_velocity_rad_s};
  if (world.OverTable(s.x.x(), s.x.y())) s.x.z() = std::max(s.x.z(), floor);
  bool rolling = false;
  int bounces = 0;

  auto do_bounce = [&]() {
    BallBounce event;
    event.time_s = s.t;
    event.before = {s.x, s.u, s.w};
    BallState after = event.before;
    ApplyBounce(world, params.scene, &after);
    if (after.velocity_m_s.z() < world.rest_speed_m_s) {
      after.velocity_m_s.z() = 0.0;
      event.comes_to_rest = true;
      rolling = true;
    }
    event.after = after;
    s.u = after.velocity_m_s;
    s.w = after.angular_velocity_rad_s;
    ++bounces;
    bounce(event);
  };
  if (s.x.z() <= floor && s.u.z() <= 0.0 && world.OverTable(s.x.x(), s.x.y())) do_bounce();

  int i = 0;
  // Samples at (or, against the contract, before) the start take the initial state.
  while (i < n && times[i] <= s.t) {
    sample(i, s, 0.0, s.x, s.u, rolling);
    ++i;
  }
  for (std::int64_t k = 1; i < n; ++k) {
    const double grid_end = params.start_time_s + static_cast<double>(k) * world.step_s;
    // A step may be cut by bounces; each piece is integrated from the last event. More than
    // kMaxBouncesPerStep bounces in one step (a ball settling into ever smaller hops) put it to
    // rest on the table, so the loop always ends.
    int step_bounces = 0;
    while (s.t < grid_end && i < n) {
      double dt = grid_end - s.t;
      Vector3d x1, u1, w1;
      flight.Rk4(s, dt, rolling, &x1, &u1, &w1);
      bool hit = false;
      // Only a ball that starts the piece on or above the plane can land on it (one that fell
      // past the table's edge stays below).
      if (!rolling && s.x.z() >= floor - 1e-9) {
        const double cross = FirstCrossing(s.x.z(), dt * s.u.z(), x1.z(), dt * u1.z(), floor);
        if (cross > 0) {
          // Newton on the true sub-step from the Hermite guess; the height is then exact.
          double tau = cross * dt;
          Vector3d xh, uh, wh;
          for (int it = 0; it < 3; ++it) {
            flight.Rk4(s, tau, false, &xh, &uh, &wh);
            if (uh.z() >= 0) break;
            tau = std::clamp(tau - (xh.z() - floor) / uh.z(), 0.0, dt);
          }
          flight.Rk4(s, tau, false, &xh, &uh, &wh);
          if (world.OverTable(xh.x(), xh.y())) {
            x1 = xh;
            u1 = uh;
            w1 = wh;
            x1.z() = floor;
            dt = tau;
            hit = true;
          }
        }
      }
      const double t1 = hit ? s.t + dt : grid_end;
      while (i < n && times[i] <= t1) {
        sample(i, s, dt, x1, u1, rolling);
        ++i;
      }
      s = {t1, x1, u1, w1};
      if (rolling) {
        s.x.z() = floor;
        // Rolling off the table's edge: the ball falls again.
        if (!world.OverTable(s.x.x(), s.x.y())) rolling = false;
      }
      if (hit && i < n) {
        do_bounce();
        if (++step_bounces >= kMaxBouncesPerStep && !rolling) {
          s.u.z() = 0.0;
          rolling = true;
        }
      }
      if (!std::isfinite(s.t)) {  // A state that blew up: the rest of the samples keep it.
        for (; i < n; ++i) sample(i, s, 0.0, s.x, s.u, rolling);
      }
    }
  }
  return bounces;
}

Vector3d HermitePosition(const Segment& s, double dt, double t, const Vector3d& x1, const Vector3d& u1) {
  if (dt <= 0.0) return s.x;
  return Hermite<Vector3d>(s.x, dt * s.u, x1, dt * u1, (t - s.t) / dt);
}

}  // namespace

int SimulateBallPositions(const BallWorld& world, const BallParams& params, std::span<const double> times_s,
                          std::span<Eigen::Vector3d> positions_m) {
  assert(times_s.size() == positions_m.size());
  return Integrate(
      world, params, times_s,
      [&](int i, const Segment& s, double dt, const Vector3d& x1, const Vector3d& u1, bool) {
        positions_m[i] = HermitePosition(s, dt, times_s[i], x1, u1);
      },
      [](const BallBounce&) {});
}

BallTrajectory SimulateBallTrajectory(const BallWorld& world, const BallParams& params,
                                      std::span<const double> times_s) {
  BallTrajectory out;
  out.times_s.assign(times_s.begin(), times_s.end());
  out.states.resize(times_s.size());
  const Flight flight(world, params);
  Integrate(
      world, params, times_s,
      [&](int i, const Segment& s, double dt, const Vector3d& x1, const Vector3d& u1, bool rolling) {
        BallState& state = out.states[i];
        const double tau = std::max(0.0, times_s[i] - s.t);
        Vector3d x, u, w;
        flight.Rk4(s, tau, rolling, &x, &u, &w);
        state.position_m = HermitePosition(s, dt, times_s[i], x1, u1);
        state.velocity_m_s = u;
        state.angular_velocity_rad_s = w;
      },
      [&](const BallBounce& b) { out.bounces.push_back(b); });
  return out;
}

std::vector<double> UniformTimes(double start_s, double end_s, double dt_s) {
  assert(dt_s > 0);
  std::vector<double> times;
  const double count = std::floor((end_s - start_s) / dt_s + 1e-9);
  for (std::int64_t k = 0; k <= static_cast<std::int64_t>(count); ++k) {
    times.push_back(start_s + static_cast<double>(k) * dt_s);
  }
  return times;
}

}  // namespace mbtrack
