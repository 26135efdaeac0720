#include "mbtrack/experiments/ball_experiments.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "mbtrack/core/parallel.h"
#include "mbtrack/experiments/ball_fit_presets.h"
#include "mbtrack/experiments/ball_reports.h"
#include "mbtrack/io/ball_files.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/plot.h"
#include "mbtrack/physics/ball_fit.h"
#include "mbtrack/physics/ball_synth.h"
#include "mbtrack/physics/ball_table.h"

namespace mbtrack {
using namespace ball_reports;
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

}  // namespace

namespace {

// One fit of the experiments and what it scored.
struct ExperimentRun {
  std::string section;
  int scene = 0;
  int throw_index = 0;
  double noise_m = 0.0;
  int repetition = 0;
  double trajectory_error_m = 0.0;
  double window_error_m = 0.0;  // Occlusion: error inside the hidden window.
  double observation_error = 0.0;
  double fit_seconds = 0.0;
  double true_top_spin = 0.0;
  double fitted_top_spin = 0.0;
  BallParams truth;
  BallParams fitted;
};

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};

MeanStd Stats(const std::vector<double>& v) {
  MeanStd s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(v.size()));
  return s;
}

std::string Cm(const MeanStd& s) { return Fmt("%.2f", 100 * s.mean) + " ± " + Fmt("%.2f", 100 * s.std); }

// What a section of the synthetic experiments fits: which observations, whether the scene
// properties are given, whether the throws are hidden in a window, which throws.
enum class BallInput { k3d, kCamera0 };  // 3D observations, or camera 0's 2D observations
struct BallSection {
  const char* name;  // runs.csv's "section"
  BallInput input;
  bool known_scene;  // scene properties given: only the initial state (9-D) is fitted
  bool occluded;     // no observations in the hidden window
  bool spin_throws;  // the throws along +x with strong back- or top-spin
};
constexpr BallSection kBallSections[] = {
    {"noise", BallInput::k3d, false, false, false},
    {"camera_free", BallInput::kCamera0, false, false, false},
    {"camera_known", BallInput::kCamera0, true, false, false},
    {"occlusion_3d", BallInput::k3d, false, true, false},
    {"occlusion_camera", BallInput::kCamera0, true, true, false},
    {"spin_free", BallInput::kCamera0, false, false, true},
    {"spin_known", BallInput::kCamera0, true, false, true},
};

const BallSection* Section(std::string_view name) {
  for (const BallSection& s : kBallSections) {
    if (name == s.name) return &s;
  }
  throw std::logic_error("no ball experiment section " + std::string(name));
}

// A throw drawn from `rng` that bounces within `duration`.
BallState BouncingThrow(const BallWorld& world, const BallScene& scene, double duration, Rng* rng) {
  const std::vector<double> times = UniformTimes(0.0, duration, 0.01);
  std::vector<Vector3d> positions(times.size());
  for (;;) {
    BallParams p;
    p.scene = scene;
    p.initial = RandomBallThrow(world, rng);
    if (SimulateBallPositions(world, p, times, positions) > 0) return p.initial;
  }
}

}  // namespace

