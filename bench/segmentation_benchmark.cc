// Google Benchmark of the hand segmentation (observe/hand_segmentation.h), the one-hand
// tracker's serial step before every search: a 640 x 480 depth frame with a rendered hand at
// 450 mm in front of a wall at 900 mm and a skin-coloured face at 700 mm, segmented around the
// previous palm with its wrist plane, as `track` does on every tracked frame.
//   build/mbtrack_benchmarks --benchmark_filter=SegmentHand
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "mbtrack/model/hand_model.h"
#include "mbtrack/observe/hand_segmentation.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/render/tile_renderer.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

struct SegmentationScene {
  Camera camera;
  HandModel model;
  std::array<double, kHandParams> pose{};
  Image<float> depth_mm;
  Image<std::uint8_t> skin;
};

SegmentationScene MakeScene() {
  SegmentationScene s;
  s.pose = HandModel::OpenPalmPose({20, -10, 450});
  std::vector<Primitive> prims(kHandPrimitives);
  s.model.ComputePrimitives(s.pose, prims);
  const RenderedImages hand = RenderImages(prims, s.camera);
  const int w = s.camera.intrinsics.width, h = s.camera.intrinsics.height;
  s.depth_mm = Image<float>(w, h, 900.0f);
  s.skin = Image<std::uint8_t>(w, h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = (x - 470) / 55.0, v = (y - 150) / 70.0;
      if (u * u + v * v <= 1) {  // the face
        s.depth_mm(x, y) = 700.0f;
        s.skin(x, y) = 255;
      }
      if (hand.labels(x, y)) {
        s.depth_mm(x, y) = hand.depth_mm(x, y);
        s.skin(x, y) = 255;
      }
      if ((x * 7 + y * 13) % 97 == 0) s.depth_mm(x, y) = 0.0f;  // sensor holes
    }
  }
  return s;
}

void SegmentHandTracked(benchmark::State& state) {
  const SegmentationScene s = MakeScene();
  const Eigen::Vector3d palm(s.pose[0], s.pose[1], s.pose[2]);
  const WristPlane wrist = WristPlaneOf(s.model, s.pose);
  const HandSegmentationOptions options;
  HandSegmentation seg;  // reused, as the trackers do
  for (auto _ : state) {
    SegmentHand(s.depth_mm, &s.skin, s.camera, {&palm, 1}, options, {&wrist, 1}, &seg);
    benchmark::DoNotOptimize(seg.mask.pixels().data());
  }
  state.counters["hand_pixels"] = seg.pixels;
}
BENCHMARK(SegmentHandTracked)->Unit(benchmark::kMicrosecond);

// Its two image operations alone, on the hand's box (as SegmentHand runs them): the largest
// blob, then the dilation by a disc of the default 5 pixels.
Image<std::uint8_t> HandBox(const SegmentationScene& s) {
  int x0 = s.skin.width(), y0 = s.skin.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < s.skin.height(); ++y) {
    for (int x = 0; x < 400; ++x) {  // left of the face
      if (!s.skin(x, y)) continue;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
  }
  x0 -= 5, y0 -= 5, x1 += 6, y1 += 6;
  Image<std::uint8_t> box(x1 - x0, y1 - y0, 0);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) box(x - x0, y - y0) = s.skin(x, y) ? 1 : 0;
  }
  return box;
}

void SegmentHandBlobStage(benchmark::State& state) {
  const Image<std::uint8_t> box = HandBox(MakeScene());
  for (auto _ : state) benchmark::DoNotOptimize(KeepLargestBlobs(box, 1, 0.05));
  state.counters["box_pixels"] = box.width() * box.height();
}
BENCHMARK(SegmentHandBlobStage)->Unit(benchmark::kMicrosecond);

void SegmentHandDilationStage(benchmark::State& state) {
  const Image<std::uint8_t> box = HandBox(MakeScene());
  for (auto _ : state) benchmark::DoNotOptimize(DilateDisc(box, 5));
  state.counters["box_pixels"] = box.width() * box.height();
}
BENCHMARK(SegmentHandDilationStage)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbtrack
