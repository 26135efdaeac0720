// Parametric manipulated objects of attachment A: ellipsoid (3 shape parameters: semi-axes),
// cylinder (2: radius, height) and cuboid (3: edge lengths), each with a 7-parameter pose.
//
// Parameter layout: 0-2 centre position (mm), 3-6 orientation quaternion (w, x, y, z), then the
// shape parameters in mm. Objects are not skin: their labels carry kNonSkinLabelBit.
#pragma once

#include "mbtrack/model/decoder.h"

namespace mbtrack {

enum class ObjectShape { kEllipsoid, kCylinder, kCuboid };

/// "ellipsoid", "cylinder", "cuboid".
const char* ObjectShapeName(ObjectShape shape);
/// The shape named `name`; throws std::invalid_argument listing the names otherwise.
ObjectShape ParseObjectShape(const std::string& name);

class ObjectDecoder final : public Decoder {
 public:
  /// Shape parameters are searched in [min_size_mm, max_size_mm].
  explicit ObjectDecoder(ObjectShape shape, double min_size_mm = 5.0, double max_size_mm = 400.0,
                         std::uint8_t label = kNonSkinLabelBit | 1);

  ObjectShape shape() const { return shape_; }
  /// 3, 2 or 3.
  int num_shape_params() const;
  int num_params() const override { return 7 + num_shape_params(); }
  int num_primitives() const override { return 1; }
  Bounds ParamBounds() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<LabelInfo> Labels() const override;
  void Decode(std::span<const double> params, std::span<Primitive> out) const override;

 private:
  ObjectShape shape_;
  double min_size_mm_;
  double max_size_mm_;
  std::uint8_t label_;
};

}  // namespace mbtrack
