// Dimensions of the hand model (attachment B §2.2): lengths and radii in millimetres, rest
// angles in radians. Defaults describe an average adult right hand; a JSON file can override
// any field (io/hand_spec_json.h). The hand frame: origin at the palm centre, +y distal (wrist to
// middle finger), +x radial (towards the thumb, for the right hand), +z palmar (out of the palm).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace mbtrack {

enum class Side { kRight, kLeft };

/// "right" / "left".
const char* SideName(Side side);
/// The side named "right" or "left"; throws std::invalid_argument naming `what` otherwise.
Side ParseSideName(const std::string& name, const std::string& what = "side");

/// Digits in the order of the 21-keypoint convention.
enum class Digit { kThumb = 0, kIndex, kMiddle, kRing, kLittle };
inline constexpr int kNumDigits = 5;
/// "thumb", "index", "middle", "ring", "little".
const char* DigitName(int digit);

/// The palm: an elliptic cylinder along y with ellipsoid caps at both ends.
struct PalmSpec {
  double half_width_mm = 40.0;      // semi-axis along x
  double half_thickness_mm = 14.0;  // semi-axis along z
  double half_length_mm = 36.0;     // cylinder half-length along y
  double top_cap_mm = 12.0;         // semi-axis along y of the distal cap
  double bottom_cap_mm = 12.0;      // semi-axis along y of the proximal cap (wrist side)
};

/// One digit. For fingers: segments are the proximal, middle and distal phalanges and
/// radii_mm are those of the joint spheres at MCP, PIP, DIP and TIP. For the thumb: segments are
/// the metacarpal, proximal and distal phalanges; radii_mm[0] is the metacarpal ellipsoid's
/// radius and radii_mm[1..3] those of the spheres at MCP, IP and TIP.
struct DigitSpec {
  Eigen::Vector3d base_mm = Eigen::Vector3d::Zero();  // MCP (fingers) or CMC (thumb) joint
  std::array<double, 3> lengths_mm{};
  std::array<double, 4> radii_mm{};
  // Rest orientation of the base joint frame relative to the hand frame, applied as
  // Rz(-rest_abduction) * Rx(rest_flexion) * Ry(rest_twist).
  double rest_abduction_rad = 0.0;
  double rest_flexion_rad = 0.0;
  double rest_twist_rad = 0.0;
};

struct HandSpec {
  PalmSpec palm;
  std::array<DigitSpec, kNumDigits> digits;
  /// Multiplies every length (a child's hand is about 0.8, a large adult's 1.1).
  double scale = 1.0;

  /// The average adult right hand (hand length about 190 mm).
  static HandSpec Default();
  /// Empty when valid, else a message naming the offending field.
  std::string Validate() const;
};

}  // namespace mbtrack
