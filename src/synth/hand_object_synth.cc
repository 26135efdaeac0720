#include "mbtrack/synth/hand_object_synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "mbtrack/core/random.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/penetration.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kFps = 30.0;
const Eigen::Vector3d kObjectMeanMm(0, 0, 500);
constexpr double kContactClearanceMm = 0.5;  // autograsp stops this far from the object
constexpr double kPalmGapMm = 1.0;
constexpr int kSamplesPerSegment = 6;
// Pixels of the hand an object must hide in a view to count as occluding it there.
constexpr int kMinOccludedPixels = 20;

const Rgb8 kSkin{212, 158, 128};
const Rgb8 kObjectColor{70, 95, 190};
const Rgb8 kBackground{25, 25, 28};

// Signed distance (mm, negative inside) of p (object frame) to the object's surface
// (model/penetration.h: exact outside, a lower bound of the depth inside an ellipsoid).
double SignedDistance(ObjectShape shape, std::span<const double> size, const Eigen::Vector3d& p) {
  ObjectGeometry object;
  object.shape = shape;
  object.size << size[0], size[1], shape == ObjectShape::kCylinder ? 0.0 : size[2];
  return ObjectSignedDistanceMm(object, p);
}

Eigen::Isometry3d ObjectPose(std::span<const double> object_params) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << object_params[0], object_params[1], object_params[2];
  t.linear() = Eigen::Quaterniond(object_params[3], object_params[4], object_params[5], object_params[6])
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// Smallest clearance (signed distance minus sample radius, mm) of each segment of digit d.
std::array<double, 3> DigitClearance(const HandModel& model, const HandKinematics& k, int digit, ObjectShape shape,
                                     std::span<const double> size, const Eigen::Isometry3d& object_from_world) {
  const DigitSpec& spec = model.scaled_spec().digits[digit];
  const int first = digit == 0 ? 1 : 1 + 4 * digit;  // thumb CMC, or the finger's MCP
  std::array<double, 3> clearance{};
  for (int s = 0; s < 3; ++s) {
    const Eigen::Vector3d a = object_from_world * k.keypoints[first + s];
    const Eigen::Vector3d b = object_from_world * k.keypoints[first + s + 1];
    double worst = 1e9;
    for (int i = 0; i <= kSamplesPerSegment; ++i) {
      const double u = static_cast<double>(i) / kSamplesPerSegment;
      const double r = (1 - u) * spec.radii_mm[s] + u * spec.radii_mm[s + 1];
      worst = std::min(worst, SignedDistance(shape, size, (1 - u) * a + u * b) - r);
    }
    clearance[s] = worst;
  }
  return clearance;
}

// Smallest clearance of points on the palm's palmar surface (the elliptic cylinder and its caps).
double PalmClearance(const HandModel& model, const HandKinematics& k, ObjectShape shape, std::span<const double> size,
                     const Eigen::Isometry3d& object_from_world) {
  const PalmSpec& palm = model.scaled_spec().palm;
  const Eigen::Affine3d object_from_hand = object_from_world * k.world_from_hand;
  double worst = 1e9;
  constexpr int n = 10;
  for (int i = 0; i <= n; ++i) {
    const double x = palm.half_width_mm * (2.0 * i / n - 1.0);
    const double zx =
        palm.half_thickness_mm * std::sqrt(std::max(0.0, 1 - (x / palm.half_width_mm) * (x / palm.half_width_mm)));
    for (int j = 0; j <= n; ++j) {
      const double y0 = -palm.half_length_mm - palm.bottom_cap_mm, y1 = palm.half_length_mm + palm.top_cap_mm;
      const double y = y0 + (y1 - y0) * j / n;
      double f = 1.0;
      if (y > palm.half_length_mm)
        f = std::sqrt(std::max(0.0, 1 - std::pow((y - palm.half_length_mm) / palm.top_cap_mm, 2)));
      if (y < -palm.half_length_mm)
        f = std::sqrt(std::max(0.0, 1 - std::pow((-y - palm.half_length_mm) / palm.bottom_cap_mm, 2)));
      worst = std::min(worst, SignedDistance(shape, size, object_from_hand * Eigen::Vector3d(x * f, y, zx * f)));
    }
  }
  return worst;
}

std::span<const double> ShapeParams(std::span<const double> object_params) { return object_params.subspan(7); }

// The digit's three flexion parameters (thumb: CMC flexion, MCP, IP).
int FlexionParam(int digit, int joint) { return DigitParam(digit) + 1 + joint; }

