#include "mbtrack/io/ball_files.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mbtrack {
namespace {

using nlohmann::json;

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// Splits a row on `separator` and parses each field as a finite number.
std::vector<double> ParseRow(const std::string& line, char separator, const std::string& where) {
  std::vector<double> values;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, separator)) {
    const std::string f = Trim(field);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(f.c_str(), &end);
    if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE) {
      throw std::invalid_argument(where + ": '" + f + "' is not a number");
    }
    if (!std::isfinite(v)) throw std::invalid_argument(where + ": '" + f + "' is not finite");
    values.push_back(v);
  }
  return values;
}

std::string Compact(const std::string& row) {
  std::string compact;
  for (char c : row) {
    if (c != ' ' && c != '\t') compact += c;
  }
  return compact;
}

// One data row of an observation file and the line it came from.
struct Row {
  int line = 0;
  std::vector<double> values;
};

// Reads the rows of `columns` numbers separated by `separator`, after the exact header `header`
// (empty: no header). Time (the first column) must not go back; rows that repeat a time are
// merged into their mean, with a warning naming their lines (real recordings have them).
std::vector<Row> ReadRows(const std::string& path, const std::string& header, char separator, size_t columns,
                          std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::string line;
  int line_number = 0;
  bool have_header = header.empty();
  std::vector<Row> rows;
  std::vector<int> merged_lines;  // Lines of the current run of equal times.
  auto flush_merge = [&]() {
    if (merged_lines.size() < 2) return;
    std::ostringstream w;
    w << path << ": lines";
    for (int l : merged_lines) w << " " << l;
    w << " repeat the time t = " << rows.back().values[0] << " s; merged into their mean";
    if (warnings != nullptr) warnings->push_back(w.str());
    for (size_t c = 1; c < columns; ++c) rows.back().values[c] /= static_cast<double>(merged_lines.size());
  };
  while (std::getline(in, line)) {
    ++line_number;
    const std::string row = Trim(line);
    if (row.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_number);
    if (!have_header) {
      if (Compact(row) != header) {
        throw std::invalid_argument(where + ": expected the header '" + header + "', got '" + row + "'");
      }
      have_header = true;
      continue;
    }
    std::vector<double> values = ParseRow(row, separator, where);
    if (values.size() != columns) {
      throw std::invalid_argument(where + ": expected " + std::to_string(columns) + " values, got " +
                                  std::to_string(values.size()));
    }
    if (!rows.empty() && values[0] < rows.back().values[0]) {
      std::ostringstream m;
      m << where << ": time must increase, got t = " << values[0] << " after t = " << rows.back().values[0];
      throw std::invalid_argument(m.str());
    }
    if (!rows.empty() && values[0] == rows.back().values[0]) {
      if (merged_lines.empty()) merged_lines.push_back(rows.back().line);
      merged_lines.push_back(line_number);
      for (size_t c = 1; c < columns; ++c) rows.back().values[c] += values[c];
      continue;
    }
    flush_merge();
    merged_lines.clear();
    rows.push_back({line_number, std::move(values)});
  }
  flush_merge();
  if (!have_header) throw std::invalid_argument(path + ": empty file, expected the header '" + header + "'");
  if (rows.size() < 2) {
    throw std::invalid_argument(path + ": needs at least 2 observations, got " + std::to_string(rows.size()));
  }
  return rows;
}

// One CSV row of numbers as "%.9g" with commas.
template <typename... T>
void AppendRow(std::string* out, const char* format, T... values) {
  char row[160];
  const int n = std::snprintf(row, sizeof row, format, values...);
  out->append(row, static_cast<size_t>(std::clamp(n, 0, static_cast<int>(sizeof row) - 1)));
}

double Number(const json& j, const std::string& key, const std::string& source) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument(source + ": missing key '" + key + "'");
  const json& v = j.at(key);
  if (!v.is_number()) throw std::invalid_argument(source + ": '" + key + "' must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw std::invalid_argument(source + ": '" + key + "' must be finite");
  return d;
}

