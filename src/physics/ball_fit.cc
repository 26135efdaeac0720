#include "mbtrack/physics/ball_fit.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "mbtrack/physics/ball_table.h"

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// Pixel error of a hypothesis that puts the ball behind a camera: worse than any real miss.
constexpr double kBehindCameraPx = 1e5;

// The observations of the first kStartWindowS seconds (at least kStartMinSamples) bound the
// initial state, to kStartSigmas standard errors of a polynomial fit of them.
constexpr double kStartWindowS = 0.15;
constexpr int kStartMinSamples = 6;
constexpr double kStartSigmas = 5.0;

// Value and rate of change of one coordinate at the first observation, with standard errors.
struct StartFit {
  double value = 0.0;
  double rate = 0.0;
  double value_sigma = std::numeric_limits<double>::infinity();
  double rate_sigma = std::numeric_limits<double>::infinity();
};

// Number of first observations used by FitStart.
int StartWindow(const std::vector<double>& times) {
  const int n_all = static_cast<int>(times.size());
  int n = 0;
  while (n < n_all && (n < kStartMinSamples || times[n] <= times[0] + kStartWindowS)) ++n;
  return n;
}

// Least-squares y(τ) = c0 + c1 τ (+ c2 τ² when `quadratic`), τ = t - t_first, over the first n
// samples. With too few samples for residuals the standard errors stay infinite.
StartFit FitStart(const std::vector<double>& times, int n, const std::function<double(int)>& y, bool quadratic) {
  const int k = quadratic ? 3 : 2;
  StartFit fit;
  fit.value = y(0);
  if (n <= k) return fit;
  Eigen::MatrixXd a(n, k);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double tau = times[i] - times[0];
    a(i, 0) = 1.0;
    a(i, 1) = tau;
    if (quadratic) a(i, 2) = tau * tau;
    b[i] = y(i);
  }
  const Eigen::MatrixXd normal = a.transpose() * a;
  const Eigen::VectorXd c = normal.ldlt().solve(a.transpose() * b);
  const double sigma2 = (a * c - b).squaredNorm() / (n - k);
  const Eigen::MatrixXd covariance = sigma2 * normal.inverse();
  if (!c.allFinite() || !covariance.allFinite()) return fit;
  fit.value = c[0];
  fit.rate = c[1];
  fit.value_sigma = std::sqrt(covariance(0, 0));
  fit.rate_sigma = std::sqrt(covariance(1, 1));
  return fit;
}

// Restart r runs DE from seed + r * kRestartSeedStride (its stages use seed + stage).
constexpr std::uint64_t kRestartSeedStride = 1000;

// Simulations of the refinements after the horizon stages of a restart (2D fits only).
int StageRefineSimulations(const BallFitOptions& o, bool two_d) {
  return two_d && o.refine_simulations > 0 && o.horizon_stages > 1 ? o.stage_refine_simulations : 0;
}

// DE generations of one restart: its share of the budget less the refinements' simulations
// (at most half of it, so that small budgets stay valid).
int DeGenerationsPerRestart(const BallFitOptions& o, bool two_d) {
  const int share = o.de.generations / o.restarts;
  const int stage_refines = StageRefineSimulations(o, two_d) > 0 ? o.horizon_stages - 1 : 0;
  const int reserved =
      (o.refine_simulations * (1 + o.depth_hops) + o.stage_refine_simulations * stage_refines + o.de.population - 1) /
      o.de.population;
  return share - std::min(reserved, share / 2);
}

void ThrowIfInvalid(const std::string& msg, const char* what) {
  if (!msg.empty()) throw std::invalid_argument(std::string(what) + ": " + msg);
}

// The scene properties' entries of a fit vector (restitution .. inertia ratio); mass enters only
// through K/m and I/(m r^2).
void EncodeScene(const BallScene& s, double radius_m, std::span<double> v) {
  v[kFitRestitution] = s.restitution;
  v[kFitFriction] = s.friction;
  v[kFitLinearDamping] = s.linear_damping_per_s;
  v[kFitAngularDamping] = s.angular_damping_per_s;
  v[kFitMagnusPerMass] = s.magnus_kg / s.mass_kg;
  v[kFitInertiaRatio] = s.inertia_kg_m2 / (s.mass_kg * radius_m * radius_m);
}

}  // namespace