void RunBallExperiments(const BallExperimentsOptions& o, std::ostream& out) {
  if (o.repetitions < 1) throw std::invalid_argument("--repetitions must be >= 1");
  if (o.generations < 4) throw std::invalid_argument("--generations must be >= 4");
  const auto start_all = std::chrono::steady_clock::now();
  MakeDirectories(o.out_dir);
  const fs::path dir(o.out_dir);
  const BallWorld world;
  const double duration = 4.0;
  const std::vector<double> noises = {0.0, 0.03, 0.05, 0.1, 0.2, 0.5};
  const std::pair<double, double> window = {1.0, 2.0};
  // 3 scene property vectors and 3 initial conditions, as in the paper (Sec. 4.1).
  Rng rng(o.seed);
  std::vector<BallScene> scenes;
  std::vector<BallState> throws;
  for (int i = 0; i < 3; ++i) scenes.push_back(RandomBallScene(world, &rng));
  for (int j = 0; j < 3; ++j) throws.push_back(BouncingThrow(world, scenes[j], duration, &rng));
  // Spin inference: a throw along +x with strong back-spin or top-spin (about -y or +y).
  std::vector<BallState> spin_throws;
  for (int j = 0; j < 6; ++j) {
    BallState s = throws[j % 3];
    s.velocity_m_s = {rng.Uniform(1.0, 1.8), rng.Uniform(-0.2, 0.2), rng.Uniform(0.0, 1.0)};
    const double rate = rng.Uniform(80, 150);
    s.angular_velocity_rad_s = {rng.Uniform(-10, 10), (j % 2 == 0 ? -1 : 1) * rate, rng.Uniform(-10, 10)};
    spin_throws.push_back(s);
  }

  // Every fit of every section, as independent jobs.
  struct Job {
    const BallSection* section;
    int scene, throw_index, noise_index, repetition;
  };
  std::vector<Job> jobs;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int n = 0; n < static_cast<int>(noises.size()); ++n) {
        for (int r = 0; r < o.repetitions; ++r) jobs.push_back({Section("noise"), i, j, n, r});
      }
      jobs.push_back({Section("camera_free"), i, j, 0, 0});
      jobs.push_back({Section("camera_known"), i, j, 0, 0});
      jobs.push_back({Section("occlusion_3d"), i, j, 1, 0});
      jobs.push_back({Section("occlusion_camera"), i, j, 0, 0});
    }
  }
  for (int j = 0; j < static_cast<int>(spin_throws.size()); ++j) {
    jobs.push_back({Section("spin_free"), j % 3, j, 0, 0});
    jobs.push_back({Section("spin_known"), j % 3, j, 0, 0});
  }
  std::vector<ExperimentRun> runs(jobs.size());
  std::vector<BallTrajectory> truths(jobs.size());
  std::vector<BallSynthScene> observed(jobs.size());
  ThreadTeam team(o.threads);
  out << "ball experiments: " << jobs.size() << " fits on " << team.num_threads() << " threads\n";
  team.ParallelFor(static_cast<int>(jobs.size()), 1, [&](int begin, int end, int) {
    for (int k = begin; k < end; ++k) {
      const Job& job = jobs[k];
      const bool spin = job.section->spin_throws;
      BallParams truth;
      truth.scene = scenes[job.scene];
      truth.initial = spin ? spin_throws[job.throw_index] : throws[job.throw_index];
      BallSynthOptions so;
      so.seed = o.seed * 1000003 + static_cast<std::uint64_t>(k);
      so.duration_s = duration;
      so.noise_m = noises[job.noise_index];
      if (job.section->occluded) so.occlusion_s = window;
      const BallSynthScene scene = ObserveBallScene(world, truth, so);
      BallFitOptions fo;
      fo.threads = 1;
      fo.de.generations = o.generations;
      fo.de.seed = static_cast<std::uint64_t>(job.repetition) + 1;
      const bool camera = job.section->input == BallInput::kCamera0;
      if (job.section->known_scene) {
        fo.known_scene = truth.scene;
      }
      const std::vector<BallObservations2d> cam0 = {scene.observations2d[0]};
      const BallFitResult fit = camera ? FitBall2d(cam0, scene.cameras, fo) : FitBall3d(scene.observations3d, fo);
      ExperimentRun& run = runs[k];
      run.section = job.section->name;
      run.scene = job.scene;
      run.throw_index = job.throw_index;
      run.noise_m = so.noise_m;
      run.repetition = job.repetition;
      run.trajectory_error_m = TrajectoryError(world, fit.params, scene.truth_trajectory, 0, duration);
      run.window_error_m = so.occlusion_s
                               ? TrajectoryError(world, fit.params, scene.truth_trajectory, window.first, window.second)
                               : 0.0;
      run.observation_error = fit.mean_observation_error;
      run.fit_seconds = fit.fit_seconds;
      run.true_top_spin = TopSpin(StateAt(world, truth, fit.params.start_time_s));
      run.fitted_top_spin = TopSpin(fit.params.initial);
      run.truth = truth;
      run.fitted = fit.params;
      truths[k] = scene.truth_trajectory;
      observed[k] = scene;
    }
  });
  const double total_seconds = Seconds(start_all);

  // runs.csv: every fit.
  {
    std::ostringstream csv;
    csv << "section,scene,throw,noise_m,repetition,trajectory_error_m,window_error_m,"
           "observation_error,fit_seconds,true_top_spin_rad_s,fitted_top_spin_rad_s\n";
    for (const ExperimentRun& r : runs) {
      csv << r.section << "," << r.scene << "," << r.throw_index << "," << r.noise_m << "," << r.repetition << ","
          << r.trajectory_error_m << "," << r.window_error_m << "," << r.observation_error << "," << r.fit_seconds
          << "," << r.true_top_spin << "," << r.fitted_top_spin << "\n";
    }
    WriteTextFile((dir / "runs.csv").string(), csv.str());
  }
  auto select = [&](const std::string& section, auto pred) {
    std::vector<const ExperimentRun*> v;
    for (const ExperimentRun& r : runs) {
      if (r.section == section && pred(r)) v.push_back(&r);
    }
    return v;
  };
  auto errors = [](const std::vector<const ExperimentRun*>& v, bool window_only = false) {
    std::vector<double> e;
    for (const ExperimentRun* r : v) e.push_back(window_only ? r->window_error_m : r->trajectory_error_m);
    return e;
  };
  auto fit_times = [&]() {
    std::vector<double> t;
    for (const ExperimentRun& r : runs) t.push_back(r.fit_seconds);
    return Stats(t);
  }();

  std::ostringstream md;
  md << "# Bouncing-ball experiments (generated)\n\n"
     << "Command: `mbtrack ball experiments --out " << o.out_dir << " --repetitions " << o.repetitions << " --seed "
     << o.seed << " --threads " << team.num_threads() << " --generations " << o.generations << "`\n\n"
     << "Run time: " << Fmt("%.1f", total_seconds) << " s for " << runs.size() << " fits on " << team.num_threads()
     << " threads (one thread per fit); one fit (36 x " << o.generations
     << " simulations of a 4 s throw, 2 restarts of serial DE + refinement) took " << Fmt("%.2f", fit_times.mean)
     << " ± " << Fmt("%.2f", fit_times.std) << " s.\n\n"
     << "Errors are the paper's metric: the mean Euclidean distance between the true and the "
        "fitted 3D trajectory, sampled at 200 Hz over the 4 s throw, in cm (mean ± std over "
        "runs).\n\n";

  // Fig. 3a: error against noise, per scene vector and overall.
  md << "## Trajectory error against observation noise (Fig. 3a)\n\n"
     << "3 scene property vectors x 3 initial conditions x " << o.repetitions
     << " repetitions per noise level; 3D observations at 100 Hz with Gaussian noise of the "
        "given σ on each axis.\n\n| σ (m) | scene 1 | scene 2 | scene 3 | all |\n|---|---|---|---|---|\n";
  PlotPanel noise_panel{"Trajectory error against observation noise (3D observations)",
                        "noise sigma (m)",
                        "mean trajectory error (m)",
                        {},
                        false,
                        false};
  const unsigned char colours[4][3] = {{30, 90, 200}, {40, 160, 40}, {230, 140, 20}, {200, 30, 30}};
  std::vector<PlotSeries> per_scene(4);
  for (int s = 0; s < 4; ++s) {
    per_scene[s].label = s < 3 ? "scene " + std::to_string(s + 1) : "all";
    per_scene[s].r = colours[s][0], per_scene[s].g = colours[s][1], per_scene[s].b = colours[s][2];
  }
  for (double noise : noises) {
    md << "| " << noise << " |";
    for (int s = 0; s < 4; ++s) {
      const MeanStd st = Stats(errors(
          select("noise", [&](const ExperimentRun& r) { return r.noise_m == noise && (s == 3 || r.scene == s); })));
      md << " " << Cm(st) << " |";
      per_scene[s].x.push_back(noise + (s - 1.5) * 0.004);  // Offsets keep error bars apart.
      per_scene[s].y.push_back(st.mean);
      per_scene[s].y_error.push_back(st.std);
    }
    md << "\n";
  }
  noise_panel.series = per_scene;
  WritePlotPng((dir / "noise_error.png").string(), {{noise_panel}, 1, 900, 450});
  md << "\n![error against noise](noise_error.png)\n\n";

  // An example at σ = 0.1 m.
  for (size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].section == "noise" && runs[k].noise_m == 0.1 && runs[k].repetition == 0) {
      const BallTrajectory fitted = Sampled(world, runs[k].fitted, duration, 200);
      WritePlotPng((dir / "example_noise_0.1.png").string(),
                   TrajectoryFigure("sigma 0.1 m", &observed[k].observations3d, fitted, &truths[k]));
      md << "Example, σ = 0.1 m (scene 1, throw 1): error " << Fmt("%.2f", 100 * runs[k].trajectory_error_m)
         << " cm.\n\n![example fit](example_noise_0.1.png)\n\n";
      break;
    }
  }

  // Single camera.
  md << "## 3D trajectory from one camera (Sec. 4.3)\n\n"
     << "2D observations of camera 0 only (side view, 100 Hz, no noise), the 9 scene x throw "
        "combinations. *Known world*: scene properties given, the initial state (9-D) is fitted, "
        "as in the paper; *free*: all 15 parameters fitted.\n\n| fit | trajectory error (cm) | "
        "worst (cm) | mean image error (px) |\n|---|---|---|---|\n";
  for (const char* section : {"camera_known", "camera_free"}) {
    const auto v = select(section, [](const ExperimentRun&) { return true; });
    std::vector<double> e = errors(v), px;
    for (const ExperimentRun* r : v) px.push_back(r->observation_error);
    md << "| " << (std::string(section) == "camera_known" ? "known world" : "free") << " | " << Cm(Stats(e)) << " | "
       << Fmt("%.2f", 100 * *std::max_element(e.begin(), e.end())) << " | " << Fmt("%.2f", Stats(px).mean) << " |\n";
  }
  for (size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].section == "camera_known") {
      const BallTrajectory fitted = Sampled(world, runs[k].fitted, duration, 200);
      WritePlotPng(
          (dir / "single_camera_image.png").string(),
          CameraFigure("one camera", observed[k].cameras[0], observed[k].observations2d[0], fitted, &truths[k]));
      WritePlotPng((dir / "single_camera_3d.png").string(),
                   TrajectoryFigure("from one camera", nullptr, fitted, &truths[k]));
      md << "\n![single camera, image](single_camera_image.png)\n\n"
         << "![single camera, recovered 3D](single_camera_3d.png)\n\n";
      break;
    }
  }

  // Occlusion.
  md << "## Through an occlusion (Sec. 4.4)\n\n"
     << "No observations in [" << window.first << ", " << window.second
     << "] s. 3D: σ = 0.03 m, all parameters fitted. One camera: camera 0, no noise, known "
        "world.\n\n| input | error over the throw (cm) | error inside the hidden window (cm) |\n"
        "|---|---|---|\n";
  for (const char* section : {"occlusion_3d", "occlusion_camera"}) {
    const auto v = select(section, [](const ExperimentRun&) { return true; });
    md << "| " << (std::string(section) == "occlusion_3d" ? "3D, σ = 0.03 m" : "camera 0 (2D)") << " | "
       << Cm(Stats(errors(v))) << " | " << Cm(Stats(errors(v, true))) << " |\n";
  }
  for (size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].section == "occlusion_3d") {
      const BallTrajectory fitted = Sampled(world, runs[k].fitted, duration, 200);
      WritePlotPng((dir / "occlusion.png").string(),
                   TrajectoryFigure("hidden in [1, 2] s", &observed[k].observations3d, fitted, &truths[k]));
      md << "\n![occlusion](occlusion.png)\n\n";
      break;
    }
  }

  // Spin.
  md << "## Spin from one camera (Sec. 4.5)\n\n"
     << "Throws along +x with a strong back-spin or top-spin (80-150 rad/s about the horizontal "
        "axis across the motion), 2D observations of camera 0 only, no noise. Top-spin rate = "
        "(ω × up) · direction of travel, at the first observation.\n\n"
     << "| throw | true (rad/s) | known world: fitted | free: fitted |\n|---|---|---|---|\n";
  int correct_known = 0, correct_free = 0, spin_count = 0;
  PlotPanel spin_panel{"Top-spin rate: true against fitted (one camera)",
                       "true top-spin (rad/s)",
                       "fitted top-spin (rad/s)",
                       {},
                       true,
                       false};
  PlotSeries known_pts = Series("known world", {}, {}, 30, 90, 200, false);
  PlotSeries free_pts = Series("free", {}, {}, 210, 40, 40, false);
  for (int j = 0; j < static_cast<int>(spin_throws.size()); ++j) {
    const auto known = select("spin_known", [&](const ExperimentRun& r) { return r.throw_index == j; });
    const auto free = select("spin_free", [&](const ExperimentRun& r) { return r.throw_index == j; });
    const double t = known[0]->true_top_spin;
    ++spin_count;
    correct_known += (known[0]->fitted_top_spin >= 0) == (t >= 0);
    correct_free += (free[0]->fitted_top_spin >= 0) == (t >= 0);
    known_pts.x.push_back(t);
    known_pts.y.push_back(known[0]->fitted_top_spin);
    free_pts.x.push_back(t);
    free_pts.y.push_back(free[0]->fitted_top_spin);
    md << "| " << j + 1 << " | " << Fmt("%.1f", t) << " (" << SpinKind(t) << ") | "
       << Fmt("%.1f", known[0]->fitted_top_spin) << " | " << Fmt("%.1f", free[0]->fitted_top_spin) << " |\n";
  }
  PlotSeries diagonal = Series("", {-160, 160}, {-160, 160}, 160, 160, 160, true);
  spin_panel.series = {diagonal, known_pts, free_pts};
  WritePlotPng((dir / "spin.png").string(), {{spin_panel}, 1, 700, 500});
  md << "\nBack-spin vs top-spin recognised: known world " << correct_known << "/" << spin_count << ", free "
     << correct_free << "/" << spin_count << ".\n\n![spin](spin.png)\n";
  WriteTextFile((dir / "experiments.md").string(), md.str());
  out << md.str();
  out << "total_seconds: " << Fmt("%.1f", total_seconds) << "\n";
}

