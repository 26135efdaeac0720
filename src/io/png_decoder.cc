#include "mbtrack/io/png_decoder.h"

#include <libdeflate.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "mbtrack/core/simd.h"
#include "mbtrack/io/image_io.h"

namespace mbtrack {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
// Larger images go to OpenCV, whose own pixel limit (2^30) then applies.
constexpr std::uint64_t kMaxFastPixels = std::uint64_t{1} << 28;

std::uint32_t Be32(const std::uint8_t* b) {
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | b[3];
}

bool ChunkIs(const std::uint8_t* type, const char* name) { return std::memcmp(type, name, 4) == 0; }

// libpng refuses a chunk type that is not four ASCII letters.
bool ValidChunkType(const std::uint8_t* type) {
  return std::all_of(type, type + 4, [](std::uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); });
}

struct DecompressorDeleter {
  void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

// One decompressor and one buffer for the inflated rows per thread: frames are decoded one
// after another, and fresh pages for every frame would cost more than the decoding.
libdeflate_decompressor* ThreadDecompressor() {
  thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> d(libdeflate_alloc_decompressor());
  return d.get();
}

// Undoes one row's filter in place (PNG specification, section 9): `row` holds n bytes, n a
// multiple of the kBpp bytes of one pixel, `prior` the previous row already unfiltered (zeros
// above the first row). The left pixel `a` and the upper-left `c` stay in registers: reading
// them back from the row just written would chain every byte through a store and a load.
// False for an unknown filter type.
template <size_t kBpp>
bool UnfilterRow(std::uint8_t type, std::uint8_t* __restrict row, const std::uint8_t* __restrict prior, size_t n) {
  std::uint8_t a[kBpp] = {}, c[kBpp] = {};
  switch (type) {
    case 0:  // None
      return true;
    case 1:  // Sub
      for (size_t i = 0; i < n; i += kBpp) {
        for (size_t k = 0; k < kBpp; ++k) row[i + k] = a[k] = std::uint8_t(row[i + k] + a[k]);
      }
      return true;
    case 2:  // Up
      for (size_t i = 0; i < n; ++i) row[i] = std::uint8_t(row[i] + prior[i]);
      return true;
    case 3:  // Average
      for (size_t i = 0; i < n; i += kBpp) {
        for (size_t k = 0; k < kBpp; ++k) row[i + k] = a[k] = std::uint8_t(row[i + k] + ((a[k] + prior[i + k]) >> 1));
      }
      return true;
    case 4:  // Paeth
      for (size_t i = 0; i < n; i += kBpp) {
        for (size_t k = 0; k < kBpp; ++k) {
          const int b = prior[i + k];
          const int pa = std::abs(b - c[k]), pb = std::abs(a[k] - c[k]), pc = std::abs(a[k] + b - 2 * c[k]);
          const int predictor = (pa <= pb && pa <= pc) ? a[k] : pb <= pc ? b : c[k];
          row[i + k] = a[k] = std::uint8_t(row[i + k] + predictor);
          c[k] = std::uint8_t(b);
        }
      }
      return true;
    default:
      return false;
  }
}

bool Unfilter(std::uint8_t type, std::uint8_t* row, const std::uint8_t* prior, size_t n, size_t bpp) {
  switch (bpp) {
    case 1:
      return UnfilterRow<1>(type, row, prior, n);
    case 2:
      return UnfilterRow<2>(type, row, prior, n);
    case 3:
      return UnfilterRow<3>(type, row, prior, n);
    case 4:
      return UnfilterRow<4>(type, row, prior, n);
    case 6:
      return UnfilterRow<6>(type, row, prior, n);
    case 8:
      return UnfilterRow<8>(type, row, prior, n);
  }
  return false;
}

// One unfiltered PNG row of kChannels samples of type T per pixel into an OpenCV row: colour
// channels reversed (R, G, B -> B, G, R), 16-bit samples from big-endian to host order. The
// channel count is a constant, so the strides are and the loop vectorises.
template <typename T, int kChannels>
void ConvertRow(const std::uint8_t* __restrict src, T* __restrict dst, int width) {
  const auto sample = [src](int i) {
    if constexpr (sizeof(T) == 1) return src[i];
    return T((src[2 * i] << 8) | src[2 * i + 1]);
  };
  for (int i = 0; i < kChannels * width; i += kChannels) {
    if constexpr (kChannels == 1) {
      dst[i] = sample(i);
    } else {
      dst[i] = sample(i + 2);
      dst[i + 1] = sample(i + 1);
      dst[i + 2] = sample(i);
      if constexpr (kChannels == 4) dst[i + 3] = sample(i + 3);
    }
  }
}

template <typename T>
void ConvertRow(const std::uint8_t* src, std::uint8_t* dst, int width, int channels) {
  T* out = reinterpret_cast<T*>(dst);
  if (channels == 1) return ConvertRow<T, 1>(src, out, width);
  if (channels == 3) return ConvertRow<T, 3>(src, out, width);
  ConvertRow<T, 4>(src, out, width);
}

// A PNG parsed and inflated by InflatePng: its rows in `raw`, each a filter byte and then
// row_bytes of samples in the file's order (16-bit ones big-endian).
struct InflatedPng {
  std::uint8_t* raw = nullptr;
  size_t row_bytes = 0;
  int width = 0, height = 0, channels = 0, bytes_per_sample = 0;
};

// Undoes every row's filter in place and hands each row to convert(y, samples). Inlined into
// the cloned functions below, so each compiles it for its own ISA: the byte shuffles of the
// conversions and the Up filter, most rows of camera frames, need more than SSE2.
template <typename Convert>
inline bool UnfilterRows(const InflatedPng& png, Convert&& convert) {
  thread_local std::vector<std::uint8_t> zeros;
  if (zeros.size() < png.row_bytes) zeros.assign(png.row_bytes, 0);
  const size_t bpp = size_t(png.channels) * size_t(png.bytes_per_sample);
  const std::uint8_t* prior = zeros.data();
  for (int y = 0; y < png.height; ++y) {
    std::uint8_t* row = png.raw + size_t(y) * (png.row_bytes + 1);
    if (!Unfilter(row[0], row + 1, prior, png.row_bytes, bpp)) return false;
    convert(y, row + 1);
    prior = row + 1;
  }
  return true;
}

// Into OpenCV's layout (DecodePngFast).
MBTRACK_SIMD_CLONES
bool UnfilterToMat(const InflatedPng& png, cv::Mat* image) {
  return UnfilterRows(png, [&](int y, const std::uint8_t* samples) {
    if (png.bytes_per_sample == 1) {
      ConvertRow<std::uint8_t>(samples, image->ptr<std::uint8_t>(y), png.width, png.channels);
    } else {
      ConvertRow<std::uint16_t>(samples, image->ptr<std::uint8_t>(y), png.width, png.channels);
    }
  });
}

// 8-bit RGB or RGBA into RGB (DecodeRgbPngFast): the file's order is ours, alpha is dropped.
MBTRACK_SIMD_CLONES
bool UnfilterToRgb(const InflatedPng& png, Image<Rgb8>* image) {
  static_assert(sizeof(Rgb8) == 3);
  return UnfilterRows(png, [&](int y, const std::uint8_t* __restrict samples) {
    std::uint8_t* __restrict out = image->row(y)->data();
    if (png.channels == 3) {
      std::memcpy(out, samples, png.row_bytes);
      return;
    }
    for (int x = 0; x < png.width; ++x) {
      out[3 * x] = samples[4 * x];
      out[3 * x + 1] = samples[4 * x + 1];
      out[3 * x + 2] = samples[4 * x + 2];
    }
  });
}

// 16-bit grey into float samples times `scale` (DecodeScaledPngFast).
MBTRACK_SIMD_CLONES
bool UnfilterToScaled(const InflatedPng& png, float scale, Image<float>* image) {
  return UnfilterRows(png, [&](int y, const std::uint8_t* __restrict samples) {
    float* __restrict out = image->row(y);
    for (int x = 0; x < png.width; ++x) {
      out[x] = static_cast<float>(std::uint16_t((samples[2 * x] << 8) | samples[2 * x + 1])) * scale;
    }
  });
}

// Parses the chunks and inflates the image data into a buffer kept per thread; false for
// everything the fast path leaves to OpenCV (DecodePngFast's comment in the header).
bool InflatePng(std::span<const std::uint8_t> png, InflatedPng* out) {
  const std::uint8_t* const data = png.data();
  const size_t size = png.size();
  if (size < 8 + 25 || std::memcmp(data, kSignature, 8) != 0) return false;
  std::uint32_t width = 0, height = 0;
  int channels = 0, bytes_per_sample = 0;
  bool header = false, ended = false;
  // The IDAT chunks' bytes: one chunk is used in place, several are joined (thread-local).
  const std::uint8_t* compressed = nullptr;
  size_t compressed_size = 0;
  thread_local std::vector<std::uint8_t> joined;
  int idat_chunks = 0;
  bool idat_run_over = false;  // a chunk other than IDAT came after the IDATs
  for (size_t pos = 8; !ended;) {
    if (size - pos < 12) return false;  // truncated
    const std::uint32_t length = Be32(data + pos);
    if (length > 0x7fffffffu || size - pos - 12 < length) return false;
    const std::uint8_t* type = data + pos + 4;
    const std::uint8_t* body = type + 4;
    if (!ValidChunkType(type)) return false;
    const bool critical = (type[0] & 0x20) == 0;
    // A critical chunk's checksum is checked, as libpng does; an ancillary chunk, which libpng
    // would drop when its checksum is bad, is skipped unread.
    if (critical && libdeflate_crc32(0, type, size_t(length) + 4) != Be32(body + length)) return false;
    if (!header) {
      if (!ChunkIs(type, "IHDR") || length != 13) return false;
      width = Be32(body);
      height = Be32(body + 4);
      const int bit_depth = body[8], colour_type = body[9];
      if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu) return false;
      if (std::uint64_t{width} * height > kMaxFastPixels) return false;
      if (bit_depth != 8 && bit_depth != 16) return false;
      channels = colour_type == 0 ? 1 : colour_type == 2 ? 3 : colour_type == 6 ? 4 : 0;
      if (channels == 0) return false;  // palette or grey + alpha: OpenCV converts those
      if (body[10] != 0 || body[11] != 0 || body[12] != 0) return false;  // compression, filter, interlace
      bytes_per_sample = bit_depth / 8;
      header = true;
    } else if (ChunkIs(type, "IDAT")) {
      if (idat_run_over) return false;
      if (idat_chunks == 1) joined.assign(compressed, compressed + compressed_size);
      if (idat_chunks >= 1) joined.insert(joined.end(), body, body + length);
      compressed = body;
      compressed_size = length;
      ++idat_chunks;
    } else if (ChunkIs(type, "IEND")) {
      ended = true;
    } else if (ChunkIs(type, "PLTE")) {                    // a colour image's suggested palette, ignored as libpng does
      if (channels == 1 || idat_chunks > 0) return false;  // errors for libpng
    } else if (critical || ChunkIs(type, "tRNS")) {
      return false;  // a second IHDR, unknown critical chunks; OpenCV turns tRNS into alpha
    } else if (idat_chunks > 0) {
      idat_run_over = true;
    }
    pos += size_t(length) + 12;
  }
  if (idat_chunks == 0) return false;
  if (idat_chunks > 1) {
    compressed = joined.data();
    compressed_size = joined.size();
  }

