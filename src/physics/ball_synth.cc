#include "mbtrack/physics/ball_synth.h"

#include <cmath>
#include <stdexcept>

namespace mbtrack {
namespace {

using Eigen::Vector3d;

// A throw is redrawn (from the same stream) until it bounces; a few draws always suffice.
constexpr int kMaxThrowDraws = 100;

}  // namespace

std::string BallSynthOptions::Validate() const {
  if (!(std::isfinite(duration_s) && duration_s > 0 && duration_s <= 60)) {
    return "duration_s must be in (0, 60], got " + std::to_string(duration_s);
  }
  if (!(std::isfinite(noise_m) && noise_m >= 0)) return "noise_m must be >= 0";
  if (!(std::isfinite(noise_px) && noise_px >= 0)) return "noise_px must be >= 0";
  if (!(std::isfinite(fps) && fps > 0 && fps <= 10000)) return "fps must be in (0, 10000]";
  if (!(std::isfinite(truth_rate_hz) && truth_rate_hz > 0 && truth_rate_hz <= 10000)) {
    return "truth_rate_hz must be in (0, 10000]";
  }
  if (occlusion_s) {
    const auto [t0, t1] = *occlusion_s;
    if (!(std::isfinite(t0) && std::isfinite(t1) && t0 < t1)) {
      return "occlusion window must be T0,T1 with T0 < T1, got " + std::to_string(t0) + "," + std::to_string(t1);
    }
  }
  return {};
}

BallScene RandomBallScene(const BallWorld& world, Rng* rng) {
  BallScene s;
  s.mass_kg = 0.0027;
  s.restitution = rng->Uniform(0.75, 0.95);
  s.friction = rng->Uniform(-0.3, 0.6);
  s.linear_damping_per_s = rng->Uniform(0.1, 0.8);
  s.angular_damping_per_s = rng->Uniform(0.1, 1.0);
  s.magnus_kg = rng->Uniform(-0.008, -0.002) * s.mass_kg;
  s.inertia_kg_m2 = rng->Uniform(0.45, 0.7) * s.mass_kg * world.radius_m * world.radius_m;
  return s;
}

BallState RandomBallThrow(const BallWorld& world, Rng* rng) {
  BallState s;
  s.position_m = {rng->Uniform(-0.9, -0.6), rng->Uniform(-0.25, 0.25), world.radius_m + rng->Uniform(0.2, 0.5)};
  s.velocity_m_s = {rng->Uniform(0.8, 2.0), rng->Uniform(-0.3, 0.3), rng->Uniform(-0.5, 1.5)};
  for (int a = 0; a < 3; ++a) s.angular_velocity_rad_s[a] = rng->Uniform(-150, 150);
  return s;
}

Eigen::Isometry3d LookAt(const Vector3d& eye, const Vector3d& target) {
  const Vector3d z = (target - eye).normalized();
  const Vector3d x = z.cross(Vector3d::UnitZ()).normalized();
  const Vector3d y = z.cross(x);  // Image down is world down-ish.
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = r;
  cam_from_world.translation() = -r * eye;
  return cam_from_world;
}

std::vector<BallCamera> DefaultBallCameras(double fps) {
  const Vector3d target(0.0, 0.0, 0.15);
  const Vector3d eyes[] = {{0.0, -4.0, 0.6}, {-4.0, 0.3, 1.2}, {2.5, 2.5, 2.0}, {-2.0, -2.5, 2.5}};
  std::vector<BallCamera> cameras;
  for (int c = 0; c < 4; ++c) {
    BallCamera cam;
    cam.camera.intrinsics = {1280, 960, 1100.0, 1100.0, 639.5, 479.5};
    cam.camera.cam_from_world = LookAt(eyes[c], target);
    cam.fps = fps;
    cam.phase_s = 0.25 * c / fps;
    cameras.push_back(cam);
  }
  return cameras;
}

bool Occluded(const std::optional<std::pair<double, double>>& window, double t) {
  return window && t >= window->first && t <= window->second;
}

BallObservations3d Observe3d(const BallWorld& world, const BallParams& params, std::span<const double> times_s,
                             double noise_m, const std::optional<std::pair<double, double>>& occlusion, Rng* rng) {
  std::vector<Vector3d> positions(times_s.size());
  SimulateBallPositions(world, params, times_s, positions);
  BallObservations3d obs;
  for (size_t i = 0; i < times_s.size(); ++i) {
    // Noise is drawn for every frame, seen or not, so an occlusion leaves the rest unchanged.
    const Vector3d noise(rng->Normal(), rng->Normal(), rng->Normal());
    if (Occluded(occlusion, times_s[i])) continue;
    obs.times_s.push_back(times_s[i]);
    obs.positions_m.push_back(positions[i] + noise_m * noise);
  }
  return obs;
}

BallObservations2d Observe2d(const BallWorld& world, const BallParams& params, std::span<const BallCamera> cameras,
                             int index, double start_s, double end_s, double noise_px,
                             const std::optional<std::pair<double, double>>& occlusion, Rng* rng) {
  const BallCamera& cam = cameras[index];
  std::vector<double> times;
  for (int k = static_cast<int>(std::ceil((start_s - cam.phase_s) * cam.fps - 1e-9));; ++k) {
    const double t = cam.FrameTime(k);
    if (t > end_s + 1e-12) break;
    times.push_back(t);
  }
  std::vector<Vector3d> positions(times.size());
  SimulateBallPositions(world, params, times, positions);
  BallObservations2d obs;
  obs.camera = index;
  const Intrinsics& k = cam.camera.intrinsics;
  for (size_t i = 0; i < times.size(); ++i) {
    const Eigen::Vector2d noise(rng->Normal(), rng->Normal());
    const Vector3d p_in_cam = cam.camera.cam_from_world * positions[i];
    if (Occluded(occlusion, times[i]) || p_in_cam.z() <= 0.0) continue;
    const Eigen::Vector2d uv = cam.camera.ProjectCam(p_in_cam) + noise_px * noise;
    if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > k.width - 0.5 || uv.y() > k.height - 0.5) {
      continue;
    }
    obs.times_s.push_back(times[i]);
    obs.pixels.push_back(uv);
  }
  return obs;
}