std::string BallFitOptions::Validate() const {
  if (auto msg = world.Validate(); !msg.empty()) return msg;
  if (auto msg = de.Validate(); !msg.empty()) return msg;
  if (!(mass_kg > 0) || !std::isfinite(mass_kg)) return "mass_kg must be positive";
  if (known_scene) {
    if (auto msg = known_scene->Validate(); !msg.empty()) return "known scene: " + msg;
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::isfinite(position_margin_m) && position_margin_m >= 0)) {
    return "position_margin_m must be >= 0";
  }
  if (refine_simulations < 0) return "refine_simulations must be >= 0";
  if (stage_refine_simulations < 0) return "stage_refine_simulations must be >= 0";
  if (stage_refine_candidates < 1) return "stage_refine_candidates must be >= 1";
  if (restarts < 1) return "restarts must be >= 1, got " + std::to_string(restarts);
  const int de_generations = DeGenerationsPerRestart(*this, /*two_d=*/true);  // The fewer.
  // Stage k gets a share k + 1 of a restart's DE generations, so the first gets 1 / (1 + ...
  // + stages) of them.
  if (horizon_stages < 1 || horizon_stages * (horizon_stages + 1) / 2 > de_generations) {
    return "horizon_stages must be >= 1 with stages (stages + 1) / 2 <= the DE generations of "
           "a restart (" +
           std::to_string(de_generations) + "), got " + std::to_string(horizon_stages);
  }
  if (!(std::isfinite(velocity_margin_m_s) && velocity_margin_m_s >= 0)) {
    return "velocity_margin_m_s must be >= 0";
  }
  if (!scene_box_lo_m.allFinite() || !scene_box_hi_m.allFinite() || (scene_box_hi_m - scene_box_lo_m).minCoeff() <= 0) {
    return "scene box must be finite with lo < hi on every axis";
  }
  if (!(std::isfinite(max_position_margin_m) && max_position_margin_m >= position_margin_m)) {
    return "max_position_margin_m must be >= position_margin_m";
  }
  if (!(std::isfinite(pixel_margin) && pixel_margin >= 0 && max_pixel_margin >= pixel_margin &&
        std::isfinite(max_pixel_margin))) {
    return "pixel margins must satisfy 0 <= pixel_margin <= max_pixel_margin";
  }
  if (!(std::isfinite(pixel_velocity_margin_px_s) && pixel_velocity_margin_px_s >= 0 &&
        max_pixel_speed_px_s >= pixel_velocity_margin_px_s && std::isfinite(max_pixel_speed_px_s))) {
    return "pixel velocity margins must satisfy 0 <= margin <= max_pixel_speed_px_s";
  }
  if (!positive(min_depth_m) || !(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m)) {
    return "depth range must satisfy 0 < min_depth_m < max_depth_m";
  }
  if (!positive(max_speed_m_s)) return "max_speed_m_s must be positive";
  if (depth_hops < 0) return "depth_hops must be >= 0";
  if (!(depth_hop > 0 && depth_hop < 0.5)) return "depth_hop must be in (0, 0.5)";
  if (!(std::isfinite(max_spin_rad_s) && max_spin_rad_s >= 0)) return "max_spin_rad_s must be >= 0";
  if (!(min_restitution >= 0 && max_restitution <= 1 && min_restitution <= max_restitution)) {
    return "restitution range must lie in [0, 1]";
  }
  if (!(std::isfinite(max_linear_damping_per_s) && max_linear_damping_per_s >= 0) ||
      !(std::isfinite(max_angular_damping_per_s) && max_angular_damping_per_s >= 0)) {
    return "damping limits must be >= 0";
  }
  if (magnus_per_mass_range) {
    const auto [lo, hi] = *magnus_per_mass_range;
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
      return "magnus_per_mass_range must be finite with lo <= hi";
    }
  } else if (!(std::isfinite(air_density_kg_m3) && air_density_kg_m3 >= 0 && std::isfinite(max_lift_slope) &&
               min_lift_slope >= 0 && min_lift_slope <= max_lift_slope)) {
    return "Magnus prior needs air_density_kg_m3 >= 0 and 0 <= min_lift_slope <= max_lift_slope";
  }
  if (!(std::isfinite(prior_noise) && prior_noise > 0)) return "prior_noise must be positive";
  if (!(std::isfinite(time_limit_s) && time_limit_s >= 0)) return "time_limit_s must be >= 0";
  if (!(max_span_s > 0)) return "max_span_s must be positive";
  if (!(std::isfinite(along_flight_spin_sigma_rad_s) && along_flight_spin_sigma_rad_s >= 0)) {
    return "along_flight_spin_sigma_rad_s must be >= 0";
  }
  for (const BallFitPrior& p : priors) {
    if (p.index < kFitRestitution || p.index >= kBallFitDim) {
      return "priors are on scene properties only (index " + std::to_string(p.index) + ")";
    }
    if (!(std::isfinite(p.mean) && std::isfinite(p.sigma) && p.sigma > 0)) {
      return "a prior needs a finite mean and a positive sigma";
    }
  }
  if (!(min_inertia_ratio > 0 && max_inertia_ratio >= min_inertia_ratio && std::isfinite(max_inertia_ratio))) {
    return "inertia ratio range must satisfy 0 < min <= max";
  }
  return {};
}

std::pair<double, double> BallMagnusPerMassRange(const BallFitOptions& o) {
  if (o.magnus_per_mass_range) return *o.magnus_per_mass_range;
  const double r = o.world.radius_m;
  const double per_slope = o.air_density_kg_m3 * M_PI * r * r * r / (2.0 * o.mass_kg);
  return {-o.max_lift_slope * per_slope, -o.min_lift_slope * per_slope};
}

std::vector<BallFitPrior> BallTableTennisPriors(const BallFitOptions& o) {
  // K/m per unit lift slope c (BallFitOptions): c = 0.5 ± 0.2, the median and spread of what
  // SpinDOE's even-numbered throws imply (their curvature with the measured spin, docs/ball.md).
  const double r = o.world.radius_m;
  const double per_slope = o.air_density_kg_m3 * M_PI * r * r * r / (2.0 * o.mass_kg);
  return {{kFitRestitution, 0.96, 0.04},
          {kFitFriction, 0.5, 0.3},
          {kFitInertiaRatio, 2.0 / 3.0, 0.05},
          {kFitAngularDamping, 0.5, 0.5},
          {kFitMagnusPerMass, -0.5 * per_slope, 0.2 * per_slope}};
}

void ApplyTableTennisPresets(BallFitOptions* o) {
  o->magnus_per_mass_range.reset();
  o->max_spin_rad_s = 600.0;
  o->max_speed_m_s = 30.0;
  o->max_linear_damping_per_s = 3.0;  // Drag of a 10 m/s table-tennis ball is about 1.4 /s.
  o->priors = BallTableTennisPriors(*o);
  o->along_flight_spin_sigma_rad_s = 30.0;
  o->start_before_first_bounce = true;
}

