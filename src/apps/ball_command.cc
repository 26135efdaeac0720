#include "mbtrack/apps/ball_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/experiments/ball_fit_presets.h"
#include "mbtrack/experiments/ball_reports.h"
#include "mbtrack/io/ball_files.h"
#include "mbtrack/io/ball_image_folder.h"
#include "mbtrack/io/plot.h"
#include "mbtrack/physics/ball_fit.h"
#include "mbtrack/physics/ball_synth.h"
#include "mbtrack/physics/ball_table.h"
#include "mbtrack/synth/ball_frames.h"

namespace mbtrack {
using namespace ball_reports;
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

DeVariant ParseVariant(const std::string& name) {
  if (name == "serial") return DeVariant::kSerial;
  if (name == "parallel") return DeVariant::kParallel;
  throw std::invalid_argument("--variant must be serial or parallel, got '" + name + "'");
}

BallFitLoss ParseLoss(const std::string& name) {
  if (name == "squared") return BallFitLoss::kSquared;
  if (name == "distance") return BallFitLoss::kDistance;
  throw std::invalid_argument("--loss must be squared or distance, got '" + name + "'");
}

}  // namespace

std::pair<double, double> ParseTimeWindow(const std::string& text) {
  const size_t comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    size_t used0 = 0, used1 = 0;
    const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
    const double t0 = std::stod(a, &used0), t1 = std::stod(b, &used1);
    if (used0 != a.size() || used1 != b.size() || !std::isfinite(t0) || !std::isfinite(t1) || !(t0 < t1)) {
      throw std::invalid_argument("bad numbers");
    }
    return {t0, t1};
  } catch (const std::exception&) {
    throw std::invalid_argument("--occlude must be T0,T1 (seconds, T0 < T1), got '" + text + "'");
  }
}

void RunBallSynth(const BallSynthCommandOptions& o, std::ostream& out) {
  if (o.out_dir.empty()) throw std::invalid_argument("--out is required");
  BallSynthOptions so;
  so.seed = o.seed;
  so.noise_m = o.noise_m;
  so.noise_px = o.noise_px;
  so.duration_s = o.duration_s;
  so.fps = o.fps;
  so.synchronized = o.synchronized;
  if (!o.occlude.empty()) so.occlusion_s = ParseTimeWindow(o.occlude);
  if (!(o.exposure_s >= 0 && std::isfinite(o.exposure_s))) {
    throw std::invalid_argument("--exposure-s must be >= 0");
  }
  const BallSynthScene scene = SynthesizeBallScene(so);
  MakeDirectories(o.out_dir);
  const fs::path dir(o.out_dir);
  WriteBallObservations3d((dir / "observations3d.csv").string(), scene.observations3d);
  WriteBallCameras((dir / "cameras.json").string(), scene.cameras);
  for (const BallObservations2d& obs : scene.observations2d) {
    WriteBallObservations2d((dir / ("cam" + std::to_string(obs.camera) + ".csv")).string(), obs);
  }
  BallThrowFile gt{scene.world, scene.truth, scene.truth_trajectory, nlohmann::json::object()};
  gt.extra["synth"] = {
      {"seed", o.seed}, {"noise_m", o.noise_m}, {"noise_px", o.noise_px}, {"duration_s", o.duration_s}, {"fps", o.fps}};
  if (so.occlusion_s) gt.extra["synth"]["occlusion_s"] = {so.occlusion_s->first, so.occlusion_s->second};
  WriteBallThrow((dir / "groundtruth.json").string(), gt);
  int frames = 0;
  if (o.images) {
    BallRenderOptions render;
    render.radius_m = scene.world.radius_m;
    for (size_t k = 0; k < scene.cameras.size(); ++k) {
      const BallCamera& cam = scene.cameras[k];
      const fs::path cam_dir = dir / "images" / ("cam" + std::to_string(k));
      MakeDirectories(cam_dir.string());
      for (int f = 0; cam.FrameTime(f) <= so.duration_s + 1e-12; ++f) {
        // Nine instants over the exposure, centred on the frame time (one without blur).
        std::vector<double> instants;
        const int count = o.exposure_s > 0 ? 9 : 1;
        for (int i = 0; i < count; ++i) {
          const double offset = count > 1 ? o.exposure_s * (i / (count - 1.0) - 0.5) : 0.0;
          instants.push_back(std::max(0.0, cam.FrameTime(f) + offset));
        }
        std::sort(instants.begin(), instants.end());
        std::vector<Vector3d> positions(instants.size());
        SimulateBallPositions(scene.world, scene.truth, instants, positions);
        if (Occluded(so.occlusion_s, cam.FrameTime(f))) positions.clear();
        char name[32];
        std::snprintf(name, sizeof name, "%06d.png", f);
        const std::string path = (cam_dir / name).string();
        std::vector<std::uint8_t> png;
        if (!cv::imencode(".png", RenderBallFrame(cam, positions, render), png)) {
          throw std::runtime_error(path + ": cannot encode image");
        }
        WritePngBytes(path, png);
        ++frames;
      }
    }
  }
  out << "wrote " << o.out_dir << ": " << scene.observations3d.times_s.size() << " 3D observations, "
      << scene.cameras.size() << " cameras, " << scene.truth_trajectory.bounces.size() << " bounces in " << o.duration_s
      << " s";
  if (o.images) out << ", " << frames << " images";
  out << "\n";
}

