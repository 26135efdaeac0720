#include "mbtrack/experiments/ball_reports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace mbtrack::ball_reports {
namespace {

namespace fs = std::filesystem;

}  // namespace

using Eigen::Vector3d;

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

void MakeDirectories(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create folder");
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double TopSpin(const BallState& s) {
  const Eigen::Vector2d d = s.velocity_m_s.head<2>();
  if (d.norm() < 1e-9) return 0.0;
  const Eigen::Vector2d u = d.normalized();
  return s.angular_velocity_rad_s.y() * u.x() - s.angular_velocity_rad_s.x() * u.y();
}

const char* SpinKind(double top_spin) { return top_spin >= 0 ? "top-spin" : "back-spin"; }

BallState StateAt(const BallWorld& world, const BallParams& params, double t) {
  const double times[] = {std::max(t, params.start_time_s)};
  return SimulateBallTrajectory(world, params, times).states[0];
}

BallTrajectory Sampled(const BallWorld& world, const BallParams& params, double end_s, double rate_hz) {
  std::vector<double> times = UniformTimes(params.start_time_s, end_s, 1.0 / rate_hz);
  if (times.back() < end_s - 1e-12) times.push_back(end_s);
  return SimulateBallTrajectory(world, params, times);
}

PlotSeries Series(const std::string& label, std::vector<double> x, std::vector<double> y, unsigned char r,
                  unsigned char g, unsigned char b, bool line) {
  PlotSeries s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.r = r, s.g = g, s.b = b;
  s.line = line;
  return s;
}

PlotFigure TrajectoryFigure(const std::string& title, const BallObservations3d* observed, const BallTrajectory& fitted,
                            const BallTrajectory* truth) {
  static const char* names[] = {"x", "y", "z"};
  PlotFigure fig;
  fig.columns = 2;
  fig.panel_width = 700;
  fig.panel_height = 330;
  auto coord = [](const BallTrajectory& tr, int a) {
    std::vector<double> v;
    for (const BallState& s : tr.states) v.push_back(s.position_m[a]);
    return v;
  };
  for (int a = 0; a < 4; ++a) {
    PlotPanel panel;
    const int ax = a < 3 ? -1 : 0;  // The fourth panel is the top view (x, y).
    const int ay = a < 3 ? a : 1;
    panel.title = a < 3 ? title + ": " + names[a] + "(t)" : title + ": top view";
    panel.x_label = a < 3 ? "t (s)" : "x (m)";
    panel.y_label = a < 3 ? std::string(names[a]) + " (m)" : "y (m)";
    panel.equal_axes = a == 3;
    auto xs = [&](const BallTrajectory& tr) { return ax < 0 ? tr.times_s : coord(tr, ax); };
    if (observed != nullptr) {
      std::vector<double> ox, oy;
      for (size_t i = 0; i < observed->times_s.size(); ++i) {
        ox.push_back(ax < 0 ? observed->times_s[i] : observed->positions_m[i][ax]);
        oy.push_back(observed->positions_m[i][ay]);
      }
      panel.series.push_back(Series("observed", ox, oy, 30, 90, 200, false));
    }
    if (truth != nullptr) panel.series.push_back(Series("truth", xs(*truth), coord(*truth, ay), 40, 160, 40, true));
    panel.series.push_back(Series("fitted", xs(fitted), coord(fitted, ay), 210, 40, 40, true));
    fig.panels.push_back(panel);
  }
  return fig;
}

PlotFigure CameraFigure(const std::string& title, const BallCamera& cam, const BallObservations2d& observed,
                        const BallTrajectory& fitted, const BallTrajectory* truth) {
  auto project = [&](const BallTrajectory& tr, std::vector<double>* t, std::vector<double>* u, std::vector<double>* v) {
    for (size_t i = 0; i < tr.states.size(); ++i) {
      const Vector3d p = cam.camera.cam_from_world * tr.states[i].position_m;
      if (p.z() <= 0) continue;
      const Eigen::Vector2d uv = cam.camera.ProjectCam(p);
      t->push_back(tr.times_s[i]);
      u->push_back(uv.x());
      v->push_back(uv.y());
    }
  };
  std::vector<double> ot, ou, ov;
  for (size_t i = 0; i < observed.times_s.size(); ++i) {
    ot.push_back(observed.times_s[i]);
    ou.push_back(observed.pixels[i].x());
    ov.push_back(observed.pixels[i].y());
  }
  std::vector<double> ft, fu, fv, tt, tu, tv;
  project(fitted, &ft, &fu, &fv);
  if (truth != nullptr) project(*truth, &tt, &tu, &tv);
  PlotFigure fig;
  fig.columns = 1;
  fig.panel_width = 900;
  fig.panel_height = 330;
  PlotPanel image{title + ": image of camera " + std::to_string(observed.camera), "u (px)", "v (px)", {}, true, true};
  PlotPanel pu{title + ": u(t)", "t (s)", "u (px)", {}, false, false};
  PlotPanel pv{title + ": v(t)", "t (s)", "v (px)", {}, false, true};
  image.series.push_back(Series("observed", ou, ov, 30, 90, 200, false));
  pu.series.push_back(Series("observed", ot, ou, 30, 90, 200, false));
  pv.series.push_back(Series("observed", ot, ov, 30, 90, 200, false));
  if (truth != nullptr) {
    image.series.push_back(Series("truth", tu, tv, 40, 160, 40, true));
    pu.series.push_back(Series("truth", tt, tu, 40, 160, 40, true));
    pv.series.push_back(Series("truth", tt, tv, 40, 160, 40, true));
  }
  image.series.push_back(Series("fitted", fu, fv, 210, 40, 40, true));
  pu.series.push_back(Series("fitted", ft, fu, 210, 40, 40, true));
  pv.series.push_back(Series("fitted", ft, fv, 210, 40, 40, true));
  fig.panels = {image, pu, pv};
  return fig;
}

double TrajectoryError(const BallWorld& world, const BallParams& params, const BallTrajectory& reference, double from_s,
                       double to_s) {
  std::vector<double> times;
  std::vector<Vector3d> expected;
  for (size_t i = 0; i < reference.times_s.size(); ++i) {
    const double t = reference.times_s[i];
    if (t < params.start_time_s || t < from_s || t > to_s) continue;
    times.push_back(t);
    expected.push_back(reference.states[i].position_m);
  }
  if (times.empty()) throw std::invalid_argument("no ground-truth samples within the fitted time span");
  std::vector<Vector3d> positions(times.size());
  SimulateBallPositions(world, params, times, positions);
  double sum = 0;
  for (size_t i = 0; i < times.size(); ++i) sum += (positions[i] - expected[i]).norm();
  return sum / static_cast<double>(times.size());
}

}  // namespace mbtrack::ball_reports
