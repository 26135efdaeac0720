#include "mbtrack/io/multiview.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "mbtrack/io/file_output.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/io/sequence.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kRigidTolerance = 1e-3;

// "cameras.json: camera 2 (\"view2\")": how errors name a camera.
std::string CameraSource(const std::string& path, size_t i, const json& cam) {
  std::string s = path + ": camera " + std::to_string(i);
  if (cam.is_object() && cam.contains("name") && cam.at("name").is_string()) {
    s += " (\"" + cam.at("name").get<std::string>() + "\")";
  }
  return s;
}

// A rigid 4x4 from rows; the rotation is re-orthonormalised (the file has a few digits only).
Eigen::Isometry3d ParseRigid(const json& cam, const std::string& source) {
  if (!cam.contains("cam_from_world")) throw std::invalid_argument(source + ": missing \"cam_from_world\"");
  const json& m = cam.at("cam_from_world");
  const bool shape_ok = m.is_array() && m.size() == 4 &&
                        std::all_of(m.begin(), m.end(), [](const json& r) { return r.is_array() && r.size() == 4; });
  if (!shape_ok) throw std::invalid_argument(source + ": \"cam_from_world\" must be a 4x4 list of rows");
  Eigen::Matrix4d a;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const json& v = m[r][c];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        throw std::invalid_argument(source + ": \"cam_from_world\"[" + std::to_string(r) + "][" + std::to_string(c) +
                                    "] is not a finite number");
      }
      a(r, c) = v.get<double>();
    }
  }
  if ((a.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw std::invalid_argument(source + ": \"cam_from_world\"'s last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d rot = a.topLeftCorner<3, 3>();
  const double det = rot.determinant();
  if (!(std::abs(det) > 1e-6)) throw std::invalid_argument(source + ": \"cam_from_world\" is singular");
  if (det < 0) throw std::invalid_argument(source + ": \"cam_from_world\" is a reflection (det < 0)");
  const double err = (rot * rot.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > kRigidTolerance) {
    throw std::invalid_argument(source + ": \"cam_from_world\" is not rigid (rotation not orthonormal, error " +
                                std::to_string(err) + ")");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rot, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = svd.matrixU() * svd.matrixV().transpose();
  t.translation() = a.topRightCorner<3, 1>();
  return t;
}

json RigidToJson(const Eigen::Isometry3d& t) {
  json rows = json::array();
  const Eigen::Matrix4d& m = t.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Frame numbers of a folder of NNNNNN.png files (others starting with "." are ignored).
std::vector<int> FrameNumbers(const fs::path& dir) {
  std::vector<int> numbers;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".")) continue;
    const bool ok = name.size() == 10 && name.ends_with(".png") &&
                    std::all_of(name.begin(), name.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
    if (!ok) {
      throw std::runtime_error((dir / name).string() +
                               ": unexpected file name (frames are named 000000.png, 000001.png, ...)");
    }
    numbers.push_back(std::stoi(name.substr(0, 6)));
  }
  std::sort(numbers.begin(), numbers.end());
  return numbers;
}

void CheckImageSize(const std::string& path, int w, int h, const Intrinsics& k) {
  if (w != k.width || h != k.height) {
    throw std::runtime_error(path + ": image is " + SizeText(w, h) + ", its camera is " + SizeText(k.width, k.height));
  }
}

void MakeFolder(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) {
    throw std::runtime_error(p.string() + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
  }
}

}  // namespace

CameraRig ReadCameraRig(const std::string& path) {
  const json j = ReadJsonFile(path);  // names the file for unreadable / invalid JSON
  if (!j.is_array()) throw std::runtime_error(path + ": cameras.json must be a list of cameras");
  if (j.empty()) throw std::runtime_error(path + ": no cameras");
  CameraRig rig;
  for (size_t i = 0; i < j.size(); ++i) {
    const json& cam = j[i];
    const std::string source = CameraSource(path, i, cam);
    try {
      if (!cam.is_object()) throw std::invalid_argument(source + ": a camera must be a JSON object");
      if (!cam.contains("name") || !cam.at("name").is_string()) {
        throw std::invalid_argument(source + ": missing \"name\" (a string)");
      }
      const Eigen::Isometry3d cam_from_world = ParseRigid(cam, source);
      json intrinsics = cam;
      intrinsics.erase("cam_from_world");
      Camera c = ParseCamera(intrinsics, source);  // missing fields and Intrinsics::Validate
      c.cam_from_world = cam_from_world;
      rig.names.push_back(cam.at("name").get<std::string>());
      rig.cameras.push_back(c);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  return rig;
}

void WriteCameraRig(const std::string& path, const CameraRig& rig) {
  if (rig.names.size() != rig.cameras.size()) {
    throw std::invalid_argument("camera rig: " + std::to_string(rig.names.size()) + " names for " +
                                std::to_string(rig.cameras.size()) + " cameras");
  }
  if (rig.cameras.empty()) throw std::invalid_argument("camera rig: no cameras");
  // One camera per line, as the shared data.
  std::string text = "[\n";
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const Camera& c = rig.cameras[i];
    if (auto msg = c.Validate(); !msg.empty()) {
      throw std::invalid_argument("camera rig: camera " + std::to_string(i) + " (\"" + rig.names[i] + "\"): " + msg);
    }
    const Intrinsics& k = c.intrinsics;
    const json cam = {{"name", rig.names[i]}, {"width", k.width},
                      {"height", k.height},   {"fx", k.fx},
                      {"fy", k.fy},           {"cx", k.cx},
                      {"cy", k.cy},           {"cam_from_world", RigidToJson(c.cam_from_world)}};
    text += "  " + cam.dump() + (i + 1 < rig.cameras.size() ? ",\n" : "\n");
  }
  text += "]\n";
  WriteTextFile(path, text);
}

bool IsMultiViewFolder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / "cameras.json", ec);
}

