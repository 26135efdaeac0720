// The fixed-step simulator of a bouncing ball (attachment D, Sec. 3.2), sub-sampled at the
// times a camera took its frames.
//
// Flight is integrated with classical RK4 at a fixed step; the spin's decay exp(-d_a t) is exact.
// Bounces are events located inside a step (cubic Hermite bracket of the height over the step,
// then Newton on the RK4 sub-step), so a coarse step neither tunnels through the table nor
// misses a bounce, and the grid of steps stays the same whatever the samples are. Positions at
// sample times come from cubic Hermite interpolation of the step's end states (error O(step^4)),
// which is how a camera's frame rate and exposure phase alias the bounces (Sec. 4.3).
//
// Thread safety: all functions are pure; SimulateBallPositions allocates nothing, so one call per
// hypothesis runs in parallel on caller-owned buffers.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "mbtrack/physics/ball_model.h"

namespace mbtrack {

/// A bounce found by the simulator.
struct BallBounce {
  double time_s = 0.0;
  BallState before;
  BallState after;
  bool comes_to_rest = false;  // The ball left slower than BallWorld::rest_speed_m_s.
};

/// Simulates the throw and writes the ball's centre at each time of `times_s` (ascending, none
/// before params.start_time_s) into `positions_m` (same size). Returns the number of bounces up
/// to the last sample. Allocates nothing. A start below the table is lifted onto it.
int SimulateBallPositions(const BallWorld& world, const BallParams& params, std::span<const double> times_s,
                          std::span<Eigen::Vector3d> positions_m);

/// Full states at sample times and every bounce: for outputs, plots and tests.
struct BallTrajectory {
  std::vector<double> times_s;      // (n)
  std::vector<BallState> states;    // (n)
  std::vector<BallBounce> bounces;  // Up to the last sample time.
};

/// Like SimulateBallPositions, with velocities, spins and bounce events. The positions are
/// identical to SimulateBallPositions' for the same inputs.
BallTrajectory SimulateBallTrajectory(const BallWorld& world, const BallParams& params,
                                      std::span<const double> times_s);

/// start, start + dt, ... up to end (inclusive within dt * 1e-9); dt > 0.
std::vector<double> UniformTimes(double start_s, double end_s, double dt_s);

}  // namespace mbtrack