BallFitObjective::BallFitObjective(const BallObservations3d& observations, const BallFitOptions& options,
                                   ThreadTeam* team)
    : team_(team) {
  ThrowIfInvalid(options.Validate(), "ball fit options");
  ThrowIfInvalid(observations.Validate(), "3D observations");
  times_ = observations.times_s;
  for (size_t i = 0; i < times_.size(); ++i) {
    targets_.push_back({static_cast<int>(i), -1, observations.positions_m[i]});
  }
  // The start is bounded by a ballistic least-squares fit of the first observations,
  // x(t) = x0 + u0 t + g t² / 2, whose residuals set the scale of the bounds: noise, or a bounce
  // inside the window, widens them, clean data narrows them.
  int n = StartWindow(times_);
  if (options.start_before_first_bounce) {
    // A bounce inside the window bends the ballistic fit: end the window before it.
    const std::vector<BallObservedBounce> bounces = FindObservedBounces(options.world, observations);
    if (!bounces.empty() && bounces[0].index < n) n = std::max(bounces[0].index, 3);
  }
  const double g = options.world.gravity_m_s2;
  Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    const StartFit fit = FitStart(
        times_, n,
        [&](int i) {
          const double tau = times_[i] - times_[0];
          return observations.positions_m[i][a] + (a == 2 ? 0.5 * g * tau * tau : 0.0);
        },
        false);
    const double position_margin = std::max(kStartSigmas * fit.value_sigma, options.position_margin_m);
    const double velocity_margin = std::max(kStartSigmas * fit.rate_sigma, options.velocity_margin_m_s);
    lo[a] = fit.value - std::min(position_margin, options.max_position_margin_m);
    hi[a] = fit.value + std::min(position_margin, options.max_position_margin_m);
    // The centre is clamped first, so a throw faster than max_speed_m_s keeps a box of width.
    const double rate = std::clamp(fit.rate, -options.max_speed_m_s, options.max_speed_m_s);
    velocity_lo_[a] = std::max(rate - velocity_margin, -options.max_speed_m_s);
    velocity_hi_[a] = std::min(rate + velocity_margin, options.max_speed_m_s);
    if (!(velocity_lo_[a] < velocity_hi_[a])) {  // A rate too fast to be a throw: stay valid.
      velocity_lo_[a] = -options.max_speed_m_s;
      velocity_hi_[a] = options.max_speed_m_s;
    }
  }
  // A throw over the table starts on or above it (one off its edge may start lower).
  if (options.world.OverTable(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()))) {
    lo.z() = std::max(lo.z(), options.world.ContactZ());
  }
  hi.z() = std::max(hi.z(), lo.z());
  Setup(options, lo, hi);
}

BallFitObjective::BallFitObjective(std::span<const BallObservations2d> observations,
                                   std::span<const BallCamera> cameras, const BallFitOptions& options, ThreadTeam* team)
    : two_d_(true), cameras_(cameras.begin(), cameras.end()), team_(team) {
  ThrowIfInvalid(options.Validate(), "ball fit options");
  if (observations.empty()) throw std::invalid_argument("2D fit needs at least one camera's observations");
  for (size_t k = 0; k < cameras_.size(); ++k) {
    ThrowIfInvalid(cameras_[k].Validate(), ("camera " + std::to_string(k)).c_str());
  }
  // Merge every camera's times into one ascending list of distinct sample times.
  const BallObservations2d* earliest = nullptr;
  for (const BallObservations2d& obs : observations) {
    ThrowIfInvalid(obs.Validate(), ("2D observations of camera " + std::to_string(obs.camera)).c_str());
    if (obs.camera >= static_cast<int>(cameras_.size())) {
      throw std::invalid_argument("unknown camera index " + std::to_string(obs.camera) + ": " +
                                  std::to_string(cameras_.size()) + " cameras are defined");
    }
    times_.insert(times_.end(), obs.times_s.begin(), obs.times_s.end());
    if (earliest == nullptr || obs.times_s[0] < earliest->times_s[0]) earliest = &obs;
  }
  std::sort(times_.begin(), times_.end());
  times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  for (const BallObservations2d& obs : observations) {
    for (size_t i = 0; i < obs.times_s.size(); ++i) {
      const auto it = std::lower_bound(times_.begin(), times_.end(), obs.times_s[i]);
      targets_.push_back(
          {static_cast<int>(it - times_.begin()), obs.camera, Vector3d(obs.pixels[i].x(), obs.pixels[i].y(), 0.0)});
    }
  }
  // The position is searched as (u, v, depth) on the earliest camera, the velocity as the image
  // velocity (u', v') plus the depth rate; quadratic fits of the first pixels bound u, v, u', v'.
  ray_camera_ = earliest->camera;
  world_from_ray_cam_ = cameras_[ray_camera_].camera.cam_from_world.inverse();
  const int n = StartWindow(earliest->times_s);
  Vector3d lo, hi;
  for (int a = 0; a < 2; ++a) {
    const StartFit fit = FitStart(
        earliest->times_s, n, [&](int i) { return earliest->pixels[i][a]; }, true);
    const double margin = std::max(kStartSigmas * fit.value_sigma, options.pixel_margin);
    const double rate_margin = std::max(kStartSigmas * fit.rate_sigma, options.pixel_velocity_margin_px_s);
    lo[a] = fit.value - std::min(margin, options.max_pixel_margin);
    hi[a] = fit.value + std::min(margin, options.max_pixel_margin);
    velocity_lo_[a] = fit.rate - std::min(rate_margin, options.max_pixel_speed_px_s);
    velocity_hi_[a] = fit.rate + std::min(rate_margin, options.max_pixel_speed_px_s);
  }
  // Depths along the first observation's ray where the ball is inside the scene box.
  const Camera& cam = cameras_[ray_camera_].camera;
  const Eigen::Vector2d& uv = earliest->pixels[0];
  const Vector3d centre = world_from_ray_cam_.translation();
  const Vector3d ray = world_from_ray_cam_.linear() * cam.Unproject(uv.x(), uv.y(), 1.0);
  double near = options.min_depth_m;
  double far = options.max_depth_m;
  const Vector3d box_lo = options.scene_box_lo_m.cwiseMax(Vector3d(-1e9, -1e9, options.world.ContactZ()));
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ray[a]) < 1e-12) {
      if (centre[a] < box_lo[a] || centre[a] > options.scene_box_hi_m[a]) far = -1.0;
      continue;
    }
    const double t0 = (box_lo[a] - centre[a]) / ray[a];
    const double t1 = (options.scene_box_hi_m[a] - centre[a]) / ray[a];
    near = std::max(near, std::min(t0, t1));
    far = std::min(far, std::max(t0, t1));
  }
  if (!(near < far)) {
    throw std::invalid_argument("the ray of camera " + std::to_string(ray_camera_) +
                                "'s first observation misses the scene box within the depth range");
  }
  lo.z() = near;
  hi.z() = far;
  velocity_lo_.z() = -options.max_speed_m_s;
  velocity_hi_.z() = options.max_speed_m_s;
  Setup(options, lo, hi);
}

