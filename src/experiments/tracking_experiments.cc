#include "mbtrack/experiments/tracking_experiments.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mbtrack/io/file_output.h"
#include "mbtrack/io/plot.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/synth/sequence_synthesizer.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/two_hand_mode.h"

namespace mbtrack {
namespace {

using Clock = std::chrono::steady_clock;

// A synthesized sequence kept in memory as the tracker sees it: depth, skin map, truth.
struct Sequence {
  Camera camera;
  std::vector<HandModel> models;  // one hand, or left and right
  std::vector<MultiFrame> frames;
  std::vector<std::vector<double>> truth;  // 27 per hand per frame
};

Sequence Synthesize(const SynthOptions& synth_options, bool depth_only) {
  const SequenceSynthesizer synth(synth_options);
  Sequence s{synth.camera(), {synth.models().begin(), synth.models().end()}, {}, {}};
  const SkinModel skin = DefaultSkinModel();
  SkinDetectorOptions detector;  // the raw mask: the segmentation chooses the hands and dilates
  detector.keep_largest_blob = false;
  detector.dilation_radius_px = 0;
  for (int i = 0; i < synth.num_frames(); ++i) {
    SynthFrame f = synth.Render(i);
    s.frames.push_back(
        DepthFrame(std::move(f.depth_mm), depth_only ? Image<std::uint8_t>() : DetectSkin(skin, f.rgb, detector)));
    s.truth.emplace_back(synth.params(i).begin(), synth.params(i).end());
  }
  return s;
}

// Mean keypoint error over the hands of one frame, mm.
double KeypointError(const Sequence& s, int frame, int hand, std::span<const Eigen::Vector3d> keypoints) {
  const auto gt =
      s.models[hand].Keypoints(std::span<const double>(s.truth[frame]).subspan(hand * kHandParams, kHandParams));
  double e = 0;
  for (int k = 0; k < kHandKeypoints; ++k) e += (keypoints[k] - gt[k]).norm();
  return e / kHandKeypoints;
}

struct RunResult {
  double mean_error_mm = 0;  // over frames and hands; no pose counts kNoPoseErrorMm
  double seconds = 0;        // inside the tracker(s)
  int frames = 0;
};
constexpr double kNoPoseErrorMm = 100.0;

// How two hands are tracked: attachment C's joint model, or the baseline of two independent
// single-hand trackers (each sees the whole observation and explains it with one hand).
struct TwoHandMethod {
  bool independent = false;
  double collision_weight = TwoHandTrackerOptions{}.collision_weight;
};

// Tracks a sequence from its ground-truth first pose.
RunResult TrackSequence(const Sequence& s, const HandTrackerOptions& options, int threads,
                        const TwoHandMethod& mode = {}) {
  RunResult r;
  double sum = 0;
  const int hands = static_cast<int>(s.models.size());
  auto timed = [&](auto&& fn) {
    const auto t0 = Clock::now();
    fn();
    r.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (hands == 2 && !mode.independent) {
    TwoHandTrackerOptions t;
    t.search = options;
    t.collision_weight = mode.collision_weight;
    Tracker tracker(std::make_unique<TwoHandMode>(s.camera, s.models[0], s.models[1], t, threads));
    tracker.SetPose(s.truth[0]);
    for (size_t i = 1; i < s.frames.size(); ++i) {
      TrackResult res;
      timed([&] { res = tracker.Track(s.frames[i]); });
      for (int h = 0; h < 2; ++h) {
        sum += res.parts[h].has_pose ? KeypointError(s, i, h, res.parts[h].keypoints_mm) : kNoPoseErrorMm;
      }
      ++r.frames;
    }
  } else {
    std::vector<Tracker> trackers;
    for (int h = 0; h < hands; ++h) {
      trackers.emplace_back(std::make_unique<HandMode>(s.camera, s.models[h], options, threads));
      trackers.back().SetPose(std::span<const double>(s.truth[0]).subspan(h * kHandParams, kHandParams));
    }
    for (size_t i = 1; i < s.frames.size(); ++i) {
      for (int h = 0; h < hands; ++h) {
        TrackResult res;
        timed([&] { res = trackers[h].Track(s.frames[i]); });
        sum += res.has_pose() ? KeypointError(s, i, h, res.parts[0].keypoints_mm) : kNoPoseErrorMm;
      }
      ++r.frames;
    }
  }
  r.mean_error_mm = sum / std::max(r.frames * hands, 1);
  return r;
}

// The search settings of the experiments: attachment B's for one hand, C's for two.
HandTrackerOptions DefaultSearch(int hands) {
  return hands == 2 ? TwoHandTrackerOptions{}.search : HandTrackerOptions{};
}

std::string BudgetName(int hands) {
  const HandTrackerOptions o = DefaultSearch(hands);
  return std::to_string(o.particles) + " x " + std::to_string(o.generations);
}

SynthOptions BaseSynth(const TrackingExperimentOptions& o, int repetition) {
  SynthOptions s;
  s.frames = o.frames;
  s.hands = o.hands;
  s.motion = DefaultMotion(o.hands);
  if (o.hands == 2) s.distance_mm = 600;  // the default two-hand sequence
  s.seed = 1 + repetition;
  s.write_masks = false;
  s.threads = o.threads;
  return s;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

PlotSeries Series(const std::string& label, std::vector<double> x, std::vector<double> y, int colour) {
  static const unsigned char kColours[6][3] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                               {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
  PlotSeries s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.r = kColours[colour % 6][0];
  s.g = kColours[colour % 6][1];
  s.b = kColours[colour % 6][2];
  return s;
}

class Report {
 public:
  explicit Report(const TrackingExperimentOptions& o) : o_(o) {}
  void Line(const std::string& s) {
    text_ << s << "\n";
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  }
  std::string str() const { return text_.str(); }
  std::string Path(const std::string& name) const { return (std::filesystem::path(o_.out_dir) / name).string(); }

 private:
  const TrackingExperimentOptions& o_;
  std::ostringstream text_;
};

void Budget(const TrackingExperimentOptions& o, Report* rep) {
  const std::vector<int> particles =
      o.hands == 2 ? std::vector<int>{16, 32, 64, 128} : std::vector<int>{8, 16, 32, 64, 128};
  const std::vector<int> generations =
      o.hands == 2 ? std::vector<int>{10, 20, 30, 45, 60} : std::vector<int>{5, 10, 15, 20, 25, 30, 40, 50};
  std::vector<Sequence> seqs;
  for (int r = 0; r < o.repetitions; ++r) seqs.push_back(Synthesize(BaseSynth(o, r), o.depth_only));
  rep->Line("### Error against PSO budget (" + std::to_string(BaseSynth(o, 0).distance_mm / 1000).substr(0, 3) +
            " m, noise-free, median over sequences, mm)\n");
  std::string header = "| particles \\ generations |", rule = "|---|";
  for (int g : generations) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on " " + std::string here.
    header += " ";
    header += std::to_string(g);
    header += " |";
    rule += "---|";
  }
  rep->Line(header);
  rep->Line(rule);
  PlotPanel panel{"Error against PSO budget", "generations", "median mean keypoint error (mm)", {}};
  for (size_t pi = 0; pi < particles.size(); ++pi) {
    std::string row = "| " + std::to_string(particles[pi]) + " |";
    std::vector<double> xs, ys;
    for (int g : generations) {
      HandTrackerOptions t = DefaultSearch(o.hands);
      t.particles = particles[pi];
      t.generations = g;
      std::vector<double> errors;
      for (const Sequence& s : seqs) errors.push_back(TrackSequence(s, t, o.threads).mean_error_mm);
      char cell[32];
      std::snprintf(cell, sizeof cell, " %.1f |", Median(errors));
      row += cell;
      xs.push_back(g);
      ys.push_back(Median(errors));
    }
    rep->Line(row);
    panel.series.push_back(Series(std::to_string(particles[pi]) + " particles", xs, ys, pi));
  }
  WritePlotPng(rep->Path("budget.png"), {{panel}});
  rep->Line("\n![budget](budget.png)\n");
}

// A one-parameter sweep: label, values, how to set up the synthetic sequence for a value.
void Sweep(const TrackingExperimentOptions& o, Report* rep, const std::string& title, const std::string& unit,
           const std::vector<double>& values, const std::function<void(double, SynthOptions*)>& setup,
           const std::string& file) {
  rep->Line("### " + title + " (" + BudgetName(o.hands) + ", " + std::to_string(o.repetitions) + " sequences of " +
            std::to_string(o.frames) + " frames)\n");
  rep->Line("| " + unit + " | mean keypoint error (mm) | median over sequences (mm) | frames/s |");
  rep->Line("|---|---|---|---|");
  std::vector<double> xs, ys;
  for (double v : values) {
    std::vector<double> errors;
    double seconds = 0;
    int frames = 0;
    for (int r = 0; r < o.repetitions; ++r) {
      SynthOptions s = BaseSynth(o, r);
      setup(v, &s);
      const RunResult res = TrackSequence(Synthesize(s, o.depth_only), DefaultSearch(o.hands), o.threads);
      errors.push_back(res.mean_error_mm);
      seconds += res.seconds;
      frames += res.frames;
    }
    char line[160];
    std::snprintf(line, sizeof line, "| %g | %.1f | %.1f | %.1f |", v, Mean(errors), Median(errors),
                  frames / std::max(seconds, 1e-9));
    rep->Line(line);
    xs.push_back(v);
    ys.push_back(Mean(errors));
  }
  PlotPanel panel{title, unit, "mean keypoint error (mm)", {Series(BudgetName(o.hands), xs, ys, 0)}};
  WritePlotPng(rep->Path(file), {{panel}});
  rep->Line("\n![" + file + "](" + file + ")\n");
}

void Noise(const TrackingExperimentOptions& o, Report* rep) {
  const double sigmas[] = {0, 5, 10, 15, 20};
  const double flips[] = {0, 10, 20};
  rep->Line("### Error against depth noise and skin-label flips (1 m, mean keypoint error, mm)\n");
  rep->Line("| depth noise sigma (mm) | 0% flips | 10% flips | 20% flips |");
  rep->Line("|---|---|---|---|");
  PlotPanel panel{"Error against noise (1 m)", "depth noise sigma (mm)", "mean keypoint error (mm)", {}};
  std::vector<std::vector<double>> curves(std::size(flips));
  for (double sigma : sigmas) {
    std::string row = "| " + std::to_string(static_cast<int>(sigma)) + " |";
    for (size_t fi = 0; fi < std::size(flips); ++fi) {
      std::vector<double> errors;
      for (int r = 0; r < o.repetitions; ++r) {
        SynthOptions s = BaseSynth(o, r);
        s.distance_mm = 1000;
        s.depth_noise_mm = sigma;
        s.skin_flip_pct = flips[fi];
        errors.push_back(TrackSequence(Synthesize(s, o.depth_only), DefaultSearch(o.hands), o.threads).mean_error_mm);
      }
      char cell[32];
      std::snprintf(cell, sizeof cell, " %.1f |", Mean(errors));
      row += cell;
      curves[fi].push_back(Mean(errors));
    }
    rep->Line(row);
  }
  for (size_t fi = 0; fi < std::size(flips); ++fi) {
    panel.series.push_back(Series(std::to_string(static_cast<int>(flips[fi])) + "% skin flips",
                                  {std::begin(sigmas), std::end(sigmas)}, curves[fi], fi));
  }
  WritePlotPng(rep->Path("noise.png"), {{panel}});
  rep->Line("\n![noise](noise.png)\n");
}

void Viewpoint(const TrackingExperimentOptions& o, Report* rep) {
  // Eight cameras on the hemisphere in front of the hand.
  const double views[8][2] = {{0, 0}, {45, 0}, {-45, 0}, {0, 45}, {0, -30}, {45, 30}, {-45, 30}, {90, 20}};
  rep->Line("### Error against viewpoint (" + std::to_string(BaseSynth(o, 0).distance_mm / 1000).substr(0, 3) + " m, " +
            BudgetName(o.hands) + ")\n");
  rep->Line("| azimuth, elevation (deg) | mean keypoint error (mm) |");
  rep->Line("|---|---|");
  std::vector<double> xs, ys;
  for (int v = 0; v < 8; ++v) {
    std::vector<double> errors;
    for (int r = 0; r < o.repetitions; ++r) {
      SynthOptions s = BaseSynth(o, r);
      s.view_azimuth_deg = views[v][0];
      s.view_elevation_deg = views[v][1];
      errors.push_back(TrackSequence(Synthesize(s, o.depth_only), DefaultSearch(o.hands), o.threads).mean_error_mm);
    }
    char line[96];
    std::snprintf(line, sizeof line, "| %g, %g | %.1f |", views[v][0], views[v][1], Mean(errors));
    rep->Line(line);
    xs.push_back(v + 1);
    ys.push_back(Mean(errors));
  }
  PlotSeries s = Series(BudgetName(o.hands), xs, ys, 0);
  s.line = false;
  WritePlotPng(rep->Path("viewpoint.png"),
               {{PlotPanel{"Error against viewpoint", "view (see table)", "mean keypoint error (mm)", {s}}}});
  rep->Line("\n![viewpoint](viewpoint.png)\n");
}

void Init(const TrackingExperimentOptions& o, Report* rep) {
  // Single-frame pose estimation on frames spread over the sequences (paper: 74% within 40 mm).
  std::vector<double> errors;
  double seconds = 0;
  for (int r = 0; r < o.repetitions; ++r) {
    const Sequence s = Synthesize(BaseSynth(o, r), o.depth_only);
    for (size_t i = 0; i < s.frames.size(); i += std::max<size_t>(1, s.frames.size() / 10)) {
      const auto t0 = Clock::now();
      if (o.hands == 2) {
        Tracker tracker(
            std::make_unique<TwoHandMode>(s.camera, s.models[0], s.models[1], TwoHandTrackerOptions{}, o.threads));
        const TrackResult t = tracker.Track(s.frames[i]);
        double e = 0;
        for (int h = 0; h < 2; ++h)
          e += t.parts[h].has_pose ? KeypointError(s, i, h, t.parts[h].keypoints_mm) : kNoPoseErrorMm;
        errors.push_back(e / 2);
      } else {
        Tracker tracker(std::make_unique<HandMode>(s.camera, s.models[0], HandTrackerOptions{}, o.threads));
        const TrackResult t = tracker.Track(s.frames[i]);
        errors.push_back(t.has_pose() ? KeypointError(s, i, 0, t.parts[0].keypoints_mm) : kNoPoseErrorMm);
      }
      seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    }
  }
  const double bins[] = {10, 20, 40, 80, 1e9};
  rep->Line("### Single-frame initialization (" + std::to_string(errors.size()) + " frames)\n");
  rep->Line("| mean keypoint error | fraction of frames |");
  rep->Line("|---|---|");
  double lo = 0;
  std::vector<double> xs, ys;
  for (double hi : bins) {
    int n = 0;
    for (double e : errors) n += e >= lo && e < hi;
    char line[96];
    std::snprintf(line, sizeof line, "| %s | %.0f%% |",
                  hi > 1e8 ? (">= " + std::to_string(int(lo)) + " mm").c_str()
                           : (std::to_string(int(lo)) + "-" + std::to_string(int(hi)) + " mm").c_str(),
                  100.0 * n / errors.size());
    rep->Line(line);
    xs.push_back(std::min(hi, 160.0));
    ys.push_back(100.0 * n / errors.size());
    lo = hi;
  }
  int within = 0;
  for (double e : errors) within += e < 40;
  char line[160];
  std::snprintf(line, sizeof line, "\nwithin 40 mm: %.0f%%%s; %.2f s per initialization\n",
                100.0 * within / errors.size(), o.hands == 1 ? " (paper B: 74%)" : "", seconds / errors.size());
  rep->Line(line);
  PlotSeries s = Series("initializations", xs, ys, 0);
  s.line = false;
  WritePlotPng(rep->Path("init.png"),
               {{PlotPanel{"Single-frame initialization", "error bin upper edge (mm)", "% of frames", {s}}}});
  rep->Line("![init](init.png)\n");
}

// Two hands: what the joint model buys over two independent single-hand trackers (paper C:
// 145 mm for those), and whether a collision-sphere term between the hands helps.
void Models(const TrackingExperimentOptions& o, Report* rep, bool baseline) {
  struct Variant {
    std::string name;
    TwoHandMethod mode;
  };
  std::vector<Variant> variants;
  if (baseline) {
    variants = {{"joint 54-D model + collision term (default)", {}},
                {"joint 54-D model, no collision term (attachment C)", {false, 0.0}},
                {"two independent single-hand trackers", {true, 0.0}}};
    rep->Line("### Joint model against two independent single-hand trackers (" + std::to_string(o.repetitions) +
              " sequences of " + std::to_string(o.frames) + " frames, " + BudgetName(2) +
              " per frame for the joint model, " + BudgetName(2) + " per hand for the baseline)\n");
  } else {
    for (double w : {0.0, 0.003, 0.01, 0.03, 0.1}) {
      char name[64];
      std::snprintf(name, sizeof name, "collision weight %g /mm", w);
      variants.push_back({name, {false, w}});
    }
    rep->Line("### Collision-sphere term between the hands (" + std::to_string(o.repetitions) + " sequences of " +
              std::to_string(o.frames) + " frames, " + BudgetName(2) + ")\n");
  }
  rep->Line("| tracker | mean keypoint error (mm) | median over sequences (mm) | worst sequence (mm) | frames/s |");
  rep->Line("|---|---|---|---|---|");
  std::vector<Sequence> seqs;
  for (int r = 0; r < o.repetitions; ++r) seqs.push_back(Synthesize(BaseSynth(o, r), o.depth_only));
  std::vector<double> xs, ys;
  for (size_t v = 0; v < variants.size(); ++v) {
    std::vector<double> errors;
    double seconds = 0;
    int frames = 0;
    for (const Sequence& s : seqs) {
      const RunResult res = TrackSequence(s, DefaultSearch(2), o.threads, variants[v].mode);
      errors.push_back(res.mean_error_mm);
      seconds += res.seconds;
      frames += res.frames;
    }
    char line[200];
    std::snprintf(line, sizeof line, "| %s | %.1f | %.1f | %.1f | %.1f |", variants[v].name.c_str(), Mean(errors),
                  Median(errors), *std::max_element(errors.begin(), errors.end()), frames / std::max(seconds, 1e-9));
    rep->Line(line);
    xs.push_back(baseline ? v + 1.0 : variants[v].mode.collision_weight);
    ys.push_back(Mean(errors));
  }
  const std::string file = baseline ? "baseline.png" : "collision.png";
  PlotSeries series = Series(BudgetName(2), xs, ys, 0);
  series.line = !baseline;
  WritePlotPng(rep->Path(file), {{PlotPanel{baseline ? "Joint (1, 2) vs independent (3) trackers" : "Collision term",
                                            baseline ? "tracker (see table)" : "collision weight (1/mm)",
                                            "mean keypoint error (mm)",
                                            {series}}}});
  rep->Line("\n![" + file + "](" + file + ")\n");
}

}  // namespace

std::string TrackingExperimentOptions::Validate() const {
  static const char* const kNames[] = {"all",       "budget", "distance", "noise",
                                       "viewpoint", "init",   "baseline", "collision"};
  if (std::find(std::begin(kNames), std::end(kNames), experiment) == std::end(kNames)) {
    return "--experiment must be all, budget, distance, noise, viewpoint, init, baseline or collision";
  }
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2";
  if (hands == 1 && (experiment == "baseline" || experiment == "collision")) {
    return "--experiment " + experiment + " needs --hands 2";
  }
  if (frames < 2 || frames > 10000) return "--frames must be in [2, 10000]";
  if (repetitions < 1 || repetitions > 100) return "--repetitions must be in [1, 100]";
  if (threads < 0) return "--threads must be >= 0";
  return {};
}

std::string RunTrackingExperiments(const TrackingExperimentOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  std::filesystem::create_directories(o.out_dir);
  Report rep(o);
  const auto start = Clock::now();
  auto want = [&](const char* name) { return o.experiment == "all" || o.experiment == name; };
  if (want("budget")) Budget(o, &rep);
  if (want("distance")) {
    Sweep(
        o, &rep, "Error against distance", "distance (mm)", {500, 1000, 1500, 2000, 2500},
        [](double v, SynthOptions* s) { s->distance_mm = v; }, "distance.png");
  }
  if (want("noise")) Noise(o, &rep);
  if (want("viewpoint")) Viewpoint(o, &rep);
  if (want("init")) Init(o, &rep);
  if (o.hands == 2 && want("baseline")) Models(o, &rep, true);
  if (o.hands == 2 && want("collision")) Models(o, &rep, false);
  char line[96];
  std::snprintf(line, sizeof line, "run time: %.0f s", std::chrono::duration<double>(Clock::now() - start).count());
  rep.Line(line);
  WriteTextFile(rep.Path("results.md"), rep.str());
  return rep.str();
}

}  // namespace mbtrack
