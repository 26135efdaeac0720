#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "mbtrack/apps/selection_bench.h"
#include "mbtrack/core/random.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/synth/sequence_synthesizer.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

// What one frame's selection got right.
struct Outcome {
  bool correct = false;
  int candidates = 0;
  double error_mm = -1;           // palm estimate to the true palm of the matched hand (first hand)
  double centroid_error_mm = -1;  // the same for the candidate's centroid
  double precision = 0;           // of the chosen mask, the share of the hand's pixels
  double recall = 0;              // of the hand, the share in the chosen mask
  double ms = 0;
  std::string chosen;    // what the chosen candidate mostly is (person scenes)
  std::string describe;  // the chosen candidate's features
};

const char* EntityName(SceneEntity e) {
  switch (e) {
    case SceneEntity::kHand:
      return "hand";
    case SceneEntity::kSecondHand:
      return "second_hand";
    case SceneEntity::kForearm:
      return "forearm";
    case SceneEntity::kSleeve:
      return "sleeve";
    case SceneEntity::kHead:
      return "face";
    case SceneEntity::kHair:
      return "hair";
    case SceneEntity::kNeck:
      return "neck";
    case SceneEntity::kTorso:
      return "torso";
    case SceneEntity::kWall:
      return "wall";
    default:
      return "nothing";
  }
}

SkinDetectorOptions SelectionSkinOptions() {
  SkinDetectorOptions d;
  d.keep_largest_blob = false;  // every skin region is a candidate
  d.dilation_radius_px = 0;
  return d;
}

// Scores the candidates of one frame against the true hands: `truth` holds per pixel 0 or the
// hand number (1, 2), `palms` the true palm centres. Each hand must be matched by one of the
// best `palms.size()` candidates.
Outcome Judge(const std::vector<HandCandidate>& candidates, const Image<std::uint8_t>& truth,
              const std::vector<Eigen::Vector3d>& palms, const SelectionBenchOptions& o) {
  Outcome out;
  out.candidates = static_cast<int>(candidates.size());
  const size_t need = palms.size();
  if (candidates.size() < need) {
    out.chosen = candidates.empty() ? "none" : "too_few";
  }
  std::vector<bool> matched(need, false);
  for (size_t c = 0; c < std::min(need, candidates.size()); ++c) {
    const HandCandidate& cand = candidates[c];
    std::vector<std::int64_t> inside(need + 1, 0);
    std::int64_t n = 0;
    for (size_t i = 0; i < cand.mask.pixels().size(); ++i) {
      if (!cand.mask.pixels()[i]) continue;
      ++n;
      const int t = truth.pixels()[i];
      if (t >= 1 && t <= static_cast<int>(need)) ++inside[t];
    }
    int best = 0;
    for (size_t h = 1; h <= need; ++h) {
      if (inside[h] > inside[best] || best == 0) best = static_cast<int>(h);
    }
    std::int64_t hand_pixels = 0;
    for (std::uint8_t t : truth.pixels()) hand_pixels += t == best;
    const double precision = n > 0 ? static_cast<double>(inside[best]) / n : 0;
    const double recall = hand_pixels > 0 ? static_cast<double>(inside[best]) / hand_pixels : 0;
    const double error = (cand.palm_mm - palms[best - 1]).norm();
    if (c == 0) {
      out.error_mm = error;
      out.centroid_error_mm = (cand.centroid_mm - palms[best - 1]).norm();
      out.precision = precision;
      out.recall = recall;
      const Eigen::Vector3d d = cand.palm_mm - palms[best - 1];
      char xyz[64];
      std::snprintf(xyz, sizeof xyz, "palm - truth (%.0f, %.0f, %.0f) mm; ", d.x(), d.y(), d.z());
      out.describe = xyz + cand.Describe();
    }
    if (error <= o.max_error_mm && precision >= o.min_precision) matched[best - 1] = true;
  }
  out.correct = candidates.size() >= need && std::all_of(matched.begin(), matched.end(), [](bool b) { return b; });
  return out;
}

// The majority scene entity of a candidate's mask.
std::string MajorityEntity(const HandCandidate& c, const Image<std::uint8_t>& entities) {
  std::array<int, 256> count{};
  for (size_t i = 0; i < c.mask.pixels().size(); ++i) {
    if (c.mask.pixels()[i]) ++count[entities.pixels()[i]];
  }
  return EntityName(static_cast<SceneEntity>(std::max_element(count.begin(), count.end()) - count.begin()));
}