void BallFitObjective::Setup(const BallFitOptions& options, const Vector3d& position_lo, const Vector3d& position_hi) {
  world_ = options.world;
  mass_kg_ = options.mass_kg;
  const double span = times_.back() - times_.front();
  if (!(span <= options.max_span_s)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "the observations span %.4g s, more than max_span_s = %.4g s: not one throw", span,
                  options.max_span_s);
    throw std::invalid_argument(msg);
  }
  prior_noise_ = options.prior_noise;
  if (!options.known_scene) priors_ = options.priors;
  along_flight_spin_sigma_ = options.along_flight_spin_sigma_rad_s;
  Bounds full;
  full.lower.assign(kBallFitDim, 0.0);
  full.upper.assign(kBallFitDim, 0.0);
  auto set = [&](int i, double lo, double hi) {
    full.lower[i] = lo;
    full.upper[i] = hi;
  };
  for (int a = 0; a < 3; ++a) {
    set(kFitPosition + a, position_lo[a], position_hi[a]);
    set(kFitVelocity + a, velocity_lo_[a], velocity_hi_[a]);
    set(kFitSpin + a, -options.max_spin_rad_s, options.max_spin_rad_s);
  }
  set(kFitRestitution, options.min_restitution, options.max_restitution);
  set(kFitFriction, -1.0, 1.0);
  set(kFitLinearDamping, 0.0, options.max_linear_damping_per_s);
  set(kFitAngularDamping, 0.0, options.max_angular_damping_per_s);
  const auto [magnus_lo, magnus_hi] = BallMagnusPerMassRange(options);
  set(kFitMagnusPerMass, magnus_lo, magnus_hi);
  set(kFitInertiaRatio, options.min_inertia_ratio, options.max_inertia_ratio);

  full_defaults_.assign(kBallFitDim, 0.0);
  const int searched = options.known_scene ? kFitRestitution : kBallFitDim;
  if (options.known_scene) {
    mass_kg_ = options.known_scene->mass_kg;
    EncodeScene(*options.known_scene, world_.radius_m, full_defaults_);
  }
  for (int i = 0; i < searched; ++i) {
    free_.push_back(i);
    bounds_.lower.push_back(full.lower[i]);
    bounds_.upper.push_back(full.upper[i]);
  }
  ThrowIfInvalid(bounds_.Validate(), "ball fit bounds");
  std::stable_sort(targets_.begin(), targets_.end(),
                   [](const Target& a, const Target& b) { return a.time_index < b.time_index; });
  SetHorizon(std::numeric_limits<double>::infinity());
  scratch_.assign(std::max(1, team_->num_threads()), std::vector<Vector3d>(times_.size()));
}

void BallFitObjective::SetHorizon(double end_s) {
  active_times_ = static_cast<int>(std::upper_bound(times_.begin(), times_.end(), end_s) - times_.begin());
  active_times_ = std::max(active_times_, 1);
  active_targets_ = 0;
  while (active_targets_ < static_cast<int>(targets_.size()) && targets_[active_targets_].time_index < active_times_) {
    ++active_targets_;
  }
}