double NumberOr(const json& j, const std::string& key, double fallback, const std::string& source) {
  return j.contains(key) ? Number(j, key, source) : fallback;
}

Eigen::Vector3d Vector(const json& j, const std::string& key, const std::string& source) {
  if (!j.contains(key)) throw std::invalid_argument(source + ": missing key '" + key + "'");
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 3) {
    throw std::invalid_argument(source + ": '" + key + "' must be a list of 3 numbers");
  }
  Eigen::Vector3d out;
  for (int a = 0; a < 3; ++a) {
    if (!v[a].is_number() || !std::isfinite(v[a].get<double>())) {
      throw std::invalid_argument(source + ": '" + key + "' must hold finite numbers");
    }
    out[a] = v[a].get<double>();
  }
  return out;
}

json ToJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json StateToJson(const BallState& s) {
  return {{"position_m", ToJson(s.position_m)},
          {"velocity_m_s", ToJson(s.velocity_m_s)},
          {"angular_velocity_rad_s", ToJson(s.angular_velocity_rad_s)}};
}

}  // namespace

std::string BallFileFormatName(BallFileFormat format) {
  switch (format) {
    case BallFileFormat::kAuto:
      return "auto";
    case BallFileFormat::kCsv:
      return "csv";
    case BallFileFormat::kTt3d:
      return "tt3d";
    case BallFileFormat::kSpindoe:
      return "spindoe";
  }
  return "?";
}

BallFileFormat ParseBallFileFormat(const std::string& name) {
  for (BallFileFormat f :
       {BallFileFormat::kAuto, BallFileFormat::kCsv, BallFileFormat::kTt3d, BallFileFormat::kSpindoe}) {
    if (name == BallFileFormatName(f)) return f;
  }
  throw std::invalid_argument("--format must be auto, csv, tt3d or spindoe, got '" + name + "'");
}

BallFileFormat DetectBallFileFormat(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::string line;
  while (std::getline(in, line)) {
    const std::string row = Compact(Trim(line));
    if (row.empty()) continue;
    if (row == "t,x,y,z") return BallFileFormat::kCsv;
    if (row == "Timestamp,X,Y,Z") return BallFileFormat::kTt3d;
    if (std::count(row.begin(), row.end(), ';') == 3) return BallFileFormat::kSpindoe;
    throw std::invalid_argument(path +
                                ":1: unknown 3D observation format: expected the header "
                                "'t,x,y,z' (csv) or 'Timestamp,X,Y,Z' (tt3d), or rows 't;x;y;z' "
                                "(spindoe), got '" +
                                Trim(line) + "'");
  }
  throw std::invalid_argument(path + ": empty file, expected the header 't,x,y,z'");
}

BallObservations3d ReadBallObservations3d(const std::string& path, BallFileFormat format,
                                          std::vector<std::string>* warnings) {
  if (format == BallFileFormat::kAuto) format = DetectBallFileFormat(path);
  std::string header = "t,x,y,z";
  char separator = ',';
  if (format == BallFileFormat::kTt3d) header = "Timestamp,X,Y,Z";
  if (format == BallFileFormat::kSpindoe) {
    header.clear();
    separator = ';';
  }
  BallObservations3d obs;
  for (const Row& row : ReadRows(path, header, separator, 4, warnings)) {
    obs.times_s.push_back(row.values[0]);
    obs.positions_m.emplace_back(row.values[1], row.values[2], row.values[3]);
  }
  return obs;
}

void WriteBallObservations3d(const std::string& path, const BallObservations3d& obs) {
  std::string text = "t,x,y,z\n";
  for (size_t i = 0; i < obs.times_s.size(); ++i) {
    const Eigen::Vector3d& p = obs.positions_m[i];
    AppendRow(&text, "%.9g,%.9g,%.9g,%.9g\n", obs.times_s[i], p.x(), p.y(), p.z());
  }
  WriteTextFile(path, text);
}

