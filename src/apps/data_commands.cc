#include "mbtrack/apps/data_commands.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mbtrack/apps/cli.h"
#include "mbtrack/eval/evaluation.h"
#include "mbtrack/eval/object_evaluation.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/io/skin_model_io.h"
#include "mbtrack/synth/hand_object_synth.h"

namespace mbtrack {

void ParseView(const std::string& text, SynthOptions* options) {
  const size_t comma = text.find(',');
  double az = 0, el = 0;
  bool ok = comma != std::string::npos;
  if (ok) {
    try {
      size_t used_az = 0, used_el = 0;
      az = std::stod(text.substr(0, comma), &used_az);
      el = std::stod(text.substr(comma + 1), &used_el);
      ok = used_az == comma && used_el == text.size() - comma - 1 && std::isfinite(az) && std::isfinite(el);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) throw std::invalid_argument("--view must be AZ,EL in degrees (e.g. 45,30), got \"" + text + "\"");
  options->view_azimuth_deg = az;
  options->view_elevation_deg = el;
}

std::vector<double> ParseSizeList(const std::string& text) {
  std::vector<double> sizes;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0;
    size_t used = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v) || v <= 0) {
      throw std::invalid_argument("--object-size must be positive numbers in mm like 60,80,100, got \"" + text + "\"");
    }
    sizes.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return sizes;
}

namespace {

std::string RunHandObjectSynth(const SynthCommandOptions& c) {
  HandObjectSynthOptions o;
  o.shape = ParseObjectShape(c.object);
  if (!c.object_size.empty()) o.size_mm = ParseSizeList(c.object_size);
  o.views = c.views;
  o.frames = c.synth.frames;
  o.seed = c.synth.seed;
  o.side = ParseSideName(c.side, "--side");
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  return WriteHandObjectSequence(c.out_dir, o).Report();
}

}  // namespace

std::string RunSynth(const SynthCommandOptions& c) {
  if (c.out_dir.empty()) throw std::invalid_argument("--out is required");
  if (!c.object.empty()) return RunHandObjectSynth(c);
  if (!c.object_size.empty() || c.views_given) {
    throw std::invalid_argument("--object-size and --views need --object (a multi-view hand-object sequence)");
  }
  SynthOptions o = c.synth;
  o.motion = c.motion.empty() ? DefaultMotion(o.hands) : ParseHandMotion(c.motion);
  if (!c.view.empty()) ParseView(c.view, &o);
  if (c.side == "right" || c.side == "left") {
    o.side = c.side == "right" ? Side::kRight : Side::kLeft;
  } else {
    throw std::invalid_argument("--side must be right or left, got \"" + c.side + "\"");
  }
  o.skin_tone = ParseSkinTone(c.skin_tone);
  o.scene = ParseSynthScene(c.scene);
  const SensorPreset sensor = ParseSensorPreset(c.sensor);
  if (c.clean && sensor != SensorPreset::kDefault && sensor != SensorPreset::kClean) {
    throw std::invalid_argument("--clean contradicts --sensor " + c.sensor);
  }
  if (sensor != SensorPreset::kDefault) {
    o.ApplySensorPreset(sensor);
    if (c.depth_noise_given) o.depth_noise_mm = c.synth.depth_noise_mm;
    if (c.dropout_given) o.dropout_pct = c.synth.dropout_pct;
  }
  if (c.clean) o.DisableSensorEffects();
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  return WriteSynthSequence(c.out_dir, o).Report();
}

std::string RunEval(const EvalCommandOptions& o) {
  const std::vector<PoseRecord> estimates = ReadPoseRecords(o.poses_path);
  const std::vector<PoseRecord> truth = ReadPoseRecords(o.groundtruth_path);
  bool has_hands = false, has_objects = false;
  for (const PoseRecord& r : truth) {
    has_hands = has_hands || !r.hands.empty();
    has_objects = has_objects || !r.objects.empty();
  }
  EvaluationSummary s;
  std::string object_report;
  try {
    if (has_objects) object_report = EvaluateObjects(estimates, truth).Report();
    if (has_objects && !has_hands) return object_report;  // objects alone
    s = Evaluate(estimates, truth);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.groundtruth_path + ": " + e.what());
  }
  if (!o.per_frame_csv.empty()) {
    std::ostringstream csv;
    csv << "frame,failed,mean_mm,max_mm\n";
    for (const FrameError& f : s.frames) {
      csv << f.frame << "," << (f.failed ? 1 : 0) << "," << f.mean_mm << "," << f.max_mm << "\n";
    }
    WriteTextFile(o.per_frame_csv, csv.str());
  }
  return object_report.empty() ? s.Report() : s.Report() + "\n" + object_report;
}