BallParams BallFitObjective::Decode(std::span<const double> x) const {
  std::array<double, kBallFitDim> v;
  std::copy(full_defaults_.begin(), full_defaults_.end(), v.begin());
  for (size_t i = 0; i < free_.size(); ++i) v[free_[i]] = x[i];
  BallParams p;
  p.start_time_s = times_.front();
  const Vector3d position(v[kFitPosition], v[kFitPosition + 1], v[kFitPosition + 2]);
  const Vector3d velocity(v[kFitVelocity], v[kFitVelocity + 1], v[kFitVelocity + 2]);
  if (two_d_) {
    // (u, v, z) and (u', v', z') to camera coordinates: x = (u - cx) z / fx, so
    // x' = (u' z + (u - cx) z') / fx, and likewise for y.
    const Intrinsics& k = cameras_[ray_camera_].camera.intrinsics;
    const double z = position.z();
    const double dz = velocity.z();
    const Vector3d p_in_cam((position.x() - k.cx) * z / k.fx, (position.y() - k.cy) * z / k.fy, z);
    const Vector3d v_in_cam((velocity.x() * z + (position.x() - k.cx) * dz) / k.fx,
                            (velocity.y() * z + (position.y() - k.cy) * dz) / k.fy, dz);
    p.initial.position_m = world_from_ray_cam_ * p_in_cam;
    p.initial.velocity_m_s = world_from_ray_cam_.linear() * v_in_cam;
  } else {
    p.initial.position_m = position;
    p.initial.velocity_m_s = velocity;
  }
  p.initial.angular_velocity_rad_s = {v[kFitSpin], v[kFitSpin + 1], v[kFitSpin + 2]};
  const double r = world_.radius_m;
  p.scene.mass_kg = mass_kg_;
  p.scene.inertia_kg_m2 = v[kFitInertiaRatio] * mass_kg_ * r * r;
  p.scene.restitution = v[kFitRestitution];
  p.scene.friction = v[kFitFriction];
  p.scene.linear_damping_per_s = v[kFitLinearDamping];
  p.scene.angular_damping_per_s = v[kFitAngularDamping];
  p.scene.magnus_kg = v[kFitMagnusPerMass] * mass_kg_;
  return p;
}

double BallFitObjective::PriorSquares(const BallParams& params) const {
  if (num_priors() == 0) return 0.0;
  std::array<double, kBallFitDim + 1> r{};
  PriorResiduals(params, r.data());
  double sum = 0.0;
  for (int i = 0; i < num_priors(); ++i) sum += r[i] * r[i];
  return sum / (prior_noise_ * prior_noise_);
}

void BallFitObjective::PriorResiduals(const BallParams& params, double* r) const {
  if (num_priors() == 0) return;
  std::array<double, kBallFitDim> v{};
  EncodeScene(params.scene, world_.radius_m, v);
  for (const BallFitPrior& p : priors_) *r++ = prior_noise_ * (v[p.index] - p.mean) / p.sigma;
  if (along_flight_spin_sigma_ > 0) {
    const BallState& s = params.initial;
    const double speed = s.velocity_m_s.norm();
    const double along = speed > 0 ? s.angular_velocity_rad_s.dot(s.velocity_m_s) / speed : 0.0;
    *r++ = prior_noise_ * along / along_flight_spin_sigma_;
  }
}

double BallFitObjective::Objective(const BallParams& params) const {
  std::vector<Vector3d> positions(times_.size());
  return Score(params, positions);
}

double BallFitObjective::Score(const BallParams& params, std::span<Eigen::Vector3d> positions) const {
  const double data = DataScore(params, positions);
  if (!std::isfinite(data)) return std::numeric_limits<double>::max();  // Worse than any throw.
  if (num_priors() == 0) return data;
  return data + prior_noise_ * PriorSquares(params) / (2.0 * active_targets_);
}

double BallFitObjective::DataScore(const BallParams& params, std::span<Eigen::Vector3d> positions) const {
  SimulateBallPositions(world_, params, std::span(times_).first(active_times_), positions.first(active_times_));
  double sum = 0.0;
  for (const Target& target : std::span(targets_).first(active_targets_)) {
    const Vector3d& p = positions[target.time_index];
    if (target.camera < 0) {
      sum += (p - target.value).norm();
      continue;
    }
    const Camera& cam = cameras_[target.camera].camera;
    const Vector3d p_in_cam = cam.cam_from_world * p;
    if (p_in_cam.z() <= 1e-6) {
      sum += kBehindCameraPx;
      continue;
    }
    sum += (cam.ProjectCam(p_in_cam) - target.value.head<2>()).norm();
  }
  return sum / static_cast<double>(active_targets_);
}

void BallFitObjective::TargetResiduals(const BallParams& params, std::span<Eigen::Vector3d> positions,
                                       std::span<double> residuals) const {
  SimulateBallPositions(world_, params, std::span(times_).first(active_times_), positions.first(active_times_));
  double* r = residuals.data();
  for (const Target& target : std::span(targets_).first(active_targets_)) {
    const Vector3d& p = positions[target.time_index];
    if (target.camera < 0) {
      const Vector3d d = p - target.value;
      *r++ = d.x();
      *r++ = d.y();
      *r++ = d.z();
      continue;
    }
    const Camera& cam = cameras_[target.camera].camera;
    const Vector3d p_in_cam = cam.cam_from_world * p;
    if (p_in_cam.z() <= 1e-6) {
      *r++ = kBehindCameraPx;
      *r++ = 0.0;
      continue;
    }
    const Eigen::Vector2d d = cam.ProjectCam(p_in_cam) - target.value.head<2>();
    *r++ = d.x();
    *r++ = d.y();
  }
  PriorResiduals(params, r);
}

int BallFitObjective::num_residuals() const { return active_targets_ * (two_d_ ? 2 : 3) + num_priors(); }

bool BallFitObjective::Expired() {
  if (!expired_ && deadline_ && std::chrono::steady_clock::now() >= *deadline_) expired_ = true;
  return expired_;
}

