// Scene composition: textures, the person scene (head, hair, neck, torso, arms) and the names of
// scenes and skin tones.
#include "mbtrack/synth/scene_composition.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "synth_internal.h"

namespace mbtrack {
using namespace synth_internal;
namespace {

// ---------------------------------------------------------------------------------------------
// The person scene: static head, hair, neck, torso (and, with one hand, the other arm hanging),
// rendered once; per frame a forearm from each wrist towards its elbow and a sleeve from the
// elbow to the shoulder, rendered with the hands so they occlude each other.

constexpr std::uint8_t kForearmLabel = 100;  // + hand index; kForearmLabel + 2: the hanging arm
constexpr std::uint8_t kHeadLabel = 110;
constexpr std::uint8_t kNeckLabel = 111;
constexpr std::uint8_t kSleeveLabel = kNonSkinLabelBit | 10;  // elbows and upper arms
constexpr std::uint8_t kHairLabel = kNonSkinLabelBit | 20;
constexpr std::uint8_t kTorsoLabel = kNonSkinLabelBit | 21;
constexpr double kForearmThickness = 0.65;  // of its width
constexpr double kForearmIntoPalmMm = 14;   // the forearm starts inside the palm's wrist cap

Primitive MakeEllipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, std::uint8_t label) {
  Primitive p;
  p.kind = PrimitiveKind::kEllipsoid;
  p.label = label;
  p.world_from_unit = Eigen::Translation3d(centre) * Eigen::Scaling(radii);
  return p;
}

// A truncated cone from a to b with an elliptic cross-section: half-width `half_width` along
// `width_dir` (made orthogonal to b - a), `thickness` times that across, both scaled by `taper`
// at b.
Primitive MakeEllipticCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double half_width, double thickness,
                           double taper, const Eigen::Vector3d& width_dir, std::uint8_t label, bool capped) {
  const Eigen::Vector3d axis = b - a;
  const Eigen::Vector3d along = axis.normalized();
  Eigen::Vector3d e1 = width_dir - width_dir.dot(along) * along;
  if (e1.norm() < 1e-6) e1 = along.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = along.cross(e1);
  Primitive p;
  p.kind = PrimitiveKind::kCone;
  p.capped = capped;
  p.label = label;
  p.taper = taper;
  Eigen::Matrix3d m;
  m.col(0) = half_width * e1;
  m.col(1) = half_width * thickness * e2;
  m.col(2) = axis;
  p.world_from_unit.linear() = m;
  p.world_from_unit.translation() = a;
  return p;
}

}  // namespace

namespace synth_internal {

double ValueNoise(double x, double y, std::uint64_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t i, std::int64_t j) {
    const std::uint64_t h = Mix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
                                  static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL ^ salt);
    return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
  };
  const double u = x - fx, v = y - fy;
  const double su = u * u * (3 - 2 * u), sv = v * v * (3 - 2 * v);
  const double top = lattice(ix, iy) + su * (lattice(ix + 1, iy) - lattice(ix, iy));
  const double bottom = lattice(ix, iy + 1) + su * (lattice(ix + 1, iy + 1) - lattice(ix, iy + 1));
  return top + sv * (bottom - top);
}

SceneEntity EntityOfLabel(std::uint8_t label) {
  if (label >= 1 && label <= kHandPrimitives) return SceneEntity::kHand;
  if (label > kHandPrimitives && label <= 2 * kHandPrimitives) return SceneEntity::kSecondHand;
  switch (label) {
    case kForearmLabel:
    case kForearmLabel + 1:
    case kForearmLabel + 2:
      return SceneEntity::kForearm;
    case kHeadLabel:
      return SceneEntity::kHead;
    case kNeckLabel:
      return SceneEntity::kNeck;
    case kSleeveLabel:
      return SceneEntity::kSleeve;
    case kHairLabel:
      return SceneEntity::kHair;
    case kTorsoLabel:
      return SceneEntity::kTorso;
    default:
      return SceneEntity::kNothing;
  }
}

