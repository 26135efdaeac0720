// Google Benchmark of skin detection (observe/skin_detector.h), the tracker's per-frame cost
// before any search, on a 640x480 colour frame: a skin-coloured hand and face over a textured
// background (a bluish wall, a wooden desk that is partly skin-coloured), sensor noise on every
// pixel. One benchmark per stage of the reference chain, that chain whole, and DetectSkin (the
// fused levels + one labelling, identical masks).
//   build/mbtrack_benchmarks --benchmark_filter=Skin
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "mbtrack/core/random.h"
#include "mbtrack/observe/skin_detector.h"

namespace mbtrack {
namespace {

Image<Rgb8> MakeFrame() {
  Image<Rgb8> f(640, 480);
  Rng rng(7);
  const auto inside = [](int x, int y, double cx, double cy, double rx, double ry) {
    const double u = (x - cx) / rx, v = (y - cy) / ry;
    return u * u + v * v <= 1;
  };
  for (int y = 0; y < f.height(); ++y) {
    for (int x = 0; x < f.width(); ++x) {
      // A wall and a desk of slowly varying colours, then the face and the hand.
      double r = 100 + 40 * std::sin(x * 0.02), g = 115 + 30 * std::cos(y * 0.03),
             b = 135 + 30 * std::sin((x + y) * 0.01);
      if (y > 360) r = 150, g = 110, b = 70;
      if (inside(x, y, 420, 140, 60, 80)) r = 205, g = 150, b = 125;  // face
      if (inside(x, y, 250, 260, 55, 70)) r = 220, g = 165, b = 140;  // hand
      const auto noisy = [&rng](double c) {
        return static_cast<std::uint8_t>(std::clamp(c + rng.Normal(0, 4), 0.0, 255.0));
      };
      f(x, y) = {noisy(r), noisy(g), noisy(b)};
    }
  }
  return f;
}

const Image<Rgb8>& Frame() {
  static const Image<Rgb8> frame = MakeFrame();
  return frame;
}

void SkinProbabilityStage(benchmark::State& state) {
  const SkinModel model = DefaultSkinModel();
  for (auto _ : state) benchmark::DoNotOptimize(SkinProbability(model, Frame(), 20));
}
BENCHMARK(SkinProbabilityStage)->Unit(benchmark::kMillisecond);

void SkinHysteresisStage(benchmark::State& state) {
  const Image<float> p = SkinProbability(DefaultSkinModel(), Frame(), 20);
  for (auto _ : state) benchmark::DoNotOptimize(HysteresisThreshold(p, 0.15, 0.5));
}
BENCHMARK(SkinHysteresisStage)->Unit(benchmark::kMillisecond);

void SkinBlobsStage(benchmark::State& state) {
  const Image<std::uint8_t> m = HysteresisThreshold(SkinProbability(DefaultSkinModel(), Frame(), 20), 0.15, 0.5);
  for (auto _ : state) benchmark::DoNotOptimize(KeepLargestBlobs(m, 1, 0.05));
}
BENCHMARK(SkinBlobsStage)->Unit(benchmark::kMillisecond);

void SkinDilationStage(benchmark::State& state) {
  const Image<std::uint8_t> m =
      KeepLargestBlobs(HysteresisThreshold(SkinProbability(DefaultSkinModel(), Frame(), 20), 0.15, 0.5), 1);
  for (auto _ : state) benchmark::DoNotOptimize(DilateDisc(m, 5));
}
BENCHMARK(SkinDilationStage)->Unit(benchmark::kMillisecond);

void SkinLevelsStage(benchmark::State& state) {
  const SkinModel model = DefaultSkinModel();
  Image<std::uint8_t> levels(640, 480);
  for (auto _ : state) {
    model.Levels(Frame().pixels(), 20, 0.15, 0.5, levels.pixels());
    benchmark::DoNotOptimize(levels.row(0));
  }
}
BENCHMARK(SkinLevelsStage)->Unit(benchmark::kMillisecond);

void SkinSeededRegionsStage(benchmark::State& state) {
  Image<std::uint8_t> levels(640, 480);
  DefaultSkinModel().Levels(Frame().pixels(), 20, 0.15, 0.5, levels.pixels());
  for (auto _ : state) benchmark::DoNotOptimize(SeededRegions(levels, 1, 0.05));
}
BENCHMARK(SkinSeededRegionsStage)->Unit(benchmark::kMillisecond);

void SkinDetectionReferenceChain(benchmark::State& state) {
  const SkinModel model = DefaultSkinModel();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        DilateDisc(KeepLargestBlobs(HysteresisThreshold(SkinProbability(model, Frame(), 20), 0.15, 0.5), 1, 0.05), 5));
  }
}
BENCHMARK(SkinDetectionReferenceChain)->Unit(benchmark::kMillisecond);

void SkinDetection(benchmark::State& state) {
  const SkinModel model = DefaultSkinModel();
  const SkinDetectorOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(DetectSkin(model, Frame(), options));
  const Image<std::uint8_t> mask = DetectSkin(model, Frame(), options);
  state.counters["skin_pct"] = 100.0 * std::count(mask.pixels().begin(), mask.pixels().end(), 1) / (640 * 480);
}
BENCHMARK(SkinDetection)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mbtrack
