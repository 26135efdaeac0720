#include "mbtrack/model/hand_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

HandSpec Scaled(const HandSpec& spec) {
  HandSpec s = spec;
  const double k = spec.scale;
  for (double* v : {&s.palm.half_width_mm, &s.palm.half_thickness_mm, &s.palm.half_length_mm, &s.palm.top_cap_mm,
                    &s.palm.bottom_cap_mm}) {
    *v *= k;
  }
  for (auto& d : s.digits) {
    d.base_mm *= k;
    for (double& l : d.lengths_mm) l *= k;
    for (double& r : d.radii_mm) r *= k;
  }
  s.scale = 1.0;
  return s;
}

// The in-place writers below set every field of a primitive where the decoder keeps it:
// returning one by value and copying it cost a store-forwarding stall per primitive (the copy's
// wide loads over the callee's narrow stores), 9% of `bench render`.
void SetEllipsoid(const Eigen::Matrix3d& axes_frame, const Eigen::Vector3d& centre, const Eigen::Vector3d& semi_axes,
                  Primitive* out) {
  out->kind = PrimitiveKind::kEllipsoid;
  out->capped = false;
  out->label = 1;
  out->taper = 1.0;
  Eigen::Matrix4d& m = out->world_from_unit.matrix();
  m.topLeftCorner<3, 3>() = axes_frame * semi_axes.asDiagonal();
  m.row(3) << 0.0, 0.0, 0.0, 1.0;
  m.topRightCorner<3, 1>() = centre;
}

void SetSphere(const Eigen::Vector3d& centre, double r, Primitive* out) {
  out->kind = PrimitiveKind::kEllipsoid;
  out->capped = false;
  out->label = 1;
  out->taper = 1.0;
  Eigen::Matrix4d& m = out->world_from_unit.matrix();
  m.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * r;
  m.row(3) << 0.0, 0.0, 0.0, 1.0;
  m.topRightCorner<3, 1>() = centre;
}

// Quaternion parameters to a rotation; a (near) zero quaternion, which a search can propose,
// means identity.
Eigen::Matrix3d RotationFromParams(std::span<const double> params) {
  Eigen::Quaterniond q(params[kHandQuaternion], params[kHandQuaternion + 1], params[kHandQuaternion + 2],
                       params[kHandQuaternion + 3]);
  const double n = q.norm();
  if (!(n > 1e-12)) return Eigen::Matrix3d::Identity();
  q.coeffs() /= n;
  return q.toRotationMatrix();
}

}  // namespace

const char* HandPrimitiveName(int i) {
  static const char* const kNames[kHandPrimitives] = {
      "palm",         "palm_distal_cap", "palm_proximal_cap", "thumb_metacarpal", "thumb_mcp",       "thumb_ip",
      "thumb_tip",    "thumb_proximal",  "thumb_distal",      "index_mcp",        "index_pip",       "index_dip",
      "index_tip",    "index_proximal",  "index_middle",      "index_distal",     "middle_mcp",      "middle_pip",
      "middle_dip",   "middle_tip",      "middle_proximal",   "middle_middle",    "middle_distal",   "ring_mcp",
      "ring_pip",     "ring_dip",        "ring_tip",          "ring_proximal",    "ring_middle",     "ring_distal",
      "little_mcp",   "little_pip",      "little_dip",        "little_tip",       "little_proximal", "little_middle",
      "little_distal"};
  return kNames[i];
}