namespace {

// One real trajectory of the real-data experiments and what its fits scored.
struct RealRun {
  std::string dataset;  // "spindoe" or "tt3d".
  std::string name;     // File stem, e.g. "125".
  std::string path;
  int observations = 0;
  int warnings = 0;  // Merged repeated times.
  int cut = 0;       // Observations after a non-table impact, left out.
  int observed_bounces = 0;
  std::string error;  // Non-empty when a fit threw.
  // Fit of the whole trajectory.
  BallWorld world;
  BallParams params;
  std::string table_source;
  double fit_error_m = 0.0;
  double fit_seconds = 0.0;
  int fitted_bounces = 0;
  // SpinDOE: spin against the measured one, perpendicular to the fitted flight direction.
  bool has_spin = false;
  Vector3d measured = Vector3d::Zero();
  Vector3d estimated_perp = Vector3d::Zero();
  Vector3d measured_perp = Vector3d::Zero();
  double cosine = 0.0;
  double angle_deg = 0.0;
  double ratio = 0.0;             // |estimated ⊥| / |measured ⊥|.
  double curvature_cosine = 0.0;  // The spin-free reference (CurvatureCosine).
  // TT3D: fit before the first bounce, prediction after the last fitted sample.
  bool predicted = false;
  int fit_samples = 0;
  double prefit_seconds = 0.0;
  double prefit_error_m = 0.0;
  BallParams prefit;
  BallWorld prefit_world;
  std::vector<double> predict_dt_s;  // After the last fitted sample.
  std::vector<double> predict_error_m;
  double predict_mean_m = 0.0;
  double predict_max_m = 0.0;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

// Numbered CSV files of a folder (index.csv and other names left out), by number.
std::vector<std::pair<int, fs::path>> NumberedCsvs(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such folder");
  std::vector<std::pair<int, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".csv" || stem.empty() ||
        stem.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    files.emplace_back(std::stoi(stem), entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// SpinDOE's index.csv: traj_file,x_spin,y_spin,z_spin (rad/s).
std::map<std::string, Vector3d> ReadSpinIndex(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::map<std::string, Vector3d> spins;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string name, field;
    std::getline(ss, name, ',');
    Vector3d w;
    for (int a = 0; a < 3; ++a) {
      if (!std::getline(ss, field, ',')) {
        throw std::invalid_argument(path + ":" + std::to_string(number) + ": expected 4 fields");
      }
      w[a] = std::stod(field);
    }
    spins[name] = w;
  }
  return spins;
}

std::string Mm(double m) { return Fmt("%.1f", 1000 * m); }

// The spin-free reference of the SpinDOE table: a parabola fitted to the samples before the
// first bounce (all of them without one); its acceleration less gravity, perpendicular to the
// mean velocity, against the measured ω × u (the direction a lifting Magnus force takes).
// Returns the cosine, or NaN with fewer than 6 samples.
double CurvatureCosine(const BallWorld& world, const BallObservations3d& obs,
                       const std::vector<BallObservedBounce>& bounces, const Vector3d& measured) {
  const int n = bounces.empty() ? static_cast<int>(obs.times_s.size()) : bounces[0].index;
  if (n < 6) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd a(n, 3);
  Eigen::MatrixXd b(n, 3);
  const double mid = 0.5 * (obs.times_s[0] + obs.times_s[n - 1]);
  for (int i = 0; i < n; ++i) {
    const double tau = obs.times_s[i] - mid;
    a.row(i) << 1.0, tau, tau * tau;
    b.row(i) = obs.positions_m[i].transpose();
  }
  const Eigen::MatrixXd c = (a.transpose() * a).ldlt().solve(a.transpose() * b);  // (3 x 3)
  const Vector3d u = c.row(1).transpose();
  Vector3d acc = 2.0 * c.row(2).transpose();
  acc.z() += world.gravity_m_s2;
  const Vector3d d = u.normalized();
  const Vector3d curvature = acc - acc.dot(d) * d;
  const Vector3d lift = measured.cross(u);
  return curvature.dot(lift) / (curvature.norm() * lift.norm());
}

}  // namespace

void RunBallRealExperiments(const BallRealExperimentsOptions& o, std::ostream& out) {
  if (o.data_dir.empty()) throw std::invalid_argument("--real needs the data folder");
  if (!(o.predict_s > 0)) throw std::invalid_argument("predict_s must be positive");
  const auto start_all = std::chrono::steady_clock::now();
  const fs::path data(o.data_dir);
  const std::map<std::string, Vector3d> spins = ReadSpinIndex((data / "spindoe" / "index.csv").string());
  std::vector<RealRun> runs;
  for (const char* dataset : {"spindoe", "tt3d"}) {
    for (const auto& [number, path] : NumberedCsvs(data / dataset)) {
      if (o.parity >= 0 && number % 2 != o.parity) continue;
      RealRun r;
      r.dataset = dataset;
      r.name = path.stem().string();
      r.path = path.string();
      runs.push_back(r);
    }
  }
  MakeDirectories(o.out_dir);
  const fs::path dir(o.out_dir);
  ThreadTeam team(o.threads);
  out << "ball experiments --real: " << runs.size() << " trajectories on " << team.num_threads() << " threads\n";
  team.ParallelFor(static_cast<int>(runs.size()), 1, [&](int begin, int end, int) {
    for (int k = begin; k < end; ++k) {
      RealRun& r = runs[k];
      const BallFileFormat format = r.dataset == "tt3d" ? BallFileFormat::kTt3d : BallFileFormat::kSpindoe;
      try {
        std::vector<std::string> warnings;
        BallObservations3d obs = ReadBallObservations3d(r.path, format, &warnings);
        r.warnings = static_cast<int>(warnings.size());
        {
          BallWorld world;
          world.table_z_m = format == BallFileFormat::kSpindoe ? -0.02 : 0.0;
          const size_t all = obs.times_s.size();
          obs = UntilNonTableImpact(obs, world, r.path, &warnings);
          r.cut = static_cast<int>(all - obs.times_s.size());
        }
        r.observations = static_cast<int>(obs.times_s.size());
        BallFitCommandOptions co;
        co.format = BallFileFormatName(format);
        BallFitOptions fo;
        fo.threads = 1;
        fo.de.seed = o.seed;
        const TableChoice table = ConfigureFit3d(co, format, obs, r.path, &fo);
        r.observed_bounces = table.observed_bounces;
        r.table_source = table.source;
        const BallFitResult fit = FitBall3d(obs, fo);
        r.world = fo.world;
        r.params = fit.params;
        r.fit_error_m = fit.mean_observation_error;
        r.fit_seconds = fit.fit_seconds;
        r.fitted_bounces = fit.bounces;
        const auto spin = spins.find(r.name);
        if (r.dataset == "spindoe" && spin != spins.end()) {
          r.has_spin = true;
          r.measured = spin->second;
          const BallState& s0 = fit.params.initial;
          r.estimated_perp = ObservableSpin(s0);
          r.measured_perp = ObservableSpin({s0.position_m, s0.velocity_m_s, r.measured});
          const double ne = r.estimated_perp.norm(), nm = r.measured_perp.norm();
          r.cosine = ne > 0 && nm > 0 ? r.estimated_perp.dot(r.measured_perp) / (ne * nm) : 0.0;
          r.angle_deg = std::acos(std::clamp(r.cosine, -1.0, 1.0)) * 180.0 / M_PI;
          r.ratio = nm > 0 ? ne / nm : 0.0;
          r.curvature_cosine = CurvatureCosine(fo.world, obs, FindObservedBounces(fo.world, obs), r.measured);
        }
        if (r.dataset == "tt3d") {
          const std::vector<BallObservedBounce> bounces = FindObservedBounces(fo.world, obs);
          if (!bounces.empty()) {
            BallObservations3d pre;
            for (size_t i = 0; i < obs.times_s.size() && obs.times_s[i] < bounces[0].time_s; ++i) {
              pre.times_s.push_back(obs.times_s[i]);
              pre.positions_m.push_back(obs.positions_m[i]);
            }
            r.fit_samples = static_cast<int>(pre.times_s.size());
            if (r.fit_samples >= kMinFitObservations) {
              BallFitOptions po;
              po.threads = 1;
              po.de.seed = o.seed;
              ConfigureFit3d(co, format, pre, r.path, &po);
              const BallFitResult prefit = FitBall3d(pre, po);
              r.prefit = prefit.params;
              r.prefit_world = po.world;
              r.prefit_seconds = prefit.fit_seconds;
              r.prefit_error_m = prefit.mean_observation_error;
              const double t_last = pre.times_s.back();
              std::vector<double> times;
              std::vector<Vector3d> expected;
              for (size_t i = 0; i < obs.times_s.size(); ++i) {
                if (obs.times_s[i] > t_last && obs.times_s[i] <= t_last + o.predict_s + 1e-9) {
                  times.push_back(obs.times_s[i]);
                  expected.push_back(obs.positions_m[i]);
                }
              }
              std::vector<Vector3d> predicted(times.size());
              SimulateBallPositions(po.world, prefit.params, times, predicted);
              for (size_t i = 0; i < times.size(); ++i) {
                r.predict_dt_s.push_back(times[i] - t_last);
                r.predict_error_m.push_back((predicted[i] - expected[i]).norm());
                r.predict_mean_m += r.predict_error_m.back() / static_cast<double>(times.size());
                r.predict_max_m = std::max(r.predict_max_m, r.predict_error_m.back());
              }
              r.predicted = !times.empty();
            }
          }
        }
      } catch (const std::exception& e) {
        r.error = e.what();
      }
    }
  });
  const double total_seconds = Seconds(start_all);

  auto pick = [&](const std::string& dataset, auto pred) {
    std::vector<const RealRun*> v;
    for (const RealRun& r : runs) {
      if (r.dataset == dataset && r.error.empty() && pred(r)) v.push_back(&r);
    }
    return v;
  };
  auto even = [](const RealRun& r) { return std::stoi(r.name) % 2 == 0; };
  std::ostringstream md;
  md << "# Bouncing ball on real trajectories (generated)\n\n"
     << "Command: `mbtrack ball experiments --real " << o.data_dir << " --out " << o.out_dir << " --threads "
     << team.num_threads() << " --seed " << o.seed
     << (o.parity >= 0 ? " --parity " + std::to_string(o.parity) : std::string()) << "`\n\n"
     << "Every trajectory of the folders, none left out; `ball fit`'s defaults for the real "
        "formats (physically signed Magnus term in its prior range, table from the observed "
        "bounces or the dataset's nominal height, ITTF table extent, table-tennis priors, "
        "spin <= 600 rad/s per axis, default budget 21,600 simulations, seed "
     << o.seed << "). Run time " << Fmt("%.1f", total_seconds) << " s for " << runs.size() << " trajectories.\n\n";
  for (const RealRun& r : runs) {
    if (!r.error.empty()) md << "- **" << r.dataset << " " << r.name << ": failed**: " << r.error << "\n";
  }

  // SpinDOE.
  auto spin_summary = [&](const std::string& label, const std::vector<const RealRun*>& v) {
    std::vector<double> cosines, ratios, errors, seconds, curvature;
    int within = 0, ratio_ok = 0, curvature_within = 0;
    for (const RealRun* r : v) {
      curvature.push_back(std::isfinite(r->curvature_cosine) ? r->curvature_cosine : -1.0);
      curvature_within += r->curvature_cosine >= std::cos(M_PI / 6);
      cosines.push_back(r->cosine);
      ratios.push_back(r->ratio);
      errors.push_back(r->fit_error_m);
      seconds.push_back(r->fit_seconds);
      within += r->angle_deg <= 30.0;
      ratio_ok += r->ratio >= 1 / 1.5 && r->ratio <= 1.5;
    }
    const double n = std::max<double>(1, static_cast<double>(v.size()));
    md << "| " << label << " | " << v.size() << " | " << Fmt("%.2f", Percentile(cosines, 0.5)) << " | "
       << Fmt("%.0f", 100 * within / n) << " % | " << Fmt("%.2f", Percentile(ratios, 0.5)) << " | "
       << Fmt("%.0f", 100 * ratio_ok / n) << " % | " << Mm(Percentile(errors, 0.5)) << " / "
       << Mm(Percentile(errors, 1.0)) << " | " << Fmt("%.2f", Percentile(seconds, 1.0)) << " | "
       << Fmt("%.2f", Percentile(curvature, 0.5)) << " / " << Fmt("%.0f", 100 * curvature_within / n) << " % |\n";
  };
  auto spin_runs = [&](auto pred) { return pick("spindoe", [&](const RealRun& r) { return r.has_spin && pred(r); }); };
  md << "## SpinDOE: spin against the measured spin\n\n"
     << "Measured spin: `index.csv` (from the ball's printed dots, independent of the "
        "trajectory). Both spins are compared on their component perpendicular to the fitted "
        "initial velocity (the only part the Magnus force sees): cosine, angle within 30°, and "
        "the magnitude ratio |estimated⊥| / |measured⊥|. Target set: trajectories with at least "
        "one observed bounce.\n\n"
     << "The last column is a reference without physics: the curvature of a parabola fitted "
        "before the first bounce (gravity removed, perpendicular to the flight) against the "
        "measured ω × u, median cosine / share within 30°. Where the measured spin disagrees "
        "with the flight's own curvature, no fit of the flight can agree with it.\n\n"
     << "| trajectories | n | median cosine | within 30° | median magnitude ratio | ratio in "
        "[1/1.5, 1.5] | fit error median / worst (mm) | slowest fit (s) | curvature reference |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  spin_summary("with a bounce (target set)", spin_runs([](const RealRun& r) { return r.observed_bounces > 0; }));
  spin_summary("with a bounce, even files",
               spin_runs([&](const RealRun& r) { return r.observed_bounces > 0 && even(r); }));
  spin_summary("with a bounce, odd files",
               spin_runs([&](const RealRun& r) { return r.observed_bounces > 0 && !even(r); }));
  spin_summary("without a bounce", spin_runs([](const RealRun& r) { return r.observed_bounces == 0; }));
  spin_summary("all", spin_runs([](const RealRun&) { return true; }));
  md << "\nEvery SpinDOE trajectory:\n\n"
     << "| file | samples | merged | cut | bounces seen | table z (mm) | fit error (mm) | fit (s) "
        "| "
        "measured⊥ (rad/s) | estimated⊥ (rad/s) | cosine | angle (°) | ratio | curvature cosine |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RealRun& r : runs) {
    if (r.dataset != "spindoe") continue;
    if (!r.error.empty()) {
      md << "| " << r.name << " | failed | | | | | | | | | | | | |\n";
      continue;
    }
    md << "| " << r.name << " | " << r.observations << " | " << r.warnings << " | " << r.cut << " | "
       << r.observed_bounces << " | " << Mm(r.world.table_z_m) << " | " << Mm(r.fit_error_m) << " | "
       << Fmt("%.2f", r.fit_seconds) << " | " << Fmt("%.0f", r.measured_perp.norm()) << " | "
       << Fmt("%.0f", r.estimated_perp.norm()) << " | " << Fmt("%.2f", r.cosine) << " | " << Fmt("%.0f", r.angle_deg)
       << " | " << Fmt("%.2f", r.ratio) << " | " << Fmt("%.2f", r.curvature_cosine) << " |\n";
  }