constexpr double kFingerMaxDeg[3] = {85, 100, 75};
constexpr double kFingerRateDeg[3] = {1.0, 1.2, 0.9};
constexpr double kThumbMaxDeg[3] = {40, 60, 70};
constexpr double kThumbRateDeg[3] = {0.6, 0.8, 1.0};

// Closes digit d around the object (autograsp, see the header) from its current angles.
void CloseDigit(const HandModel& model, int digit, ObjectShape shape, std::span<const double> object_params,
                std::array<double, kHandParams>* params, HandKinematics* k) {
  const Eigen::Isometry3d object_from_world = ObjectPose(object_params).inverse();
  const std::span<const double> size = ShapeParams(object_params);
  const double* max_deg = digit == 0 ? kThumbMaxDeg : kFingerMaxDeg;
  const double* rate_deg = digit == 0 ? kThumbRateDeg : kFingerRateDeg;
  bool moving[3] = {true, true, true};
  for (int step = 0; step < 300; ++step) {
    std::array<double, kHandParams> cand = *params;
    bool changed = false;
    for (int j = 0; j < 3; ++j) {
      if (!moving[j]) continue;
      double& a = cand[FlexionParam(digit, j)];
      const double next = std::min(a + rate_deg[j] * kDeg, max_deg[j] * kDeg);
      if (next <= a) {
        moving[j] = false;
        continue;
      }
      a = next;
      changed = true;
    }
    if (!changed) break;
    model.Compute(cand, k);
    const std::array<double, 3> c = DigitClearance(model, *k, digit, shape, size, object_from_world);
    int contact = -1;
    for (int s = 0; s < 3 && contact < 0; ++s) {
      if (c[s] < kContactClearanceMm) contact = s;
    }
    if (contact < 0) {
      *params = cand;
    } else {
      for (int j = 0; j <= contact; ++j) moving[j] = false;
    }
  }
}

Eigen::Quaterniond ToQuaternion(const Eigen::Matrix3d& r) { return Eigen::Quaterniond(r).normalized(); }

// Default sizes, and the rotation taking object axes to hand axes: the longest across the palm
// (hand x), the shortest along the fingers (hand y), the middle one along the palm normal.
Eigen::Matrix3d HandFromObjectRotation(ObjectShape shape, const std::vector<double>& size) {
  Eigen::Matrix3d r;
  if (shape == ObjectShape::kCylinder) {  // axis (object z) across the palm
    r.col(0) = Eigen::Vector3d::UnitY();
    r.col(1) = Eigen::Vector3d::UnitZ();
    r.col(2) = Eigen::Vector3d::UnitX();
    return r;
  }
  std::array<int, 3> order = {0, 1, 2};  // object axes, by increasing size
  std::sort(order.begin(), order.end(), [&](int a, int b) { return size[a] < size[b]; });
  Eigen::Matrix3d hand_axis_of_object = Eigen::Matrix3d::Zero();
  hand_axis_of_object.col(order[0]) = Eigen::Vector3d::UnitY();
  hand_axis_of_object.col(order[1]) = Eigen::Vector3d::UnitZ();
  hand_axis_of_object.col(order[2]) = Eigen::Vector3d::UnitX();
  if (hand_axis_of_object.determinant() < 0) hand_axis_of_object.col(order[0]) *= -1;
  return hand_axis_of_object;
}

// Extent of the object along the object-frame direction `dir_in_object` (support distance).
double Extent(ObjectShape shape, const std::vector<double>& s, const Eigen::Vector3d& d) {
  switch (shape) {
    case ObjectShape::kCuboid:
      return 0.5 * (std::abs(d.x()) * s[0] + std::abs(d.y()) * s[1] + std::abs(d.z()) * s[2]);
    case ObjectShape::kEllipsoid:
      return Eigen::Vector3d(d.x() * s[0], d.y() * s[1], d.z() * s[2]).norm();
    case ObjectShape::kCylinder:
      return s[0] * d.head<2>().norm() + 0.5 * s[1] * std::abs(d.z());
  }
  return 0;
}

