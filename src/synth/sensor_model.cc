// The sensor model: presets, depth noise, losses, dropouts and quantisation, colour flips and
// noise.
#include "mbtrack/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mbtrack/synth/sequence_synthesizer.h"
#include "synth_internal.h"

namespace mbtrack {
using namespace synth_internal;
namespace {

// Approximately standard normal from one 64-bit draw (Irwin-Hall sum of four 16-bit uniforms):
// cheap enough for per-channel colour noise; depth noise uses Rng::Normal.
double QuickNormal(Rng& rng) {
  const std::uint64_t r = rng.NextU64();
  const double sum =
      static_cast<double>((r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) + (r >> 48)) / 65536.0;
  return (sum - 2.0) * std::sqrt(3.0);
}

// Marks depth lost at grazing angles: the angle between the surface normal (from the clean
// depth's neighbours on the same surface) and the viewing ray exceeds `angle_deg`, lost with a
// probability rising linearly to 1 at 90 degrees.
void MarkGrazingLosses(const Image<float>& clean, const Camera& camera, double angle_deg, Rng& rng,
                       Image<std::uint8_t>* lost) {
  const int w = clean.width(), h = clean.height();
  const double cos_start = std::cos(angle_deg * kDeg);
  const Intrinsics& k = camera.intrinsics;
  auto same = [&](int x, int y, float z) {
    return x >= 0 && y >= 0 && x < w && y < h && clean(x, y) > 0 && std::abs(clean(x, y) - z) < 15;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float z = clean(x, y);
      if (z <= 0) continue;
      const int xl = same(x - 1, y, z) ? x - 1 : x, xr = same(x + 1, y, z) ? x + 1 : x;
      const int yu = same(x, y - 1, z) ? y - 1 : y, yd = same(x, y + 1, z) ? y + 1 : y;
      if (xl == xr || yu == yd) continue;  // a silhouette: the band's business
      const Eigen::Vector3d n =
          (camera.Unproject(xr, y, clean(xr, y)) - camera.Unproject(xl, y, clean(xl, y)))
              .cross(camera.Unproject(x, yd, clean(x, yd)) - camera.Unproject(x, yu, clean(x, yu)));
      const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double nn = n.norm();
      if (nn <= 0) continue;
      const double c = std::abs(n.dot(ray)) / (nn * ray.norm());  // cos of the angle to the ray
      if (c >= cos_start) continue;
      const double p = 1.0 - c / cos_start;  // ~linear in the angle near 90 degrees
      if (rng.Uniform() < p) (*lost)(x, y) = 1;
    }
  }
}

}  // namespace

void synth_internal::ApplyDepthSensor(const SynthOptions& o, const Camera& camera, const Image<float>& clean, Rng& rng,
                                      Rng& extra_rng, SynthScratch* scratch, Image<float>* depth_mm) {
  const Intrinsics& k = o.intrinsics;
  const int w = k.width, h = k.height;
  Image<float>& depth = *depth_mm;
  depth = clean;
  if (o.depth_noise_mm > 0) {
    for (float& z : depth.pixels()) {
      if (z > 0) z += static_cast<float>(o.depth_noise_mm * rng.Normal());
    }
  }
  const double fb = k.fx * o.baseline_mm;  // disparity (px) = fb / z
  Image<std::uint8_t>& lost = scratch->lost;
  Reset(&lost, w, h);
  if (o.projector_shadows) {
    // The projector sits at +x: a point is hidden from it when a point to its right on the same
    // row maps to a smaller projector column u - fb / z.
    for (int y = 0; y < h; ++y) {
      double min_column = 1e300;
      for (int x = w - 1; x >= 0; --x) {
        const float z = clean(x, y);
        if (z <= 0) continue;
        const double column = x - fb / z;
        if (column > min_column) lost(x, y) = 1;
        min_column = std::min(min_column, column);
      }
    }
  }
  if (o.silhouette_band_px > 0) {
    Image<std::uint8_t>& edge = scratch->edge;
    Reset(&edge, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float z = clean(x, y);
        if (z <= 0) continue;
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int n = 0; n < 4; ++n) {
          if (nx[n] < 0 || ny[n] < 0 || nx[n] >= w || ny[n] >= h) continue;
          const float zn = clean(nx[n], ny[n]);
          if (zn <= 0 || std::abs(zn - z) > kDepthEdgeMm) edge(x, y) = 1;
        }
      }
    }
    const int r = o.silhouette_band_px - 1;
    // A probabilistic band is drawn into `band` first, so each pixel is decided once.
    const bool all = o.silhouette_drop_probability >= 1.0;
    Image<std::uint8_t>& band = all ? lost : scratch->band;
    if (!all) Reset(&band, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!edge(x, y)) continue;
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) band(xx, yy) = 1;
      }
    }
    if (!all) {
      for (size_t p = 0; p < band.pixels().size(); ++p) {
        if (band.pixels()[p] && extra_rng.Uniform() < o.silhouette_drop_probability) lost.pixels()[p] = 1;
      }
    }
  }
  if (o.grazing_angle_deg > 0) MarkGrazingLosses(clean, camera, o.grazing_angle_deg, extra_rng, &lost);
  if (o.holes_per_frame > 0) {
    // Poisson count by inversion (Knuth), then discs at uniform positions.
    const double limit = std::exp(-o.holes_per_frame);
    int holes = 0;
    for (double prod = extra_rng.Uniform(); prod > limit && holes < 100000; prod *= extra_rng.Uniform()) ++holes;
    for (int n = 0; n < holes; ++n) {
      const int cx = static_cast<int>(extra_rng.UniformInt(w)), cy = static_cast<int>(extra_rng.UniformInt(h));
      const int r = 1 + static_cast<int>(extra_rng.UniformInt(4));
      for (int yy = std::max(0, cy - r); yy <= std::min(h - 1, cy + r); ++yy)
        for (int xx = std::max(0, cx - r); xx <= std::min(w - 1, cx + r); ++xx)
          if ((xx - cx) * (xx - cx) + (yy - cy) * (yy - cy) <= r * r) lost(xx, yy) = 1;
    }
  }
  const double dropout = o.dropout_pct / 100.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float& z = depth(x, y);
      const bool drop = dropout > 0 && rng.Uniform() < dropout;
      if (lost(x, y) || drop || z <= 0) {
        z = 0;
        continue;
      }
      if (o.disparity_step_px > 0) {
        const double d = std::round(fb / z / o.disparity_step_px) * o.disparity_step_px;
        z = d > 0 ? static_cast<float>(fb / d) : 0.0f;
      }
      if (z < o.min_range_mm || z > o.max_range_mm) z = 0;
    }
  }
}