bool IsSkinEntity(SceneEntity e) {
  return e == SceneEntity::kHand || e == SceneEntity::kSecondHand || e == SceneEntity::kForearm ||
         e == SceneEntity::kHead || e == SceneEntity::kNeck;
}

double LambertAt(const Image<float>& depth, const Image<std::uint8_t>& entity, const Camera& camera, int x, int y) {
  const int w = depth.width(), h = depth.height();
  const float z = depth(x, y);
  const std::uint8_t e = entity(x, y);
  auto same = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && entity(u, v) == e && std::abs(depth(u, v) - z) < 15;
  };
  const int xl = same(x - 1, y) ? x - 1 : x, xr = same(x + 1, y) ? x + 1 : x;
  const int yu = same(x, y - 1) ? y - 1 : y, yd = same(x, y + 1) ? y + 1 : y;
  if (xl == xr || yu == yd) return 0.8;
  Eigen::Vector3d n = (camera.Unproject(xr, y, depth(xr, y)) - camera.Unproject(xl, y, depth(xl, y)))
                          .cross(camera.Unproject(x, yd, depth(x, yd)) - camera.Unproject(x, yu, depth(x, yu)));
  if (n.z() > 0) n = -n;  // towards the camera
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.3, -0.7, -0.65).normalized();
  return std::max(0.0, n.normalized().dot(to_light));
}