Camera RingCamera(const HandObjectSynthOptions& o, double azimuth_deg, const Eigen::Vector3d& centre) {
  const double az = azimuth_deg * kDeg, el = o.ring_elevation_deg * kDeg;
  const Eigen::Vector3d horizontal(std::sin(az), 0, -std::cos(az));  // from the centre
  const Eigen::Vector3d position =
      centre + o.ring_radius_mm * (std::cos(el) * horizontal + std::sin(el) * Eigen::Vector3d(0, -1, 0));
  const Eigen::Vector3d z = (centre - position).normalized();
  const Eigen::Vector3d down(0, 1, 0);
  const Eigen::Vector3d y = (down - down.dot(z) * z).normalized();
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  world_from_cam.linear().col(0) = y.cross(z);
  world_from_cam.linear().col(1) = y;
  world_from_cam.linear().col(2) = z;
  world_from_cam.translation() = position;
  Camera c;
  c.intrinsics = {o.width, o.height, o.focal_px, o.focal_px, 0.5 * (o.width - 1), 0.5 * (o.height - 1)};
  c.cam_from_world = world_from_cam.inverse();
  return c;
}

double RingAzimuthDeg(int view) {
  static constexpr double kFirst[8] = {0, 180, 90, 270, 45, 225, 135, 315};
  if (view < 8) return kFirst[view];
  return kFirst[view - 8] + 22.5;
}

// Shade (lo..hi) of a pixel by the angle between the surface normal (from the depth image, over
// neighbours of the same label) and the viewing ray.
double Shade(const Image<float>& depth, const Image<std::uint8_t>& labels, const Camera& cam, int x, int y, double lo,
             double hi) {
  const std::uint8_t l = labels(x, y);
  const auto point = [&](int u, int v) { return cam.Unproject(u, v, depth(u, v)); };
  const auto same = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < depth.width() && v < depth.height() && labels(u, v) == l && depth(u, v) > 0;
  };
  const Eigen::Vector3d p = point(x, y);
  Eigen::Vector3d du, dv;
  if (same(x + 1, y)) {
    du = point(x + 1, y) - p;
  } else if (same(x - 1, y)) {
    du = p - point(x - 1, y);
  } else {
    return hi;
  }
  if (same(x, y + 1)) {
    dv = point(x, y + 1) - p;
  } else if (same(x, y - 1)) {
    dv = p - point(x, y - 1);
  } else {
    return hi;
  }
  const Eigen::Vector3d n = du.cross(dv);
  if (n.norm() < 1e-12) return hi;
  const double c = std::abs(n.normalized().dot(p.normalized()));
  return lo + (hi - lo) * c;
}

Rgb8 Scaled(Rgb8 c, double f) {
  return {static_cast<std::uint8_t>(std::lround(c[0] * f)), static_cast<std::uint8_t>(std::lround(c[1] * f)),
          static_cast<std::uint8_t>(std::lround(c[2] * f))};
}

}  // namespace

std::vector<double> HandObjectSynthOptions::EffectiveSize() const {
  if (!size_mm.empty()) return size_mm;
  switch (shape) {
    case ObjectShape::kCuboid:
      return {60, 80, 100};
    case ObjectShape::kEllipsoid:
      return {30, 40, 55};
    case ObjectShape::kCylinder:
      return {35, 120};
  }
  return {};
}

std::string HandObjectSynthOptions::Validate() const {
  const size_t want = shape == ObjectShape::kCylinder ? 2 : 3;
  if (!size_mm.empty() && size_mm.size() != want) {
    return std::string("object size: a ") + ObjectShapeName(shape) + " takes " + std::to_string(want) +
           " sizes (mm), got " + std::to_string(size_mm.size());
  }
  for (double s : size_mm) {
    if (!(std::isfinite(s) && s >= 10 && s <= 300)) return "object size: each size must be in [10, 300] mm";
  }
  if (views < 1 || views > 16) return "views must be in [1, 16], got " + std::to_string(views);
  if (frames < 1 || frames > 100000) return "frames must be in [1, 100000], got " + std::to_string(frames);
  if (!(std::isfinite(ring_radius_mm) && ring_radius_mm >= 250 && ring_radius_mm <= 5000)) {
    return "ring_radius_mm must be in [250, 5000]";
  }
  if (!(std::isfinite(ring_elevation_deg) && std::abs(ring_elevation_deg) <= 80)) {
    return "ring_elevation_deg must be in [-80, 80]";
  }
  if (width < 16 || height < 16 || width > 4096 || height > 4096) return "width and height must be in [16, 4096]";
  if (!(std::isfinite(focal_px) && focal_px > 0)) return "focal_px must be positive";
  return {};
}

