// What the `mbtrack ball` commands and the ball experiments (experiments/ball_experiments.h)
// share for their reports: number formatting, output folders, spin, sampled trajectories, plots
// of observed, fitted and true trajectories, and the paper's trajectory error.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "mbtrack/io/plot.h"
#include "mbtrack/physics/ball_fit.h"
#include "mbtrack/physics/ball_synth.h"

namespace mbtrack::ball_reports {

std::string Fmt(const char* format, double v);

void MakeDirectories(const std::string& dir);

double Seconds(std::chrono::steady_clock::time_point since);

// Rate of top-spin (rad/s) relative to the horizontal direction of travel: > 0 top-spin (the
// top of the ball moves forwards), < 0 back-spin. For travel d, (ω × up) · d = ω_y d_x - ω_x d_y.
double TopSpin(const BallState& s);

const char* SpinKind(double top_spin);

// The state of a throw at time t (>= its start).
BallState StateAt(const BallWorld& world, const BallParams& params, double t);

// The fitted or true trajectory over [start, end] at `rate_hz` (end included).
BallTrajectory Sampled(const BallWorld& world, const BallParams& params, double end_s, double rate_hz);

PlotSeries Series(const std::string& label, std::vector<double> x, std::vector<double> y, unsigned char r,
                  unsigned char g, unsigned char b, bool line);

// Panels x(t), y(t), z(t) and the top view of observed points, fitted and true trajectories.
PlotFigure TrajectoryFigure(const std::string& title, const BallObservations3d* observed, const BallTrajectory& fitted,
                            const BallTrajectory* truth);

// The image-plane panel and u(t), v(t) of one camera: 2D observations vs projections.
PlotFigure CameraFigure(const std::string& title, const BallCamera& cam, const BallObservations2d& observed,
                        const BallTrajectory& fitted, const BallTrajectory* truth);

// Mean distance between a trajectory's positions and a throw simulated at the same times.
double TrajectoryError(const BallWorld& world, const BallParams& params, const BallTrajectory& reference, double from_s,
                       double to_s);

}  // namespace mbtrack::ball_reports
