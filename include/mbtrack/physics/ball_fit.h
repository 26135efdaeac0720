// The physical explanation of ball observations (attachment D, Eq. 1): the scene properties and
// initial state whose simulated throw, sampled at the observation times, best matches what was
// observed, found by Differential Evolution.
//
// The score of a hypothesis is the mean back-projection error: the mean 3D distance (m) between
// simulated and observed positions, or the mean pixel distance between the projections of the
// simulated positions and the 2D observations, over all observations of all cameras.
//
// Search space (kBallFitDim = 15): initial position (3), velocity (3), angular velocity (3),
// restitution β, friction α, linear and angular damping, Magnus coefficient per mass K/m, and
// the inertia ratio I / (m r²). Mass is not observable (gravity does not depend on it, and m
// enters the motion only through K/m and I/(m r²)), so it is fixed (BallFitOptions::mass_kg).
// With 3D observations the initial position and velocity are searched in the table frame, in a
// box around a ballistic fit of the first observations; with 2D observations they are searched
// as image position and velocity of the earliest camera plus depth and depth rate, so the box
// stays tight in the image without knowing the depth.
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mbtrack/core/bounds.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/optimize/batch_objective.h"
#include "mbtrack/optimize/differential_evolution.h"
#include "mbtrack/optimize/optimize_summary.h"
#include "mbtrack/physics/ball_model.h"
#include "mbtrack/physics/ball_observations.h"
#include "mbtrack/physics/ball_simulator.h"