PersonLayout DrawPerson(const SynthOptions& o, std::span<const HandModel> models, std::span<const double> params0,
                        const Eigen::Isometry3d& stage_from_cam, std::vector<Primitive>* statics) {
  Rng rng(o.seed ^ 0x9E250A1157A6E5ULL);
  PersonLayout person;
  const int hands = static_cast<int>(models.size());
  std::vector<Eigen::Vector3d> palm(hands), down(hands), width_dir(hands);
  std::vector<double> side(hands);  // +1: the body lies to +x of this hand (a right hand)
  Eigen::Vector3d palms_mean = Eigen::Vector3d::Zero();
  for (int h = 0; h < hands; ++h) {
    const std::span<const double> p = params0.subspan(h * kHandParams, kHandParams);
    const Eigen::Matrix3d r =
        stage_from_cam.linear() * Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    palm[h] = stage_from_cam * Eigen::Vector3d(p[0], p[1], p[2]);
    down[h] = -r.col(1);  // from the fingers towards the wrist
    width_dir[h] = r.col(0);
    side[h] = models[h].side() == Side::kRight ? 1.0 : -1.0;
    palms_mean += palm[h] / hands;
  }
  const Eigen::Vector3d radii(rng.Uniform(70, 80), rng.Uniform(96, 108), rng.Uniform(86, 95));
  Eigen::Vector3d head;
  person.beside_face = hands == 1 && rng.Uniform() < 0.3;
  if (hands == 2) {
    head = palms_mean + Eigen::Vector3d(rng.Uniform(-50, 50), -rng.Uniform(50, 260), radii.z() + rng.Uniform(150, 400));
  } else if (person.beside_face) {  // waving beside the face, the face front -40 to +80 mm from the palm
    head = palm[0] +
           Eigen::Vector3d(side[0] * rng.Uniform(190, 280), rng.Uniform(-60, 40), radii.z() + rng.Uniform(-40, 80));
  } else {  // in front of the body, the face 150-400 mm behind the hand
    head = palm[0] +
           Eigen::Vector3d(side[0] * rng.Uniform(-40, 220), -rng.Uniform(-20, 320), radii.z() + rng.Uniform(150, 400));
  }
  // Keep the face in view (of the (0, 0) view): its centre at least 70 px inside the image.
  const Intrinsics& k = o.intrinsics;
  const double margin = 70;
  head.x() = std::clamp(head.x(), (margin - k.cx) * head.z() / k.fx, (k.width - 1 - margin - k.cx) * head.z() / k.fx);
  head.y() = std::clamp(head.y(), (margin - k.cy) * head.z() / k.fy, (k.height - 1 - margin - k.cy) * head.z() / k.fy);

  const double torso_half_width = rng.Uniform(165, 195), torso_half_depth = rng.Uniform(95, 115);
  const double shoulder_y = head.y() + radii.y() + 60;
  const double torso_z = head.z() + 40;
  person.forearm_length_mm = rng.Uniform(240, 270);
  person.wrist_half_width_mm = rng.Uniform(28, 33);
  person.elbow_half_width_mm = rng.Uniform(38, 44);
  static const Rgb8 kClothes[] = {{38, 48, 92}, {112, 112, 118}, {42, 82, 56},
                                  {32, 32, 36}, {218, 220, 224}, {58, 92, 158}};
  static const Rgb8 kHair[] = {{28, 24, 22}, {58, 40, 30}, {128, 126, 124}};
  person.clothing = kClothes[rng.UniformInt(std::size(kClothes))];
  person.hair = kHair[rng.UniformInt(std::size(kHair))];
  const double wall_z = head.z() + rng.Uniform(500, 1300);
  for (int h = 0; h < hands; ++h) {
    // Down the hand's axis, tilted back towards the body and out to the hand's side.
    const double back = (person.beside_face ? rng.Uniform(10, 30) : rng.Uniform(20, 50)) * kDeg;
    const double out = rng.Uniform(0, 25) * kDeg;
    const Eigen::Vector3d dir =
        (down[h] + std::tan(back) * Eigen::Vector3d::UnitZ() - side[h] * std::tan(out) * Eigen::Vector3d::UnitX())
            .normalized();
    person.forearm_dir.push_back(dir);
    person.shoulder_mm.push_back({head.x() - side[h] * (torso_half_width - 45), shoulder_y + 35, torso_z});
  }
  person.head_mm = head;
  person.head_radii_mm = radii;
  person.wall_depth_mm = wall_z;

  // Static primitives, stage frame.
  statics->clear();
  statics->push_back(MakeEllipsoid(head, radii, kHeadLabel));
  statics->push_back(MakeEllipsoid(head + Eigen::Vector3d(0, -0.25 * radii.y(), 0.12 * radii.z()),
                                   Eigen::Vector3d(1.07 * radii.x(), 0.9 * radii.y(), 1.05 * radii.z()), kHairLabel));
  const double neck = rng.Uniform(50, 57);
  statics->push_back(MakeEllipticCone(head + Eigen::Vector3d(0, 0.5 * radii.y(), 0.12 * radii.z()),
                                      head + Eigen::Vector3d(0, radii.y() + 80, 0.15 * radii.z()), neck, 0.95, 1.0,
                                      Eigen::Vector3d::UnitX(), kNeckLabel, false));
  const Eigen::Vector3d torso_top(head.x(), shoulder_y + 70, torso_z);
  statics->push_back(MakeEllipsoid(torso_top, {torso_half_width, 75, torso_half_depth}, kTorsoLabel));
  statics->push_back(MakeEllipticCone(torso_top, torso_top + Eigen::Vector3d(0, 1000, 0), torso_half_width,
                                      torso_half_depth / torso_half_width, 1.0, Eigen::Vector3d::UnitX(), kTorsoLabel,
                                      true));
  // Arms hanging at the body's sides: sleeve, then a skin forearm. With one hand shown, the
  // other arm; with no hand shown, both.
  std::vector<double> hanging;  // +1: on the body's +x side
  if (!o.show_hands) {
    hanging = {1.0, -1.0};
  } else if (hands == 1) {
    hanging = {side[0]};
  }
  for (double hs : hanging) {
    const Eigen::Vector3d shoulder(head.x() + hs * (torso_half_width - 45), shoulder_y + 35, torso_z);
    const Eigen::Vector3d elbow = shoulder + Eigen::Vector3d(hs * 25, 300, 10);
    const double r = person.elbow_half_width_mm;
    statics->push_back(
        MakeEllipticCone(shoulder, elbow, 50, 1.0, (r + 3) / 50, Eigen::Vector3d::UnitX(), kSleeveLabel, false));
    statics->push_back(MakeEllipsoid(elbow, Eigen::Vector3d::Constant(r + 3), kSleeveLabel));
    statics->push_back(MakeEllipticCone(elbow, elbow + Eigen::Vector3d(hs * 10, person.forearm_length_mm, -20), r,
                                        kForearmThickness, person.wrist_half_width_mm / r, Eigen::Vector3d::UnitX(),
                                        kForearmLabel + 2, true));
  }
  // To the camera frame.
  const Eigen::Isometry3d cam_from_stage = stage_from_cam.inverse();
  for (Primitive& p : *statics) p.world_from_unit = cam_from_stage * p.world_from_unit;
  person.head_mm = cam_from_stage * person.head_mm;
  for (int h = 0; h < hands; ++h) {
    person.forearm_dir[h] = cam_from_stage.linear() * person.forearm_dir[h];
    person.shoulder_mm[h] = cam_from_stage * person.shoulder_mm[h];
  }
  return person;
}