void BallFitObjective::Residuals(std::span<const double> params, std::span<double> residuals) {
  const size_t d = free_.size();
  const size_t m = static_cast<size_t>(num_residuals());
  const int n = static_cast<int>(params.size() / d);
  if (Expired()) {
    std::fill(residuals.begin(), residuals.begin() + n * m, 1e10);
    return;
  }
  team_->ParallelFor(n, 1, [&](int begin, int end, int slot) {
    std::vector<Vector3d>& positions = scratch_[slot];
    for (int i = begin; i < end; ++i) {
      TargetResiduals(Decode(params.subspan(i * d, d)), positions, residuals.subspan(i * m, m));
    }
  });
}

std::vector<double> BallFitObjective::Encode(const BallParams& params) const {
  std::array<double, kBallFitDim> v{};
  Vector3d position = params.initial.position_m;
  Vector3d velocity = params.initial.velocity_m_s;
  if (two_d_) {
    const Camera& cam = cameras_[ray_camera_].camera;
    const Intrinsics& k = cam.intrinsics;
    const Vector3d p = cam.cam_from_world * position;
    const Vector3d u = cam.cam_from_world.linear() * velocity;
    position = {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy, p.z()};
    velocity = {k.fx * (u.x() * p.z() - p.x() * u.z()) / (p.z() * p.z()),
                k.fy * (u.y() * p.z() - p.y() * u.z()) / (p.z() * p.z()), u.z()};
  }
  for (int a = 0; a < 3; ++a) {
    v[kFitPosition + a] = position[a];
    v[kFitVelocity + a] = velocity[a];
    v[kFitSpin + a] = params.initial.angular_velocity_rad_s[a];
  }
  EncodeScene(params.scene, world_.radius_m, v);
  std::vector<double> x(free_.size());
  for (size_t i = 0; i < free_.size(); ++i) x[i] = v[free_[i]];
  return x;
}

void BallFitObjective::Evaluate(std::span<const double> params, std::span<double> scores) {
  const int n = static_cast<int>(scores.size());
  const size_t d = free_.size();
  if (Expired()) {
    std::fill(scores.begin(), scores.end(), std::numeric_limits<double>::max());
    return;
  }
  team_->ParallelFor(n, 1, [&](int begin, int end, int slot) {
    std::vector<Vector3d>& positions = scratch_[slot];
    for (int i = begin; i < end; ++i) {
      scores[i] = Score(Decode(params.subspan(i * d, d)), positions);
    }
  });
}

double BallFitObjective::MeanError(const BallParams& params) const {
  std::vector<Vector3d> positions(times_.size());
  return DataScore(params, positions);
}

std::string BallFitResult::OneLine() const {
  char line[200];
  std::snprintf(line, sizeof line, "ball fit: %.4g %s mean error, %d bounces, %lld simulations in %.3f s",
                mean_observation_error, error_unit.c_str(), bounces, static_cast<long long>(summary.evaluations),
                fit_seconds);
  return line;
}

namespace {

// Loss of a residual vector: groups of `k` per observation, then `priors` prior residuals
// ρ = prior_noise z, which add ρ² (squared loss) or ρ² / (2 prior_noise) (distance loss: the
// same posterior as DE's score, scaled by the number of observations).
double LossOf(std::span<const double> r, int k, int priors, double prior_noise, BallFitLoss loss) {
  double sum = 0.0;
  const size_t data = r.size() - static_cast<size_t>(priors);
  for (size_t i = 0; i < data; i += k) {
    double q = 0.0;
    for (int j = 0; j < k; ++j) q += r[i + j] * r[i + j];
    sum += loss == BallFitLoss::kSquared ? q : std::sqrt(q);
  }
  for (size_t i = data; i < r.size(); ++i) {
    sum += loss == BallFitLoss::kSquared ? r[i] * r[i] : r[i] * r[i] / (2.0 * prior_noise);
  }
  return sum;
}

// Levenberg-Marquardt from `x` within the bounds, spending at most `budget` simulations;
// returns the simulations used. Works in coordinates scaled by the box, with forward-difference
// Jacobians (one batch of dim() simulations, so threads share it). The distance loss is
// minimized by reweighting each observation's residuals by 1 / its distance.
std::int64_t Refine(BallFitObjective& objective, std::int64_t budget, BallFitLoss loss, std::vector<double>* x) {
  const int d = objective.dim();
  const int m = objective.num_residuals();
  const int k = objective.residuals_per_observation();
  const int priors = objective.num_priors();
  const double prior_noise = objective.prior_noise();
  const Bounds& bounds = objective.bounds();
  Eigen::VectorXd scale(d);
  for (int j = 0; j < d; ++j) scale[j] = bounds.upper[j] - bounds.lower[j];
  std::vector<double> r(m), trial_r(m), jac_r(static_cast<size_t>(m) * d);
  std::vector<double> trial(d), jac_x(static_cast<size_t>(d) * d);
  std::int64_t used = 0;
  if (budget < d + 2) return used;
  objective.Residuals(*x, r);
  ++used;
  double cost = LossOf(r, k, priors, prior_noise, loss);
  double lambda = 1e-3;
  Eigen::MatrixXd jac(m, d);
  std::vector<double> steps(d);
  while (used + d + 1 <= budget) {
    for (int j = 0; j < d; ++j) {
      double h = 1e-7 * scale[j];
      if ((*x)[j] + h > bounds.upper[j]) h = -h;
      steps[j] = h;
      std::copy(x->begin(), x->end(), jac_x.begin() + static_cast<size_t>(j) * d);
      jac_x[static_cast<size_t>(j) * d + j] += h;
    }
    objective.Residuals(jac_x, jac_r);
    used += d;
    Eigen::VectorXd weights = Eigen::VectorXd::Ones(m);
    if (loss == BallFitLoss::kDistance) {
      for (int i = 0; i < m - priors; i += k) {
        double q = 0.0;
        for (int j = 0; j < k; ++j) q += r[i + j] * r[i + j];
        weights.segment(i, k).setConstant(1.0 / std::max(std::sqrt(q), 1e-9));
      }
      weights.tail(priors).setConstant(1.0 / prior_noise);
    }
    for (int j = 0; j < d; ++j) {
      for (int i = 0; i < m; ++i) {
        // A dimension of zero width (its box collapsed) has no step and no column.
        const double dr = jac_r[static_cast<size_t>(j) * m + i] - r[i];
        jac(i, j) = steps[j] != 0.0 && std::isfinite(dr) ? dr / steps[j] * scale[j] : 0.0;
      }
    }
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), m);
    const Eigen::MatrixXd a = jac.transpose() * weights.asDiagonal() * jac;
    const Eigen::VectorXd g = jac.transpose() * weights.cwiseProduct(rv);
    bool accepted = false;
    while (!accepted && used < budget && lambda < 1e10) {
      Eigen::MatrixXd damped = a;
      for (int j = 0; j < d; ++j) damped(j, j) += lambda * std::max(a(j, j), 1e-12);
      const Eigen::VectorXd delta = -damped.ldlt().solve(g);
      if (!delta.allFinite()) break;
      for (int j = 0; j < d; ++j) {
        trial[j] = std::clamp((*x)[j] + delta[j] * scale[j], bounds.lower[j], bounds.upper[j]);
      }
      objective.Residuals(trial, trial_r);
      ++used;
      const double trial_cost = LossOf(trial_r, k, priors, prior_noise, loss);
      if (std::isfinite(trial_cost) && trial_cost < cost) {
        accepted = true;
        const bool tiny = cost - trial_cost <= 1e-12 * cost;
        *x = trial;
        r.swap(trial_r);
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-9);
        if (tiny) return used;
      } else {
        lambda *= 5.0;
      }
    }
    if (!accepted) break;
  }
  return used;
}