std::vector<int> ParseViewList(const std::string& text, int num_views) {
  const std::string what = "view list \"" + text + "\"";
  if (text.empty()) throw std::invalid_argument(what + ": empty (give indices like 0,3,5)");
  std::vector<int> views;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const bool digits = !item.empty() && item.size() <= 6 &&
                        std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits) throw std::invalid_argument(what + ": \"" + item + "\" is not a view index");
    const int v = std::stoi(item);
    if (v >= num_views) {
      throw std::invalid_argument(what + ": view " + item + " out of range (the rig has " + std::to_string(num_views) +
                                  " views, 0 to " + std::to_string(num_views - 1) + ")");
    }
    if (std::find(views.begin(), views.end(), v) != views.end()) {
      throw std::invalid_argument(what + ": view " + item + " given twice");
    }
    views.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return views;
}

std::string ViewFolder(const std::string& dir, int view) {
  return (fs::path(dir) / ("view" + std::to_string(view))).string();
}

MultiViewReader MultiViewReader::Open(const std::string& dir, std::vector<int> views) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such multi-view folder");
  const std::string rig_path = (fs::path(dir) / "cameras.json").string();
  if (!fs::exists(rig_path)) throw std::runtime_error(rig_path + ": no such file");
  const CameraRig all = ReadCameraRig(rig_path);
  if (views.empty()) {
    for (int v = 0; v < all.size(); ++v) views.push_back(v);
  }
  MultiViewReader r;
  r.dir_ = dir;
  std::set<int> seen;
  for (int v : views) {
    if (v < 0 || v >= all.size()) {
      throw std::runtime_error(rig_path + ": view " + std::to_string(v) + " out of range (" +
                               std::to_string(all.size()) + " cameras)");
    }
    if (!seen.insert(v).second) throw std::runtime_error(rig_path + ": view " + std::to_string(v) + " selected twice");
    r.rig_.names.push_back(all.names[v]);
    r.rig_.cameras.push_back(all.cameras[v]);
  }
  r.view_indices_ = views;

  std::vector<int> reference;  // frame numbers of the first selected view
  std::string reference_dir;
  int with_depth = 0;
  for (size_t k = 0; k < views.size(); ++k) {
    const fs::path view_dir = ViewFolder(dir, views[k]);
    if (!fs::is_directory(view_dir)) {
      throw std::runtime_error(view_dir.string() + ": no such view folder (camera " + std::to_string(views[k]) + " \"" +
                               all.names[views[k]] + "\")");
    }
    const fs::path color_dir = view_dir / "color";
    if (!fs::is_directory(color_dir)) throw std::runtime_error(color_dir.string() + ": no such folder");
    const std::vector<int> numbers = FrameNumbers(color_dir);
    if (k == 0) {
      if (numbers.empty()) throw std::runtime_error(color_dir.string() + ": no frames (expected 000000.png, ...)");
      for (size_t i = 0; i < numbers.size(); ++i) {
        if (numbers[i] != static_cast<int>(i)) {
          throw std::runtime_error(SequenceFramePath(view_dir.string(), "color", static_cast<int>(i)) +
                                   ": missing frame (frames are numbered from 000000.png without gaps)");
        }
      }
      reference = numbers;
      reference_dir = color_dir.string();
    } else if (numbers != reference) {
      // The first frame of the reference this view lacks, or the first extra one.
      for (int n : reference) {
        if (!std::binary_search(numbers.begin(), numbers.end(), n)) {
          throw std::runtime_error(SequenceFramePath(view_dir.string(), "color", n) + ": missing frame (" +
                                   reference_dir + " has it)");
        }
      }
      for (int n : numbers) {
        if (!std::binary_search(reference.begin(), reference.end(), n)) {
          throw std::runtime_error(SequenceFramePath(view_dir.string(), "color", n) + ": extra frame (" +
                                   reference_dir + " has " + std::to_string(reference.size()) + " frames)");
        }
      }
    }
    with_depth += fs::is_directory(view_dir / "depth") ? 1 : 0;
  }
  r.num_frames_ = static_cast<int>(reference.size());
  if (with_depth != 0 && with_depth != static_cast<int>(views.size())) {
    for (int v : views) {
      if (!fs::is_directory(fs::path(ViewFolder(dir, v)) / "depth")) {
        throw std::runtime_error((fs::path(ViewFolder(dir, v)) / "depth").string() +
                                 ": no such folder (other selected views have depth: all or none must)");
      }
    }
  }
  r.has_depth_ = with_depth > 0;
  if (r.has_depth_) {
    for (int k = 0; k < r.num_views(); ++k) {
      for (int i = 0; i < r.num_frames_; ++i) {
        if (!fs::exists(r.DepthPath(k, i))) {
          throw std::runtime_error(r.DepthPath(k, i) + ": missing depth frame (" + r.ColorPath(k, i) + " exists)");
        }
      }
    }
  }
  return r;
}

