#include "mbtrack/io/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "mbtrack/io/file_output.h"
#include "mbtrack/io/png_decoder.h"

namespace mbtrack {
namespace {

// Encodes in memory and writes atomically (io/file_output.h): cv::imwrite leaves a partial
// file behind on a full disk. cv::imencode reports some failures by returning false and others
// by throwing.
void WritePngOrThrow(const std::string& path, const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  try {
    if (!cv::imencode(".png", image, png)) png.clear();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
  }
  if (png.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  WritePngBytes(path, png);
}

}  // namespace

void WriteGreyPng(const std::string& path, const Image<std::uint8_t>& image) {
  const cv::Mat m(image.height(), image.width(), CV_8UC1, const_cast<std::uint8_t*>(image.row(0)));
  WritePngOrThrow(path, m);
}

void WriteDepthPng(const std::string& path, const Image<float>& depth_mm) {
  cv::Mat m(depth_mm.height(), depth_mm.width(), CV_16UC1);
  for (int y = 0; y < depth_mm.height(); ++y) {
    for (int x = 0; x < depth_mm.width(); ++x) {
      const float z = depth_mm(x, y);
      m.at<std::uint16_t>(y, x) =
          std::isfinite(z) && z > 0 ? static_cast<std::uint16_t>(std::min(std::lround(z), 65535L)) : 0;
    }
  }
  WritePngOrThrow(path, m);
}

std::pair<std::uint32_t, std::uint32_t> CheckPngHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + (std::filesystem::exists(path) ? ": cannot open file" : ": no such file"));
  }
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kIhdr[4] = {'I', 'H', 'D', 'R'};
  if (!in || !std::equal(kSignature, kSignature + 8, h) || !std::equal(kIhdr, kIhdr + 4, h + 12)) {
    throw std::runtime_error(path + ": not a readable image (not a PNG file, or truncated before its header)");
  }
  const auto be32 = [](const unsigned char* b) {
    return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
  };
  return {be32(h + 16), be32(h + 20)};
}

Image<float> ReadDepthPng(const std::string& path, double scale_mm) {
  const cv::Mat m = ReadPng(path);
  if (m.channels() != 1) {
    throw std::runtime_error(path + ": depth must be a single-channel image, got " + std::to_string(m.channels()) +
                             " channels");
  }
  Image<float> out(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const double v = m.depth() == CV_16U  ? m.at<std::uint16_t>(y, x)
                       : m.depth() == CV_8U ? m.at<std::uint8_t>(y, x)
                                            : -1.0;
      if (v < 0) throw std::runtime_error(path + ": depth must be 8- or 16-bit unsigned");
      out(x, y) = static_cast<float>(v * scale_mm);
    }
  }
  return out;
}

std::vector<Rgb> LabelPalette(const std::vector<LabelInfo>& labels) {
  std::vector<Rgb> palette(256, Rgb{0, 0, 0});
  const std::map<std::string, Rgb> hues = {{"palm", {200, 170, 150}}, {"thumb", {230, 60, 60}},
                                           {"index", {240, 150, 40}}, {"middle", {230, 220, 50}},
                                           {"ring", {70, 200, 90}},   {"little", {60, 130, 240}}};
  std::map<std::string, int> entity_index;
  for (const LabelInfo& info : labels) {
    if (!info.skin()) {
      palette[info.label] = {120, 140, 170};
      continue;
    }
    const int entity = entity_index.emplace(info.entity, int(entity_index.size())).first->second;
    Rgb c{180, 180, 180};
    for (const auto& [prefix, hue] : hues) {
      if (info.part.rfind(prefix, 0) == 0) c = hue;
    }
    // Segments further from the palm are darker, so phalanges are told apart.
    double shade = 1.0;
    if (info.part.find("middle", info.part.find('_') + 1) != std::string::npos ||
        info.part.find("_pip") != std::string::npos || info.part.find("_ip") != std::string::npos) {
      shade = 0.85;
    } else if (info.part.find("distal") != std::string::npos || info.part.find("_dip") != std::string::npos) {
      shade = 0.7;
    } else if (info.part.find("_tip") != std::string::npos) {
      shade = 0.6;
    }
    if (entity % 2 == 1) c = {static_cast<std::uint8_t>(c.b), c.r, c.g};  // the second hand
    palette[info.label] = {static_cast<std::uint8_t>(c.r * shade), static_cast<std::uint8_t>(c.g * shade),
                           static_cast<std::uint8_t>(c.b * shade)};
  }
  return palette;
}

void WriteLabelPng(const std::string& path, const Image<std::uint8_t>& labels, const std::vector<Rgb>& palette) {
  cv::Mat m(labels.height(), labels.width(), CV_8UC3);
  for (int y = 0; y < labels.height(); ++y) {
    for (int x = 0; x < labels.width(); ++x) {
      const Rgb c = palette.at(labels(x, y));
      m.at<cv::Vec3b>(y, x) = {c.b, c.g, c.r};
    }
  }
  WritePngOrThrow(path, m);
}

}  // namespace mbtrack
