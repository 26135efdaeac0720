// The bouncing ball's files: observation CSVs, the camera list, and the JSON of a throw (fitted
// or ground truth) with its trajectory.
//
// Formats (issue 5):
// - 3D observations: CSV with header `t,x,y,z` (s, m, table frame), or the real datasets'
//   layouts (TT3D `Timestamp,X,Y,Z`, SpinDOE `t;x;y;z` without header); 2D observations: CSV
//   `t,u,v` (s, px) per camera. Missing samples are absent rows; time never goes back, and rows
//   that repeat a time are merged with a warning.
// - Cameras: JSON list of {"width", "height", "fx", "fy", "cx", "cy", "cam_from_world": 4x4
//   row-major (table frame in metres to camera in metres), "fps", optional "phase_s"}.
// - A throw: JSON object with named keys, "position_m", "velocity_m_s",
//   "angular_velocity_rad_s", "start_time_s", "restitution", "friction", "magnus" (K, kg),
//   "linear_damping", "angular_damping", "mass_kg", "inertia_kg_m2", "world" {...}, plus a
//   "trajectory" {"t", "position_m", "velocity_m_s", "angular_velocity_rad_s"} and "bounces".
// Every reader throws std::runtime_error for a missing file and std::invalid_argument for bad
// content, naming the file and the line or key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mbtrack/io/file_output.h"  // WriteTextFile
#include "mbtrack/physics/ball_fit.h"
#include "mbtrack/physics/ball_model.h"
#include "mbtrack/physics/ball_observations.h"
#include "mbtrack/physics/ball_simulator.h"

namespace mbtrack {

/// Layouts of 3D observation files.
enum class BallFileFormat {
  kAuto,     // Detected from the first line (DetectBallFileFormat).
  kCsv,      // The project's: header `t,x,y,z`, commas.
  kTt3d,     // TT3D's 3D ground truth: header `Timestamp,X,Y,Z`, commas (s, m, table frame).
  kSpindoe,  // SpinDOE's trajectories: no header, rows `t;x;y;z` (s, m).
};
/// "auto", "csv", "tt3d", "spindoe".
std::string BallFileFormatName(BallFileFormat format);
/// The inverse of BallFileFormatName; throws std::invalid_argument naming the value.
BallFileFormat ParseBallFileFormat(const std::string& name);
/// The format of a 3D observation file, from its first non-empty line. Throws
/// std::runtime_error for a missing file, std::invalid_argument for an unknown layout.
BallFileFormat DetectBallFileFormat(const std::string& path);

/// Reads 3D observations in `format`. Time must not go back (an error naming the line); rows
/// that repeat a time are merged into their mean and a warning naming their lines is appended
/// to `warnings` (when not null). At least 2 distinct times.
BallObservations3d ReadBallObservations3d(const std::string& path, BallFileFormat format = BallFileFormat::kCsv,
                                          std::vector<std::string>* warnings = nullptr);
/// Writes a `t,x,y,z` CSV.
void WriteBallObservations3d(const std::string& path, const BallObservations3d& observations);

/// Reads a `t,u,v` CSV of camera `camera`; repeated times are merged as for 3D files.
BallObservations2d ReadBallObservations2d(const std::string& path, int camera,
                                          std::vector<std::string>* warnings = nullptr);
/// Writes a `t,u,v` CSV.
void WriteBallObservations2d(const std::string& path, const BallObservations2d& observations);

/// Reads the camera list (at least one camera).
std::vector<BallCamera> ReadBallCameras(const std::string& path);
/// Writes the camera list.
void WriteBallCameras(const std::string& path, const std::vector<BallCamera>& cameras);

/// A throw as stored in fit and ground-truth files.
struct BallThrowFile {
  BallWorld world;
  BallParams params;
  BallTrajectory trajectory;  // May be empty when read from a file without one.
  nlohmann::json extra;       // Other keys (e.g. "fit" statistics), kept as they are.
};

/// The JSON object of a throw (parameters with named keys, world, trajectory, bounces).
nlohmann::json BallThrowToJson(const BallThrowFile& file);
/// The "fit" statistics every fit file has (method, errors, objective, time, evaluations,
/// bounces, ...); callers add their settings.
nlohmann::json BallFitStatisticsJson(const BallFitResult& fit);
/// Parses a throw; `source` names the file in messages.
BallThrowFile BallThrowFromJson(const nlohmann::json& j, const std::string& source);
/// Reads a throw file.
BallThrowFile ReadBallThrow(const std::string& path);
/// Writes a throw file (pretty-printed).
void WriteBallThrow(const std::string& path, const BallThrowFile& file);

/// Parses a JSON file; throws std::runtime_error naming the file if missing or not JSON.
nlohmann::json ReadBallJson(const std::string& path);

}  // namespace mbtrack