BallSynthScene ObserveBallScene(const BallWorld& world, const BallParams& truth, const BallSynthOptions& options) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  BallSynthScene scene;
  scene.world = world;
  scene.truth = truth;
  scene.cameras = DefaultBallCameras(options.fps);
  if (options.synchronized) {
    for (BallCamera& cam : scene.cameras) cam.phase_s = 0.0;
  }
  // A stream of its own for the noise, so the throw drawn from `seed` does not
  // depend on how many noise values were drawn.
  Rng rng(options.seed + 0x9e3779b97f4a7c15ULL);
  const double start = truth.start_time_s;
  const double end = start + options.duration_s;
  std::vector<double> frame_times;
  const BallCamera& cam0 = scene.cameras[0];
  for (int k = 0; cam0.FrameTime(k) <= end + 1e-12; ++k) {
    if (cam0.FrameTime(k) >= start) frame_times.push_back(cam0.FrameTime(k));
  }
  scene.observations3d = Observe3d(world, truth, frame_times, options.noise_m, options.occlusion_s, &rng);
  for (int c = 0; c < static_cast<int>(scene.cameras.size()); ++c) {
    scene.observations2d.push_back(
        Observe2d(world, truth, scene.cameras, c, start, end, options.noise_px, options.occlusion_s, &rng));
  }
  scene.truth_trajectory = SimulateBallTrajectory(world, truth, UniformTimes(start, end, 1.0 / options.truth_rate_hz));
  return scene;
}

BallSynthScene SynthesizeBallScene(const BallSynthOptions& options) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const BallWorld world;
  Rng rng(options.seed);
  BallParams truth;
  truth.scene = RandomBallScene(world, &rng);
  const std::vector<double> check = UniformTimes(0.0, options.duration_s, 0.01);
  std::vector<Vector3d> positions(check.size());
  for (int draw = 0;; ++draw) {
    truth.initial = RandomBallThrow(world, &rng);
    if (SimulateBallPositions(world, truth, check, positions) > 0) break;
    if (draw + 1 == kMaxThrowDraws) {
      throw std::invalid_argument("no bouncing throw found in " + std::to_string(options.duration_s) +
                                  " s; use a longer duration");
    }
  }
  return ObserveBallScene(world, truth, options);
}

}  // namespace mbtrack