void RunBallFit(const BallFitCommandOptions& o, std::ostream& out) {
  const bool three_d = !o.observations.empty();
  if (three_d == !o.observations2d.empty()) {
    throw std::invalid_argument(
        "give either --observations FILE.csv or --observations2d FILE.csv "
        "with --cameras and --camera");
  }
  if (o.out.empty()) throw std::invalid_argument("--out is required");
  if (!(o.trajectory_rate_hz > 0 && o.trajectory_rate_hz <= 10000)) {
    throw std::invalid_argument("--trajectory-rate-hz must be in (0, 10000]");
  }
  BallFitOptions fo;
  fo.world.radius_m = o.radius_m;
  fo.mass_kg = o.mass_kg;
  fo.threads = o.threads;
  fo.de.seed = o.seed;
  fo.de.population = o.population;
  fo.de.generations = o.generations;
  fo.de.variant = ParseVariant(o.variant);
  fo.horizon_stages = o.stages;
  fo.refine_simulations = o.refine_simulations;
  fo.restarts = o.restarts;
  fo.depth_hops = o.depth_hops;
  fo.refine_loss = ParseLoss(o.loss);
  if (!o.scene.empty()) fo.known_scene = ReadBallThrow(o.scene).params.scene;
  const std::string input = three_d ? o.observations : o.observations2d;
  BallFitResult fit;
  double last_time = 0.0;
  std::vector<std::string> warnings;
  BallFileFormat format = ParseBallFileFormat(o.format);
  TableChoice table;
  int observations = 0;
  if (three_d) {
    if (format == BallFileFormat::kAuto) format = DetectBallFileFormat(o.observations);
    BallObservations3d obs = ReadBallObservations3d(o.observations, format, &warnings);
    if (format != BallFileFormat::kCsv) {
      BallWorld world;
      world.table_z_m = format == BallFileFormat::kSpindoe ? -o.radius_m : 0.0;
      obs = UntilNonTableImpact(obs, world, o.observations, &warnings);
    }
    for (const std::string& w : warnings) std::cerr << "mbtrack: warning: " << w << "\n";
    observations = static_cast<int>(obs.times_s.size());
    if (observations < kMinFitObservations) {
      throw std::invalid_argument(o.observations + ": too few observations for a fit: " + std::to_string(observations) +
                                  ", need at least " + std::to_string(kMinFitObservations));
    }
    table = ConfigureFit3d(o, format, obs, o.observations, &fo);
    last_time = obs.times_s.back();
    if (auto msg = fo.Validate(); !msg.empty()) throw std::invalid_argument("ball fit options: " + msg);
    try {
      fit = FitBall3d(obs, fo);
    } catch (const std::invalid_argument& e) {  // Bad data: name the file.
      throw std::invalid_argument(o.observations + ": " + e.what());
    }
  } else {
    if (o.cameras.empty()) throw std::invalid_argument("--observations2d needs --cameras");
    if (o.format != "auto" && o.format != "csv") {
      throw std::invalid_argument("--format " + o.format + " is for 3D observations");
    }
    format = BallFileFormat::kCsv;
    const std::vector<BallCamera> cameras = ReadBallCameras(o.cameras);
    if (o.camera < 0 || o.camera >= static_cast<int>(cameras.size())) {
      throw std::invalid_argument("unknown camera index " + std::to_string(o.camera) + ": " + o.cameras + " defines " +
                                  std::to_string(cameras.size()) + " cameras");
    }
    const std::vector<BallObservations2d> obs = {ReadBallObservations2d(o.observations2d, o.camera, &warnings)};
    for (const std::string& w : warnings) std::cerr << "mbtrack: warning: " << w << "\n";
    observations = static_cast<int>(obs[0].times_s.size());
    if (!o.table_z_m.empty() && o.table_z_m != "auto") {
      fo.world.table_z_m = ParseNumbers(o.table_z_m, 1, "--table-z-m")[0];
    }
    if (o.max_spin_rad_s > 0) fo.max_spin_rad_s = o.max_spin_rad_s;
    fo.time_limit_s = o.time_limit_s >= 0 ? o.time_limit_s : 10.0;
    last_time = obs[0].times_s.back();
    if (auto msg = fo.Validate(); !msg.empty()) throw std::invalid_argument("ball fit options: " + msg);
    try {
      fit = FitBall2d(obs, cameras, fo);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(o.observations2d + ": " + e.what());
    }
  }
  if (fit.timed_out) {
    std::cerr << "mbtrack: warning: " << input << ": the fit stopped at its time limit (" << fo.time_limit_s
              << " s, --time-limit-s); the best throw found so far is kept\n";
  }
  const BallState& start = fit.params.initial;
  const Vector3d observable = ObservableSpin(start);
  BallThrowFile file{fo.world, fit.params, Sampled(fo.world, fit.params, last_time, o.trajectory_rate_hz),
                     nlohmann::json::object()};
  file.extra["angular_velocity_observable_rad_s"] = {observable.x(), observable.y(), observable.z()};
  file.extra["spin_along_flight_rad_s"] =
      start.velocity_m_s.norm() > 0 ? start.angular_velocity_rad_s.dot(start.velocity_m_s.normalized()) : 0.0;
  nlohmann::json& stats = file.extra["fit"] = BallFitStatisticsJson(fit);
  stats.update({{"population", o.population},
                {"horizon_stages", o.stages},
                {"threads", o.threads},
                {"seed", o.seed},
                {"input", input},
                {"format", BallFileFormatName(format)},
                {"observations", observations},
                {"input_warnings", warnings},
                {"magnus_per_mass_range", {BallMagnusPerMassRange(fo).first, BallMagnusPerMassRange(fo).second}},
                {"priors", fo.priors.size()},
                {"top_spin_rad_s", TopSpin(fit.params.initial)}});
  if (three_d) {
    file.extra["fit"]["table"] = {{"z_m", fo.world.table_z_m},
                                  {"source", table.source},
                                  {"observed_bounces", table.observed_bounces},
                                  {"bounded", fo.world.TableBounded()}};
  }
  WriteBallThrow(o.out, file);
  out << fit.OneLine() << "\n";
  out << "restitution: " << fit.params.scene.restitution << "  friction: " << fit.params.scene.friction
      << "  spin: " << SpinKind(TopSpin(fit.params.initial)) << " " << Fmt("%.1f", TopSpin(fit.params.initial))
      << " rad/s\n";
  if (three_d) {
    out << "table_z_m: " << Fmt("%.4f", fo.world.table_z_m) << " (" << table.source << ")\n";
  }
  out << "angular_velocity_observable_rad_s: " << Fmt("%.1f", observable.x()) << " " << Fmt("%.1f", observable.y())
      << " " << Fmt("%.1f", observable.z()) << "\n";
  out << "fit_seconds: " << Fmt("%.3f", fit.fit_seconds) << "\n";
  out << "mean_observation_error_" << fit.error_unit << ": " << Fmt("%.6g", fit.mean_observation_error) << "\n";
}

