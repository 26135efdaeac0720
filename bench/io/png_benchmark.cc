// Google Benchmark of PNG decoding (io/png_decoder.h), which the tracker's reading thread runs
// for every frame: a 640x480 colour frame and a 16-bit depth frame, encoded as mbtrack's
// sequence writer does (OpenCV, level 1, run-length strategy), decoded by the fast path and by
// OpenCV (libpng + zlib).
//   build/mbtrack_io_benchmarks
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "mbtrack/io/png_decoder.h"

namespace mbtrack {
namespace {

// A camera-like scene: smooth wall and desk, a skin-coloured blob; `noisy`: sensor noise on a
// third of the pixels. The shared real sequences (rendered meshes) compress about 75:1 like the
// clean frame; the noisy one about 10:1, where inflating dominates either decoder.
std::vector<std::uint8_t> Encoded(bool depth, bool noisy) {
  cv::Mat m = depth ? cv::Mat(480, 640, CV_16UC1) : cv::Mat(480, 640, CV_8UC3);
  cv::RNG rng(7);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const bool hand = std::hypot(x - 250.0, (y - 260.0) * 0.8) < 60;
      const int noise = noisy && rng.uniform(0, 3) == 0 ? rng.uniform(-3, 4) : 0;
      if (depth) {
        m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(hand ? 600 + noise : y > 360 ? 0 : 1500 + y + noise);
      } else {
        const int b = hand ? 140 : 135 + x / 20, g = hand ? 165 : 115 + y / 30, r = hand ? 220 : 100;
        m.at<cv::Vec3b>(y, x) = {cv::saturate_cast<std::uint8_t>(b + noise), cv::saturate_cast<std::uint8_t>(g + noise),
                                 cv::saturate_cast<std::uint8_t>(r + noise)};
      }
    }
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", m, png, {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE});
  return png;
}

void PngDecodeFast(benchmark::State& state) {
  const std::vector<std::uint8_t> png = Encoded(state.range(0) == 1, state.range(1) == 1);
  for (auto _ : state) {
    cv::Mat m;
    if (!DecodePngFast(png, &m)) state.SkipWithError("the fast path refused the file");
    benchmark::DoNotOptimize(m.data);
  }
  state.SetLabel(std::string(state.range(0) == 1 ? "depth 16-bit" : "colour 8-bit") +
                 (state.range(1) == 1 ? ", noisy" : ", clean") + ", " + std::to_string(png.size() / 1024) + " KiB");
}
BENCHMARK(PngDecodeFast)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

// Into the tracker's own images, as SequenceReader reads a frame: colour to RGB, depth to float
// mm (the fast path's direct decoders), against the OpenCV-layout image and the conversion
// after it that they replaced.
void PngDecodeToFrameImage(benchmark::State& state) {
  const bool depth = state.range(0) == 1, direct = state.range(1) == 1;
  const std::vector<std::uint8_t> png = Encoded(depth, false);
  for (auto _ : state) {
    Image<Rgb8> rgb;
    Image<float> mm;
    cv::Mat m;
    if (direct) {
      if (!(depth ? DecodeScaledPngFast(png, 1.0f, &mm) : DecodeRgbPngFast(png, &rgb))) {
        state.SkipWithError("the fast path refused the file");
      }
    } else if (DecodePngFast(png, &m)) {
      if (depth) {
        mm = Image<float>(m.cols, m.rows);
        for (int y = 0; y < m.rows; ++y) {
          for (int x = 0; x < m.cols; ++x) mm(x, y) = static_cast<float>(m.at<std::uint16_t>(y, x)) * 1.0f;
        }
      } else {
        rgb = Image<Rgb8>(m.cols, m.rows);
        for (int y = 0; y < m.rows; ++y) {
          const cv::Vec3b* src = m.ptr<cv::Vec3b>(y);
          for (int x = 0; x < m.cols; ++x) rgb(x, y) = {src[x][2], src[x][1], src[x][0]};
        }
      }
    }
    benchmark::DoNotOptimize(rgb.pixels().data());
    benchmark::DoNotOptimize(mm.pixels().data());
  }
  state.SetLabel(std::string(depth ? "depth 16-bit to float" : "colour 8-bit to RGB") +
                 (direct ? ", direct" : ", through OpenCV's layout"));
}
BENCHMARK(PngDecodeToFrameImage)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

void PngDecodeOpenCv(benchmark::State& state) {
  const std::vector<std::uint8_t> png = Encoded(state.range(0) == 1, state.range(1) == 1);
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(png, cv::IMREAD_UNCHANGED).data);
  state.SetLabel(std::string(state.range(0) == 1 ? "depth 16-bit" : "colour 8-bit") +
                 (state.range(1) == 1 ? ", noisy" : ", clean") + ", " + std::to_string(png.size() / 1024) + " KiB");
}
BENCHMARK(PngDecodeOpenCv)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mbtrack