  const size_t row_bytes = size_t(width) * size_t(channels) * size_t(bytes_per_sample);
  const size_t expected = size_t(height) * (row_bytes + 1);
  thread_local std::vector<std::uint8_t> raw;
  if (raw.size() < expected) raw.resize(expected);
  size_t used_in = 0, produced = 0;
  // Exactly the image's bytes from exactly the IDAT bytes: anything else (libpng's "extra
  // compressed data", "not enough image data") is left to OpenCV.
  if (libdeflate_zlib_decompress_ex(ThreadDecompressor(), compressed, compressed_size, raw.data(), expected, &used_in,
                                    &produced) != LIBDEFLATE_SUCCESS ||
      used_in != compressed_size || produced != expected) {
    return false;
  }

  *out = {raw.data(), row_bytes, int(width), int(height), channels, bytes_per_sample};
  return true;
}

}  // namespace

bool DecodePngFast(std::span<const std::uint8_t> png, cv::Mat* out) {
  InflatedPng p;
  if (!InflatePng(png, &p)) return false;
  cv::Mat image(p.height, p.width, CV_MAKETYPE(p.bytes_per_sample == 1 ? CV_8U : CV_16U, p.channels));
  if (!UnfilterToMat(p, &image)) return false;
  *out = std::move(image);
  return true;
}