void RunBallEval(const BallEvalCommandOptions& o, std::ostream& out) {
  if (o.fit.empty() || o.groundtruth.empty()) {
    throw std::invalid_argument("--fit and --groundtruth are required");
  }
  const BallThrowFile fit = ReadBallThrow(o.fit);
  const BallThrowFile gt = ReadBallThrow(o.groundtruth);
  if (gt.trajectory.times_s.empty()) {
    throw std::invalid_argument(o.groundtruth + ": has no trajectory to compare with");
  }
  const double error = TrajectoryError(fit.world, fit.params, gt.trajectory, -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::infinity());
  // Spins are compared where the fit starts (the truth has decayed a little by then).
  const BallState true_state = StateAt(gt.world, gt.params, fit.params.start_time_s);
  const Vector3d& wt = true_state.angular_velocity_rad_s;
  const Vector3d& wf = fit.params.initial.angular_velocity_rad_s;
  const double angle = wt.norm() > 0 && wf.norm() > 0
                           ? std::acos(std::clamp(wt.dot(wf) / (wt.norm() * wf.norm()), -1.0, 1.0)) * 180 / M_PI
                           : 0.0;
  out << "restitution: true " << gt.params.scene.restitution << " fitted " << fit.params.scene.restitution << "\n";
  out << "friction: true " << gt.params.scene.friction << " fitted " << fit.params.scene.friction << "\n";
  out << "top_spin_rad_s: true " << Fmt("%.1f", TopSpin(true_state)) << " (" << SpinKind(TopSpin(true_state))
      << ") fitted " << Fmt("%.1f", TopSpin(fit.params.initial)) << " (" << SpinKind(TopSpin(fit.params.initial))
      << ")\n";
  out << "spin_kind_correct: "
      << (SpinKind(TopSpin(true_state)) == SpinKind(TopSpin(fit.params.initial)) ? "yes" : "no") << "\n";
  out << "spin_angle_error_deg: " << Fmt("%.1f", angle) << "\n";
  out << "spin_error_rad_s: " << Fmt("%.3f", (wf - wt).norm()) << "\n";
  out << "mean_trajectory_error_m: " << Fmt("%.6f", error) << "\n";
}