void synth_internal::ApplyColorSensor(const SynthOptions& o, const Image<Rgb8>& background_rgb,
                                      const Image<std::uint8_t>& hand_mask, const Rgb8& tone, Rng& rng,
                                      Image<Rgb8>* rgb) {
  const int w = rgb->width(), h = rgb->height();
  const double flip = o.skin_flip_pct / 100.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Rgb8& c = (*rgb)(x, y);
      if (flip > 0 && rng.Uniform() < flip) {
        c = hand_mask(x, y) ? background_rgb(x, y) : Scaled(tone, rng.Uniform(0.5, 1.0));
      }
      if (o.color_noise > 0) {
        for (int ch = 0; ch < 3; ++ch) c[ch] = ToByte(c[ch] + o.color_noise * QuickNormal(rng));
      }
    }
  }
}

void SynthOptions::DisableSensorEffects() {
  disparity_step_px = 0;
  projector_shadows = false;
  silhouette_band_px = 0;
  dropout_pct = 0;
  silhouette_drop_probability = 1.0;
  grazing_angle_deg = 0;
  holes_per_frame = 0;
}

void SynthOptions::ApplySensorPreset(SensorPreset preset) {
  const SynthOptions defaults;
  depth_noise_mm = defaults.depth_noise_mm;
  disparity_step_px = defaults.disparity_step_px;
  baseline_mm = defaults.baseline_mm;
  projector_shadows = defaults.projector_shadows;
  silhouette_band_px = defaults.silhouette_band_px;
  silhouette_drop_probability = defaults.silhouette_drop_probability;
  dropout_pct = defaults.dropout_pct;
  grazing_angle_deg = defaults.grazing_angle_deg;
  holes_per_frame = defaults.holes_per_frame;
  switch (preset) {
    case SensorPreset::kDefault:
      break;
    case SensorPreset::kKinect1:  // as ../shared/realdata/hand/*-kinect (meta.json "realism")
      depth_noise_mm = 1.5;
      silhouette_band_px = 2;
      silhouette_drop_probability = 0.6;
      dropout_pct = 0.5;
      grazing_angle_deg = 72;
      holes_per_frame = 12;
      break;
    case SensorPreset::kClean:
      DisableSensorEffects();
      break;
  }
}

const char* SensorPresetName(SensorPreset preset) {
  switch (preset) {
    case SensorPreset::kDefault:
      return "default";
    case SensorPreset::kKinect1:
      return "kinect1";
    case SensorPreset::kClean:
      return "clean";
  }
  return "?";
}

SensorPreset ParseSensorPreset(const std::string& name) {
  for (SensorPreset p : {SensorPreset::kDefault, SensorPreset::kKinect1, SensorPreset::kClean}) {
    if (name == SensorPresetName(p)) return p;
  }
  throw std::invalid_argument("unknown sensor \"" + name + "\" (default, kinect1 or clean)");
}

}  // namespace mbtrack