int MakeArms(const PersonLayout& person, std::span<const HandModel> models, std::span<const double> params,
             std::span<Primitive> out) {
  int n = 0;
  for (size_t h = 0; h < models.size(); ++h) {
    const std::span<const double> p = params.subspan(h * kHandParams, kHandParams);
    const Eigen::Vector3d wrist = models[h].Keypoints(p)[0];
    const Eigen::Matrix3d r = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    const Eigen::Vector3d dir = person.forearm_dir[h];
    const Eigen::Vector3d start = wrist - kForearmIntoPalmMm * dir;
    const Eigen::Vector3d elbow = wrist + person.forearm_length_mm * dir;
    const double we = person.wrist_half_width_mm, ee = person.elbow_half_width_mm;
    out[n++] = MakeEllipticCone(start, elbow, we, kForearmThickness, ee / we, r.col(0),
                                static_cast<std::uint8_t>(kForearmLabel + h), true);
    out[n++] = MakeEllipsoid(elbow, Eigen::Vector3d::Constant(ee + 3), kSleeveLabel);
    out[n++] = MakeEllipticCone(elbow, person.shoulder_mm[h], ee + 3, 1.0, 50 / (ee + 3), Eigen::Vector3d::UnitX(),
                                kSleeveLabel, false);
  }
  return n;
}

}  // namespace synth_internal

const char* SkinToneName(SkinTone tone) {
  static const char* const kNames[] = {"light", "medium", "tan", "brown", "dark"};
  return kNames[static_cast<int>(tone)];
}

SkinTone ParseSkinTone(const std::string& name) {
  for (int i = 0; i < 5; ++i) {
    if (name == SkinToneName(static_cast<SkinTone>(i))) return static_cast<SkinTone>(i);
  }
  throw std::invalid_argument("unknown skin tone \"" + name + "\" (light, medium, tan, brown or dark)");
}

Rgb8 SkinToneColor(SkinTone tone) {
  static const Rgb8 kTones[] = {{241, 194, 167}, {224, 172, 138}, {198, 134, 99}, {141, 85, 54}, {92, 58, 40}};
  return kTones[static_cast<int>(tone)];
}

const char* SynthSceneName(SynthScene scene) {
  switch (scene) {
    case SynthScene::kWallAndDesk:
      return "wall_desk";
    case SynthScene::kNone:
      return "none";
    case SynthScene::kPerson:
      return "person";
  }
  return "?";
}

SynthScene ParseSynthScene(const std::string& name) {
  for (SynthScene s : {SynthScene::kWallAndDesk, SynthScene::kNone, SynthScene::kPerson}) {
    if (name == SynthSceneName(s)) return s;
  }
  throw std::invalid_argument("--scene must be wall_desk, none or person, got \"" + name + "\"");
}

}  // namespace mbtrack
