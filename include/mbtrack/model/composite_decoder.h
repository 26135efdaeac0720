// A Decoder made of other decoders side by side: two hands (27 + 27 = 54 parameters), a hand and
// an object (27 + 7 + shape), ... Parameters are the children's, concatenated in order;
// primitives likewise. Labels are renumbered so they stay unique: skin labels from 1 upwards,
// non-skin labels from 129 upwards, in child order.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "mbtrack/model/decoder.h"

namespace mbtrack {

class CompositeDecoder final : public Decoder {
 public:
  /// Throws std::invalid_argument if empty or if labels do not fit in 8 bits.
  explicit CompositeDecoder(std::vector<std::shared_ptr<const Decoder>> children);

  int num_children() const { return static_cast<int>(children_.size()); }
  const Decoder& child(int i) const { return *children_[i].decoder; }
  /// Index of child i's first parameter / primitive.
  int param_offset(int i) const { return children_[i].param_offset; }
  int primitive_offset(int i) const { return children_[i].primitive_offset; }
  int sphere_offset(int i) const { return children_[i].sphere_offset; }

  int num_params() const override { return num_params_; }
  int num_primitives() const override { return num_primitives_; }
  Bounds ParamBounds() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<LabelInfo> Labels() const override;
  void Decode(std::span<const double> params, std::span<Primitive> out) const override;
  /// The children's spheres, concatenated in order.
  int num_spheres() const override { return num_spheres_; }
  void DecodeWithSpheres(std::span<const double> params, std::span<Primitive> out,
                         std::span<Sphere> spheres) const override;

 private:
  struct Child {
    std::shared_ptr<const Decoder> decoder;
    int param_offset = 0;
    int primitive_offset = 0;
    int sphere_offset = 0;
    std::array<std::uint8_t, 256> label_map{};  // child label -> composite label
  };
  std::vector<Child> children_;
  int num_params_ = 0;
  int num_primitives_ = 0;
  int num_spheres_ = 0;
};

}  // namespace mbtrack
