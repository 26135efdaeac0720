#include "mbtrack/model/object_model.h"

#include <stdexcept>

namespace mbtrack {

const char* ObjectShapeName(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::kEllipsoid:
      return "ellipsoid";
    case ObjectShape::kCylinder:
      return "cylinder";
    case ObjectShape::kCuboid:
      return "cuboid";
  }
  return "?";
}

ObjectShape ParseObjectShape(const std::string& name) {
  for (ObjectShape s : {ObjectShape::kCuboid, ObjectShape::kEllipsoid, ObjectShape::kCylinder}) {
    if (name == ObjectShapeName(s)) return s;
  }
  throw std::invalid_argument("unknown object \"" + name + "\" (cuboid, ellipsoid or cylinder)");
}

ObjectDecoder::ObjectDecoder(ObjectShape shape, double min_size_mm, double max_size_mm, std::uint8_t label)
    : shape_(shape), min_size_mm_(min_size_mm), max_size_mm_(max_size_mm), label_(label) {
  if (!(min_size_mm > 0 && max_size_mm >= min_size_mm)) {
    throw std::invalid_argument("ObjectDecoder: need 0 < min_size_mm <= max_size_mm");
  }
  if (!(label & kNonSkinLabelBit) || label > kMaxLabel) {
    throw std::invalid_argument("ObjectDecoder: object labels must lie in [129, 254]");
  }
}

int ObjectDecoder::num_shape_params() const { return shape_ == ObjectShape::kCylinder ? 2 : 3; }

Bounds ObjectDecoder::ParamBounds() const {
  Bounds b = Bounds::Uniform(num_params(), -1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    b.lower[i] = -5000.0;
    b.upper[i] = 5000.0;
  }
  for (int i = 7; i < num_params(); ++i) {
    b.lower[i] = min_size_mm_;
    b.upper[i] = max_size_mm_;
  }
  return b;
}

std::vector<std::string> ObjectDecoder::ParamNames() const {
  std::vector<std::string> names = {"x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"};
  switch (shape_) {
    case ObjectShape::kEllipsoid:
      names.insert(names.end(), {"semi_axis_x_mm", "semi_axis_y_mm", "semi_axis_z_mm"});
      break;
    case ObjectShape::kCylinder:
      names.insert(names.end(), {"radius_mm", "height_mm"});
      break;
    case ObjectShape::kCuboid:
      names.insert(names.end(), {"size_x_mm", "size_y_mm", "size_z_mm"});
      break;
  }
  return names;
}

std::vector<LabelInfo> ObjectDecoder::Labels() const { return {{label_, "object", ObjectShapeName(shape_)}}; }

void ObjectDecoder::Decode(std::span<const double> params, std::span<Primitive> out) const {
  Eigen::Affine3d world_from_object = Eigen::Affine3d::Identity();
  world_from_object.translation() << params[0], params[1], params[2];
  Eigen::Quaterniond q(params[3], params[4], params[5], params[6]);
  if (q.norm() > 1e-12) world_from_object.linear() = q.normalized().toRotationMatrix();
  Primitive& p = out[0];
  p = Primitive{};
  p.label = label_;
  switch (shape_) {
    case ObjectShape::kEllipsoid:
      p.kind = PrimitiveKind::kEllipsoid;
      p.world_from_unit = world_from_object * Eigen::Scaling(Eigen::Vector3d(params[7], params[8], params[9]));
      break;
    case ObjectShape::kCylinder: {
      // Unit cone z in [0, 1] -> centred along the object's z axis.
      p.kind = PrimitiveKind::kCone;
      p.capped = true;
      Eigen::Affine3d local = Eigen::Affine3d::Identity();
      local.linear() = Eigen::Vector3d(params[7], params[7], params[8]).asDiagonal();
      local.translation() = Eigen::Vector3d(0, 0, -0.5 * params[8]);
      p.world_from_unit = world_from_object * local;
      break;
    }
    case ObjectShape::kCuboid:
      p.kind = PrimitiveKind::kBox;
      p.world_from_unit = world_from_object * Eigen::Scaling(Eigen::Vector3d(params[7], params[8], params[9]) * 0.5);
      break;
  }
}

}  // namespace mbtrack