BallObservations2d ReadBallObservations2d(const std::string& path, int camera, std::vector<std::string>* warnings) {
  BallObservations2d obs;
  obs.camera = camera;
  for (const Row& row : ReadRows(path, "t,u,v", ',', 3, warnings)) {
    obs.times_s.push_back(row.values[0]);
    obs.pixels.emplace_back(row.values[1], row.values[2]);
  }
  return obs;
}

void WriteBallObservations2d(const std::string& path, const BallObservations2d& obs) {
  std::string text = "t,u,v\n";
  for (size_t i = 0; i < obs.times_s.size(); ++i) {
    AppendRow(&text, "%.9g,%.9g,%.9g\n", obs.times_s[i], obs.pixels[i].x(), obs.pixels[i].y());
  }
  WriteTextFile(path, text);
}

json ReadBallJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // syntax errors, and numbers out of double's range
    throw std::invalid_argument(path + ": invalid JSON: " + e.what());
  }
}

std::vector<BallCamera> ReadBallCameras(const std::string& path) {
  const json j = ReadBallJson(path);
  if (!j.is_array() || j.empty()) {
    throw std::invalid_argument(path + ": expected a non-empty JSON list of cameras");
  }
  std::vector<BallCamera> cameras;
  for (size_t k = 0; k < j.size(); ++k) {
    const std::string source = path + ": camera " + std::to_string(k);
    const json& c = j[k];
    BallCamera cam;
    Intrinsics& in = cam.camera.intrinsics;
    // Checked before the conversion to int, which is undefined out of int's range.
    const double width = Number(c, "width", source), height = Number(c, "height", source);
    if (width != std::floor(width) || height != std::floor(height) || width < 1 || height < 1 || width > 16384 ||
        height > 16384) {
      throw std::invalid_argument(source + ": width and height must be integers in [1, 16384]");
    }
    in.width = static_cast<int>(width);
    in.height = static_cast<int>(height);
    in.fx = Number(c, "fx", source);
    in.fy = Number(c, "fy", source);
    in.cx = Number(c, "cx", source);
    in.cy = Number(c, "cy", source);
    cam.fps = Number(c, "fps", source);
    cam.phase_s = NumberOr(c, "phase_s", 0.0, source);
    if (!c.contains("cam_from_world")) {
      throw std::invalid_argument(source + ": missing key 'cam_from_world'");
    }
    const json& m = c.at("cam_from_world");
    if (!m.is_array() || m.size() != 4) {
      throw std::invalid_argument(source + ": 'cam_from_world' must be 4 rows of 4 numbers");
    }
    Eigen::Matrix4d mat;
    for (int r = 0; r < 4; ++r) {
      if (!m[r].is_array() || m[r].size() != 4) {
        throw std::invalid_argument(source + ": 'cam_from_world' must be 4 rows of 4 numbers");
      }
      for (int col = 0; col < 4; ++col) {
        if (!m[r][col].is_number()) {
          throw std::invalid_argument(source + ": 'cam_from_world' must hold numbers");
        }
        mat(r, col) = m[r][col].get<double>();
      }
    }
    if ((mat.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
      throw std::invalid_argument(source + ": 'cam_from_world' last row must be 0 0 0 1");
    }
    cam.camera.cam_from_world.matrix() = mat;
    if (auto msg = cam.Validate(); !msg.empty()) throw std::invalid_argument(source + ": " + msg);
    cameras.push_back(cam);
  }
  return cameras;
}

void WriteBallCameras(const std::string& path, const std::vector<BallCamera>& cameras) {
  json j = json::array();
  for (const BallCamera& cam : cameras) {
    const Intrinsics& in = cam.camera.intrinsics;
    json m = json::array();
    const Eigen::Matrix4d mat = cam.camera.cam_from_world.matrix();
    for (int r = 0; r < 4; ++r) m.push_back({mat(r, 0), mat(r, 1), mat(r, 2), mat(r, 3)});
    j.push_back({{"width", in.width},
                 {"height", in.height},
                 {"fx", in.fx},
                 {"fy", in.fy},
                 {"cx", in.cx},
                 {"cy", in.cy},
                 {"cam_from_world", m},
                 {"fps", cam.fps},
                 {"phase_s", cam.phase_s}});
  }
  WriteTextFile(path, j.dump(2) + "\n");
}

json BallFitStatisticsJson(const BallFitResult& fit) {
  return {{"method", fit.summary.method},
          {"mean_observation_error", fit.mean_observation_error},
          {"unit", fit.error_unit},
          {"objective", fit.objective},
          {"timed_out", fit.timed_out},
          {"fit_seconds", fit.fit_seconds},
          {"evaluations", fit.summary.evaluations},
          {"generations", fit.summary.generations},
          {"bounces", fit.bounces},
          {"restart", fit.restart}};
}

json BallThrowToJson(const BallThrowFile& file) {
  const BallParams& p = file.params;
  const BallScene& s = p.scene;
  json j = file.extra.is_object() ? file.extra : json::object();
  j["position_m"] = ToJson(p.initial.position_m);
  j["velocity_m_s"] = ToJson(p.initial.velocity_m_s);
  j["angular_velocity_rad_s"] = ToJson(p.initial.angular_velocity_rad_s);
  j["start_time_s"] = p.start_time_s;
  j["restitution"] = s.restitution;
  j["friction"] = s.friction;
  j["magnus"] = s.magnus_kg;
  j["magnus_per_mass"] = s.magnus_kg / s.mass_kg;
  j["linear_damping"] = s.linear_damping_per_s;
  j["angular_damping"] = s.angular_damping_per_s;
  j["mass_kg"] = s.mass_kg;
  j["inertia_kg_m2"] = s.inertia_kg_m2;
  j["world"] = {{"gravity_m_s2", file.world.gravity_m_s2},
                {"radius_m", file.world.radius_m},
                {"step_s", file.world.step_s},
                {"rest_speed_m_s", file.world.rest_speed_m_s},
                {"table_z_m", file.world.table_z_m}};
  // Infinite edges (an unbounded table) are left out: JSON has no infinity.
  for (int a = 0; a < 2; ++a) {
    const char* axis = a == 0 ? "x" : "y";
    if (std::isfinite(file.world.table_min_xy_m[a])) {
      j["world"][std::string("table_min_") + axis + "_m"] = file.world.table_min_xy_m[a];
    }
    if (std::isfinite(file.world.table_max_xy_m[a])) {
      j["world"][std::string("table_max_") + axis + "_m"] = file.world.table_max_xy_m[a];
    }
  }
  json t = json::array(), pos = json::array(), vel = json::array(), spin = json::array();
  for (size_t i = 0; i < file.trajectory.times_s.size(); ++i) {
    const BallState& st = file.trajectory.states[i];
    t.push_back(file.trajectory.times_s[i]);
    pos.push_back(ToJson(st.position_m));
    vel.push_back(ToJson(st.velocity_m_s));
    spin.push_back(ToJson(st.angular_velocity_rad_s));
  }
  j["trajectory"] = {{"t", t}, {"position_m", pos}, {"velocity_m_s", vel}, {"angular_velocity_rad_s", spin}};
  json bounces = json::array();
  for (const BallBounce& b : file.trajectory.bounces) {
    bounces.push_back({{"t", b.time_s},
                       {"before", StateToJson(b.before)},
                       {"after", StateToJson(b.after)},
                       {"comes_to_rest", b.comes_to_rest}});
  }
  j["bounces"] = bounces;
  return j;
}

BallThrowFile BallThrowFromJson(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": expected a JSON object");
  BallThrowFile file;
  BallParams& p = file.params;
  p.initial.position_m = Vector(j, "position_m", source);
  p.initial.velocity_m_s = Vector(j, "velocity_m_s", source);
  p.initial.angular_velocity_rad_s = Vector(j, "angular_velocity_rad_s", source);
  p.start_time_s = NumberOr(j, "start_time_s", 0.0, source);
  p.scene.restitution = Number(j, "restitution", source);
  p.scene.friction = Number(j, "friction", source);
  p.scene.magnus_kg = Number(j, "magnus", source);
  p.scene.linear_damping_per_s = Number(j, "linear_damping", source);
  p.scene.angular_damping_per_s = Number(j, "angular_damping", source);
  p.scene.mass_kg = Number(j, "mass_kg", source);
  p.scene.inertia_kg_m2 = Number(j, "inertia_kg_m2", source);
  if (auto msg = p.Validate(); !msg.empty()) throw std::invalid_argument(source + ": " + msg);
  if (j.contains("world")) {
    const json& w = j.at("world");
    const std::string ws = source + ": world";
    file.world.gravity_m_s2 = NumberOr(w, "gravity_m_s2", file.world.gravity_m_s2, ws);
    file.world.radius_m = NumberOr(w, "radius_m", file.world.radius_m, ws);
    file.world.step_s = NumberOr(w, "step_s", file.world.step_s, ws);
    file.world.rest_speed_m_s = NumberOr(w, "rest_speed_m_s", file.world.rest_speed_m_s, ws);
    file.world.table_z_m = NumberOr(w, "table_z_m", file.world.table_z_m, ws);
    for (int a = 0; a < 2; ++a) {
      const std::string axis = a == 0 ? "x" : "y";
      file.world.table_min_xy_m[a] = NumberOr(w, "table_min_" + axis + "_m", file.world.table_min_xy_m[a], ws);
      file.world.table_max_xy_m[a] = NumberOr(w, "table_max_" + axis + "_m", file.world.table_max_xy_m[a], ws);
    }
    if (auto msg = file.world.Validate(); !msg.empty()) throw std::invalid_argument(ws + ": " + msg);
  }
  if (j.contains("trajectory")) {
    const json& t = j.at("trajectory");
    const std::string ts = source + ": trajectory";
    if (!t.is_object() || !t.contains("t") || !t.contains("position_m") || !t["t"].is_array() ||
        !t["position_m"].is_array() || t["t"].size() != t["position_m"].size()) {
      throw std::invalid_argument(ts + ": needs lists 't' and 'position_m' of equal length");
    }
    for (size_t i = 0; i < t["t"].size(); ++i) {
      const std::string at = ts + "[" + std::to_string(i) + "]";
      if (!t["t"][i].is_number()) throw std::invalid_argument(at + ": 't' must be a number");
      const double time = t["t"][i].get<double>();
      if (!std::isfinite(time) || (i > 0 && time <= file.trajectory.times_s.back())) {
        throw std::invalid_argument(at + ": 't' must be finite and increase strictly");
      }
      BallState st;
      st.position_m = Vector(json{{"p", t["position_m"][i]}}, "p", at);
      file.trajectory.times_s.push_back(time);
      file.trajectory.states.push_back(st);
    }
  }
  for (const auto& [key, value] : j.items()) {
    static const char* known[] = {"position_m",      "velocity_m_s",    "angular_velocity_rad_s",
                                  "start_time_s",    "restitution",     "friction",
                                  "magnus",          "magnus_per_mass", "linear_damping",
                                  "angular_damping", "mass_kg",         "inertia_kg_m2",
                                  "world",           "trajectory",      "bounces"};
    bool is_known = false;
    for (const char* k : known) is_known = is_known || key == k;
    if (!is_known) file.extra[key] = value;
  }
  return file;
}

BallThrowFile ReadBallThrow(const std::string& path) { return BallThrowFromJson(ReadBallJson(path), path); }

void WriteBallThrow(const std::string& path, const BallThrowFile& file) {
  WriteTextFile(path, BallThrowToJson(file).dump(1) + "\n");
}

}  // namespace mbtrack