  // TT3D.
  md << "\n## TT3D: fit and bounce prediction\n\n"
     << "Fit of the whole trajectory (position error), and the prediction: fit the samples "
        "before the first observed bounce (the table at the dataset's z = 0: the fitted part "
        "shows no bounce), then predict the next "
     << Fmt("%.2f", o.predict_s)
     << " s after the last fitted sample, bounce included, against the measured positions.\n\n";
  auto tt_summary = [&](const std::string& label, const std::vector<const RealRun*>& v) {
    std::vector<double> means, pooled, fit_errors;
    for (const RealRun* r : v) {
      means.push_back(r->predict_mean_m);
      pooled.insert(pooled.end(), r->predict_error_m.begin(), r->predict_error_m.end());
      fit_errors.push_back(r->prefit_error_m);
    }
    md << "| " << label << " | " << v.size() << " | " << Mm(Percentile(means, 0.5)) << " | "
       << Mm(Percentile(means, 0.25)) << " / " << Mm(Percentile(means, 0.75)) << " / " << Mm(Percentile(means, 0.9))
       << " / " << Mm(Percentile(means, 1.0)) << " | " << Mm(Percentile(pooled, 0.5)) << " / "
       << Mm(Percentile(pooled, 0.9)) << " | " << Mm(Percentile(fit_errors, 0.5)) << " |\n";
  };
  md << "| trajectories | n | median of per-trajectory mean error (mm) | p25 / p75 / p90 / worst "
        "(mm) | all samples: median / p90 (mm) | fit error before the bounce, median (mm) |\n"
     << "|---|---|---|---|---|---|\n";
  tt_summary("all with a bounce", pick("tt3d", [](const RealRun& r) { return r.predicted; }));
  tt_summary("even files", pick("tt3d", [&](const RealRun& r) { return r.predicted && even(r); }));
  tt_summary("odd files", pick("tt3d", [&](const RealRun& r) { return r.predicted && !even(r); }));
  {
    std::vector<double> e, sec;
    for (const RealRun* r : pick("tt3d", [](const RealRun&) { return true; })) {
      e.push_back(r->fit_error_m);
      sec.push_back(r->fit_seconds);
    }
    md << "\nWhole-trajectory fits: mean observation error median " << Mm(Percentile(e, 0.5)) << " mm, worst "
       << Mm(Percentile(e, 1.0)) << " mm over " << e.size() << " trajectories; slowest fit "
       << Fmt("%.2f", Percentile(sec, 1.0)) << " s.\n";
  }
  md << "\nEvery TT3D trajectory:\n\n"
     << "| file | samples | cut | bounces seen | table z (mm) | whole fit error (mm) | fitted "
        "before "
        "bounce | prediction mean / worst (mm) |\n|---|---|---|---|---|---|---|---|\n";
  for (const RealRun& r : runs) {
    if (r.dataset != "tt3d") continue;
    if (!r.error.empty()) {
      md << "| " << r.name << " | failed | | | | | | |\n";
      continue;
    }
    md << "| " << r.name << " | " << r.observations << " | " << r.cut << " | " << r.observed_bounces << " | "
       << Mm(r.world.table_z_m) << " | " << Mm(r.fit_error_m) << " | " << r.fit_samples << " | "
       << (r.predicted ? Mm(r.predict_mean_m) + " / " + Mm(r.predict_max_m)
                       : std::string(r.observed_bounces == 0 ? "no bounce" : "too few samples"))
       << " |\n";
  }

