#include "mbtrack/model/hand_size.h"

#include <cmath>
#include <stdexcept>

namespace mbtrack {

std::string HandSize::Validate() const {
  const auto bad = [](double v) { return !(std::isfinite(v) && v >= 0.5 && v <= 2.0); };
  if (bad(scale)) return "hand size: scale must be in [0.5, 2]";
  if (bad(palm_width)) return "hand size: palm_width must be in [0.5, 2]";
  if (bad(finger_length)) return "hand size: finger_length must be in [0.5, 2]";
  return {};
}

HandSpec ResizeHandSpec(const HandSpec& base, const HandSize& size) {
  if (auto msg = size.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  HandSpec s = base;
  s.scale *= size.scale;
  s.palm.half_width_mm *= size.palm_width;
  for (int d = 0; d < kNumDigits; ++d) {
    DigitSpec& digit = s.digits[d];
    digit.base_mm.x() *= size.palm_width;  // x runs across the palm
    // The thumb's first segment is its metacarpal, part of the palm: not a finger length.
    for (int k = d == 0 ? 1 : 0; k < 3; ++k) digit.lengths_mm[k] *= size.finger_length;
  }
  return s;
}

}  // namespace mbtrack
