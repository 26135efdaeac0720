// Decoding PNG files: the kinds that depth cameras, datasets and mbtrack write by a fast path
// (libdeflate's whole-buffer inflater, then the rows' filters undone), every other kind by
// OpenCV. On camera frames the fast path is about ten times faster than OpenCV through libpng
// and zlib (docs/performance.md), and that decoding runs on the thread that also searches.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <span>
#include <string>

namespace mbtrack {

/// The image of an in-memory PNG as cv::imdecode(png, cv::IMREAD_UNCHANGED) gives it: channels
/// in OpenCV's order (B, G, R, A), 16-bit samples in host order; empty if it cannot be decoded
/// (or PngChunkOverrun finds a chunk running past the end).
cv::Mat DecodePng(std::span<const std::uint8_t> png);

/// DecodePng's own decoder. It handles non-interlaced 8- and 16-bit grey, RGB and RGBA images
/// without a transparency chunk, and returns false, leaving `out` alone, for every other kind
/// and for any file with a doubtful byte (a bad checksum, an unknown critical chunk, too much or
/// too little image data), so that OpenCV decides on it and the result and its errors stay
/// OpenCV's. When it returns true the image is byte-identical to OpenCV's.
bool DecodePngFast(std::span<const std::uint8_t> png, cv::Mat* out);

/// Empty, or why the file cannot be read: a chunk that declares more bytes than the file holds
/// after it (up to IEND). libpng allocates a chunk's declared size before reading it, so a
/// 52-byte file declaring a 2 GB text chunk made it allocate 2 GB (docs/reliability.md,
/// finding 5); DecodePng and ReadPng refuse such files before OpenCV sees them.
std::string PngChunkOverrun(std::span<const std::uint8_t> png);

/// Reads and decodes a PNG file (DecodePng). Throws std::runtime_error naming the file if it is
/// missing, not a PNG (io/image_io.h, CheckPngHeader) or cannot be decoded.
cv::Mat ReadPng(const std::string& path);

}  // namespace mbtrack