std::string MultiViewReader::groundtruth_path() const {
  const fs::path p = fs::path(dir_) / "groundtruth.jsonl";
  return fs::exists(p) ? p.string() : std::string();
}

std::string MultiViewReader::ColorPath(int v, int i) const {
  return SequenceFramePath(ViewFolder(dir_, view_indices_.at(v)), "color", i);
}

std::string MultiViewReader::DepthPath(int v, int i) const {
  return SequenceFramePath(ViewFolder(dir_, view_indices_.at(v)), "depth", i);
}

MultiFrame ToMultiFrame(MultiViewFrame frame) {
  MultiFrame out;
  out.views.resize(frame.color.size());
  for (size_t v = 0; v < frame.color.size(); ++v) {
    out.views[v].colour = std::move(frame.color[v]);
    if (v < frame.depth_mm.size()) out.views[v].depth_mm = std::move(frame.depth_mm[v]);
  }
  return out;
}

MultiViewFrame MultiViewReader::Read(int i) const {
  if (i < 0 || i >= num_frames_) {
    throw std::out_of_range("frame " + std::to_string(i) + " out of range [0, " + std::to_string(num_frames_) + ")");
  }
  MultiViewFrame f;
  f.index = i;
  for (int v = 0; v < num_views(); ++v) {
    const Intrinsics& k = rig_.cameras[v].intrinsics;
    const std::string color_path = ColorPath(v, i);
    const auto [cw, ch] = CheckPngHeader(color_path);  // size checked before decoding
    CheckImageSize(color_path, static_cast<int>(cw), static_cast<int>(ch), k);
    f.color.push_back(ReadRgbPng(color_path));
    CheckImageSize(color_path, f.color.back().width(), f.color.back().height(), k);
    if (has_depth_) {
      const std::string depth_path = DepthPath(v, i);
      const auto [dw, dh] = CheckPngHeader(depth_path);
      CheckImageSize(depth_path, static_cast<int>(dw), static_cast<int>(dh), k);
      f.depth_mm.push_back(ReadDepthPng(depth_path));
      CheckImageSize(depth_path, f.depth_mm.back().width(), f.depth_mm.back().height(), k);
    }
  }
  return f;
}

void WriteMultiViewFrame(const std::string& dir, const MultiViewFrame& frame,
                         const std::vector<Image<std::uint8_t>>* labels) {
  const size_t n = frame.color.size();
  if (!frame.depth_mm.empty() && frame.depth_mm.size() != n) {
    throw std::invalid_argument("multi-view frame " + std::to_string(frame.index) + ": " + std::to_string(n) +
                                " colour images but " + std::to_string(frame.depth_mm.size()) + " depth images");
  }
  if (labels != nullptr && labels->size() != n) {
    throw std::invalid_argument("multi-view frame " + std::to_string(frame.index) + ": " + std::to_string(n) +
                                " colour images but " + std::to_string(labels->size()) + " label images");
  }
  for (size_t v = 0; v < n; ++v) {
    const std::string view_dir = ViewFolder(dir, static_cast<int>(v));
    MakeFolder(fs::path(view_dir) / "color");
    WriteRgbPng(SequenceFramePath(view_dir, "color", frame.index), frame.color[v]);
    if (!frame.depth_mm.empty()) {
      MakeFolder(fs::path(view_dir) / "depth");
      WriteDepthPng(SequenceFramePath(view_dir, "depth", frame.index), frame.depth_mm[v]);
    }
    if (labels != nullptr) {
      MakeFolder(fs::path(view_dir) / "label");
      WriteGreyPng(SequenceFramePath(view_dir, "label", frame.index), (*labels)[v]);
    }
  }
}

}  // namespace mbtrack