  // real_runs.csv.
  {
    std::ostringstream csv;
    csv << "dataset,file,samples,merged,cut,observed_bounces,table_z_m,fit_error_m,fit_seconds,"
           "cosine,angle_deg,ratio,measured_perp_rad_s,estimated_perp_rad_s,predict_mean_m,"
           "predict_max_m,restitution,friction,inertia_ratio,magnus_per_mass,linear_damping,"
           "angular_damping,curvature_cosine,error\n";
    for (const RealRun& r : runs) {
      csv << r.dataset << "," << r.name << "," << r.observations << "," << r.warnings << "," << r.cut << ","
          << r.observed_bounces << "," << r.world.table_z_m << "," << r.fit_error_m << "," << r.fit_seconds << ","
          << r.cosine << "," << r.angle_deg << "," << r.ratio << "," << r.measured_perp.norm() << ","
          << r.estimated_perp.norm() << "," << r.predict_mean_m << "," << r.predict_max_m << ","
          << r.params.scene.restitution << "," << r.params.scene.friction << ","
          << r.params.scene.inertia_kg_m2 / (r.params.scene.mass_kg * r.world.radius_m * r.world.radius_m) << ","
          << r.params.scene.magnus_kg / r.params.scene.mass_kg << "," << r.params.scene.linear_damping_per_s << ","
          << r.params.scene.angular_damping_per_s << "," << r.curvature_cosine << ","
          << (r.error.empty() ? "" : "failed") << "\n";
    }
    WriteTextFile((dir / "real_runs.csv").string(), csv.str());
  }