namespace mbtrack {

/// Indices of the full parameter vector of a fit.
enum BallFitIndex : int {
  kFitPosition = 0,     // 3: table frame (m), or (u px, v px, depth m) for 2D fits.
  kFitVelocity = 3,     // 3: m/s, or (u' px/s, v' px/s, depth' m/s) for 2D fits.
  kFitSpin = 6,         // 3: rad/s.
  kFitRestitution = 9,  // β.
  kFitFriction = 10,    // α.
  kFitLinearDamping = 11,
  kFitAngularDamping = 12,
  kFitMagnusPerMass = 13,  // K / m (1/rad).
  kFitInertiaRatio = 14,   // I / (m r²).
  kBallFitDim = 15,
};

/// A Gaussian prior on one entry of the fit vector (a scene property: kFitRestitution and up;
/// K/m for kFitMagnusPerMass).
struct BallFitPrior {
  BallFitIndex index = kFitRestitution;
  double mean = 0.0;
  double sigma = 1.0;
};

/// What the local refinement after DE minimizes.
enum class BallFitLoss {
  /// Sum of squared residuals (m² or px²): the maximum-likelihood fit under Gaussian noise.
  kSquared,
  /// Sum of distances, as DE's score (the paper's mean back-projection error), by
  /// iteratively reweighted least squares.
  kDistance,
};

/// Options and search ranges of a fit. The defaults suit a table-tennis ball filmed at 30 to
/// 200 Hz as well as larger balls (set world.radius_m and mass_kg).
struct BallFitOptions {
  BallWorld world;
  /// DE/rand/1/bin, paper D's serial variant, F = 0.9, CR = 0.9, δ = 1.5, with reflection at
  /// the bounds (clamping piles trials up on the bounds, which F up to 2.4 makes frequent). The
  /// budget is de.population x de.generations simulations, 21,600 as in the paper, but spent as
  /// 36 x 600 rather than the paper's 72 x 300: a smaller population over more generations did
  /// better at the same budget (docs/ball.md); population 72, generations 300, restarts 1,
  /// refine_simulations 0, horizon_stages 1 is paper D's plain run.
  DeOptions de = [] {
    DeOptions o;
    o.population = 36;
    o.generations = 600;
    o.bound_policy = DeBoundPolicy::kReflect;
    return o;
  }();
  /// Continuation in time: a restart's DE generations are split into this many stages whose
  /// horizons double up to the last observation (1/8, 1/4, 1/2, all of it for 4 stages); each
  /// stage starts from the previous one's population. The early stages fix the throw and the
  /// first bounce before later bounces can pull the search into a wrong restitution. 1 is the
  /// paper's single run on all observations.
  int horizon_stages = 4;
  /// Simulations of each restart's budget spent on a Levenberg-Marquardt refinement of its DE
  /// result (forward-difference Jacobians, one batch of dim() simulations each), and again
  /// from each depth hop; DE runs the generations that leave at least that many. 0: DE only.
  int refine_simulations = 600;
  BallFitLoss refine_loss = BallFitLoss::kSquared;
  /// 2D only (memetic continuation): after each horizon stage but the last, the stage's
  /// stage_refine_candidates best hypotheses are refined by Levenberg-Marquardt on the stage's
  /// horizon (stage_refine_simulations shared among them) and replace themselves in the
  /// population the next stage starts from. DE alone leaves an early stage at a few pixels
  /// (a 15-D search in a few dozen generations); finished there, the throw and first bounces
  /// are explained before the next horizon adds more, which made wrong-depth one-camera fits
  /// rare (docs/ball.md); on 3D input it did not help reliably. Taken from the DE
  /// generations; needs refine_simulations > 0.
  int stage_refine_simulations = 300;
  int stage_refine_candidates = 2;
  /// Independent runs (DE stages + refinement, seeds de.seed + 1000 r) sharing the budget
  /// equally; the one with the lowest mean observation error wins. A single run lands in a
  /// wrong basin now and then; two rarely both do. They run in parallel on `threads` (one
  /// thread each), unless de.on_generation is set (then one after the other, restart 0 first).
  int restarts = 2;
  /// 2D only: after the refinement, the throw is scaled about the ray camera's centre by
  /// 1 ± depth_hop, 1 ± 2 depth_hop, ... (depth_hops of them: same image at the start, another
  /// depth) and refined again; the best explanation is kept. A single view pins the depth only
  /// through gravity's scale, so a search often settles at a wrong depth that the image
  /// almost explains.
  int depth_hops = 2;
  double depth_hop = 0.1;
  int threads = 0;  // <= 0: all hardware threads.
  /// > 0: a fit stops simulating after this many seconds and returns the best throw found so
  /// far (BallFitResult::timed_out). A safety net for inputs far from a throw of seconds; the
  /// budget (simulations) is what normally ends a fit, so results stay deterministic unless
  /// the limit is hit. 0 (default): none.
  double time_limit_s = 0.0;
  /// Observations spanning longer than this (s) are rejected: not one throw (and each
  /// simulation would integrate all of it).
  double max_span_s = 60.0;
  double mass_kg = 0.0027;  // Fixed: not observable.
  /// Known scene properties (the paper's "given physical world", Sec. 4.3-4.4): only the
  /// initial state is searched.
  std::optional<BallScene> known_scene;

