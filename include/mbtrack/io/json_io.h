// Reading mbtrack's JSON inputs (cameras, poses, hand specs) with errors that name the file and
// the field. Every number is checked to be finite.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/model/hand_spec.h"

namespace mbtrack {

/// Parses a JSON file. Throws std::runtime_error naming the file for a missing or unreadable
/// file and for invalid JSON (with the parser's position).
nlohmann::json ReadJsonFile(const std::string& path);

/// A camera from {"width", "height", "fx", "fy", "cx", "cy"} and an optional 4x4 row-major
/// "cam_from_world" (default identity). `source` names the file in error messages. Throws
/// std::invalid_argument for missing, non-numeric, non-finite or invalid values.
Camera ParseCamera(const nlohmann::json& j, const std::string& source);

/// A hand pose file: {"params": [27 numbers], "side": "right" | "left" (default right)}.
struct HandPoseFile {
  std::vector<double> params;
  Side side = Side::kRight;
};
HandPoseFile ParseHandPose(const nlohmann::json& j, const std::string& source);

/// A hand spec: any field of HandSpec may be given (lengths in mm, angles in degrees), e.g.
/// {"scale": 1.1, "palm": {"half_width_mm": 42}, "index": {"lengths_mm": [41, 24, 16]}};
/// absent fields keep the defaults.
HandSpec ParseHandSpec(const nlohmann::json& j, const std::string& source);

/// A finite number at j[key]; throws std::invalid_argument "<source>: <key> ..." otherwise.
double RequireNumber(const nlohmann::json& j, const std::string& key, const std::string& source);

}  // namespace mbtrack
