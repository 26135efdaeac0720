// Decoders map a parameter vector to primitive instances (the seed framework's "decoders").
//
// A single hand, two hands, a hand with an object: each is a Decoder, and compositions are
// built with CompositeDecoder rather than by copying models. Decoders are immutable after
// construction and thread-safe; Decode allocates nothing.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/bounds.h"
#include "mbtrack/model/primitive.h"

namespace mbtrack {

class Decoder {
 public:
  virtual ~Decoder() = default;

  /// Length of a parameter vector.
  virtual int num_params() const = 0;
  /// Number of primitives Decode writes.
  virtual int num_primitives() const = 0;
  /// Valid range of every parameter.
  virtual Bounds ParamBounds() const = 0;
  /// One short name per parameter, e.g. "index_mcp_flexion".
  virtual std::vector<std::string> ParamNames() const = 0;
  /// Every label this decoder writes, each once. Skin parts use labels without
  /// kNonSkinLabelBit, others with it.
  virtual std::vector<LabelInfo> Labels() const = 0;
  /// Writes num_primitives() primitives for `params` (num_params() values) into `out`.
  virtual void Decode(std::span<const double> params, std::span<Primitive> out) const = 0;
  /// Collision spheres DecodeWithSpheres writes (0: the decoder has no collision model).
  virtual int num_spheres() const { return 0; }
  /// Decode, and the num_spheres() collision spheres of the same parameters into `spheres`,
  /// from the same forward kinematics (a penalty then needs no second pass). Empty `spheres`:
  /// Decode alone.
  virtual void DecodeWithSpheres(std::span<const double> params, std::span<Primitive> out,
                                 std::span<Sphere> /*spheres*/) const {
    Decode(params, out);
  }
};

}  // namespace mbtrack