std::string RunSkinTrain(const SkinTrainCommandOptions& o) {
  if (o.out_path.empty()) throw std::invalid_argument("--out is required");
  if (auto msg = o.train.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  std::ostringstream summary;
  if (o.prior_only) {
    if (!o.images.empty() || !o.masks.empty()) {
      throw std::invalid_argument("--prior-only takes no --image or --mask");
    }
    const double prior = o.train.skin_prior > 0 ? o.train.skin_prior : kDefaultSkinPrior;
    WriteSkinModel(o.out_path, SkinModel(PublishedSkinPriorHistograms(o.train.bins), prior));
    summary << "wrote the published-prior skin model (" << o.train.bins << "x" << o.train.bins
            << " bins, P(skin) = " << prior << ") to " << o.out_path;
    return summary.str();
  }
  if (o.images.empty()) throw std::invalid_argument("give --image and --mask pairs, or --prior-only");
  if (o.images.size() != o.masks.size()) {
    throw std::invalid_argument("need one --mask per --image, got " + std::to_string(o.images.size()) + " images and " +
                                std::to_string(o.masks.size()) + " masks");
  }
  std::vector<Image<Rgb8>> images;
  std::vector<Image<std::uint8_t>> masks;
  std::int64_t skin = 0, total = 0;
  for (size_t i = 0; i < o.images.size(); ++i) {
    images.push_back(ReadRgbPng(o.images[i]));
    masks.push_back(ReadMaskPng(o.masks[i]));
    if (images.back().width() != masks.back().width() || images.back().height() != masks.back().height()) {
      throw std::runtime_error(o.masks[i] + ": mask is " + std::to_string(masks.back().width()) + "x" +
                               std::to_string(masks.back().height()) + ", its image " + o.images[i] + " is " +
                               std::to_string(images.back().width()) + "x" + std::to_string(images.back().height()));
    }
    for (std::uint8_t m : masks.back().pixels()) skin += m != 0;
    total += static_cast<std::int64_t>(masks.back().pixels().size());
  }
  const SkinModel model = TrainSkinModel(images, masks, o.train);
  WriteSkinModel(o.out_path, model);
  summary << "trained on " << images.size() << " image(s), " << total << " pixels (" << skin
          << " skin); P(skin) = " << model.skin_prior() << "; wrote " << o.out_path;
  return summary.str();
}

std::string RunSkinDetect(const SkinDetectCommandOptions& o) {
  if (o.out_path.empty()) throw std::invalid_argument("--out is required");
  if (auto msg = o.detector.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const SkinModel model = o.model_path.empty() ? DefaultSkinModel() : ReadSkinModel(o.model_path);
  const Image<Rgb8> image = ReadRgbPng(o.image_path);
  const Image<std::uint8_t> mask = DetectSkin(model, image, o.detector);
  WriteMaskPng(o.out_path, mask);
  std::int64_t n = 0;
  for (std::uint8_t m : mask.pixels()) n += m != 0;
  std::ostringstream s;
  s << "skin_pixels: " << n;
  if (!o.truth_path.empty()) {
    const Image<std::uint8_t> truth = ReadMaskPng(o.truth_path);
    if (truth.width() != mask.width() || truth.height() != mask.height()) {
      throw std::runtime_error(o.truth_path + ": the true mask's size differs from " + o.image_path);
    }
    const MaskAgreement a = CompareMasks(mask, truth);
    char buf[128];
    std::snprintf(buf, sizeof buf, "\nprecision: %.4f\nrecall: %.4f", a.precision(), a.recall());
    s << buf;
  }
  return s.str();
}

void RegisterDataCommands(CLI::App* app) {
  auto synth = std::make_shared<SynthCommandOptions>();
  CLI::App* s = app->add_subcommand("synth", "Synthesize an RGB-D sequence of one or two hands with ground truth");
  s->add_option("--out", synth->out_dir, "Output sequence folder")->required();
  s->add_option("--frames", synth->synth.frames, "Number of frames (30 per second)");
  s->add_option("--seed", synth->synth.seed, "Random seed (motion and noise)");
  s->add_option("--distance-mm", synth->synth.distance_mm, "Mean camera-to-palm distance (mm)");
  s->add_option("--depth-noise-mm", synth->synth.depth_noise_mm, "Gaussian depth noise sigma (mm)");
  s->add_option("--skin-flip-pct", synth->synth.skin_flip_pct, "Percentage of pixels with flipped skin label");
  s->add_option("--hands", synth->synth.hands, "1, or 2: a left and a right hand interacting");
  s->add_option("--motion", synth->motion,
                "One hand: waving, palm_rotation, fingers, grasp or everyday (default); two hands: crossing, "
                "one_in_front, clasping, interleaved_fingers, palm_touch or interaction (default)");
  s->add_option("--view", synth->view, "Camera position AZ,EL in degrees on the sphere around the hand");
  s->add_option("--side", synth->side, "right or left hand (one hand)");
  s->add_option("--skin-tone", synth->skin_tone, "light, medium, tan, brown or dark");
  s->add_option("--scene", synth->scene,
                "wall_desk, none (only the hand) or person (face, torso, arms; the hand in front or beside)");
  s->add_option("--dropout-pct", synth->synth.dropout_pct, "Random depth dropouts (percent of pixels)");
  s->add_flag("--clean", synth->clean, "No quantisation, shadows, silhouette band or dropouts");
  s->add_flag("!--no-hands", synth->synth.show_hands,
              "Draw no hand (a person's arms hang down): ground truth says no_hand, e.g. for a face-only check");
  s->add_option("--sensor", synth->sensor,
                "default, kinect1 (Kinect v1: noise, silhouette/grazing/hole losses) or clean (= --clean); "
                "--depth-noise-mm and --dropout-pct override the preset's");
  s->add_option("--threads", synth->synth.threads, "Threads (0 = all cores)");
  s->add_option("--object", synth->object,
                "cuboid, ellipsoid or cylinder: a multi-view sequence of the hand holding and moving it "
                "(with --frames, --seed, --side, --views, --object-size)");
  s->add_option("--object-size", synth->object_size,
                "Object sizes in mm: cuboid edges a,b,c; ellipsoid radii a,b,c; cylinder radius,height");
  s->add_option("--views", synth->views, "Cameras on the ring around the object (with --object; default 8)");
  s->callback([synth, s] {
    synth->views_given = s->count("--views") > 0;
    synth->depth_noise_given = s->count("--depth-noise-mm") > 0;
    synth->dropout_given = s->count("--dropout-pct") > 0;
    std::printf("%s\n", RunSynth(*synth).c_str());
  });

  auto eval = std::make_shared<EvalCommandOptions>();
  CLI::App* e = app->add_subcommand("eval", "Keypoint errors of pose estimates against ground truth");
  e->add_option("--poses", eval->poses_path, "Estimated poses (JSON lines)")->required();
  e->add_option("--groundtruth", eval->groundtruth_path, "Ground truth (JSON lines)")->required();
  e->add_option("--per-frame", eval->per_frame_csv, "Write per-frame errors to this CSV");
  e->callback([eval] { std::printf("%s\n", RunEval(*eval).c_str()); });

  CLI::App* skin = app->add_subcommand("skin", "Skin-colour models");
  skin->require_subcommand(1);
  auto train = std::make_shared<SkinTrainCommandOptions>();
  CLI::App* t = skin->add_subcommand("train", "Train a skin model from images and binary masks");
  t->add_option("--image", train->images, "Colour PNG (repeat, one per --mask)");
  t->add_option("--mask", train->masks, "Binary PNG, white = skin (repeat)");
  t->add_option("--out", train->out_path, "Output model JSON")->required();
  t->add_option("--bins", train->train.bins, "Histogram bins per chrominance axis");
  t->add_option("--blur", train->train.blur_sigma_bins, "Gaussian blur of the histograms (bins)");
  t->add_option("--prior", train->train.skin_prior, "P(skin) (default: fraction of skin pixels)");
  t->add_option("--with-prior", train->train.prior_pseudo_pixels, "Add the published prior as this many pseudo-pixels");
  t->add_flag("--prior-only", train->prior_only, "Write the published-prior model (no images)");
  t->callback([train] { std::printf("%s\n", RunSkinTrain(*train).c_str()); });

  auto detect = std::make_shared<SkinDetectCommandOptions>();
  CLI::App* d = skin->add_subcommand("detect", "Detect skin in a colour image");
  d->add_option("--image", detect->image_path, "Colour PNG")->required();
  d->add_option("--out", detect->out_path, "Output mask PNG")->required();
  d->add_option("--model", detect->model_path, "Skin model JSON (default: the built-in model)");
  d->add_option("--truth", detect->truth_path, "True mask PNG: print precision and recall");
  d->add_option("--t-max", detect->detector.t_max, "P(skin) of seed pixels");
  d->add_option("--t-min", detect->detector.t_min, "P(skin) regions grow over");
  d->add_option("--dilate", detect->detector.dilation_radius_px, "Disc radius of the dilation (px)");
  d->add_flag("!--all-blobs", detect->detector.keep_largest_blob, "Keep every blob, not only the largest");
  d->callback([detect] { std::printf("%s\n", RunSkinDetect(*detect).c_str()); });
}

}  // namespace mbtrack
