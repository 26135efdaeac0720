// The sequence synthesizer: options, the static scene, per-frame rendering through the scene
// and the sensor model, and writing a sequence.
#include "mbtrack/synth/sequence_synthesizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "mbtrack/core/parallel.h"
#include "mbtrack/core/random.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/render/tile_renderer.h"
#include "synth_internal.h"

namespace mbtrack {
using namespace synth_internal;
namespace {

namespace fs = std::filesystem;

// An 8-bit single-channel PNG of the values themselves (the label/ images).
void WriteLabelValuesPng(const std::string& path, const Image<std::uint8_t>& values) {
  const cv::Mat m(values.height(), values.width(), CV_8UC1, const_cast<std::uint8_t*>(values.row(0)));
  std::vector<std::uint8_t> png;
  try {
    if (!cv::imencode(".png", m, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) png.clear();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
  }
  if (png.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  WritePngBytes(path, png);
}

}  // namespace

std::string SynthOptions::Validate() const {
  if (frames < 1 || frames > 100000) return "--frames must be in [1, 100000]";
  if (!(fps > 0 && fps <= 1000)) return "fps must be in (0, 1000]";
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2, got " + std::to_string(hands);
  if (hands == 1 && IsTwoHandMotion(motion)) {
    return std::string("--motion ") + HandMotionName(motion) + " moves two hands: give --hands 2";
  }
  if (hands == 2 && !IsTwoHandMotion(motion)) {
    return std::string("--motion ") + HandMotionName(motion) +
           " moves one hand; with --hands 2 use crossing, one_in_front, clasping, interleaved_fingers, "
           "palm_touch or interaction";
  }
  if (!(distance_mm >= 300 && distance_mm <= 5000)) {
    return "--distance-mm must be in [300, 5000] (the paper: 500 to 2500)";
  }
  if (!(std::abs(view_azimuth_deg) <= 180)) return "--view azimuth must be in [-180, 180] degrees";
  if (!(std::abs(view_elevation_deg) <= 89)) return "--view elevation must be in [-89, 89] degrees";
  if (auto msg = intrinsics.Validate(); !msg.empty()) return msg;
  if (!(depth_noise_mm >= 0 && depth_noise_mm <= 500)) return "--depth-noise-mm must be in [0, 500]";
  if (!(skin_flip_pct >= 0 && skin_flip_pct <= 100)) return "--skin-flip-pct must be in [0, 100]";
  if (!(disparity_step_px >= 0 && disparity_step_px <= 4)) return "disparity step must be in [0, 4] px";
  if (!(baseline_mm > 0 && baseline_mm <= 500)) return "baseline must be in (0, 500] mm";
  if (silhouette_band_px < 0 || silhouette_band_px > 20) return "silhouette band must be in [0, 20] px";
  if (!(dropout_pct >= 0 && dropout_pct <= 100)) return "--dropout-pct must be in [0, 100]";
  if (!(silhouette_drop_probability >= 0 && silhouette_drop_probability <= 1)) {
    return "silhouette drop probability must be in [0, 1]";
  }
  if (!(grazing_angle_deg == 0 || (grazing_angle_deg >= 30 && grazing_angle_deg < 90))) {
    return "grazing angle must be 0 (off) or in [30, 90) degrees";
  }
  if (!(holes_per_frame >= 0 && holes_per_frame <= 10000)) return "holes per frame must be in [0, 10000]";
  if (!(min_range_mm >= 0 && max_range_mm > min_range_mm && max_range_mm <= 16000)) {
    return "the depth range must satisfy 0 <= min < max <= 16000 mm";
  }
  if (!(color_noise >= 0 && color_noise <= 100)) return "colour noise must be in [0, 100]";
  if (!(depth_scale_mm > 0 && depth_scale_mm <= 100)) return "depth scale must be in (0, 100] mm";
  if (threads < 0 || threads > 256) return "--threads must be in [0, 256] (0 = all cores)";
  return {};
}

SequenceSynthesizer::SequenceSynthesizer(const SynthOptions& o) : options_(o) {
  params_ = SynthesizeMotion(o);  // validates
  if (o.hands == 2) {
    models_ = {HandModel(HandSpec::Default(), Side::kLeft), HandModel(HandSpec::Default(), Side::kRight)};
  } else {
    models_ = {HandModel(HandSpec::Default(), o.side)};
  }
  for (size_t h = 0; h < models_.size(); ++h) {
    decoders_.emplace_back(models_[h], static_cast<std::uint8_t>(1 + h * kHandPrimitives));
  }
  camera_.intrinsics = o.intrinsics;
  std::vector<Primitive> statics;
  if (o.scene == SynthScene::kPerson) person_ = DrawPerson(o, models_, params_[0], StageFromCam(o), &statics);
  // Frame seeds come after the motion's draws, from a stream of their own.
  Rng rng(o.seed ^ 0x5EED5EED5EED5EEDULL);
  frame_seeds_.resize(o.frames);
  for (std::uint64_t& s : frame_seeds_) s = rng.NextU64();

  // The static scene: intersect each pixel's ray with the wall and the desk (one-sided planes,
  // drawn only from their front, so a camera behind the wall still sees the hand).
  const Intrinsics& k = o.intrinsics;
  background_depth_mm_ = Image<float>(k.width, k.height, 0.0f);
  background_rgb_ = Image<Rgb8>(k.width, k.height);
  const Eigen::Isometry3d stage_from_cam = StageFromCam(o);
  const Eigen::Vector3d origin = stage_from_cam.translation();
  const double wall_z = o.scene == SynthScene::kPerson ? person_.wall_depth_mm : o.distance_mm + kWallBehindMm;
  const std::uint64_t salt = Mix64(o.seed);
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const Eigen::Vector3d dir = stage_from_cam.linear() * Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      double depth = 0;
      Rgb8 color{38, 40, 44};  // nothing: a dark, distant room
      if (o.scene == SynthScene::kWallAndDesk || o.scene == SynthScene::kPerson) {
        if (origin.z() < wall_z && dir.z() > 0) {
          const double s = (wall_z - origin.z()) / dir.z();
          const Eigen::Vector3d p = origin + s * dir;
          if (std::abs(p.x()) < 3000 && std::abs(p.y()) < 3000) {
            depth = s;
            const double tex = 1 + 0.07 * ValueNoise(p.x() / 90, p.y() / 90, salt) +
                               0.03 * ValueNoise(p.x() / 13, p.y() / 13, salt + 1);
            color = Scaled({112, 124, 146}, tex);
          }
        }
        if (o.scene == SynthScene::kWallAndDesk && origin.y() < kDeskBelowMm && dir.y() > 0) {
          const double s = (kDeskBelowMm - origin.y()) / dir.y();
          const Eigen::Vector3d p = origin + s * dir;
          if ((depth == 0 || s < depth) && std::abs(p.x()) < 900 && p.z() > o.distance_mm - 100 && p.z() < wall_z) {
            depth = s;
            const double tex = 0.95 + 0.08 * ValueNoise(p.x() / 300, p.z() / 8, salt + 2);
            color = Scaled({82, 84, 90}, tex);
          }
        }
      }
      background_depth_mm_(x, y) = static_cast<float>(depth);
      background_rgb_(x, y) = Scaled(color, Vignette(x, y, k));
    }
  }
  if (o.scene == SynthScene::kPerson) RenderPersonBackground(statics);
}

void SequenceSynthesizer::RenderPersonBackground(std::span<const Primitive> statics) {
  const Intrinsics& k = options_.intrinsics;
  const int w = k.width, h = k.height;
  background_entities_ = Image<std::uint8_t>(w, h, 0);
  std::vector<std::uint32_t> keys(static_cast<size_t>(w) * h);
  RenderTile(statics, camera_, keys);
  Image<float> depth = background_depth_mm_;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t key = keys[static_cast<size_t>(y) * w + x];
      const float bg = background_depth_mm_(x, y);
      if (bg > 0) background_entities_(x, y) = static_cast<std::uint8_t>(SceneEntity::kWall);
      if (key == kBackgroundKey) continue;
      const float z = KeyDepth(key);
      if (bg == 0 || z < bg) {
        depth(x, y) = z;
        background_entities_(x, y) = static_cast<std::uint8_t>(EntityOfLabel(KeyLabel(key)));
      }
    }
  }
  const Rgb8 tone = SkinToneColor(options_.skin_tone);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto e = static_cast<SceneEntity>(background_entities_(x, y));
      if (e == SceneEntity::kWall || e == SceneEntity::kNothing) continue;
      const Rgb8 base = IsSkinEntity(e) ? tone : e == SceneEntity::kHair ? person_.hair : person_.clothing;
      const double lambert = LambertAt(depth, background_entities_, camera_, x, y);
      background_rgb_(x, y) = Scaled(base, (0.45 + 0.55 * lambert) * Vignette(x, y, k));
    }
  }
  background_depth_mm_ = std::move(depth);
}