  /// 3D: the initial state is searched within 5 standard errors of a ballistic fit of the
  /// first 0.15 s of observations, at least within the margins around it and at most within
  /// max_position_margin_m and max_speed_m_s.
  double position_margin_m = 0.1;
  /// 3D: the window of that ballistic fit ends before the first observed bounce
  /// (FindObservedBounces) when there is one inside it. Real throws often bounce within 0.15 s
  /// of the first sample; off by default (noise of 3 cm fakes bounces in synthetic data).
  bool start_before_first_bounce = false;
  double max_position_margin_m = 1.5;
  double velocity_margin_m_s = 1.0;
  /// 2D: likewise in the image of the earliest camera, from a quadratic fit of its first pixels.
  double pixel_margin = 10.0;
  double max_pixel_margin = 200.0;
  double pixel_velocity_margin_px_s = 100.0;
  double max_pixel_speed_px_s = 5000.0;
  double min_depth_m = 0.3;   // 2D: depth range along the first observation's ray,
  double max_depth_m = 10.0;  // further cut to where the ray is inside the scene box.
  /// 2D: where a throw can start (table frame, m; z at least the ball radius).
  Eigen::Vector3d scene_box_lo_m{-3.0, -3.0, 0.0};
  Eigen::Vector3d scene_box_hi_m{3.0, 3.0, 2.0};
  double max_speed_m_s = 10.0;    // Per component (2D: of the depth rate).
  double max_spin_rad_s = 300.0;  // Per component.
  double min_restitution = 0.3;
  double max_restitution = 1.0;
  double max_linear_damping_per_s = 2.0;
  double max_angular_damping_per_s = 3.0;
  /// The Magnus term is physically signed: the force K (u × ω) has K < 0 (back-spin lifts),
  /// so (K, ω) and (-K, -ω) no longer explain a flight equally and the spin's direction is
  /// identifiable. K's range comes from the lift of a spinning sphere: with the spin parameter
  /// S = r |ω⊥| / |u| and a lift coefficient C_L = c S, the force ½ ρ π r² C_L |u|² is
  /// c ρ π r³ / 2 |ω⊥| |u|, so K/m = -c ρ π r³ / (2 m) (BallMagnusPerMassRange). c from
  /// min_lift_slope to max_lift_slope covers measured sphere lift (C_L ≈ S at small S, less at
  /// large S); for a 40 mm, 2.7 g ball in air of 1.204 kg/m³ that is K/m in
  /// [-0.0084, -0.0011] /rad. The synthetic scenes (K/m in [-0.008, -0.002]) lie inside it.
  double air_density_kg_m3 = 1.204;  // Dry air at 20 °C and sea level.
  double min_lift_slope = 0.2;
  double max_lift_slope = 1.5;
  /// Replaces the range above when set: [first, second] of K/m (1/rad), any sign. The default
  /// is the paper's unsigned search |K/m| <= 0.02, kept for the synthetic protocol (with the
  /// physical range the 24 synthetic 3D scenes' worst fit went from 1.60 to 2.03 cm,
  /// docs/ball.md); real recordings use the physical range (ApplyTableTennisPresets resets it).
  std::optional<std::pair<double, double>> magnus_per_mass_range = std::make_pair(-0.02, 0.02);
  double min_inertia_ratio = 0.3;  // 0.4 solid sphere, 0.667 thin shell.
  double max_inertia_ratio = 0.8;