double HandObjectPenetrationMm(const HandModel& model, std::span<const double> hand_params, ObjectShape shape,
                               std::span<const double> object_params) {
  HandKinematics k;
  model.Compute(hand_params, &k);
  const Eigen::Isometry3d object_from_world = ObjectPose(object_params).inverse();
  const std::span<const double> size = ShapeParams(object_params);
  double worst = PalmClearance(model, k, shape, size, object_from_world);
  for (int d = 0; d < kNumDigits; ++d) {
    for (double c : DigitClearance(model, k, d, shape, size, object_from_world)) worst = std::min(worst, c);
  }
  return std::max(0.0, -worst);
}

HandObjectScene SynthesizeHandObjectScene(const HandObjectSynthOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  const std::vector<double> size = o.EffectiveSize();
  const HandModel model(HandSpec::Default(), o.side);
  Rng rng(o.seed);

  // Random choices, all drawn here.
  const double palm_azimuth = rng.Uniform(0, 2 * kPi);  // where the palm faces
  const double tilt = rng.Uniform(-20, 20) * kDeg;
  const int free_finger = rng.Uniform() < 0.5 ? 1 : 4;
  const double free_phase = rng.Uniform(0, 2 * kPi);
  const double turn_deg = (rng.Uniform() < 0.5 ? -1 : 1) * rng.Uniform(6, 12);
  struct Wave {
    Eigen::Vector3d axis;
    double amplitude, hz, phase;
  };
  std::array<Wave, 3> rot_waves, move_waves;
  const double rot_amplitude_deg[3] = {18, 12, 10};  // sum 40: |rotation| <= 40 degrees
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    rot_waves[i] = {axis.normalized(), rot_amplitude_deg[i] * kDeg, rng.Uniform(0.12, 0.4), rng.Uniform(0, 2 * kPi)};
  }
  for (int i = 0; i < 3; ++i) {
    move_waves[i] = {Eigen::Vector3d::Unit(i), rng.Uniform(25, 35), rng.Uniform(0.1, 0.35), rng.Uniform(0, 2 * kPi)};
  }

  // world_from_hand at rest: the object's long axis (hand x) upright, the palm facing a
  // horizontal direction, tilted a little.
  Eigen::Matrix3d base;
  const Eigen::Vector3d hx(0, -1, 0);
  const Eigen::Vector3d hz(std::sin(palm_azimuth), 0, std::cos(palm_azimuth));
  base.col(0) = hx;
  base.col(1) = hz.cross(hx);
  base.col(2) = hz;
  base = Eigen::AngleAxisd(tilt, base.col(1)).toRotationMatrix() * base;

  const Eigen::Matrix3d hand_from_object0 = HandFromObjectRotation(o.shape, size);
  // Along the fingers: the object's distal side near the MCP row.
  const double mcp_y = model.scaled_spec().digits[2].base_mm.y();
  const double y_extent = Extent(o.shape, size, hand_from_object0.transpose() * Eigen::Vector3d::UnitY());
  const double rounded = o.shape == ObjectShape::kCuboid ? 1.0 : 0.6;
  const double object_y = mcp_y - rounded * y_extent;

  HandObjectScene scene;
  const double duration = o.frames / kFps;
  std::vector<Eigen::Vector3d> object_centres;
  for (int f = 0; f < o.frames; ++f) {
    const double t = f / kFps;
    // In the hand: turn about the palm normal in the middle third.
    const double u = (t - duration / 3) / (duration / 3);
    const double turn = u > 0 && u < 1 ? turn_deg * kDeg * std::pow(std::sin(kPi * u), 2) : 0.0;
    const Eigen::Matrix3d r_ho =
        Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * hand_from_object0;

    // Rigid motion of the grasp.
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (const Wave& wave : rot_waves) w += wave.amplitude * std::sin(2 * kPi * wave.hz * t + wave.phase) * wave.axis;
    const Eigen::Matrix3d motion =
        w.norm() > 1e-12 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const Wave& wave : move_waves) d += wave.amplitude * std::sin(2 * kPi * wave.hz * t + wave.phase) * wave.axis;
    d *= 60.0 / 35.0 / std::sqrt(3.0);  // |d| <= 60 mm
    const Eigen::Matrix3d r_wh = motion * base;

    // Hand at the open pose, in its own frame first (palm centre at the origin).
    std::array<double, kHandParams> hp{};
    hp[3] = 1.0;
    hp[DigitParam(0)] = 10 * kDeg;  // thumb slightly abducted
    std::vector<double> op(7 + size.size());
    std::copy(size.begin(), size.end(), op.begin() + 7);
    const Eigen::Quaterniond q_ho = ToQuaternion(r_ho);
    op[3] = q_ho.w(), op[4] = q_ho.x(), op[5] = q_ho.y(), op[6] = q_ho.z();
    op[1] = object_y;
    // Push out along the palm normal until the open hand is clear of it.
    for (double z = 0; z < 400; z += 0.5) {
      op[2] = z;
      if (HandObjectPenetrationMm(model, hp, o.shape, op) == 0.0) break;
    }
    op[2] += kPalmGapMm;
    HandKinematics k;
    for (int digit = 0; digit < kNumDigits; ++digit) CloseDigit(model, digit, o.shape, op, &hp, &k);
    // The free finger stays off the object, moving a little.
    const double lift = 0.4 + 0.15 * std::sin(2 * kPi * 0.5 * t + free_phase);
    for (int j = 0; j < 3; ++j) hp[FlexionParam(free_finger, j)] *= lift;
    hp[DigitParam(free_finger)] = (free_finger == 1 ? 6 : -8) * kDeg * (1 + std::sin(2 * kPi * 0.3 * t + free_phase));
    if (HandObjectPenetrationMm(model, hp, o.shape, op) > 0.0) {
      // Lifting could only move it away; keep the contact angles if not.
      for (int j = 0; j < 3; ++j) hp[FlexionParam(free_finger, j)] /= lift;
      hp[DigitParam(free_finger)] = 0;
    }

    // To the world: the object's centre at kObjectMeanMm + d.
    const Eigen::Vector3d object_in_hand(op[0], op[1], op[2]);
    const Eigen::Vector3d object_w = kObjectMeanMm + d;
    const Eigen::Vector3d palm_w = object_w - r_wh * object_in_hand;
    const Eigen::Quaterniond q_wh = ToQuaternion(r_wh);
    const Eigen::Quaterniond q_wo = ToQuaternion(r_wh * r_ho);
    hp[0] = palm_w.x(), hp[1] = palm_w.y(), hp[2] = palm_w.z();
    hp[3] = q_wh.w(), hp[4] = q_wh.x(), hp[5] = q_wh.y(), hp[6] = q_wh.z();
    op[0] = object_w.x(), op[1] = object_w.y(), op[2] = object_w.z();
    op[3] = q_wo.w(), op[4] = q_wo.x(), op[5] = q_wo.y(), op[6] = q_wo.z();
    scene.hand_params.push_back(hp);
    scene.object_params.push_back(op);
    object_centres.push_back(object_w);
  }

  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : object_centres) centre += c;
  centre /= static_cast<double>(object_centres.size());
  for (int v = 0; v < o.views; ++v) {
    scene.rig.names.push_back("view" + std::to_string(v));
    scene.rig.cameras.push_back(RingCamera(o, RingAzimuthDeg(v), centre));
  }
  return scene;
}

