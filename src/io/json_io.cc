#include "mbtrack/io/json_io.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "mbtrack/model/hand_model.h"

namespace mbtrack {
namespace {

using nlohmann::json;

std::vector<double> RequireNumbers(const json& j, const std::string& key, size_t count, const std::string& source) {
  if (!j.contains(key)) throw std::invalid_argument(source + ": missing \"" + key + "\"");
  const json& a = j.at(key);
  if (!a.is_array()) throw std::invalid_argument(source + ": \"" + key + "\" must be an array");
  if (count != 0 && a.size() != count) {
    throw std::invalid_argument(source + ": \"" + key + "\" must have " + std::to_string(count) + " numbers, got " +
                                std::to_string(a.size()));
  }
  std::vector<double> v;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>())) {
      throw std::invalid_argument(source + ": \"" + key + "\"[" + std::to_string(i) + "] is not a finite number");
    }
    v.push_back(a[i].get<double>());
  }
  return v;
}

template <size_t N>
void OptionalArray(const json& j, const std::string& key, std::array<double, N>* out, const std::string& source) {
  if (!j.contains(key)) return;
  const auto v = RequireNumbers(j, key, N, source);
  std::copy(v.begin(), v.end(), out->begin());
}

void OptionalNumber(const json& j, const std::string& key, double* out, double unit, const std::string& source) {
  if (j.contains(key)) *out = RequireNumber(j, key, source) * unit;
}

}  // namespace

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // syntax errors, and numbers out of double's range
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  }
}

double RequireNumber(const json& j, const std::string& key, const std::string& source) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(source + ": missing \"" + key + "\"");
  }
  const json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw std::invalid_argument(source + ": \"" + key + "\" must be a finite number");
  }
  return v.get<double>();
}

Camera ParseCamera(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a camera must be a JSON object");
  Camera c;
  const double w = RequireNumber(j, "width", source), h = RequireNumber(j, "height", source);
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 16384 || h > 16384) {
    throw std::invalid_argument(source + ": width and height must be integers in [1, 16384]");
  }
  c.intrinsics.width = static_cast<int>(w);
  c.intrinsics.height = static_cast<int>(h);
  c.intrinsics.fx = RequireNumber(j, "fx", source);
  c.intrinsics.fy = RequireNumber(j, "fy", source);
  c.intrinsics.cx = RequireNumber(j, "cx", source);
  c.intrinsics.cy = RequireNumber(j, "cy", source);
  if (j.contains("cam_from_world")) {
    const json& m = j.at("cam_from_world");
    std::vector<double> flat;
    if (m.is_array() && m.size() == 4 && m[0].is_array()) {
      for (size_t r = 0; r < 4; ++r) {
        const auto row = RequireNumbers(json{{"row", m[r]}}, "row", 4, source + " cam_from_world");
        flat.insert(flat.end(), row.begin(), row.end());
      }
    } else {
      flat = RequireNumbers(j, "cam_from_world", 16, source);
    }
    Eigen::Matrix4d mat;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) mat(r, k) = flat[4 * r + k];
    c.cam_from_world.matrix() = mat;
  }
  if (auto msg = c.Validate(); !msg.empty()) throw std::invalid_argument(source + ": " + msg);
  return c;
}

HandPoseFile ParseHandPose(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a pose must be a JSON object");
  HandPoseFile pose;
  pose.params = RequireNumbers(j, "params", kHandParams, source);
  if (j.contains("side")) {
    const json& s = j.at("side");
    pose.side = ParseSideName(s.is_string() ? s.get<std::string>() : s.dump(), source + ": \"side\"");
  }
  return pose;
}

HandSpec ParseHandSpec(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a hand spec must be a JSON object");
  constexpr double kDeg = std::numbers::pi / 180.0;
  HandSpec spec = HandSpec::Default();
  OptionalNumber(j, "scale", &spec.scale, 1.0, source);
  if (j.contains("palm")) {
    const json& p = j.at("palm");
    const std::string src = source + " palm";
    OptionalNumber(p, "half_width_mm", &spec.palm.half_width_mm, 1.0, src);
    OptionalNumber(p, "half_thickness_mm", &spec.palm.half_thickness_mm, 1.0, src);
    OptionalNumber(p, "half_length_mm", &spec.palm.half_length_mm, 1.0, src);
    OptionalNumber(p, "top_cap_mm", &spec.palm.top_cap_mm, 1.0, src);
    OptionalNumber(p, "bottom_cap_mm", &spec.palm.bottom_cap_mm, 1.0, src);
  }
  for (int d = 0; d < kNumDigits; ++d) {
    if (!j.contains(DigitName(d))) continue;
    const json& g = j.at(DigitName(d));
    const std::string src = source + " " + DigitName(d);
    DigitSpec& digit = spec.digits[d];
    if (g.contains("base_mm")) {
      const auto b = RequireNumbers(g, "base_mm", 3, src);
      digit.base_mm = {b[0], b[1], b[2]};
    }
    OptionalArray(g, "lengths_mm", &digit.lengths_mm, src);
    OptionalArray(g, "radii_mm", &digit.radii_mm, src);
    OptionalNumber(g, "rest_abduction_deg", &digit.rest_abduction_rad, kDeg, src);
    OptionalNumber(g, "rest_flexion_deg", &digit.rest_flexion_rad, kDeg, src);
    OptionalNumber(g, "rest_twist_deg", &digit.rest_twist_rad, kDeg, src);
  }
  if (auto msg = spec.Validate(); !msg.empty()) throw std::invalid_argument(source + ": " + msg);
  return spec;
}

}  // namespace mbtrack
