#include "mbtrack/io/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "mbtrack/io/file_output.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/io/png_decoder.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

// OpenCV's fastest PNG setting (level 1, run-length strategy; also its default): synthetic
// sequences are written at tens of frames per second, and stronger settings save little on
// noisy images.
const std::vector<int> kPngParams = {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE};

// Encoded in memory and written atomically (io/file_output.h). One encoding buffer per thread,
// as for the conversion buffers below.
void WritePng(const std::string& path, const cv::Mat& m) {
  thread_local std::vector<std::uint8_t> png;
  try {
    if (!cv::imencode(".png", m, png, kPngParams)) png.clear();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
  }
  if (png.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  WritePngBytes(path, png);
}

// Frames of a sequence are PNGs of the camera's size: the size in the header is checked before
// decoding, so a header claiming a huge image costs nothing.
void CheckPngSize(const std::string& path, const Intrinsics& k) {
  const auto [w, h] = CheckPngHeader(path);
  if (w != static_cast<std::uint32_t>(k.width) || h != static_cast<std::uint32_t>(k.height)) {
    throw std::runtime_error(path + ": image is " + std::to_string(w) + "x" + std::to_string(h) + ", the camera is " +
                             std::to_string(k.width) + "x" + std::to_string(k.height));
  }
}

void CheckSize(const cv::Mat& m, const Intrinsics& k, const std::string& path) {
  if (m.cols != k.width || m.rows != k.height) {
    throw std::runtime_error(path + ": image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                             ", the camera is " + std::to_string(k.width) + "x" + std::to_string(k.height));
  }
}

// Frame numbers of the files PREFIX<digits>.png in `dir`, digits exactly `width` long. Other
// names are an error when `strict` (mbtrack's own folders hold nothing else), else ignored
// (NYU folders hold several cameras' files).
std::vector<int> FrameNumbers(const fs::path& dir, const std::string& prefix, int width, bool strict) {
  std::vector<int> numbers;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool matches =
        name.size() == prefix.size() + width + 4 && name.rfind(prefix, 0) == 0 && name.ends_with(".png") &&
        std::all_of(name.begin() + prefix.size(), name.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
    if (matches) {
      numbers.push_back(std::stoi(name.substr(prefix.size(), width)));
    } else if (strict && !name.starts_with(".")) {
      throw std::runtime_error((dir / name).string() + ": unexpected file name (frames are named " + prefix +
                               std::string(width, '0') + ".png, " + prefix + std::string(width - 1, '0') +
                               "1.png, ...)");
    }
  }
  std::sort(numbers.begin(), numbers.end());
  return numbers;
}

std::string Numbered(const std::string& prefix, int width, int index) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%0*d", width, index);
  return prefix + digits + ".png";
}

// Checks that `numbers` run consecutively and returns the first, naming the first gap.
int CheckConsecutive(const std::vector<int>& numbers, const fs::path& dir, const std::string& prefix, int width) {
  if (numbers.empty()) {
    throw std::runtime_error(dir.string() + ": no frames (expected " + Numbered(prefix, width, 0) + ", ...)");
  }
  for (size_t i = 1; i < numbers.size(); ++i) {
    if (numbers[i] != numbers[i - 1] + 1) {
      throw std::runtime_error((dir / Numbered(prefix, width, numbers[i - 1] + 1)).string() +
                               ": missing frame (a gap in the numbering before " + Numbered(prefix, width, numbers[i]) +
                               ")");
    }
  }
  return numbers.front();
}

Image<Rgb8> ToRgb(const cv::Mat& m, const std::string& path) {
  if (m.depth() != CV_8U || (m.channels() != 3 && m.channels() != 4)) {
    throw std::runtime_error(path + ": a colour image must be 8-bit RGB (got " + std::to_string(m.channels()) +
                             " channel(s), " + (m.depth() == CV_8U ? "8" : "16 or more") + "-bit)");
  }
  Image<Rgb8> out(m.cols, m.rows);
  const int step = m.channels();
  for (int y = 0; y < m.rows; ++y) {
    const std::uint8_t* src = m.ptr<std::uint8_t>(y);
    Rgb8* dst = out.row(y);
    for (int x = 0; x < m.cols; ++x) dst[x] = {src[step * x + 2], src[step * x + 1], src[step * x]};
  }
  return out;
}

// A colour PNG's bytes as RGB: the fast path straight into the image, every other kind through
// OpenCV's layout, with its errors and, given the camera's size, the size check.
Image<Rgb8> RgbOfPng(std::span<const std::uint8_t> bytes, const std::string& path, const Intrinsics* size) {
  Image<Rgb8> rgb;
  if (DecodeRgbPngFast(bytes, &rgb)) return rgb;
  const cv::Mat m = DecodePngFile(bytes, path);
  if (size) CheckSize(m, *size, path);
  return ToRgb(m, path);
}

// A depth image in OpenCV's layout into mm: NYU's 8-bit RGB (G * 256 + B) or 16-bit samples
// times `scale`.
void ConvertDepth(const cv::Mat& d, SequenceFormat format, float scale, const std::string& depth_path,
                  Image<float>* depth_mm) {
  if (format == SequenceFormat::kNyu) {
    if (d.depth() != CV_8U || d.channels() != 3) {
      throw std::runtime_error(depth_path + ": NYU depth must be an 8-bit RGB PNG (mm = G * 256 + B)");
    }
    for (int y = 0; y < d.rows; ++y) {
      const cv::Vec3b* src = d.ptr<cv::Vec3b>(y);  // OpenCV order: B, G, R
      float* dst = depth_mm->row(y);
      for (int x = 0; x < d.cols; ++x) dst[x] = static_cast<float>(src[x][1] * 256 + src[x][0]);
    }
  } else {
    if (d.channels() != 1 || d.depth() != CV_16U) {
      throw std::runtime_error(depth_path + ": depth must be a 16-bit single-channel PNG (got " +
                               std::to_string(d.channels()) + " channel(s), " + (d.depth() == CV_8U ? "8" : "not 16") +
                               "-bit)");
    }
    for (int y = 0; y < d.rows; ++y) {
      const std::uint16_t* src = d.ptr<std::uint16_t>(y);
      float* dst = depth_mm->row(y);
      for (int x = 0; x < d.cols; ++x) dst[x] = static_cast<float>(src[x]) * scale;
    }
  }
}

}  // namespace

