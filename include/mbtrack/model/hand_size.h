// A hand's size relative to a base spec, in three factors a calibration can estimate: one global
// scale, the palm's width (with the digits' bases spread across it) and the digits' length. Real
// hands differ from the default in all three: the real meshes of ../shared/realdata have their
// MCP joints 16-24% farther apart than the default model's, and fingers 2-3% longer.
#pragma once

#include <string>

#include "mbtrack/model/hand_spec.h"

namespace mbtrack {

struct HandSize {
  double scale = 1.0;          // every length
  double palm_width = 1.0;     // the palm's width and the digit bases' offsets across it
  double finger_length = 1.0;  // the phalanges of the four fingers and the thumb

  /// Empty when every factor is in [0.5, 2], else a message naming it.
  std::string Validate() const;
};

/// `base` resized by `size` (base.scale multiplied by size.scale). Throws std::invalid_argument
/// for an invalid size.
HandSpec ResizeHandSpec(const HandSpec& base, const HandSize& size);

}  // namespace mbtrack