HandModel::HandModel(const HandSpec& spec, Side side) : side_(side) {
  if (auto msg = spec.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  spec_ = Scaled(spec);
  for (int d = 0; d < kNumDigits; ++d) {
    const DigitSpec& g = spec_.digits[d];
    rest_rotation_[d] = Rz(-g.rest_abduction_rad) * Rx(g.rest_flexion_rad) * Ry(g.rest_twist_rad);
  }
}

namespace {

// frame = frame * Rx(angle), in place: columns y and z rotate about x.
void RotateX(Eigen::Matrix3d* frame, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector3d y = frame->col(1), z = frame->col(2);
  frame->col(1) = c * y + s * z;
  frame->col(2) = c * z - s * y;
}

// frame = frame * Rz(angle), in place.
void RotateZ(Eigen::Matrix3d* frame, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector3d x = frame->col(0), y = frame->col(1);
  frame->col(0) = c * x + s * y;
  frame->col(1) = c * y - s * x;
}

}  // namespace

void HandModel::Compute(std::span<const double> params, HandKinematics* out) const {
  Kinematics(params, &out->world_from_hand, out->primitives.data(), out->keypoints.data(),
             out->collision_spheres.data());
}

void HandModel::ComputePrimitives(std::span<const double> params, std::span<Primitive> out,
                                  std::span<Sphere> spheres) const {
  if (out.size() < kHandPrimitives) throw std::invalid_argument("ComputePrimitives: room for fewer than 37 primitives");
  if (!spheres.empty() && spheres.size() < kHandCollisionSpheres) {
    throw std::invalid_argument("ComputePrimitives: room for fewer than 25 collision spheres");
  }
  Kinematics(params, nullptr, out.data(), nullptr, spheres.empty() ? nullptr : spheres.data());
}

CollisionSpheres HandModel::ComputeCollisionSpheres(std::span<const double> params) const {
  CollisionSpheres spheres;
  Kinematics(params, nullptr, nullptr, nullptr, spheres.data());
  return spheres;
}

// Every output may be null: what is not asked for is not computed (the same arithmetic either
// way, so the outputs of every variant are bit-identical).
void HandModel::Kinematics(std::span<const double> params, Eigen::Affine3d* world_from_hand, Primitive* prims,
                           Eigen::Vector3d* kp, Sphere* spheres) const {
  const PalmSpec& palm = spec_.palm;
  // Rotation-only arithmetic (3x3 frames and points), cheaper than chaining 4x4 transforms.
  Eigen::Matrix3d hand_axes = RotationFromParams(params);
  if (side_ == Side::kLeft) hand_axes.col(0) *= -1.0;  // mirror x
  const Eigen::Vector3d origin(params[kHandPosition], params[kHandPosition + 1], params[kHandPosition + 2]);
  if (world_from_hand) {
    world_from_hand->linear() = hand_axes;
    world_from_hand->translation() = origin;
  }
  auto to_world = [&](const Eigen::Vector3d& p_in_hand) { return origin + hand_axes * p_in_hand; };

  // Palm: elliptic cylinder along y (cross-section axes x and z) and two ellipsoid caps whose
  // central cross-sections equal the cylinder's, so the cylinder's end disks stay inside them.
  {
    const Eigen::Vector3d a = to_world({0, -palm.half_length_mm, 0});
    const Eigen::Vector3d b = to_world({0, palm.half_length_mm, 0});
    if (prims) {
      SetSegmentCone(a, b, 1.0, 1.0, hand_axes.col(0) * palm.half_width_mm, hand_axes.col(2) * palm.half_thickness_mm,
                     &prims[0]);
      SetEllipsoid(hand_axes, b, {palm.half_width_mm, palm.top_cap_mm, palm.half_thickness_mm}, &prims[1]);
      SetEllipsoid(hand_axes, a, {palm.half_width_mm, palm.bottom_cap_mm, palm.half_thickness_mm}, &prims[2]);
    }
    if (kp) kp[0] = to_world({0, -palm.half_length_mm - palm.bottom_cap_mm, 0});
    // Collision spheres across the palm: three near the knuckles, two near the wrist.
    const double r = palm.half_thickness_mm;
    const double xs = 0.55 * palm.half_width_mm;
    const double yd = 0.55 * palm.half_length_mm;
    const Eigen::Vector3d palm_centres[5] = {{-xs, yd, 0},
                                             {0, yd, 0},
                                             {xs, yd, 0},
                                             {-0.35 * palm.half_width_mm, -yd, 0},
                                             {0.35 * palm.half_width_mm, -yd, 0}};
    if (spheres) {
      for (int i = 0; i < 5; ++i) spheres[i] = {to_world(palm_centres[i]), r};
    }
  }

  int prim = 3;
  for (int d = 0; d < kNumDigits; ++d) {
    const DigitSpec& g = spec_.digits[d];
    const double* angle = &params[DigitParam(d)];
    // Joint frames: frame[k] is at joint k (base, then two more) with the segment along +y.
    Eigen::Matrix3d frame[3];
    frame[0] = hand_axes * rest_rotation_[d];
    RotateZ(&frame[0], -angle[0]);
    RotateX(&frame[0], angle[1]);
    Eigen::Vector3d joint[4];
    joint[0] = to_world(g.base_mm);
    for (int k = 1; k < 3; ++k) {
      joint[k] = joint[k - 1] + g.lengths_mm[k - 1] * frame[k - 1].col(1);
      frame[k] = frame[k - 1];
      RotateX(&frame[k], angle[k + 1]);
    }
    joint[3] = joint[2] + g.lengths_mm[2] * frame[2].col(1);
    if (kp) {
      for (int k = 0; k < 4; ++k) kp[1 + 4 * d + k] = joint[k];
    }

    auto cone = [&](int k, double ra, double rb) {
      SetSegmentCone(joint[k], joint[k + 1], ra, rb, frame[k].col(0), frame[k].col(2), &prims[prim++]);
    };
    const auto& r = g.radii_mm;
    auto lerp = [&](int k, double t) { return joint[k] + t * (joint[k + 1] - joint[k]); };
    if (d == 0) {  // thumb: metacarpal ellipsoid, 3 spheres, 2 cones
      if (prims) {
        SetEllipsoid(frame[0], lerp(0, 0.5), {r[0], 0.5 * g.lengths_mm[0], r[0]}, &prims[prim++]);
        for (int k = 1; k < 4; ++k) SetSphere(joint[k], r[k], &prims[prim++]);
        cone(1, r[1], r[2]);
        cone(2, r[2], r[3]);
      }
      if (spheres) {
        spheres[21] = {lerp(0, 0.5), r[0]};
        spheres[22] = {lerp(1, 1.0 / 3), r[1]};
        spheres[23] = {lerp(1, 2.0 / 3), 0.5 * (r[1] + r[2])};
        spheres[24] = {lerp(2, 0.5), 0.5 * (r[2] + r[3])};
      }
    } else {  // finger: 4 spheres, 3 cones
      if (prims) {
        for (int k = 0; k < 4; ++k) SetSphere(joint[k], r[k], &prims[prim++]);
        for (int k = 0; k < 3; ++k) cone(k, r[k], r[k + 1]);
      }
      if (spheres) {
        const int s = 5 + 4 * (d - 1);
        spheres[s + 0] = {lerp(0, 0.25), 0.75 * r[0] + 0.25 * r[1]};
        spheres[s + 1] = {lerp(0, 0.75), 0.25 * r[0] + 0.75 * r[1]};
        spheres[s + 2] = {lerp(1, 0.5), 0.5 * (r[1] + r[2])};
        spheres[s + 3] = {lerp(2, 0.5), 0.5 * (r[2] + r[3])};
      }
    }
  }
  if (prims) {
    for (int i = 0; i < kHandPrimitives; ++i) prims[i].label = static_cast<std::uint8_t>(1 + i);
  }
}

std::array<Eigen::Vector3d, kHandKeypoints> HandModel::Keypoints(std::span<const double> params) const {
  HandKinematics k;
  Compute(params, &k);
  return k.keypoints;
}

std::array<double, kHandParams> HandModel::OpenPalmPose(const Eigen::Vector3d& position_mm, Side /*side*/) {
  // Rotation by pi about x: hand +y (distal) -> camera -y (up), hand +z (palmar) -> camera -z
  // (towards the camera). The same rotation shows the mirrored left hand's palm too.
  std::array<double, kHandParams> p{};
  p[0] = position_mm.x();
  p[1] = position_mm.y();
  p[2] = position_mm.z();
  p[3] = 0.0;
  p[4] = 1.0;
  // Slight natural flexion of the fingers and a relaxed thumb.
  for (int d = 1; d < kNumDigits; ++d) {
    p[DigitParam(d) + 1] = 10 * kDeg;
    p[DigitParam(d) + 2] = 10 * kDeg;
    p[DigitParam(d) + 3] = 5 * kDeg;
  }
  p[DigitParam(0) + 2] = 10 * kDeg;
  p[DigitParam(0) + 3] = 10 * kDeg;
  return p;
}

Bounds HandModel::ParamBounds() {
  Bounds b = Bounds::Uniform(kHandParams, -1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    b.lower[kHandPosition + i] = -5000.0;
    b.upper[kHandPosition + i] = 5000.0;
  }
  for (int d = 0; d < kNumDigits; ++d) {
    for (int a = 0; a < 4; ++a) {
      b.lower[DigitParam(d) + a] = kHandAngleBoundsDeg[d][a][0] * kDeg;
      b.upper[DigitParam(d) + a] = kHandAngleBoundsDeg[d][a][1] * kDeg;
    }
  }
  return b;
}

std::vector<std::string> HandModel::ParamNames() {
  std::vector<std::string> names = {"x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"};
  static const char* const kThumb[4] = {"cmc_abduction", "cmc_flexion", "mcp_flexion", "ip_flexion"};
  static const char* const kFinger[4] = {"mcp_abduction", "mcp_flexion", "pip_flexion", "dip_flexion"};
  for (int d = 0; d < kNumDigits; ++d) {
    for (int a = 0; a < 4; ++a) {
      names.push_back(std::string(DigitName(d)) + "_" + (d == 0 ? kThumb[a] : kFinger[a]));
    }
  }
  return names;
}

double HandModel::AbductionAngle(std::span<const double> params, int digit) const {
  return spec_.digits[digit].rest_abduction_rad + params[DigitParam(digit)];
}

HandDecoder::HandDecoder(HandModel model, std::uint8_t label_base) : model_(std::move(model)), label_base_(label_base) {
  if (label_base < 1 || label_base + kHandPrimitives - 1 > 127) {
    throw std::invalid_argument("HandDecoder: skin labels must lie in [1, 127]");
  }
}

std::vector<LabelInfo> HandDecoder::Labels() const {
  std::vector<LabelInfo> labels;
  const std::string entity = std::string(SideName(model_.side())) + "_hand";
  for (int i = 0; i < kHandPrimitives; ++i) {
    labels.push_back({static_cast<std::uint8_t>(label_base_ + i), entity, HandPrimitiveName(i)});
  }
  return labels;
}

void HandDecoder::Decode(std::span<const double> params, std::span<Primitive> out) const {
  DecodeWithSpheres(params, out, {});
}

void HandDecoder::DecodeWithSpheres(std::span<const double> params, std::span<Primitive> out,
                                    std::span<Sphere> spheres) const {
  model_.ComputePrimitives(params, out.first(kHandPrimitives), spheres);
  for (int i = 0; i < kHandPrimitives; ++i) out[i].label = static_cast<std::uint8_t>(label_base_ + i);
}
}  // namespace mbtrack
