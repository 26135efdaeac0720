// Synthetic ground truth for the bouncing ball (attachment D, Sec. 4.1): random scene properties
// and throws onto the table, a rig of calibrated cameras around it, and the observations they
// would give (3D positions with Gaussian noise, 2D projections, occlusion windows).
//
// All randomness comes from one Rng, drawn in a fixed order, so a seed fixes the whole scene.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mbtrack/core/random.h"
#include "mbtrack/physics/ball_model.h"
#include "mbtrack/physics/ball_observations.h"
#include "mbtrack/physics/ball_simulator.h"

namespace mbtrack {

/// Options of a synthetic scene.
struct BallSynthOptions {
  std::uint64_t seed = 1;
  double duration_s = 4.0;    // T: the paper's throws last 4 s.
  double noise_m = 0.0;       // σ of the Gaussian noise on each axis of the 3D observations.
  double noise_px = 0.0;      // σ of the Gaussian noise on each axis of the 2D observations.
  double fps = 100.0;         // Frame rate of every camera (and of the 3D observations).
  bool synchronized = false;  // All cameras expose at once (else camera c lags by c / (4 fps)).
  /// No observations in [first, second] seconds (an occluder in front of every camera).
  std::optional<std::pair<double, double>> occlusion_s;
  double truth_rate_hz = 200.0;  // Sampling of the ground-truth trajectory.

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// A synthetic scene and what was observed of it.
struct BallSynthScene {
  BallWorld world;
  BallParams truth;
  std::vector<BallCamera> cameras;                 // The rig (cam0 is the side view).
  BallObservations3d observations3d;               // At cam0's frame times.
  std::vector<BallObservations2d> observations2d;  // One per camera, in-image samples only.
  BallTrajectory truth_trajectory;                 // At truth_rate_hz over [0, duration].
};

/// Random scene properties of a table-tennis-like ball: β in [0.75, 0.95], α in [-0.3, 0.6],
/// d_l in [0.1, 0.8] /s, d_a in [0.1, 1] /s, K/m in [-0.008, -0.002] (physical Magnus), a shell
/// to solid inertia ratio in [0.45, 0.7].
BallScene RandomBallScene(const BallWorld& world, Rng* rng);

/// A random throw from above one end of the table towards the other (x), with spin of up to
/// 150 rad/s about each axis.
BallState RandomBallThrow(const BallWorld& world, Rng* rng);

/// Four 1280 x 960 cameras around a 2 x 1 m table (centre at the origin, long side along x):
/// a side view, an end view and two high oblique views; frame k of camera c at
/// (k + c / 4) / fps, so their exposures are out of phase.
std::vector<BallCamera> DefaultBallCameras(double fps);

/// cam_from_world of a camera at `eye` looking at `target` with the image's up towards +z.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// True when t lies in the occlusion window.
bool Occluded(const std::optional<std::pair<double, double>>& window, double t);

/// Positions of `params` at `times_s` plus N(0, noise_m²) on each axis, skipping occluded times.
BallObservations3d Observe3d(const BallWorld& world, const BallParams& params, std::span<const double> times_s,
                             double noise_m, const std::optional<std::pair<double, double>>& occlusion, Rng* rng);

/// Projections into `cameras[index]` of `params` at its frames within [start, end] plus
/// N(0, noise_px²) noise, skipping occluded times, samples behind the camera or outside its image.
BallObservations2d Observe2d(const BallWorld& world, const BallParams& params, std::span<const BallCamera> cameras,
                             int index, double start_s, double end_s, double noise_px,
                             const std::optional<std::pair<double, double>>& occlusion, Rng* rng);

/// Draws scene properties and a throw with at least one bounce from options.seed and observes it
/// with DefaultBallCameras. Throws std::invalid_argument on invalid options.
BallSynthScene SynthesizeBallScene(const BallSynthOptions& options);

/// Observes a given throw like SynthesizeBallScene (same cameras, rates, noise and occlusion),
/// with noise drawn from options.seed.
BallSynthScene ObserveBallScene(const BallWorld& world, const BallParams& truth, const BallSynthOptions& options);

}  // namespace mbtrack
