// What the parts of the sequence synthesizer share (src/synth/*.cc; not installed): scene
// geometry, the view, textures, the person scene's primitives and the sensor model's passes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/core/random.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/primitive.h"
#include "mbtrack/synth/sequence_synthesizer.h"

namespace mbtrack::synth_internal {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Scene geometry relative to the hand's mean position (stage frame = the camera frame of the
// (0, 0) view; y down).
constexpr double kWallBehindMm = 700.0;
constexpr double kDeskBelowMm = 300.0;
constexpr double kDepthEdgeMm = 30.0;  // a jump this large between neighbours is a silhouette
constexpr int kArmPrimitives = 3;      // forearm, elbow, upper arm

// Motion choreography (hand_motion.cc).

// stage_from_cam of the view: the camera on the sphere of radius D around the hand's mean
// position c = (0, 0, D), looking at c.
Eigen::Isometry3d StageFromCam(const SynthOptions& o);

// Scene composition (scene_composition.cc).

// ---------------------------------------------------------------------------------------------
// Textures and noise.

inline std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Smooth value noise in [-1, 1] on a unit lattice.
double ValueNoise(double x, double y, std::uint64_t salt);

inline std::uint8_t ToByte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

inline Rgb8 Scaled(const Rgb8& c, double k) { return {ToByte(c[0] * k), ToByte(c[1] * k), ToByte(c[2] * k)}; }

// Zeroes *m, reallocating only when its size changes.
inline void Reset(Image<std::uint8_t>* m, int w, int h) {
  if (m->width() != w || m->height() != h) *m = Image<std::uint8_t>(w, h, 0);
  std::fill(m->pixels().begin(), m->pixels().end(), std::uint8_t{0});
}

inline double Vignette(int x, int y, const Intrinsics& k) {
  const double dx = (x - 0.5 * (k.width - 1)) / (0.5 * k.width);
  const double dy = (y - 0.5 * (k.height - 1)) / (0.5 * k.width);
  return 1.0 - 0.18 * (dx * dx + dy * dy);
}

SceneEntity EntityOfLabel(std::uint8_t label);
bool IsSkinEntity(SceneEntity e);
// Lambert shading 0..1 at (x, y) from the depth of neighbours with the same entity and a
// depth within 15 mm (central differences where possible); 0.8 when there are none.
double LambertAt(const Image<float>& depth, const Image<std::uint8_t>& entity, const Camera& camera, int x, int y);
// Draws the person of a kPerson scene around the hands of the first frame (stage frame = the
// camera frame of the (0, 0) view; y down, z away from the camera) and returns it in the camera
// frame, with its static primitives. Its own random stream: the hands' motion is that of the
// other scenes for the same seed.
PersonLayout DrawPerson(const SynthOptions& o, std::span<const HandModel> models, std::span<const double> params0,
                        const Eigen::Isometry3d& stage_from_cam, std::vector<Primitive>* statics);
// The arms of frame `params` (camera frame): per hand a skin forearm from inside the palm's
// wrist cap towards the elbow, an elbow and an upper arm to the shoulder (clothing).
int MakeArms(const PersonLayout& person, std::span<const HandModel> models, std::span<const double> params,
             std::span<Primitive> out);

// Sensor model (sensor_model.cc).

/// Depth as the sensor reports it from the clean scene depth (0 = none): noise, then the losses
/// computed from the clean scene (projector shadows, silhouette band, grazing angles, holes),
/// then random dropouts, quantisation and the working range. Noise and dropouts draw from `rng`,
/// the effects added after the first release from `extra_rng`.
void ApplyDepthSensor(const SynthOptions& o, const Camera& camera, const Image<float>& clean, Rng& rng, Rng& extra_rng,
                      SynthScratch* scratch, Image<float>* depth_mm);
/// The colour sensor on the rendered colour image: skin label flips (flipped hand pixels take
/// the background's colour, flipped others a skin colour of `tone`), then colour noise.
void ApplyColorSensor(const SynthOptions& o, const Image<Rgb8>& background_rgb, const Image<std::uint8_t>& hand_mask,
                      const Rgb8& tone, Rng& rng, Image<Rgb8>* rgb);

}  // namespace mbtrack::synth_internal
