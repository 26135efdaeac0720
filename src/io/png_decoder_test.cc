#include "mbtrack/io/png_decoder.h"

#include <gtest/gtest.h>
#include <libdeflate.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

#include "mbtrack_testing/temp_dir.h"

namespace mbtrack {
namespace {

using Bytes = std::vector<std::uint8_t>;

void PutBe32(Bytes* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(std::uint8_t(v >> shift));
}

void PutChunk(Bytes* out, const char* type, const Bytes& body) {
  PutBe32(out, std::uint32_t(body.size()));
  Bytes typed(type, type + 4);
  typed.insert(typed.end(), body.begin(), body.end());
  out->insert(out->end(), typed.begin(), typed.end());
  PutBe32(out, std::uint32_t(libdeflate_crc32(0, typed.data(), typed.size())));
}

// What the test encoder writes besides the pixels.
struct Encoding {
  int bit_depth = 8, colour_type = 2;
  int level = 6;                        // libdeflate's compression level
  int idat_chunks = 1;                  // the compressed stream cut into this many IDAT chunks
  bool comment = false;                 // a tEXt chunk before the IDATs and one after them
  std::vector<Bytes> palette_and_more;  // extra chunks before the IDATs, as (type + body)
};

// A PNG of `raw` (rows of PNG-order samples, row_bytes each) with a random filter type per
// row: the test's own encoder, so that every filter type appears (OpenCV's encoder picks them
// by its own heuristics) and the chunk layout can be varied.
Bytes EncodePng(int width, int height, const Bytes& raw, const Encoding& e, std::mt19937* rng) {
  const int channels = e.colour_type == 0   ? 1
                       : e.colour_type == 2 ? 3
                       : e.colour_type == 4 ? 2
                       : e.colour_type == 6 ? 4
                                            : 1;
  const size_t row_bytes = (size_t(width) * channels * e.bit_depth + 7) / 8;
  const size_t bpp = std::max<size_t>(1, size_t(channels) * e.bit_depth / 8);
  Bytes filtered;
  const Bytes zero(row_bytes, 0);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = raw.data() + y * row_bytes;
    const std::uint8_t* prior = y > 0 ? row - row_bytes : zero.data();
    const int type = int((*rng)() % 5);
    filtered.push_back(std::uint8_t(type));
    for (size_t i = 0; i < row_bytes; ++i) {
      const int a = i >= bpp ? row[i - bpp] : 0, b = prior[i], c = i >= bpp ? prior[i - bpp] : 0;
      int predictor = 0;
      if (type == 1) predictor = a;
      if (type == 2) predictor = b;
      if (type == 3) predictor = (a + b) / 2;
      if (type == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        predictor = (pa <= pb && pa <= pc) ? a : pb <= pc ? b : c;
      }
      filtered.push_back(std::uint8_t(row[i] - predictor));
    }
  }
  libdeflate_compressor* compressor = libdeflate_alloc_compressor(e.level);
  Bytes compressed(libdeflate_zlib_compress_bound(compressor, filtered.size()));
  compressed.resize(
      libdeflate_zlib_compress(compressor, filtered.data(), filtered.size(), compressed.data(), compressed.size()));
  libdeflate_free_compressor(compressor);

  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  PutBe32(&ihdr, std::uint32_t(width));
  PutBe32(&ihdr, std::uint32_t(height));
  ihdr.insert(ihdr.end(), {std::uint8_t(e.bit_depth), std::uint8_t(e.colour_type), 0, 0, 0});
  PutChunk(&png, "IHDR", ihdr);
  for (const Bytes& chunk : e.palette_and_more) {
    const std::string type(chunk.begin(), chunk.begin() + 4);
    PutChunk(&png, type.c_str(), Bytes(chunk.begin() + 4, chunk.end()));
  }
  const Bytes text = {'C', 'o', 'm', 'm', 'e', 'n', 't', 0, 'h', 'i'};
  if (e.comment) PutChunk(&png, "tEXt", text);
  const size_t piece = compressed.size() / e.idat_chunks + 1;
  for (size_t at = 0; at < compressed.size(); at += piece) {
    PutChunk(&png, "IDAT",
             Bytes(compressed.begin() + at, compressed.begin() + std::min(compressed.size(), at + piece)));
  }
  if (e.comment) PutChunk(&png, "tEXt", text);
  PutChunk(&png, "IEND", {});
  return png;
}

// Rows of random samples: noise, flat runs and gradients, so that every filter has work.
Bytes RandomSamples(size_t row_bytes, int height, std::mt19937* rng) {
  Bytes raw(row_bytes * height);
  const int style = int((*rng)() % 3);
  for (size_t i = 0; i < raw.size(); ++i) {
    raw[i] = style == 0   ? std::uint8_t((*rng)())
             : style == 1 ? std::uint8_t(((*rng)() % 8 == 0) * 200)
                          : std::uint8_t(i * 7 / 5);
  }
  return raw;
}

cv::Mat OpenCvDecode(const Bytes& png) {
  return cv::imdecode(cv::Mat(1, int(png.size()), CV_8U, const_cast<std::uint8_t*>(png.data())), cv::IMREAD_UNCHANGED);
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  if (a.type() != b.type() || a.size() != b.size()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// The fast path either leaves a file to OpenCV or gives OpenCV's image exactly.
::testing::AssertionResult FastPathAgrees(const Bytes& png) {
  cv::Mat fast;
  if (!DecodePngFast(png, &fast)) return ::testing::AssertionSuccess();
  const cv::Mat reference = OpenCvDecode(png);
  if (SameImage(fast, reference)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the fast path decoded a " << fast.cols << "x" << fast.rows
                                       << " image that OpenCV decodes differently (" << reference.cols << "x"
                                       << reference.rows << ", empty: " << reference.empty() << ")";
}

TEST(PngDecoder, MatchesOpenCvForEveryKindFilterAndChunkLayout) {
  std::mt19937 rng(20261224);
  int decoded = 0;
  for (const auto& [bit_depth, colour_type] : {std::pair{8, 0}, {16, 0}, {8, 2}, {16, 2}, {8, 6}, {16, 6}}) {
    for (int trial = 0; trial < 25; ++trial) {
      const int width = 1 + int(rng() % 70), height = 1 + int(rng() % 40);
      const int channels = colour_type == 0 ? 1 : colour_type == 2 ? 3 : 4;
      const size_t row_bytes = size_t(width) * channels * bit_depth / 8;
      Encoding e;
      e.bit_depth = bit_depth;
      e.colour_type = colour_type;
      e.level = int(rng() % 13);
      e.idat_chunks = 1 + int(rng() % 4);
      e.comment = rng() % 2 == 0;
      const Bytes png = EncodePng(width, height, RandomSamples(row_bytes, height, &rng), e, &rng);
      cv::Mat fast;
      ASSERT_TRUE(DecodePngFast(png, &fast)) << bit_depth << "-bit, colour type " << colour_type;
      const cv::Mat reference = OpenCvDecode(png);
      ASSERT_FALSE(reference.empty());
      EXPECT_TRUE(SameImage(fast, reference))
          << bit_depth << "-bit, colour type " << colour_type << ", " << width << "x" << height << ", trial " << trial;
      ++decoded;
    }
  }
  EXPECT_EQ(decoded, 150);
}

// The direct decoders give what the OpenCV-layout image converts to (RGB from B, G, R and
// alpha dropped; depth as samples times the scale), on random files of every kind, and refuse
// the kinds they do not convert (the caller's general path then decides, with its errors).
TEST(PngDecoder, DirectDecodersGiveTheConvertedImage) {
  std::mt19937 rng(20261225);
  int rgb = 0, scaled = 0;
  for (const auto& [bit_depth, colour_type] : {std::pair{8, 0}, {16, 0}, {8, 2}, {16, 2}, {8, 6}, {16, 6}}) {
    for (int trial = 0; trial < 20; ++trial) {
      const int width = 1 + int(rng() % 70), height = 1 + int(rng() % 40);
      const int channels = colour_type == 0 ? 1 : colour_type == 2 ? 3 : 4;
      Encoding e;
      e.bit_depth = bit_depth;
      e.colour_type = colour_type;
      e.idat_chunks = 1 + int(rng() % 3);
      const Bytes png =
          EncodePng(width, height, RandomSamples(size_t(width) * channels * bit_depth / 8, height, &rng), e, &rng);
      const cv::Mat reference = OpenCvDecode(png);
      ASSERT_FALSE(reference.empty());
      Image<Rgb8> colour;
      const bool is_rgb = DecodeRgbPngFast(png, &colour);
      ASSERT_EQ(is_rgb, bit_depth == 8 && channels >= 3) << bit_depth << "-bit, colour type " << colour_type;
      if (is_rgb) {
        ASSERT_EQ(colour.width(), width);
        ASSERT_EQ(colour.height(), height);
        for (int y = 0; y < height; ++y) {
          for (int x = 0; x < width; ++x) {
            const std::uint8_t* bgr = reference.ptr<std::uint8_t>(y) + x * channels;
            ASSERT_EQ(colour(x, y), (Rgb8{bgr[2], bgr[1], bgr[0]})) << x << "," << y << ", trial " << trial;
          }
        }
        ++rgb;
      }
      const float scale = 0.25f + float(rng() % 8);
      Image<float> depth;
      const bool is_scaled = DecodeScaledPngFast(png, scale, &depth);
      ASSERT_EQ(is_scaled, bit_depth == 16 && channels == 1);
      if (is_scaled) {
        for (int y = 0; y < height; ++y) {
          for (int x = 0; x < width; ++x) {
            ASSERT_EQ(depth(x, y), static_cast<float>(reference.at<std::uint16_t>(y, x)) * scale) << x << "," << y;
          }
        }
        ++scaled;
      }
    }
  }
  EXPECT_EQ(rgb, 40);
  EXPECT_EQ(scaled, 20);
  // A damaged file is refused, as by DecodePngFast.
  Encoding e;
  Bytes png = EncodePng(4, 3, Bytes(4 * 3 * 3, 7), e, &rng);
  png[png.size() / 2] ^= 0x55;
  Image<Rgb8> colour(2, 2, Rgb8{1, 2, 3});
  cv::Mat fast;
  ASSERT_FALSE(DecodePngFast(png, &fast));  // a byte of the compressed data: a bad checksum
  EXPECT_FALSE(DecodeRgbPngFast(png, &colour));
  EXPECT_EQ(colour.width(), 2);  // left alone
}

TEST(PngDecoder, MatchesOpenCvOnOpenCvsOwnFiles) {
  std::mt19937 rng(7);
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4}) {
    for (const int strategy : {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                               cv::IMWRITE_PNG_STRATEGY_RLE, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}) {
      cv::Mat image(1 + int(rng() % 90), 1 + int(rng() % 120), type);
      cv::randu(image, 0, CV_MAT_DEPTH(type) == CV_8U ? 256 : 65536);
      image.rowRange(0, image.rows / 2).setTo(cv::Scalar::all(1000 % 256));  // flat half: long matches
      Bytes png;
      ASSERT_TRUE(cv::imencode(".png", image, png,
                               {cv::IMWRITE_PNG_STRATEGY, strategy, cv::IMWRITE_PNG_COMPRESSION, int(rng() % 10)}));
      cv::Mat fast;
      ASSERT_TRUE(DecodePngFast(png, &fast));
      EXPECT_TRUE(SameImage(fast, image));
      EXPECT_TRUE(SameImage(DecodePng(png), image));
    }
  }
}

TEST(PngDecoder, LeavesOtherKindsToOpenCv) {
  std::mt19937 rng(3);
  const int width = 9, height = 5;
  auto encode = [&](int bit_depth, int colour_type, std::vector<Bytes> extra = {}) {
    Encoding e;
    e.bit_depth = bit_depth;
    e.colour_type = colour_type;
    e.palette_and_more = std::move(extra);
    const int channels = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 1;
    const size_t row_bytes = (size_t(width) * channels * bit_depth + 7) / 8;
    Bytes raw = RandomSamples(row_bytes, height, &rng);
    if (colour_type == 3) {
      for (std::uint8_t& v : raw) v %= 4;  // indices into a 4-colour palette
    }
    return EncodePng(width, height, raw, e, &rng);
  };
  const Bytes palette = {'P', 'L', 'T', 'E', 255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9};
  const Bytes transparent = {'t', 'R', 'N', 'S', 0, 7, 0, 7, 0, 7};
  const Bytes unknown_critical = {'X', 'y', 'Z', 'w', 1, 2, 3};
  struct Case {
    const char* what;
    Bytes png;
  };
  const std::vector<Case> cases = {
      {"palette", encode(8, 3, {palette})},
      {"grey + alpha", encode(8, 4)},
      {"4-bit grey", encode(4, 0)},
      {"1-bit grey", encode(1, 0)},
      {"RGB with tRNS", encode(8, 2, {transparent})},
      {"an unknown critical chunk", encode(8, 2, {unknown_critical})},
      {"a palette in a grey image", encode(8, 0, {palette})},
  };
  for (const Case& c : cases) {
    cv::Mat fast;
    EXPECT_FALSE(DecodePngFast(c.png, &fast)) << c.what;
    EXPECT_TRUE(fast.empty()) << c.what;
    EXPECT_TRUE(SameImage(DecodePng(c.png), OpenCvDecode(c.png))) << c.what;
  }
  EXPECT_FALSE(OpenCvDecode(cases[0].png).empty());  // OpenCV does decode a palette image
  // Interlaced (Adam7): the flag alone sends the file to OpenCV.
  Bytes interlaced = encode(8, 2);
  interlaced[8 + 8 + 12] = 1;
  const std::uint32_t crc = std::uint32_t(libdeflate_crc32(0, interlaced.data() + 12, 17));
  for (int i = 0; i < 4; ++i) interlaced[29 + i] = std::uint8_t(crc >> (24 - 8 * i));
  cv::Mat fast;
  EXPECT_FALSE(DecodePngFast(interlaced, &fast));
}

// Every truncation and every damaged byte of a small file, with and without the damaged
// chunk's checksum recomputed (so that the damage reaches the header's fields, the compressed
// stream and the filter bytes): never a crash, and whatever the fast path decodes is OpenCV's.
TEST(PngDecoder, DamagedFilesAreOpenCvsOrIdentical) {
  std::mt19937 rng(11);
  Encoding e;
  e.comment = true;
  e.idat_chunks = 2;
  const Bytes png = EncodePng(7, 5, RandomSamples(7 * 3, 5, &rng), e, &rng);
  for (size_t n = 0; n < png.size(); ++n) {
    EXPECT_TRUE(FastPathAgrees(Bytes(png.begin(), png.begin() + n))) << "truncated to " << n << " bytes";
  }
  int refused_with_bad_checksum = 0, refused_with_fixed_checksum = 0;
  for (size_t at = 8; at < png.size(); ++at) {
    Bytes damaged = png;
    damaged[at] ^= std::uint8_t(1 + rng() % 255);
    cv::Mat ignored;
    refused_with_bad_checksum += !DecodePngFast(damaged, &ignored);
    EXPECT_TRUE(FastPathAgrees(damaged)) << "byte " << at;
    // The same damage with the checksum of the chunk holding it recomputed.
    for (size_t pos = 8; pos + 12 <= png.size();) {
      const size_t length = (size_t(png[pos]) << 24) | (png[pos + 1] << 16) | (png[pos + 2] << 8) | png[pos + 3];
      if (at >= pos + 8 && at < pos + 8 + length) {
        const std::uint32_t crc = std::uint32_t(libdeflate_crc32(0, damaged.data() + pos + 4, length + 4));
        for (int i = 0; i < 4; ++i) damaged[pos + 8 + length + i] = std::uint8_t(crc >> (24 - 8 * i));
        refused_with_fixed_checksum += !DecodePngFast(damaged, &ignored);
        EXPECT_TRUE(FastPathAgrees(damaged)) << "byte " << at << ", checksum recomputed";
        break;
      }
      pos += length + 12;
    }
  }
  // Damage to a critical chunk is refused by its checksum; tEXt damage is skipped as libpng does.
  EXPECT_GT(refused_with_bad_checksum, int(png.size()) / 2);
  EXPECT_GT(refused_with_fixed_checksum, 0);
}

// libpng allocates a chunk's declared size before reading it: a chunk declaring more than the
// file holds is refused first (fuzz finding 5: a 52-byte file made it allocate 2 GB).
TEST(PngDecoder, ChunksRunningPastTheEndAreRefusedBeforeOpenCv) {
  std::mt19937 rng(9);
  Encoding e;
  e.comment = true;
  const Bytes png = EncodePng(5, 4, RandomSamples(15, 4, &rng), e, &rng);
  EXPECT_EQ(PngChunkOverrun(png), "");
  Bytes overrun = png;
  const size_t text = 8 + 25;  // the tEXt chunk after IHDR
  ASSERT_EQ(std::string(overrun.begin() + text + 4, overrun.begin() + text + 8), "tEXt");
  overrun[text] = 0x7a;  // its length: 2 GB
  const std::string why = PngChunkOverrun(overrun);
  EXPECT_NE(why.find("the chunk \"tEXt\" at byte 33 declares"), std::string::npos) << why;
  EXPECT_TRUE(DecodePng(overrun).empty());
  // A file cut inside a chunk is caught as well; one cut between chunks is left to the decoders.
  EXPECT_NE(PngChunkOverrun(Bytes(png.begin(), png.end() - 18)), "");  // inside the last tEXt
  EXPECT_EQ(PngChunkOverrun(Bytes(png.begin(), png.end() - 12)), "");
}

TEST(PngDecoder, ReadPngNamesTheFile) {
  const std::string dir = mbtrack::testing::FreshDir("png_decoder");
  const std::string missing = dir + "/missing.png";
  try {
    ReadPng(missing);
    FAIL() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(missing + ": no such file"), std::string::npos) << err.what();
  }
  std::mt19937 rng(5);
  Bytes png = EncodePng(6, 4, RandomSamples(18, 4, &rng), Encoding{}, &rng);
  png.resize(png.size() - 20);  // the last IDAT bytes and IEND gone
  const std::string truncated = dir + "/truncated.png";
  FILE* f = std::fopen(truncated.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(png.data(), 1, png.size(), f);
  std::fclose(f);
  try {
    ReadPng(truncated);
    FAIL() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(truncated + ": not a readable image"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace mbtrack
