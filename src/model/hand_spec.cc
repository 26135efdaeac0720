#include "mbtrack/model/hand_spec.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool Positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

const char* SideName(Side side) { return side == Side::kRight ? "right" : "left"; }

Side ParseSideName(const std::string& name, const std::string& what) {
  if (name == "right") return Side::kRight;
  if (name == "left") return Side::kLeft;
  throw std::invalid_argument(what + " must be \"right\" or \"left\", got \"" + name + "\"");
}

const char* DigitName(int digit) {
  static const char* const kNames[kNumDigits] = {"thumb", "index", "middle", "ring", "little"};
  return kNames[digit];
}

HandSpec HandSpec::Default() {
  HandSpec s;
  // Phalanx lengths from anthropometric averages (adult, mixed sex); distal lengths are to the
  // centre of the fingertip sphere.
  auto& thumb = s.digits[0];
  thumb.base_mm = {22.0, -30.0, 8.0};
  thumb.lengths_mm = {44.0, 32.0, 22.0};
  thumb.radii_mm = {11.5, 10.5, 9.5, 8.5};
  thumb.rest_abduction_rad = 40.0 * kDeg;
  thumb.rest_flexion_rad = 35.0 * kDeg;
  thumb.rest_twist_rad = -60.0 * kDeg;

  struct FingerDefault {
    Eigen::Vector3d base;
    std::array<double, 3> lengths;
    std::array<double, 4> radii;
    double rest_abduction_deg;
  };
  const FingerDefault fingers[4] = {
      {{27.0, 44.0, 0.0}, {40.0, 23.0, 15.0}, {10.0, 9.0, 8.0, 7.5}, 6.0},    // index
      {{8.5, 46.0, 0.0}, {44.0, 27.0, 16.0}, {10.5, 9.3, 8.3, 7.8}, 0.0},     // middle
      {{-10.5, 43.0, 0.0}, {41.0, 26.0, 16.0}, {9.8, 8.7, 7.8, 7.3}, -6.0},   // ring
      {{-27.0, 37.0, 0.0}, {33.0, 19.0, 14.0}, {8.8, 7.8, 7.0, 6.6}, -14.0},  // little
  };
  for (int f = 0; f < 4; ++f) {
    auto& d = s.digits[f + 1];
    d.base_mm = fingers[f].base;
    d.lengths_mm = fingers[f].lengths;
    d.radii_mm = fingers[f].radii;
    d.rest_abduction_rad = fingers[f].rest_abduction_deg * kDeg;
  }
  return s;
}

std::string HandSpec::Validate() const {
  if (!Positive(scale) || scale < 0.3 || scale > 3.0) return "hand spec: scale must be in [0.3, 3]";
  for (double v :
       {palm.half_width_mm, palm.half_thickness_mm, palm.half_length_mm, palm.top_cap_mm, palm.bottom_cap_mm}) {
    if (!Positive(v)) return "hand spec: palm dimensions must be positive";
  }
  for (int d = 0; d < kNumDigits; ++d) {
    const DigitSpec& g = digits[d];
    const std::string name = std::string("hand spec: ") + DigitName(d);
    if (!g.base_mm.allFinite()) return name + " base_mm must be finite";
    for (double l : g.lengths_mm) {
      if (!Positive(l)) return name + " lengths_mm must be positive";
    }
    for (double r : g.radii_mm) {
      if (!Positive(r)) return name + " radii_mm must be positive";
    }
    for (double a : {g.rest_abduction_rad, g.rest_flexion_rad, g.rest_twist_rad}) {
      if (!std::isfinite(a)) return name + " rest angles must be finite";
    }
    // Cones end inside the joint spheres (their end disks stay hidden) only if every sphere is
    // at least as wide as the cones meeting it: the cone radii are the sphere radii.
    for (int s = 0; s < 3; ++s) {
      if (g.radii_mm[s + 1] >= g.lengths_mm[s] + g.radii_mm[s]) {
        return name + " radii_mm are too large for its lengths_mm";
      }
    }
  }
  return {};
}

}  // namespace mbtrack