  /// Gaussian priors on scene properties (empty: none, the paper's pure data fit). A property
  /// that the observations do not determine (restitution and friction of a throw seen only
  /// before its bounce) then takes its prior value instead of an arbitrary one, and one they
  /// determine barely moves. Weighed as a maximum a-posteriori fit with observation noise
  /// prior_noise (m for 3D, px for 2D): DE scores mean error + prior_noise Σ z² / (2 N) for N
  /// observations and z = (value - mean) / sigma; the refinement appends prior_noise z to its
  /// residuals.
  std::vector<BallFitPrior> priors;
  double prior_noise = 0.005;
  /// > 0: a zero-mean Gaussian prior (rad/s) on the initial spin's component along the
  /// velocity. The flight does not show it at all (ω ∥ u gives no Magnus force), but a bounce
  /// turns it into a sideways kick (r ω), so left free it takes any value in its box and
  /// wrecks predictions after a bounce the fit has not seen. Table-tennis strokes put little
  /// spin about the flight direction. 0: none (the default, the paper's fit).
  double along_flight_spin_sigma_rad_s = 0.0;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// Priors of a table-tennis ball bouncing on a table (for real recordings, where a throw seen
/// only before its bounce does not show restitution and friction). Tuned on the even-numbered
/// files of the shared TT3D and SpinDOE sets (docs/ball.md): restitution 0.96 ± 0.04 and
/// friction 0.5 ± 0.3 (medians of whole-trajectory fits; ITTF's drop test, 30.5 cm to 23 cm,
/// would say 0.87 at low speed), inertia ratio 2/3 ± 0.05 (thin shell), angular damping
/// 0.5 ± 0.5 /s, K/m at lift slope 0.5 ± 0.2 (what the throws' curvature and measured spin
/// imply).
std::vector<BallFitPrior> BallTableTennisPriors(const BallFitOptions& options);

/// The settings for real table-tennis recordings (`ball fit`'s tt3d and spindoe formats):
/// the physically signed Magnus range, spin up to 600 rad/s per axis (SpinDOE measures up to
/// 440 rad/s across the flight), speed up to 30 m/s, linear damping up to 3 /s,
/// BallTableTennisPriors, a 30 rad/s prior on the spin along the flight, and the 3D start box
/// fitted before the first observed bounce. The table is not set (ball_table.h).
void ApplyTableTennisPresets(BallFitOptions* options);

/// The searched range [lo, hi] of K/m (1/rad) under `options` (see BallFitOptions).
std::pair<double, double> BallMagnusPerMassRange(const BallFitOptions& options);

/// Scores hypotheses of a fit; one instance per fit. Thread safety: Evaluate runs the batch on
/// the ThreadTeam with one scratch buffer per thread; scores do not depend on the thread count.
class BallFitObjective final : public BatchObjective {
 public:
  /// Fit to 3D observations. Throws std::invalid_argument on invalid options or observations.
  BallFitObjective(const BallObservations3d& observations, const BallFitOptions& options, ThreadTeam* team);
  /// Fit to 2D observations in one or more of `cameras` (observations[i].camera indexes them).
  /// Throws std::invalid_argument on invalid input or an unknown camera index.
  BallFitObjective(std::span<const BallObservations2d> observations, std::span<const BallCamera> cameras,
                   const BallFitOptions& options, ThreadTeam* team);

  int dim() const override { return static_cast<int>(free_.size()); }
  void Evaluate(std::span<const double> params, std::span<double> scores) override;

  /// The search box (dim() dimensions).
  const Bounds& bounds() const { return bounds_; }
  /// The throw a search vector stands for.
  BallParams Decode(std::span<const double> x) const;
  /// Mean back-projection error of a throw (m for 3D fits, px for 2D fits).
  double MeanError(const BallParams& params) const;
  /// What the search minimizes: MeanError plus the priors' penalty (BallFitOptions::priors).
  double Objective(const BallParams& params) const;
  /// "m" or "px".
  const char* error_unit() const { return two_d_ ? "px" : "m"; }
  /// Distinct observation times, ascending (where the simulation is sampled).
  const std::vector<double>& times() const { return times_; }
  /// Scores only the observations up to `end_s` from now on (+infinity: all of them).
  void SetHorizon(double end_s);
  /// From `deadline` on, Evaluate and Residuals stop simulating: every hypothesis scores
  /// worse than any real one (BallFitOptions::time_limit_s).
  void SetDeadline(std::chrono::steady_clock::time_point deadline) { deadline_ = deadline; }
  /// True once a call found the deadline passed.
  bool expired() const { return expired_; }

  /// The search vector of a throw (inverse of Decode on the free dimensions; values outside
  /// the bounds are kept, not clamped).
  std::vector<double> Encode(const BallParams& params) const;
  /// Number of residuals of the observations within the horizon: 3 per 3D and 2 per 2D
  /// observation, then one per prior.
  int num_residuals() const;
  /// 3 (3D observations) or 2 (pixels).
  int residuals_per_observation() const { return two_d_ ? 2 : 3; }
  /// Prior residuals at the end of Residuals' rows (BallFitOptions::priors).
  int num_priors() const { return static_cast<int>(priors_.size()) + (along_flight_spin_sigma_ > 0 ? 1 : 0); }
  double prior_noise() const { return prior_noise_; }
  /// Residuals (simulated minus observed, m or px) of a batch: params n x dim(), residuals
  /// n x num_residuals(), both row-major; run on the ThreadTeam like Evaluate.
  void Residuals(std::span<const double> params, std::span<double> residuals);

