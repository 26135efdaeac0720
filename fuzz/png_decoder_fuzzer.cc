// Differential fuzzing of the PNG decoder's fast path (io/png_decoder.h) against OpenCV: on any
// file the fast path either refuses (OpenCV then decides) or gives exactly OpenCV's image. A
// difference, or a crash or sanitizer report in either, aborts and libFuzzer keeps the input.
// The direct decoders (RGB, scaled depth) must take exactly the kinds they convert and agree.
//
// Random bytes almost never carry valid checksums, so the input is read in one of two ways
// (its first byte says which): a PNG file whose chunk checksums are recomputed before decoding,
// or a recipe (size, bit depth, colour type, interlace flag, compression level, number of IDAT
// chunks, then the filtered rows, filter bytes included) that is compressed and wrapped into a
// well-formed file here, so that the fuzzer reaches the header checks, the filters and the
// conversions.
#include <libdeflate.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "mbtrack/io/png_decoder.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint32_t Be32(const std::uint8_t* b) {
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
}

void PutBe32(Bytes* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<std::uint8_t>(v >> shift));
}

void PutChunk(Bytes* out, const char* type, const std::uint8_t* body, size_t n) {
  PutBe32(out, static_cast<std::uint32_t>(n));
  const size_t at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), body, body + n);
  PutBe32(out, static_cast<std::uint32_t>(libdeflate_crc32(0, out->data() + at, n + 4)));
}

// The file with every complete chunk's checksum recomputed.
Bytes WithChecksums(const std::uint8_t* data, size_t size) {
  Bytes png(data, data + size);
  for (size_t pos = 8; pos + 12 <= png.size();) {
    const size_t length = Be32(png.data() + pos);
    if (length > png.size() - pos - 12) break;
    const std::uint32_t crc = static_cast<std::uint32_t>(libdeflate_crc32(0, png.data() + pos + 4, length + 4));
    for (int i = 0; i < 4; ++i) png[pos + 8 + length + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
    pos += length + 12;
  }
  return png;
}

// A well-formed file from a recipe (see the top of the file).
Bytes FromRecipe(const std::uint8_t* data, size_t size) {
  if (size < 8) return {};
  static constexpr int kDepths[] = {8, 16, 8, 16, 1, 2, 4, 3};
  const int width = 1 + data[0] % 48, height = 1 + data[1] % 48;
  const int bit_depth = kDepths[data[2] % 8], colour_type = data[3] % 8;  // 1, 5 and 7 are invalid
  const int interlace = data[4] % 8 == 0 ? 1 : 0, level = data[5] % 13, chunks = 1 + data[6] % 4;
  const int channels = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 1;
  const size_t row_bytes = (static_cast<size_t>(width) * channels * bit_depth + 7) / 8;
  // The filtered rows from the rest of the input, repeated as needed; one byte in 64 more or less.
  size_t n = static_cast<size_t>(height) * (row_bytes + 1);
  if (data[7] == 1) n += 1 + data[0] % 64;
  if (data[7] == 2) n -= std::min<size_t>(n, 1 + data[1] % 64);
  Bytes raw(n);
  const std::uint8_t* rows = data + 8;
  const size_t available = size - 8;
  for (size_t i = 0; i < n; ++i) raw[i] = available > 0 ? rows[i % available] : 0;
  libdeflate_compressor* compressor = libdeflate_alloc_compressor(level);
  Bytes compressed(libdeflate_zlib_compress_bound(compressor, raw.size()));
  compressed.resize(libdeflate_zlib_compress(compressor, raw.data(), raw.size(), compressed.data(), compressed.size()));
  libdeflate_free_compressor(compressor);

  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  PutBe32(&ihdr, static_cast<std::uint32_t>(width));
  PutBe32(&ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {static_cast<std::uint8_t>(bit_depth), static_cast<std::uint8_t>(colour_type), 0, 0,
                           static_cast<std::uint8_t>(interlace)});
  PutChunk(&png, "IHDR", ihdr.data(), ihdr.size());
  const size_t piece = compressed.size() / chunks + 1;
  for (size_t at = 0; at < compressed.size(); at += piece) {
    PutChunk(&png, "IDAT", compressed.data() + at, std::min(piece, compressed.size() - at));
  }
  PutChunk(&png, "IEND", nullptr, 0);
  return png;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Bytes png = data[0] % 2 == 0 ? WithChecksums(data + 1, size - 1) : FromRecipe(data + 1, size - 1);
  cv::Mat fast;
  if (!mbtrack::DecodePngFast(png, &fast)) return 0;
  cv::Mat reference;
  try {
    reference = cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8U, const_cast<std::uint8_t*>(png.data())),
                             cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  bool same = !reference.empty() && reference.type() == fast.type() && reference.size() == fast.size();
  for (int y = 0; same && y < fast.rows; ++y) {
    same = std::memcmp(fast.ptr(y), reference.ptr(y), fast.cols * fast.elemSize()) == 0;
  }
  if (!same) {
    std::fprintf(stderr, "the fast path decoded a %dx%d image (type %d) that OpenCV decodes as %dx%d (type %d)\n",
                 fast.cols, fast.rows, fast.type(), reference.cols, reference.rows, reference.type());
    std::abort();
  }
  // The direct decoders take the files they convert, and give the converted image.
  mbtrack::Image<mbtrack::Rgb8> rgb;
  const bool colour = fast.depth() == CV_8U && fast.channels() >= 3;
  bool agrees = mbtrack::DecodeRgbPngFast(png, &rgb) == colour;
  for (int y = 0; agrees && colour && y < fast.rows; ++y) {
    const std::uint8_t* bgr = fast.ptr<std::uint8_t>(y);
    for (int x = 0; agrees && x < fast.cols; ++x, bgr += fast.channels()) {
      agrees = rgb(x, y) == mbtrack::Rgb8{bgr[2], bgr[1], bgr[0]};
    }
  }
  mbtrack::Image<float> depth;
  const bool grey16 = fast.type() == CV_16UC1;
  agrees = agrees && mbtrack::DecodeScaledPngFast(png, 0.5f, &depth) == grey16;
  for (int y = 0; agrees && grey16 && y < fast.rows; ++y) {
    for (int x = 0; agrees && x < fast.cols; ++x) {
      agrees = depth(x, y) == static_cast<float>(fast.at<std::uint16_t>(y, x)) * 0.5f;
    }
  }
  if (!agrees) {
    std::fprintf(stderr, "a direct decoder disagrees with the fast path on a %dx%d image (type %d)\n", fast.cols,
                 fast.rows, fast.type());
    std::abort();
  }
  return 0;
}