// Colour with the candidates tinted (best green, others blue) and the true hand's edge in red.
void DumpScene(const std::string& path, Image<Rgb8> rgb, const std::vector<HandCandidate>& candidates,
               const Image<std::uint8_t>& truth) {
  const int w = rgb.width(), h = rgb.height();
  for (size_t c = 0; c < candidates.size(); ++c) {
    for (size_t i = 0; i < rgb.pixels().size(); ++i) {
      if (!candidates[c].mask.pixels()[i]) continue;
      Rgb8& p = rgb.pixels()[i];
      if (c == 0) {
        p = {static_cast<std::uint8_t>(p[0] / 2), static_cast<std::uint8_t>(128 + p[1] / 2),
             static_cast<std::uint8_t>(p[2] / 2)};
      } else {
        p = {static_cast<std::uint8_t>(p[0] / 2), static_cast<std::uint8_t>(p[1] / 2),
             static_cast<std::uint8_t>(128 + p[2] / 2)};
      }
    }
  }
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      if (truth(x, y) && (!truth(x - 1, y) || !truth(x + 1, y) || !truth(x, y - 1) || !truth(x, y + 1))) {
        rgb(x, y) = {255, 0, 0};
      }
    }
  }
  (void)w;
  WriteRgbPng(path, rgb);
}

double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::string SelectionBenchOptions::Validate() const {
  if (scenes < 0 || scenes > 100000) return "--scenes must be in [0, 100000]";
  if (scenes == 0 && real_dirs.empty()) return "give --scenes N > 0 or --real DIR";
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2";
  if (!(max_error_mm > 0) || !(min_precision >= 0 && min_precision <= 1)) return "bad correctness thresholds";
  return selection.Validate();
}