bool DecodeRgbPngFast(std::span<const std::uint8_t> png, Image<Rgb8>* out) {
  InflatedPng p;
  if (!InflatePng(png, &p) || p.bytes_per_sample != 1 || p.channels < 3) return false;
  Image<Rgb8> image(p.width, p.height);
  if (!UnfilterToRgb(p, &image)) return false;
  *out = std::move(image);
  return true;
}

bool DecodeScaledPngFast(std::span<const std::uint8_t> png, float scale, Image<float>* out) {
  InflatedPng p;
  if (!InflatePng(png, &p) || p.bytes_per_sample != 2 || p.channels != 1) return false;
  Image<float> image(p.width, p.height);
  if (!UnfilterToScaled(p, scale, &image)) return false;
  *out = std::move(image);
  return true;
}

std::string PngChunkOverrun(std::span<const std::uint8_t> png) {
  const size_t size = png.size();
  if (size < 8) return {};
  for (size_t pos = 8; size - pos >= 8;) {
    const std::uint32_t length = Be32(png.data() + pos);
    const size_t follow = size - pos - 8;  // after the chunk's length and type
    if (follow < std::uint64_t{length} + 4) {
      const std::uint8_t* type = png.data() + pos + 4;
      const bool named = std::all_of(type, type + 4, [](std::uint8_t c) { return c >= 0x20 && c < 0x7f; });
      std::string why = "truncated or corrupt: the chunk ";
      if (named) why.append("\"").append(type, type + 4).append("\" ");
      why.append("at byte ").append(std::to_string(pos)).append(" declares ").append(std::to_string(length));
      return why.append(" bytes but only ").append(std::to_string(follow)).append(" follow");
    }
    if (ChunkIs(png.data() + pos + 4, "IEND")) return {};
    pos += size_t(length) + 12;
  }
  return {};
}