  // Plots.
  {
    const auto v = spin_runs([](const RealRun& r) { return r.observed_bounces > 0; });
    std::vector<double> cos_sorted;
    for (const RealRun* r : v) cos_sorted.push_back(r->cosine);
    std::sort(cos_sorted.begin(), cos_sorted.end());
    std::vector<double> rank(cos_sorted.size());
    for (size_t i = 0; i < rank.size(); ++i) rank[i] = static_cast<double>(i + 1);
    PlotPanel a{"SpinDOE (with a bounce): cosine, estimated vs measured spin perpendicular to flight",
                "trajectory (sorted)",
                "cosine",
                {},
                false,
                false};
    a.series.push_back(Series("cosine", rank, cos_sorted, 30, 90, 200, false));
    a.series.push_back(Series("cos 30 deg", {1.0, std::max(1.0, static_cast<double>(rank.size()))},
                              {std::cos(M_PI / 6), std::cos(M_PI / 6)}, 200, 30, 30, true));
    std::vector<double> mx, my;
    double top = 1.0;
    for (const RealRun* r : v) {
      mx.push_back(r->measured_perp.norm());
      my.push_back(r->estimated_perp.norm());
      top = std::max({top, mx.back(), my.back()});
    }
    PlotPanel b{"SpinDOE (with a bounce): spin magnitude perpendicular to flight",
                "measured (rad/s)",
                "estimated (rad/s)",
                {},
                false,
                false};
    b.series.push_back(Series("trajectories", mx, my, 30, 90, 200, false));
    b.series.push_back(Series("equal", {0.0, top}, {0.0, top}, 40, 160, 40, true));
    b.series.push_back(Series("x 1.5", {0.0, top / 1.5}, {0.0, top}, 200, 30, 30, true));
    b.series.push_back(Series("/ 1.5", {0.0, top}, {0.0, top / 1.5}, 200, 30, 30, true));
    PlotFigure fig;
    fig.panels = {a, b};
    fig.panel_height = 420;
    if (!v.empty()) WritePlotPng((dir / "real_spindoe_spin.png").string(), fig);
  }
  {
    const auto v = pick("tt3d", [](const RealRun& r) { return r.predicted; });
    PlotPanel a{"TT3D: prediction error after the last sample before the bounce",
                "time after the last fitted sample (s)",
                "error (m)",
                {},
                false,
                false};
    std::vector<double> means;
    for (const RealRun* r : v) {
      a.series.push_back(Series("", r->predict_dt_s, r->predict_error_m, 120, 140, 200, true));
      means.push_back(r->predict_mean_m);
    }
    std::sort(means.begin(), means.end());
    std::vector<double> rank(means.size());
    for (size_t i = 0; i < rank.size(); ++i) rank[i] = static_cast<double>(i + 1);
    PlotPanel b{"TT3D: mean prediction error per trajectory (sorted)",
                "trajectory (sorted)",
                "mean error over the prediction (m)",
                {},
                false,
                false};
    b.series.push_back(Series("trajectories", rank, means, 30, 90, 200, false));
    b.series.push_back(
        Series("5 cm", {1.0, std::max(1.0, static_cast<double>(rank.size()))}, {0.05, 0.05}, 200, 30, 30, true));
    PlotFigure fig;
    fig.panels = {a, b};
    fig.panel_height = 420;
    if (!v.empty()) WritePlotPng((dir / "real_tt3d_prediction.png").string(), fig);
    // The trajectory with the median prediction error, fitted part and prediction.
    if (!v.empty()) {
      std::vector<const RealRun*> sorted = v;
      std::sort(sorted.begin(), sorted.end(),
                [](const RealRun* x, const RealRun* y) { return x->predict_mean_m < y->predict_mean_m; });
      const RealRun& r = *sorted[sorted.size() / 2];
      const BallObservations3d obs = ReadBallObservations3d(r.path, BallFileFormat::kTt3d);
      const double t_end = obs.times_s[r.fit_samples - 1] + r.predict_dt_s.back();
      WritePlotPng((dir / "real_tt3d_example.png").string(),
                   TrajectoryFigure("TT3D " + r.name +
                                        " (median prediction error): fit before the "
                                        "bounce, predicted after",
                                    &obs, Sampled(r.prefit_world, r.prefit, t_end, 500.0), nullptr));
      md << "\nMedian case (" << r.name << "): ![TT3D prediction](real_tt3d_example.png)\n";
    }
  }
  md << "\n![SpinDOE spin](real_spindoe_spin.png)\n\n![TT3D "
        "prediction](real_tt3d_prediction.png)\n";
  WriteTextFile((dir / "real.md").string(), md.str());
  out << md.str();
  out << "total_seconds: " << Fmt("%.1f", total_seconds) << "\n";
}

}  // namespace mbtrack