SequenceFormat ParseSequenceFormat(const std::string& name) {
  if (name == "mbtrack") return SequenceFormat::kMbtrack;
  if (name == "nyu") return SequenceFormat::kNyu;
  throw std::invalid_argument("unknown sequence format \"" + name + "\" (mbtrack or nyu)");
}

Camera NyuCamera() {
  Camera c;
  c.intrinsics = {640, 480, 588.03, 587.07, 320.0, 240.0};
  return c;
}

SequenceReader SequenceReader::Open(const std::string& dir, SequenceFormat format) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such sequence folder");
  SequenceReader r;
  r.dir_ = dir;
  r.format_ = format;
  if (format == SequenceFormat::kNyu) {
    r.camera_ = NyuCamera();
    const std::vector<int> depth = FrameNumbers(dir, "depth_1_", 7, false);
    r.first_index_ = CheckConsecutive(depth, dir, "depth_1_", 7);
    r.num_frames_ = static_cast<int>(depth.size());
    const std::vector<int> rgb = FrameNumbers(dir, "rgb_1_", 7, false);
    r.has_color_ = !rgb.empty();
  } else {
    const std::string camera_path = (fs::path(dir) / "camera.json").string();
    if (!fs::exists(camera_path)) throw std::runtime_error(camera_path + ": no such file");
    const nlohmann::json j = ReadJsonFile(camera_path);
    try {
      r.camera_ = ParseCamera(j, camera_path);
      if (j.contains("depth_scale_mm")) {
        r.depth_scale_mm_ = RequireNumber(j, "depth_scale_mm", camera_path);
        if (!(r.depth_scale_mm_ > 0)) {
          throw std::invalid_argument(camera_path + ": \"depth_scale_mm\" must be positive");
        }
      }
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    const fs::path depth_dir = fs::path(dir) / "depth";
    if (!fs::is_directory(depth_dir)) throw std::runtime_error(depth_dir.string() + ": no such folder");
    const std::vector<int> depth = FrameNumbers(depth_dir, "", 6, true);
    r.first_index_ = CheckConsecutive(depth, depth_dir, "", 6);
    r.num_frames_ = static_cast<int>(depth.size());
    r.has_color_ = fs::is_directory(fs::path(dir) / "color");
  }
  if (r.has_color_) {
    for (int i = 0; i < r.num_frames_; ++i) {
      if (!fs::exists(r.ColorPath(i))) {
        throw std::runtime_error(r.ColorPath(i) + ": missing colour frame (depth " + r.DepthPath(i) + " exists)");
      }
    }
  }
  return r;
}

std::string SequenceReader::groundtruth_path() const {
  const fs::path p = fs::path(dir_) / "groundtruth.jsonl";
  return format_ == SequenceFormat::kMbtrack && fs::exists(p) ? p.string() : std::string();
}

std::string SequenceReader::DepthPath(int i) const {
  const int index = first_index_ + i;
  return format_ == SequenceFormat::kNyu ? (fs::path(dir_) / Numbered("depth_1_", 7, index)).string()
                                         : SequenceFramePath(dir_, "depth", index);
}

std::string SequenceReader::ColorPath(int i) const {
  if (!has_color_) return {};
  const int index = first_index_ + i;
  return format_ == SequenceFormat::kNyu ? (fs::path(dir_) / Numbered("rgb_1_", 7, index)).string()
                                         : SequenceFramePath(dir_, "color", index);
}