std::string HandObjectSynthSummary::Report() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "wrote %d frames x %d views to %s\n"
                "object hides part of the hand in %.0f%% of the views, %d of %d frames; max "
                "penetration %.2f mm; %.1f s",
                frames, views, dir.c_str(), 100 * occluded_view_fraction, frames_with_occlusion, frames,
                max_penetration_mm, seconds);
  return buf;
}

HandObjectSynthSummary WriteHandObjectSequence(const std::string& dir, const HandObjectSynthOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const HandObjectScene scene = SynthesizeHandObjectScene(o);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create the sequence folder");

  const HandModel model(HandSpec::Default(), o.side);
  auto hand = std::make_shared<HandDecoder>(model);
  auto object = std::make_shared<ObjectDecoder>(o.shape);
  const CompositeDecoder composite({hand, object});
  const std::vector<double> size = o.EffectiveSize();
  const std::uint8_t hand_label = o.side == Side::kRight ? kSynthRightHandLabel : kSynthLeftHandLabel;

  WriteCameraRig((fs::path(dir) / "cameras.json").string(), scene.rig);
  PoseRecordWriter truth((fs::path(dir) / "groundtruth.jsonl").string());
  HandObjectSynthSummary summary;
  summary.dir = dir;
  summary.frames = o.frames;
  summary.views = o.views;
  int occluded_views = 0;
  std::vector<Primitive> all(composite.num_primitives()), hand_only(kHandPrimitives);
  std::vector<double> params(composite.num_params());
  for (int f = 0; f < o.frames; ++f) {
    const auto& hp = scene.hand_params[f];
    const auto& op = scene.object_params[f];
    std::copy(hp.begin(), hp.end(), params.begin());
    std::copy(op.begin(), op.end(), params.begin() + kHandParams);
    composite.Decode(params, all);
    hand->Decode(hp, hand_only);
    summary.max_penetration_mm = std::max(summary.max_penetration_mm, HandObjectPenetrationMm(model, hp, o.shape, op));

    MultiViewFrame frame;
    frame.index = f;
    std::vector<Image<std::uint8_t>> labels;
    bool occluded_here = false;
    for (int v = 0; v < o.views; ++v) {
      const Camera& cam = scene.rig.cameras[v];
      const RenderedImages r = RenderImages(all, cam);
      const RenderedImages h = RenderImages(hand_only, cam);
      Image<Rgb8> color(o.width, o.height, kBackground);
      Image<std::uint8_t> label(o.width, o.height, 0);
      int hidden = 0;
      for (int y = 0; y < o.height; ++y) {
        for (int x = 0; x < o.width; ++x) {
          const std::uint8_t l = r.labels(x, y);
          if (l == 0) continue;
          const bool is_object = (l & kNonSkinLabelBit) != 0;
          label(x, y) = is_object ? kSynthObjectLabel : hand_label;
          color(x, y) = is_object ? Scaled(kObjectColor, Shade(r.depth_mm, r.labels, cam, x, y, 0.5, 1.0))
                                  : Scaled(kSkin, Shade(r.depth_mm, r.labels, cam, x, y, 0.72, 1.0));
          if (is_object && h.labels(x, y) != 0) ++hidden;
        }
      }
      if (hidden >= kMinOccludedPixels) {
        ++occluded_views;
        occluded_here = true;
      }
      frame.color.push_back(std::move(color));
      if (o.depth) frame.depth_mm.push_back(r.depth_mm);
      labels.push_back(std::move(label));
    }
    summary.frames_with_occlusion += occluded_here ? 1 : 0;
    WriteMultiViewFrame(dir, frame, o.labels ? &labels : nullptr);

    PoseRecord record = MakePoseRecord(f, model, hp);
    // Hand-object records: world frame, the hands form with params.
    ObjectPoseRecord obj;
    obj.type = ObjectShapeName(o.shape);
    obj.name = obj.type;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    world_from_object.translation() << op[0], op[1], op[2];
    world_from_object.linear() = Eigen::Quaterniond(op[3], op[4], op[5], op[6]).toRotationMatrix();
    obj.world_from_object = world_from_object;
    obj.size_mm = size;
    record.objects.push_back(obj);
    truth.Write(record);
  }
  truth.Commit();
  summary.occluded_view_fraction = static_cast<double>(occluded_views) / (o.frames * o.views);

  nlohmann::json meta = {
      {"what", "mbtrack synthetic hand-object sequence (io/hand_object_synth.h)"},
      {"seed", o.seed},
      {"frames", o.frames},
      {"fps", kFps},
      {"views", o.views},
      {"world_frame", "camera-like: x right, y down, z forward, mm"},
      {"rig", {{"layout", "ring"}, {"radius_mm", o.ring_radius_mm}, {"ring_elevation_deg", o.ring_elevation_deg}}},
      {"hands", {SideName(o.side)}},
      {"objects",
       {{{"name", ObjectShapeName(o.shape)},
         {"type", ObjectShapeName(o.shape)},
         {"label", kSynthObjectLabel},
         {"size_mm", size}}}},
      {"label_ids",
       {{"0", "background"},
        {std::to_string(hand_label), std::string(SideName(o.side)) + " hand"},
        {std::to_string(kSynthObjectLabel), ObjectShapeName(o.shape)}}},
      {"colors",
       {{"hand", {212, 158, 128}},
        {"hand_shade", {0.72, 1.0}},
        {"object", {70, 95, 190}},
        {"object_shade", {0.5, 1.0}},
        {"background", {25, 25, 28}}}},
      {"max_penetration_mm", summary.max_penetration_mm},
      {"occluded_view_fraction", summary.occluded_view_fraction},
  };
  nlohmann::json azimuths = nlohmann::json::array();
  for (int v = 0; v < o.views; ++v) azimuths.push_back(RingAzimuthDeg(v));
  meta["rig"]["azimuths_deg"] = azimuths;
  WriteTextFile((fs::path(dir) / "meta.json").string(), meta.dump(2) + "\n");
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace mbtrack