// One restart: DE through the horizon stages from `seed`, then the refinement, within `budget`
// simulations. The objective's horizon is left at all observations.
OptimizeSummary RunRestart(BallFitObjective& objective, const BallFitOptions& options, std::uint64_t seed,
                           std::int64_t budget) {
  OptimizeSummary total;
  const std::vector<double>& times = objective.times();
  std::vector<double> population;  // Handed from stage to stage (population x dim).
  const int stages = options.horizon_stages;
  const bool two_d = objective.error_unit()[0] == 'p';
  const int generations = DeGenerationsPerRestart(options, two_d);
  // The simulations DE leaves are shared by the stage and final refinements in proportion to
  // what they ask for (a small budget caps what DE leaves, see DeGenerationsPerRestart).
  std::int64_t stage_refine = 0;
  if (StageRefineSimulations(options, two_d) > 0) {
    using Count = std::int64_t;
    const Count left = budget - Count{generations} * options.de.population;
    const Count asked = Count{options.stage_refine_simulations} * (stages - 1) +
                        Count{options.refine_simulations} * (1 + options.depth_hops);
    stage_refine = std::min<Count>(options.stage_refine_simulations,
                                   left * options.stage_refine_simulations / std::max<Count>(asked, 1));
  }
  for (int stage = 0; stage < stages; ++stage) {
    const bool last = stage + 1 == stages;
    objective.SetHorizon(last ? std::numeric_limits<double>::infinity()
                              : times.front() + (times.back() - times.front()) * std::ldexp(1.0, stage + 1 - stages));
    DeOptions de = options.de;
    // Stage k gets a share k + 1 of the generations: a longer horizon has more to fit.
    const int total_weight = stages * (stages + 1) / 2;
    const int done = generations * (stage * (stage + 1) / 2) / total_weight;
    de.generations = last ? generations - done : generations * ((stage + 1) * (stage + 2) / 2) / total_weight - done;
    de.seed = seed + static_cast<std::uint64_t>(stage);
    de.initial_population = population;
    std::vector<int> order;  // Of the last generation, best first.
    de.on_generation = [&](const GenerationReport& report) {
      if (options.de.on_generation) options.de.on_generation(report);
      if (report.generation + 1 == de.generations) {
        population.assign(report.positions.begin(), report.positions.end());
        order.resize(report.scores.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return report.scores[a] < report.scores[b]; });
      }
    };
    OptimizeSummary summary = MinimizeDifferentialEvolution(objective, objective.bounds(), de);
    if (!last && stage_refine > 0) {
      // Memetic continuation: LM finishes the stage's best few on the stage's horizon, and the
      // refined hypotheses replace them in the population handed to the next stage.
      const int d = objective.dim();
      const int k = std::min<int>(options.stage_refine_candidates, static_cast<int>(order.size()));
      for (int c = 0; c < k; ++c) {
        const int i = order[c];
        std::vector<double> x(population.begin() + i * d, population.begin() + (i + 1) * d);
        summary.evaluations += Refine(objective, stage_refine / k, options.refine_loss, &x);
        std::copy(x.begin(), x.end(), population.begin() + i * d);
      }
    }
    total.method = summary.method + (stages > 1 ? ", time continuation" : "");
    total.best = summary.best;
    total.best_score = summary.best_score;
    total.evaluations += summary.evaluations;
    total.generations += summary.generations;
    total.best_per_generation.insert(total.best_per_generation.end(), summary.best_per_generation.begin(),
                                     summary.best_per_generation.end());
  }
  objective.SetHorizon(std::numeric_limits<double>::infinity());
  if (options.refine_simulations > 0) {
    std::vector<double> x = total.best;
    const int hops = two_d ? options.depth_hops : 0;
    const std::int64_t each = (budget - total.evaluations) / (1 + hops);
    total.evaluations += Refine(objective, each, options.refine_loss, &x);
    double score = objective.Objective(objective.Decode(x));
    for (int h = 0; h < hops; ++h) {
      // The whole throw scaled about the camera centre: same image at t0, other depth.
      // NOLINTNEXTLINE(bugprone-integer-division): hops of 1, 1, 2, 2, ... steps
      const double f = 1.0 + options.depth_hop * (h % 2 == 0 ? 1 : -1) * (1 + h / 2);
      std::vector<double> y = total.best;
      y[kFitPosition + 2] *= f;
      y[kFitVelocity + 2] *= f;
      const Bounds& b = objective.bounds();
      for (int j : {kFitPosition + 2, kFitVelocity + 2}) y[j] = std::clamp(y[j], b.lower[j], b.upper[j]);
      total.evaluations += Refine(objective, each, options.refine_loss, &y);
      const double s = objective.Objective(objective.Decode(y));
      if (s < score) {
        score = s;
        x = y;
      }
    }
    total.best = x;
    total.method += ", Levenberg-Marquardt refinement";
  }
  total.best_score = objective.Objective(objective.Decode(total.best));
  return total;
}