namespace {

// A file the fast path refused: OpenCV decides, unless a chunk runs past the end (libpng would
// allocate its declared size first). Empty, with the reason in *overrun, for such a file.
cv::Mat DecodeRefused(std::span<const std::uint8_t> png, std::string* overrun) {
  *overrun = PngChunkOverrun(png);
  if (!overrun->empty()) return {};
  const cv::Mat bytes(1, int(std::min<size_t>(png.size(), 0x7fffffff)), CV_8U, const_cast<std::uint8_t*>(png.data()));
  return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
}

}  // namespace

cv::Mat DecodePng(std::span<const std::uint8_t> png) {
  cv::Mat m;
  if (DecodePngFast(png, &m)) return m;
  std::string overrun;
  return DecodeRefused(png, &overrun);
}

std::span<const std::uint8_t> ReadPngBytes(const std::string& path) {
  CheckPngHeader(path);  // only PNGs reach OpenCV (io/image_io.h)
  thread_local std::vector<std::uint8_t> bytes;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open file");
  bytes.clear();
  std::uint8_t block[1 << 16];
  for (size_t n; (n = std::fread(block, 1, sizeof block, f.get())) > 0;) bytes.insert(bytes.end(), block, block + n);
  if (std::ferror(f.get())) throw std::runtime_error(path + ": cannot read file");
  return bytes;
}

cv::Mat DecodePngFile(std::span<const std::uint8_t> bytes, const std::string& path) {
  cv::Mat m;
  if (DecodePngFast(bytes, &m)) return m;
  std::string overrun;
  try {
    m = DecodeRefused(bytes, &overrun);
  } catch (const cv::Exception& e) {  // e.g. an image larger than OpenCV's pixel limit
    throw std::runtime_error(path + ": cannot decode: " + e.what());
  }
  if (!overrun.empty()) throw std::runtime_error(path + ": not a readable image (" + overrun + ")");
  if (m.empty()) throw std::runtime_error(path + ": not a readable image (corrupt or unknown format)");
  return m;
}

cv::Mat ReadPng(const std::string& path) { return DecodePngFile(ReadPngBytes(path), path); }

}  // namespace mbtrack