std::string RunSelectionBench(const SelectionBenchOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const SensorPreset sensor = ParseSensorPreset(o.sensor);
  const SkinModel skin_model = DefaultSkinModel();
  const SkinDetectorOptions skin_options = SelectionSkinOptions();
  std::ostringstream report;
  char line[1024];

  // Synthetic person scenes.
  int centroid_within = 0, non_hand_accepted = 0, false_accepts = 0, largest_is_hand = 0;
  int correct = 0, face = 0, none = 0, beside = 0, beside_correct = 0;
  double ms_total = 0, ms_max = 0;
  std::vector<double> errors;
  for (int j = 0; j < o.scenes; ++j) {
    const std::uint64_t seed = o.seed + j;
    Rng rng(seed * 0x9E3779B97F4A7C15ULL + 17);
    SynthOptions s;
    s.seed = seed;
    s.frames = 60;
    s.threads = 1;
    s.hands = o.hands;
    s.motion = DefaultMotion(o.hands);
    s.scene = SynthScene::kPerson;
    s.distance_mm = rng.Uniform(500, 1000);
    s.skin_tone = static_cast<SkinTone>(rng.UniformInt(5));
    s.ApplySensorPreset(sensor);
    const int frame = static_cast<int>(rng.UniformInt(s.frames));
    s.show_hands = !o.no_hands;
    const SequenceSynthesizer synth(s);
    const SynthFrame f = synth.Render(frame);
    const Image<std::uint8_t> skin = DetectSkin(skin_model, f.rgb, skin_options);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<HandCandidate> candidates =
        SelectHandCandidates(f.depth_mm, o.depth_only ? nullptr : &skin, synth.camera(), o.selection);
    const double ms = Milliseconds(start);
    if (o.no_hands) {
      false_accepts += !candidates.empty();
      ms_total += ms;
      ms_max = std::max(ms_max, ms);
      if (!candidates.empty()) {
        report << "FALSE seed " << seed << ": accepted " << MajorityEntity(candidates[0], f.scene_labels) << ": "
               << candidates[0].Describe() << "\n";
      }
      continue;
    }
    {
      // The old rule for comparison: the largest skin blob (what DetectSkin keeps by default).
      HandCandidate largest;
      largest.mask = KeepLargestBlob(skin);
      const std::string e = MajorityEntity(largest, f.scene_labels);
      largest_is_hand += e == "hand" || e == "second_hand";
    }
    std::vector<Eigen::Vector3d> palms;
    for (int h = 0; h < o.hands; ++h) {
      const auto p = synth.params(frame).subspan(h * kHandParams, 3);
      palms.emplace_back(p[0], p[1], p[2]);
    }
    Outcome r = Judge(candidates, f.hand_mask, palms, o);
    if (!candidates.empty()) r.chosen = MajorityEntity(candidates[0], f.scene_labels);
    bool other_accepted = false;  // a face, neck or arm among the accepted candidates
    for (size_t c = 1; c < candidates.size(); ++c) {
      const std::string e = MajorityEntity(candidates[c], f.scene_labels);
      if (e != "hand" && e != "second_hand") {
        other_accepted = true;
        if (o.verbose) report << "  also accepted: " << e << ": " << candidates[c].Describe() << "\n";
      }
    }
    non_hand_accepted += other_accepted;
    correct += r.correct;
    centroid_within +=
        r.precision >= o.min_precision && r.centroid_error_mm >= 0 && r.centroid_error_mm <= o.max_error_mm;
    face += r.chosen == "face" || r.chosen == "neck";
    none += candidates.empty();
    beside += synth.person().beside_face;
    beside_correct += synth.person().beside_face && r.correct;
    ms_total += ms;
    ms_max = std::max(ms_max, ms);
    if (r.error_mm >= 0) errors.push_back(r.error_mm);
    if ((!r.correct || other_accepted) && !o.dump_dir.empty()) {
      fs::create_directories(o.dump_dir);
      DumpScene((fs::path(o.dump_dir) / ("scene_" + std::to_string(seed) + ".png")).string(), f.rgb, candidates,
                f.hand_mask);
    }
    if (!r.correct || o.verbose) {
      std::snprintf(line, sizeof line,
                    "%s seed %llu frame %d (%s, hand at %.0f mm, %s): chose %s, palm error %.0f mm (centroid %.0f), "
                    "precision %.2f, recall %.2f, %d candidates; %s\n",
                    r.correct ? "ok  " : "MISS", static_cast<unsigned long long>(seed), frame,
                    synth.person().beside_face ? "beside the face" : "in front", s.distance_mm,
                    SkinToneName(s.skin_tone), r.chosen.c_str(), r.error_mm, r.centroid_error_mm, r.precision, r.recall,
                    r.candidates, r.describe.c_str());
      report << line;
    }
  }

  // Real frames: every pixel with a label is a hand's (label/ 1 = right, 2 = left hand).
  int real_ok = 0, real_total = 0;
  for (const std::string& dir : o.real_dirs) {
    const SequenceReader reader = SequenceReader::Open(dir, SequenceFormat::kMbtrack);
    const SequenceFrame frame = reader.Read(0);
    const std::vector<PoseRecord> gt = ReadPoseRecords(reader.groundtruth_path());
    if (gt.empty() || gt[0].hands.empty()) throw std::runtime_error(dir + ": no ground truth in the first frame");
    const std::string label_path = SequenceFramePath(dir, "label", reader.first_index());
    const cv::Mat label = cv::imread(label_path, cv::IMREAD_UNCHANGED);
    if (label.empty() || label.type() != CV_8UC1) throw std::runtime_error(label_path + ": no 8-bit label image");
    // Truth: hand number in the ground truth's order (1, 2) per pixel. Real labels: 1 right, 2 left.
    Image<std::uint8_t> truth(label.cols, label.rows, 0);
    std::vector<Eigen::Vector3d> palms;
    for (size_t h = 0; h < gt[0].hands.size(); ++h) {
      const HandPoseRecord& hand = gt[0].hands[h];
      palms.push_back(0.5 * (hand.keypoints_mm[0] + hand.keypoints_mm[9]));  // wrist - middle MCP midpoint
      const int owner = hand.side == Side::kRight ? 1 : 2;
      for (int y = 0; y < label.rows; ++y)
        for (int x = 0; x < label.cols; ++x)
          if (label.at<std::uint8_t>(y, x) == owner) truth(x, y) = static_cast<std::uint8_t>(h + 1);
    }
    Image<std::uint8_t> skin;
    if (!frame.rgb.empty()) skin = DetectSkin(skin_model, frame.rgb, skin_options);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<HandCandidate> candidates = SelectHandCandidates(
        frame.depth_mm, o.depth_only || skin.empty() ? nullptr : &skin, reader.camera(), o.selection);
    const double ms = Milliseconds(start);
    const Outcome r = Judge(candidates, truth, palms, o);
    ++real_total;
    real_ok += r.correct;
    std::snprintf(line, sizeof line,
                  "%s real %s: %zu hand(s), palm error %.0f mm, precision %.2f, recall %.2f, %d candidates, "
                  "%.2f ms; %s\n",
                  r.correct ? "ok  " : "MISS", dir.c_str(), palms.size(), r.error_mm, r.precision, r.recall,
                  r.candidates, ms, r.describe.c_str());
    report << line;
  }

  if (o.scenes > 0 && !o.no_hands) {
    std::sort(errors.begin(), errors.end());
    const auto pct = [&](double q) {
      return errors.empty() ? 0.0 : errors[std::min(errors.size() - 1, static_cast<size_t>(q * errors.size()))];
    };
    std::snprintf(line, sizeof line,
                  "scenes: %d (seeds %llu-%llu, %d hand(s), sensor %s, %s)\n"
                  "hand_beside_face_scenes: %d (%d correct)\n"
                  "face_or_neck_chosen: %d\nno_candidate: %d\n"
                  "scenes_with_a_non_hand_candidate_accepted: %d\n"
                  "palm_error_mm_median: %.1f\npalm_error_mm_p90: %.1f\n"
                  "centroid_correct_pct: %.1f (the centroid instead of the palm estimate)\n"
                  "largest_skin_blob_is_a_hand_pct: %.1f (the old rule, for comparison)\n"
                  "selection_ms_mean: %.2f\nselection_ms_max: %.2f\n",
                  o.scenes, static_cast<unsigned long long>(o.seed),
                  static_cast<unsigned long long>(o.seed + o.scenes - 1), o.hands, o.sensor.c_str(),
                  o.depth_only ? "depth only" : "skin + depth", beside, beside_correct, face, none, non_hand_accepted,
                  pct(0.5), pct(0.9), 100.0 * centroid_within / o.scenes, 100.0 * largest_is_hand / o.scenes,
                  ms_total / o.scenes, ms_max);
    report << line;
  }
  if (real_total > 0) {
    std::snprintf(line, sizeof line, "real_accepted: %d of %d\nreal_accepted_pct: %.1f\n", real_ok, real_total,
                  100.0 * real_ok / real_total);
    report << line;
  }
  if (o.scenes > 0 && o.no_hands) {
    std::snprintf(line, sizeof line, "no_hand_scenes: %d\nselection_ms_mean: %.2f\nno_hand_false_accept_pct: %.1f",
                  o.scenes, ms_total / o.scenes, 100.0 * false_accepts / o.scenes);
    report << line;
  } else if (o.scenes > 0) {
    std::snprintf(line, sizeof line, "selection_correct_pct: %.1f", 100.0 * correct / o.scenes);
    report << line;
  }
  std::string s = report.str();
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

void RegisterSelectionBenchCommand(CLI::App* bench) {
  auto o = std::make_shared<SelectionBenchOptions>();
  auto box = std::make_shared<std::vector<double>>();
  auto nearest = std::make_shared<bool>(false);
  CLI::App* c = bench->add_subcommand("selection", "Hand selection on synthetic person scenes and real frames");
  c->add_option("--scenes", o->scenes, "Random person scenes (0: only --real)");
  c->add_option("--seed", o->seed, "First scene's seed");
  c->add_option("--hands", o->hands, "1, or 2 (both hands must be among the two best candidates)");
  c->add_option("--sensor", o->sensor, "default, kinect1 or clean");
  c->add_flag("--depth-only", o->depth_only, "No skin mask: regions from depth alone");
  c->add_flag("--no-hands", o->no_hands, "Scenes without a hand: count false accepts");
  c->add_option("--real", o->real_dirs, "Sequence folder whose first frame is scored too (repeat)");
  c->add_flag("--verbose", o->verbose, "A line per scene");
  c->add_option("--dump", o->dump_dir, "Write an image of each missed scene into this folder");
  c->add_flag("--keep-rejected", o->selection.keep_rejected, "Return candidates below --min-score too");
  c->add_option("--init-box", *box, "x,y,w,h (pixels): consider only this box")->delimiter(',')->expected(4);
  c->add_flag("--nearest", *nearest, "The nearest accepted candidate first");
  c->add_option("--min-score", o->selection.min_score, "Candidates scoring below are rejected");
  c->callback([o, box, nearest] {
    if (!box->empty()) o->selection.init_box = std::array<double, 4>{(*box)[0], (*box)[1], (*box)[2], (*box)[3]};
    if (*nearest) o->selection.mode = HandSelectionMode::kNearest;
    std::printf("%s\n", RunSelectionBench(*o).c_str());
  });
}

}  // namespace mbtrack