// Runs the restarts, on the team's threads when there are several (each on an objective of
// its own with one thread), and keeps the one that explains the observations best. A
// per-generation callback forces the restarts to run one after the other, in order.
template <typename MakeObjective>
BallFitResult RunFit(const BallFitOptions& options, MakeObjective make_objective) {
  const auto start = std::chrono::steady_clock::now();
  const int restarts = options.restarts;
  const std::int64_t budget = static_cast<std::int64_t>(options.de.population) * options.de.generations / restarts;
  ThreadTeam team(options.threads);
  std::atomic<bool> timed_out{false};
  auto make = [&](ThreadTeam* t) {
    std::unique_ptr<BallFitObjective> objective = make_objective(t);
    if (options.time_limit_s > 0) {
      objective->SetDeadline(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double>(options.time_limit_s)));
    }
    return objective;
  };
  // One-thread teams run inline, so the restarts' objectives can share this one.
  ThreadTeam one(1);
  std::vector<OptimizeSummary> runs(restarts);
  std::unique_ptr<BallFitObjective> first;
  if (restarts == 1) {
    first = make(&team);
    runs[0] = RunRestart(*first, options, options.de.seed, budget);
    if (first->expired()) timed_out = true;
  } else {
    first = make_objective(&one);  // No deadline: it only scores the result.
    const int outer = options.de.on_generation ? 1 : team.num_threads();
    ThreadTeam restart_team(std::min(outer, restarts));
    restart_team.ParallelFor(restarts, 1, [&](int begin, int end, int) {
      for (int r = begin; r < end; ++r) {
        std::unique_ptr<BallFitObjective> objective = make(&one);
        runs[r] = RunRestart(*objective, options, options.de.seed + kRestartSeedStride * r, budget);
        if (objective->expired()) timed_out = true;
      }
    });
  }
  int chosen = 0;
  for (int r = 1; r < restarts; ++r) {
    if (runs[r].best_score < runs[chosen].best_score) chosen = r;
  }
  BallFitResult result;
  OptimizeSummary& total = result.summary;
  total = runs[chosen];
  for (int r = 0; r < restarts; ++r) {
    if (r != chosen) total.evaluations += runs[r].evaluations;
  }
  if (restarts > 1) total.method += ", best of " + std::to_string(restarts) + " restarts";
  BallFitObjective& objective = *first;
  result.params = objective.Decode(total.best);
  result.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  total.seconds = result.fit_seconds;
  result.mean_observation_error = objective.MeanError(result.params);
  result.objective = objective.Objective(result.params);
  result.error_unit = objective.error_unit();
  result.restart = chosen;
  result.timed_out = timed_out;
  const std::vector<double>& times = objective.times();
  std::vector<Vector3d> positions(times.size());
  result.bounces = SimulateBallPositions(options.world, result.params, times, positions);
  return result;
}

}  // namespace

BallFitResult FitBall3d(const BallObservations3d& observations, const BallFitOptions& options) {
  ThrowIfInvalid(options.Validate(), "ball fit options");
  return RunFit(options,
                [&](ThreadTeam* team) { return std::make_unique<BallFitObjective>(observations, options, team); });
}

BallFitResult FitBall2d(std::span<const BallObservations2d> observations, std::span<const BallCamera> cameras,
                        const BallFitOptions& options) {
  ThrowIfInvalid(options.Validate(), "ball fit options");
  return RunFit(options, [&](ThreadTeam* team) {
    return std::make_unique<BallFitObjective>(observations, cameras, options, team);
  });
}

double MeanTrajectoryError(const BallWorld& world, const BallParams& a, const BallParams& b,
                           std::span<const double> times_s) {
  const double start = std::max(a.start_time_s, b.start_time_s);
  const auto first = std::lower_bound(times_s.begin(), times_s.end(), start);
  const std::span<const double> times(first, times_s.end());
  if (times.empty()) return 0.0;
  std::vector<Vector3d> pa(times.size()), pb(times.size());
  SimulateBallPositions(world, a, times, pa);
  SimulateBallPositions(world, b, times, pb);
  double sum = 0.0;
  for (size_t i = 0; i < times.size(); ++i) sum += (pa[i] - pb[i]).norm();
  return sum / static_cast<double>(times.size());
}

}  // namespace mbtrack