void RunBallPlot(const BallPlotCommandOptions& o, std::ostream& out) {
  if (o.fit.empty() || o.out.empty()) throw std::invalid_argument("--fit and --out are required");
  const BallThrowFile fit = ReadBallThrow(o.fit);
  if (fit.trajectory.times_s.empty()) throw std::invalid_argument(o.fit + ": has no trajectory");
  std::optional<BallThrowFile> gt;
  if (!o.groundtruth.empty()) gt = ReadBallThrow(o.groundtruth);
  const BallTrajectory* truth = gt ? &gt->trajectory : nullptr;
  if (!o.observations2d.empty()) {
    if (o.cameras.empty()) throw std::invalid_argument("--observations2d needs --cameras");
    const std::vector<BallCamera> cameras = ReadBallCameras(o.cameras);
    if (o.camera < 0 || o.camera >= static_cast<int>(cameras.size())) {
      throw std::invalid_argument("unknown camera index " + std::to_string(o.camera) + ": " + o.cameras + " defines " +
                                  std::to_string(cameras.size()) + " cameras");
    }
    const BallObservations2d obs = ReadBallObservations2d(o.observations2d, o.camera);
    WritePlotPng(o.out, CameraFigure("fit", cameras[o.camera], obs, fit.trajectory, truth));
  } else {
    std::optional<BallObservations3d> obs;
    if (!o.observations.empty()) obs = ReadBallObservations3d(o.observations);
    WritePlotPng(o.out, TrajectoryFigure("fit", obs ? &*obs : nullptr, fit.trajectory, truth));
  }
  out << "wrote " << o.out << "\n";
}

void RunBallDetect(const BallDetectCommandOptions& o, std::ostream& out) {
  if (o.images.empty() || o.cameras.empty() || o.out_dir.empty()) {
    throw std::invalid_argument("--images, --cameras and --out are required");
  }
  BallDetectOptions d;
  d.hue_lo = o.hue_lo;
  d.hue_hi = o.hue_hi;
  d.min_saturation = o.min_saturation;
  d.min_value = o.min_value;
  d.min_circularity = o.min_circularity;
  d.min_fill = o.min_fill;
  const std::vector<BallCamera> cameras = ReadBallCameras(o.cameras);
  const BallFolderDetections found = DetectBallInFolder(o.images, cameras, d);
  MakeDirectories(o.out_dir);
  const fs::path dir(o.out_dir);
  for (const BallObservations2d& obs : found.per_camera) {
    WriteBallObservations2d((dir / ("cam" + std::to_string(obs.camera) + ".csv")).string(), obs);
    out << "camera " << obs.camera << ": " << obs.times_s.size() << " detections\n";
  }
  if (!found.triangulated.times_s.empty()) {
    WriteBallObservations3d((dir / "observations3d.csv").string(), found.triangulated);
  }
  out << "images: " << found.images << "\n";
  out << "detections: " << found.detections << "\n";
  out << "rejected_by_shape: " << found.rejected_by_shape << "\n";
  out << "triangulated: " << found.triangulated.times_s.size() << "\n";
}

