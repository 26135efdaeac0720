// Decoding PNG files: the kinds that depth cameras, datasets and mbtrack write by a fast path
// (libdeflate's whole-buffer inflater, then the rows' filters undone), every other kind by
// OpenCV. On camera frames the fast path is about ten times faster than OpenCV through libpng
// and zlib (docs/performance.md), and that decoding runs on the thread that also searches.
#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <span>
#include <string>

#include "mbtrack/core/image.h"
#include "mbtrack/observe/skin_model.h"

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

/// The fast path straight into the trackers' images, without OpenCV's layout in between: an
/// 8-bit RGB or RGBA PNG as RGB (alpha dropped, as ReadRgbPng does with OpenCV's image), a
/// 16-bit grey PNG as its samples times `scale` (depth in mm, as SequenceReader converts it).
/// False, `out` left alone, for every other kind and every file DecodePngFast refuses; the
/// caller then takes the general path (DecodePngFile) and its checks.
bool DecodeRgbPngFast(std::span<const std::uint8_t> png, Image<Rgb8>* out);
bool DecodeScaledPngFast(std::span<const std::uint8_t> png, float scale, Image<float>* out);

/// Empty, or why the file cannot be read: a chunk that declares more bytes than the file holds
/// after it (up to IEND). libpng allocates a chunk's declared size before reading it, so a
/// 52-byte file declaring a 2 GB text chunk made it allocate 2 GB (docs/reliability.md,
/// finding 5); DecodePng and ReadPng refuse such files before OpenCV sees them.
std::string PngChunkOverrun(std::span<const std::uint8_t> png);

/// Reads and decodes a PNG file (DecodePng). Throws std::runtime_error naming the file if it is
/// missing, not a PNG (io/image_io.h, CheckPngHeader) or cannot be decoded.
cv::Mat ReadPng(const std::string& path);
/// ReadPng's two steps: the file's bytes (in a buffer kept per thread, valid until the thread's
/// next call; the same errors for a missing file or one that is not a PNG), then their image
/// (the errors for one that cannot be decoded).
std::span<const std::uint8_t> ReadPngBytes(const std::string& path);
cv::Mat DecodePngFile(std::span<const std::uint8_t> bytes, const std::string& path);

}  // namespace mbtrack