 private:
  // One observation: which sample time, and the observed 3D point or pixel.
  struct Target {
    int time_index = 0;
    int camera = -1;        // -1 for a 3D observation.
    Eigen::Vector3d value;  // Position (m), or (u, v, 0) in pixels.
  };
  void Setup(const BallFitOptions& options, const Eigen::Vector3d& position_lo, const Eigen::Vector3d& position_hi);
  double Score(const BallParams& params, std::span<Eigen::Vector3d> positions) const;
  double DataScore(const BallParams& params, std::span<Eigen::Vector3d> positions) const;
  // Sum of z² over the priors, and their residuals prior_noise z (one each).
  double PriorSquares(const BallParams& params) const;
  void PriorResiduals(const BallParams& params, double* residuals) const;
  // True (and remembered) when the deadline has passed.
  bool Expired();
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  bool expired_ = false;
  std::vector<BallFitPrior> priors_;
  double along_flight_spin_sigma_ = 0.0;
  double prior_noise_ = 0.0;
  void TargetResiduals(const BallParams& params, std::span<Eigen::Vector3d> positions,
                       std::span<double> residuals) const;
  // Targets, sorted by time, and sample times within the horizon: prefixes of both lists.
  int active_targets_ = 0;
  int active_times_ = 0;

  BallWorld world_;
  double mass_kg_ = 0.0;
  bool two_d_ = false;
  std::vector<BallCamera> cameras_;
  int ray_camera_ = -1;  // 2D: the camera whose ray carries the position.
  Eigen::Isometry3d world_from_ray_cam_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_lo_;  // Search box of the initial velocity.
  Eigen::Vector3d velocity_hi_;
  std::vector<double> times_;          // (num_times)
  std::vector<Target> targets_;        // (num_observations)
  std::vector<int> free_;              // Search index -> full index.
  std::vector<double> full_defaults_;  // (kBallFitDim): values of the fixed dimensions.
  Bounds bounds_;
  ThreadTeam* team_;
  std::vector<std::vector<Eigen::Vector3d>> scratch_;  // Per thread slot: (num_times).
};

/// The outcome of a fit.
struct BallFitResult {
  BallParams params;
  /// The stages' DE runs combined: evaluations and generations summed, best_per_generation
  /// concatenated (each stage scores its own horizon, so the curve jumps between stages).
  OptimizeSummary summary;
  double mean_observation_error = 0.0;  // In `error_unit`.
  std::string error_unit;               // "m" or "px".
  double fit_seconds = 0.0;
  int bounces = 0;         // Of the fitted throw, up to the last observation.
  int restart = 0;         // Which restart won.
  double objective = 0.0;  // MeanError plus the priors' penalty.
  bool timed_out = false;  // Stopped at BallFitOptions::time_limit_s.

  /// E.g. "ball fit: 0.0123 m mean error, 3 bounces, 21600 simulations in 0.91 s".
  std::string OneLine() const;
};

/// Fits a throw to 3D observations. Throws std::invalid_argument on invalid input.
BallFitResult FitBall3d(const BallObservations3d& observations, const BallFitOptions& options);

/// Fits a throw to 2D observations in calibrated cameras. Throws std::invalid_argument on
/// invalid input or an unknown camera index.
BallFitResult FitBall2d(std::span<const BallObservations2d> observations, std::span<const BallCamera> cameras,
                        const BallFitOptions& options);

/// Mean distance (m) between two throws sampled at the `times_s` (ascending) where both have
/// started: the paper's trajectory error.
double MeanTrajectoryError(const BallWorld& world, const BallParams& a, const BallParams& b,
                           std::span<const double> times_s);

}  // namespace mbtrack