SynthFrame SequenceSynthesizer::Render(int i) const {
  SynthFrame frame;
  SynthScratch scratch;
  Render(i, &frame, &scratch);
  return frame;
}

void SequenceSynthesizer::Render(int i, SynthFrame* frame, SynthScratch* scratch) const {
  const SynthOptions& o = options_;
  const Intrinsics& k = o.intrinsics;
  const int w = k.width, h = k.height;
  // Both hands in one primitive list, so the renderer resolves their mutual occlusions.
  std::array<Primitive, 2 * (kHandPrimitives + kArmPrimitives)> prims;
  const std::span<const double> params = params_.at(i);
  const int shown = o.show_hands ? num_hands() : 0;
  for (int hand = 0; hand < shown; ++hand) {
    decoders_[hand].Decode(params.subspan(hand * kHandParams, kHandParams),
                           std::span(prims).subspan(hand * kHandPrimitives, kHandPrimitives));
  }
  int num_prims = shown * kHandPrimitives;
  const bool person = o.scene == SynthScene::kPerson;
  if (person && o.show_hands) num_prims += MakeArms(person_, models_, params, std::span(prims).subspan(num_prims));
  std::vector<std::uint32_t>& keys = scratch->keys;
  keys.resize(static_cast<size_t>(w) * h);
  RenderTile(std::span<const Primitive>(prims.data(), num_prims), camera_, keys);

  // Same-size assignments below reuse the buffers of *frame and *scratch.
  SynthFrame& f = *frame;
  f.clean_depth_mm = background_depth_mm_;
  Reset(&f.hand_mask, w, h);
  Image<std::uint8_t>& labels = scratch->labels;
  Reset(&labels, w, h);
  if (person) {
    f.scene_labels = background_entities_;
  } else {
    f.scene_labels = Image<std::uint8_t>();
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t key = keys[static_cast<size_t>(y) * w + x];
      if (key == kBackgroundKey) continue;
      const float z = KeyDepth(key);
      const float bg = background_depth_mm_(x, y);
      if (bg == 0 || z < bg) {
        f.clean_depth_mm(x, y) = z;
        const std::uint8_t label = KeyLabel(key);
        labels(x, y) = label;
        f.hand_mask(x, y) = label <= kHandPrimitives ? 1 : label <= 2 * kHandPrimitives ? 2 : 0;
        if (person) f.scene_labels(x, y) = static_cast<std::uint8_t>(EntityOfLabel(label));
      }
    }
  }
  const Image<float>& clean = f.clean_depth_mm;
  Rng rng(frame_seeds_[i]);
  // Sensor effects added after the first release draw from a stream of their own, so the
  // default sensor's frames stay bit for bit as they were.
  Rng extra_rng(frame_seeds_[i] ^ 0xC1A55E7EC1A55E7EULL);

  // Depth: noise, then the losses computed from the clean scene, then quantisation and range.
  ApplyDepthSensor(o, camera_, clean, rng, extra_rng, scratch, &f.depth_mm);

  // Colour: the background, the shaded hand, skin flips, sensor noise.
  f.rgb = background_rgb_;
  const Rgb8 tone = SkinToneColor(o.skin_tone);
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.3, -0.7, -0.65).normalized();
  auto point = [&](int x, int y) { return camera_.Unproject(x, y, clean(x, y)); };
  auto same_surface = [&](int x, int y, float z) {
    return x >= 0 && y >= 0 && x < w && y < h && f.hand_mask(x, y) && std::abs(clean(x, y) - z) < 15;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!f.hand_mask(x, y)) continue;
      const float z = clean(x, y);
      // Normal from the neighbours on the same surface (central differences where possible).
      const int xl = same_surface(x - 1, y, z) ? x - 1 : x, xr = same_surface(x + 1, y, z) ? x + 1 : x;
      const int yu = same_surface(x, y - 1, z) ? y - 1 : y, yd = same_surface(x, y + 1, z) ? y + 1 : y;
      double lambert = 0.8;
      if (xl != xr && yu != yd) {
        Eigen::Vector3d n = (point(xr, y) - point(xl, y)).cross(point(x, yd) - point(x, yu));
        if (n.z() > 0) n = -n;  // towards the camera
        lambert = std::max(0.0, n.normalized().dot(to_light));
      }
      const double tint = 1 + 0.03 * std::sin(1.7 * labels(x, y));
      f.rgb(x, y) = Scaled(tone, (0.45 + 0.55 * lambert) * tint * Vignette(x, y, k));
    }
  }
  if (person) {  // the arms
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t label = labels(x, y);
        if (label == 0 || f.hand_mask(x, y)) continue;
        const SceneEntity e = EntityOfLabel(label);
        const Rgb8 base = IsSkinEntity(e) ? tone : person_.clothing;
        f.rgb(x, y) = Scaled(base, (0.45 + 0.55 * LambertAt(clean, f.scene_labels, camera_, x, y)) * Vignette(x, y, k));
      }
    }
  }
  ApplyColorSensor(o, background_rgb_, f.hand_mask, tone, rng, &f.rgb);
}