void RegisterBallCommands(CLI::App* app) {
  CLI::App* ball = app->add_subcommand("ball", "Bouncing ball: physics-based estimation (paper D)");
  ball->require_subcommand(1);

  auto synth = std::make_shared<BallSynthCommandOptions>();
  CLI::App* s = ball->add_subcommand("synth", "Random throw, cameras, observations and ground truth");
  s->add_option("--out", synth->out_dir, "Output folder")->required();
  s->add_option("--seed", synth->seed, "Random seed");
  s->add_option("--noise-m", synth->noise_m, "Sigma of the 3D observation noise per axis (m)");
  s->add_option("--noise-px", synth->noise_px, "Sigma of the 2D observation noise per axis (px)");
  s->add_option("--duration-s", synth->duration_s, "Duration T of the throw (s)");
  s->add_option("--fps", synth->fps, "Frame rate of every camera (Hz)");
  s->add_flag("--sync", synth->synchronized, "Cameras expose simultaneously (default: out of phase)");
  s->add_option("--occlude", synth->occlude, "No observations in T0,T1 (s)");
  s->add_flag("--images", synth->images, "Also render images/cam<k>/<frame>.png");
  s->add_option("--exposure-s", synth->exposure_s, "Exposure time of rendered images (motion blur)");
  s->callback([synth] { RunBallSynth(*synth, std::cout); });

  auto fit = std::make_shared<BallFitCommandOptions>();
  CLI::App* f = ball->add_subcommand("fit", "Fit scene properties and initial state to observations");
  f->add_option("--observations", fit->observations, "3D observations CSV (t,x,y,z)");
  f->add_option("--observations2d", fit->observations2d, "2D observations CSV (t,u,v)");
  f->add_option("--cameras", fit->cameras, "Cameras JSON (with --observations2d)");
  f->add_option("--camera", fit->camera, "Index of the camera of --observations2d");
  f->add_option("--out", fit->out, "Output FIT.json")->required();
  f->add_option("--scene", fit->scene, "Throw JSON (e.g. groundtruth.json) whose scene properties are known");
  f->add_option("--threads", fit->threads, "Threads (default all; used by --variant parallel)");
  f->add_option("--seed", fit->seed, "DE seed");
  f->add_option("--population", fit->population, "DE population N_H");
  f->add_option("--generations", fit->generations, "DE generations N_G");
  f->add_option("--variant", fit->variant, "DE variant: serial (paper D) or parallel");
  f->add_option("--stages", fit->stages, "Time-continuation stages (1 = plain DE on all data)");
  f->add_option("--refine-simulations", fit->refine_simulations,
                "Simulations of the budget for the Levenberg-Marquardt refinement after DE");
  f->add_option("--restarts", fit->restarts, "Independent runs sharing the budget; the best explanation wins");
  f->add_option("--depth-hops", fit->depth_hops, "2D: refinements from rescaled depths");
  f->add_option("--loss", fit->loss, "Refinement loss: squared or distance");
  f->add_option("--radius-m", fit->radius_m, "Ball radius (m)");
  f->add_option("--mass-kg", fit->mass_kg, "Ball mass (kg)");
  f->add_option("--trajectory-rate-hz", fit->trajectory_rate_hz, "Sampling of the written trajectory");
  f->add_option("--format", fit->format,
                "Layout of --observations: auto (detected), csv, tt3d or spindoe; the real "
                "layouts also choose the real presets (table, priors, spin bound)");
  f->add_option("--table-z-m", fit->table_z_m,
                "Table plane height (m), or auto (from the observed bounces); default: csv 0, "
                "real formats estimated when they bounce");
  f->add_option("--table-xy-m", fit->table_xy_m,
                "Table extent XMIN,XMAX,YMIN,YMAX (m) or none; default: csv none, real formats "
                "an ITTF table centred on the origin, long side along y");
  f->add_option("--magnus-range", fit->magnus_range,
                "K/m range LO,HI (1/rad) or physical (from radius, mass, air density); "
                "default: csv -0.02,0.02 (the paper's), real formats physical");
  f->add_option("--air-density", fit->air_density_kg_m3, "Air density for the Magnus range (kg/m^3)");
  f->add_option("--max-spin-rad-s", fit->max_spin_rad_s, "Spin bound per axis (default: csv 300, real 600)");
  f->add_option("--time-limit-s", fit->time_limit_s,
                "Stop a fit after this many seconds (0: never; default: real 2, csv 10)");
  f->add_option("--priors", fit->priors, "Scene priors: none or table-tennis (default: csv none, real table-tennis)");
  f->callback([fit] { RunBallFit(*fit, std::cout); });

  auto eval = std::make_shared<BallEvalCommandOptions>();
  CLI::App* e = ball->add_subcommand("eval", "Trajectory and spin errors of a fit against ground truth");
  e->add_option("--fit", eval->fit, "FIT.json")->required();
  e->add_option("--groundtruth", eval->groundtruth, "groundtruth.json")->required();
  e->callback([eval] { RunBallEval(*eval, std::cout); });

  auto plot = std::make_shared<BallPlotCommandOptions>();
  CLI::App* p = ball->add_subcommand("plot", "Observed vs fitted trajectory as PNG");
  p->add_option("--fit", plot->fit, "FIT.json")->required();
  p->add_option("--observations", plot->observations, "3D observations CSV");
  p->add_option("--observations2d", plot->observations2d, "2D observations CSV");
  p->add_option("--cameras", plot->cameras, "Cameras JSON");
  p->add_option("--camera", plot->camera, "Camera index of --observations2d");
  p->add_option("--groundtruth", plot->groundtruth, "groundtruth.json to draw too");
  p->add_option("--out", plot->out, "Output PNG")->required();
  p->callback([plot] { RunBallPlot(*plot, std::cout); });

  auto detect = std::make_shared<BallDetectCommandOptions>();
  CLI::App* d = ball->add_subcommand("detect", "Detect the ball in DIR/cam<k>/<frame>.png");
  d->add_option("--images", detect->images, "Image folder")->required();
  d->add_option("--cameras", detect->cameras, "Cameras JSON")->required();
  d->add_option("--out", detect->out_dir, "Output folder for cam<k>.csv, observations3d.csv")->required();
  d->add_option("--hue-lo", detect->hue_lo, "Hue window start (0-179)");
  d->add_option("--hue-hi", detect->hue_hi, "Hue window end (0-179, wraps)");
  d->add_option("--min-saturation", detect->min_saturation, "Minimum saturation (0-255)");
  d->add_option("--min-value", detect->min_value, "Minimum value (0-255)");
  d->add_option("--min-circularity", detect->min_circularity, "Minimum 4 pi A / P^2");
  d->add_option("--min-fill", detect->min_fill, "Minimum area / enclosing circle area");
  d->callback([detect] { RunBallDetect(*detect, std::cout); });

  auto exp = std::make_shared<BallExperimentsOptions>();
  CLI::App* x = ball->add_subcommand("experiments", "Reproduce paper D's experiments");
  x->add_option("--out", exp->out_dir,
                "Output folder (table, runs.csv, PNG plots; default out/ball, the committed ones: --out docs/ball)");
  x->add_option("--repetitions", exp->repetitions, "Repetitions per noise level");
  x->add_option("--seed", exp->seed, "Seed of scenes, throws and noise");
  x->add_option("--threads", exp->threads, "Parallel fits (default all cores)");
  x->add_option("--generations", exp->generations, "DE generations per fit");
  x->add_option("--real", exp->real,
                "Real-data experiments instead: folder with tt3d/ and spindoe/ (e.g. "
                "../shared/realdata/ball)");
  auto parity = std::make_shared<int>(-1);
  x->add_option("--parity", *parity, "--real: only even (0) or odd (1) numbered files");
  x->callback([exp, parity] {
    if (!exp->real.empty()) {
      BallRealExperimentsOptions r;
      r.data_dir = exp->real;
      r.out_dir = exp->out_dir;
      r.threads = exp->threads;
      r.seed = exp->seed;
      r.parity = *parity;
      RunBallRealExperiments(r, std::cout);
    } else {
      RunBallExperiments(*exp, std::cout);
    }
  });
}

}  // namespace mbtrack
