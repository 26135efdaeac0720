// Image files: 16-bit depth PNGs (mm), label images in colour, with clear errors.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mbtrack/core/image.h"
#include "mbtrack/model/primitive.h"

namespace mbtrack {

/// Writes depth in mm as a 16-bit PNG (rounded; 0 = no depth; > 65535 mm clamped). Throws
/// std::runtime_error naming the file if it cannot be written.
void WriteDepthPng(const std::string& path, const Image<float>& depth_mm);

/// Throws std::runtime_error naming the file unless it exists and starts with the PNG signature
/// and an IHDR chunk; returns the width and height the header declares. Every PNG reader calls
/// it before decoding, so a file of another format never reaches OpenCV's other decoders (a
/// 144-byte OpenEXR header made one allocate gigabytes: docs/reliability.md).
std::pair<std::uint32_t, std::uint32_t> CheckPngHeader(const std::string& path);

/// Reads a 16-bit (or 8-bit) single-channel depth PNG, scaled by `scale_mm` per unit.
/// Throws std::runtime_error naming the file if it is missing, corrupt or not single-channel.
Image<float> ReadDepthPng(const std::string& path, double scale_mm = 1.0);

/// An RGB colour per label: each digit of a hand in its own hue, darker towards the tip;
/// objects grey-blue; the second hand of a scene in a different palette; background black.
struct Rgb {
  std::uint8_t r, g, b;
};
std::vector<Rgb> LabelPalette(const std::vector<LabelInfo>& labels);

/// Writes an 8-bit single-channel PNG of the raw values (e.g. label images of a dataset).
void WriteGreyPng(const std::string& path, const Image<std::uint8_t>& image);

/// Writes labels as a colour PNG using `palette` (indexed by label).
void WriteLabelPng(const std::string& path, const Image<std::uint8_t>& labels, const std::vector<Rgb>& palette);

}  // namespace mbtrack