std::string SynthSummary::Report() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "wrote: %s\nframes: %d\nsize: %dx%d\nmean_hand_pixels: %.0f\n"
                "hand_pixels_without_depth_pct: %.1f\nseconds: %.2f\nframes_per_second: %.1f",
                dir.c_str(), frames, width, height, mean_hand_pixels, missing_depth_pct, seconds,
                seconds > 0 ? frames / seconds : 0.0);
  return buf;
}

SynthSummary WriteSynthSequence(const std::string& dir, const SynthOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const SequenceSynthesizer synth(o);
  WriteSequenceCamera(dir, o.intrinsics, o.depth_scale_mm);
  // Replace an earlier sequence in the folder: stale frames would outnumber the ground truth.
  for (const char* sub : {"depth", "color", "mask", "label"}) {
    const fs::path p = fs::path(dir) / sub;
    if (!fs::is_directory(p)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(p)) {
      const std::string name = e.path().filename().string();
      if (name.size() == 10 && name.ends_with(".png")) fs::remove(e.path());
    }
  }
  if (o.write_masks) fs::create_directories(fs::path(dir) / "mask");
  const bool labels = o.scene == SynthScene::kPerson && o.write_masks;
  if (labels) fs::create_directories(fs::path(dir) / "label");

  std::vector<std::int64_t> hand_pixels(o.frames, 0), missing(o.frames, 0);
  ThreadTeam team(o.threads);
  std::vector<SynthFrame> frames(team.num_threads());
  std::vector<SynthScratch> scratch(team.num_threads());
  team.ParallelFor(o.frames, 1, [&](int begin, int end, int slot) {
    for (int i = begin; i < end; ++i) {
      SynthFrame& f = frames[slot];
      synth.Render(i, &f, &scratch[slot]);
      for (size_t p = 0; p < f.hand_mask.pixels().size(); ++p) {
        if (!f.hand_mask.pixels()[p]) continue;
        ++hand_pixels[i];
        missing[i] += f.depth_mm.pixels()[p] == 0;
      }
      SequenceFrame frame;
      frame.index = i;
      std::swap(frame.depth_mm, f.depth_mm);
      std::swap(frame.rgb, f.rgb);
      WriteSequenceFrame(dir, frame, o.depth_scale_mm);
      std::swap(frame.depth_mm, f.depth_mm);  // hand the buffers back for the next frame
      std::swap(frame.rgb, f.rgb);
      if (o.write_masks) WriteMaskPng(SequenceFramePath(dir, "mask", i), f.hand_mask);
      if (labels) WriteLabelValuesPng(SequenceFramePath(dir, "label", i), f.scene_labels);
    }
  });
  PoseRecordWriter gt((fs::path(dir) / "groundtruth.jsonl").string());
  for (int i = 0; i < o.frames; ++i) {
    if (!o.show_hands) {
      PoseRecord none;
      none.frame = i;
      none.status = "no_hand";
      gt.Write(none);
      continue;
    }
    gt.Write(o.hands == 2 ? MakePoseRecord(i, synth.models(), synth.params(i))
                          : MakePoseRecord(i, synth.model(), synth.params(i)));
  }
  gt.Commit();

  SynthSummary s;
  s.dir = dir;
  s.frames = o.frames;
  s.width = o.intrinsics.width;
  s.height = o.intrinsics.height;
  std::int64_t total = 0, lost = 0;
  for (int i = 0; i < o.frames; ++i) {
    total += hand_pixels[i];
    lost += missing[i];
  }
  s.mean_hand_pixels = static_cast<double>(total) / o.frames;
  s.missing_depth_pct = total > 0 ? 100.0 * lost / total : 0.0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace mbtrack