SequenceFrame SequenceReader::Read(int i) const {
  if (i < 0 || i >= num_frames_) {
    throw std::out_of_range("frame " + std::to_string(i) + " out of range [0, " + std::to_string(num_frames_) + ")");
  }
  SequenceFrame f;
  f.index = first_index_ + i;
  const Intrinsics& k = camera_.intrinsics;
  const std::string depth_path = DepthPath(i);
  CheckPngSize(depth_path, k);
  const std::span<const std::uint8_t> depth_bytes = ReadPngBytes(depth_path);
  // The usual frames straight into the frame's images; the rest through OpenCV's layout, with
  // its checks and errors. (CheckPngSize checked the sizes.)
  const auto scale = static_cast<float>(depth_scale_mm_);
  if (format_ != SequenceFormat::kMbtrack || !DecodeScaledPngFast(depth_bytes, scale, &f.depth_mm)) {
    const cv::Mat d = DecodePngFile(depth_bytes, depth_path);
    CheckSize(d, k, depth_path);
    f.depth_mm = Image<float>(k.width, k.height);
    ConvertDepth(d, format_, scale, depth_path, &f.depth_mm);
  }
  if (has_color_) {
    const std::string color_path = ColorPath(i);
    CheckPngSize(color_path, k);
    f.rgb = RgbOfPng(ReadPngBytes(color_path), color_path, &k);
  }
  return f;
}

void WriteSequenceCamera(const std::string& dir, const Intrinsics& k, double depth_scale_mm) {
  if (auto msg = k.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(depth_scale_mm > 0 && std::isfinite(depth_scale_mm))) {
    throw std::invalid_argument("depth_scale_mm must be positive");
  }
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "depth", ec);
  if (ec || !fs::is_directory(fs::path(dir) / "depth")) {
    throw std::runtime_error(dir + ": cannot create the sequence folder" + (ec ? ": " + ec.message() : std::string()));
  }
  const nlohmann::json j = {{"width", k.width},
                            {"height", k.height},
                            {"fx", k.fx},
                            {"fy", k.fy},
                            {"cx", k.cx},
                            {"cy", k.cy},
                            {"depth_scale_mm", depth_scale_mm}};
  const std::string path = (fs::path(dir) / "camera.json").string();
  WriteTextFile(path, j.dump(2) + "\n");
}

void WriteSequenceFrame(const std::string& dir, const SequenceFrame& frame, double depth_scale_mm) {
  const Image<float>& depth = frame.depth_mm;
  // One conversion buffer per thread: sequences are written frame after frame, and fresh pages
  // for every frame cost more than the conversion.
  thread_local cv::Mat d;
  d.create(depth.height(), depth.width(), CV_16UC1);
  for (int y = 0; y < depth.height(); ++y) {
    const float* src = depth.row(y);
    std::uint16_t* dst = d.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.width(); ++x) {
      const double v = src[x] > 0 && std::isfinite(src[x]) ? std::round(src[x] / depth_scale_mm) : 0;
      dst[x] = static_cast<std::uint16_t>(std::min(v, 65535.0));
    }
  }
  WritePng(SequenceFramePath(dir, "depth", frame.index), d);
  if (!frame.rgb.empty()) {
    // Errors surface in the write below, which names the file.
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "color", ec);
    WriteRgbPng(SequenceFramePath(dir, "color", frame.index), frame.rgb);
  }
}

Image<Rgb8> ReadRgbPng(const std::string& path) { return RgbOfPng(ReadPngBytes(path), path, nullptr); }

void WriteRgbPng(const std::string& path, const Image<Rgb8>& rgb) {
  thread_local cv::Mat m;  // reused, as in WriteSequenceFrame
  m.create(rgb.height(), rgb.width(), CV_8UC3);
  for (int y = 0; y < rgb.height(); ++y) {
    const Rgb8* src = rgb.row(y);
    cv::Vec3b* dst = m.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.width(); ++x) dst[x] = {src[x][2], src[x][1], src[x][0]};
  }
  WritePng(path, m);
}

Image<std::uint8_t> ReadMaskPng(const std::string& path) {
  const cv::Mat m = ReadPng(path);
  if (m.depth() != CV_8U) throw std::runtime_error(path + ": a mask must be an 8-bit image");
  Image<std::uint8_t> out(m.cols, m.rows);
  const int step = m.channels();
  for (int y = 0; y < m.rows; ++y) {
    const std::uint8_t* src = m.ptr<std::uint8_t>(y);
    std::uint8_t* dst = out.row(y);
    // OpenCV's first channel is blue for colour PNGs; a binary mask is grey in every channel.
    for (int x = 0; x < m.cols; ++x) dst[x] = src[step * x] >= 128 ? 1 : 0;
  }
  return out;
}

void WriteMaskPng(const std::string& path, const Image<std::uint8_t>& mask) {
  thread_local cv::Mat m;  // reused, as in WriteSequenceFrame
  m.create(mask.height(), mask.width(), CV_8UC1);
  for (int y = 0; y < mask.height(); ++y) {
    const std::uint8_t* src = mask.row(y);
    std::uint8_t* dst = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.width(); ++x) dst[x] = src[x] ? 255 : 0;
  }
  WritePng(path, m);
}

std::string SequenceFramePath(const std::string& dir, const std::string& sub, int index) {
  return (fs::path(dir) / sub / Numbered("", 6, index)).string();
}

}  // namespace mbtrack
