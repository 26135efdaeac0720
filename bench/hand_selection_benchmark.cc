// Google Benchmark of hand selection (observe/hand_selection.h) on one 640x480 frame of a person
// facing the camera: a hand raised in front of the body with its forearm, the face 250 mm
// behind it, a neck, a clothed torso and a wall, rendered with the analytic renderer (the synth
// layer's `synth --scene person` is not linked here); Kinect-like dropouts.
//   build/mbtrack_benchmarks --benchmark_filter=SelectHand
#include <benchmark/benchmark.h>

#include "mbtrack/core/random.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/observe/hand_selection.h"
#include "mbtrack/render/tile.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

struct PersonFrame {
  Camera camera;
  Image<float> depth_mm;
  Image<std::uint8_t> skin;  // the skin-coloured labels: hand, forearm, face, neck
};

Primitive Ellipsoid(const Eigen::Vector3d& c, const Eigen::Vector3d& r, std::uint8_t label) {
  Primitive p;
  p.label = label;
  p.world_from_unit = Eigen::Translation3d(c) * Eigen::Scaling(r);
  return p;
}

PersonFrame MakePersonFrame() {
  PersonFrame f;
  const HandModel model(HandSpec::Default(), Side::kRight);
  const auto params = HandModel::OpenPalmPose({-80, -20, 650}, Side::kRight);
  std::vector<Primitive> prims(kHandPrimitives);
  HandDecoder(model, 1).Decode(params, prims);
  const Eigen::Vector3d wrist = model.Keypoints(params)[0];
  const Eigen::Vector3d elbow = wrist + 250 * Eigen::Vector3d(-0.2, 0.85, 0.5).normalized();
  prims.push_back(MakeSegmentCone(wrist + Eigen::Vector3d(0, -14, 0), elbow, 30, 40, Eigen::Vector3d::UnitX(),
                                  Eigen::Vector3d::UnitZ()));
  prims.back().label = 100;
  prims.back().capped = true;
  const Eigen::Vector3d head(60, -140, 990);
  prims.push_back(Ellipsoid(head, {75, 100, 90}, 101));  // face
  prims.push_back(MakeSegmentCone(head + Eigen::Vector3d(0, 50, 10), head + Eigen::Vector3d(0, 180, 15), 54, 54,
                                  Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()));  // neck
  prims.back().label = 102;
  prims.push_back(Ellipsoid(head + Eigen::Vector3d(0, 400, 40), {180, 230, 110}, kNonSkinLabelBit | 1));  // torso
  Primitive wall;
  wall.kind = PrimitiveKind::kBox;
  wall.label = kNonSkinLabelBit | 2;
  wall.world_from_unit = Eigen::Translation3d(0, 0, 2000) * Eigen::Scaling(Eigen::Vector3d(3000, 3000, 10));
  prims.push_back(wall);
  const int w = f.camera.intrinsics.width, h = f.camera.intrinsics.height;
  std::vector<std::uint32_t> keys(static_cast<size_t>(w) * h);
  RenderTile(prims, f.camera, keys);
  f.depth_mm = Image<float>(w, h, 0.0f);
  f.skin = Image<std::uint8_t>(w, h, 0);
  Rng rng(1);
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == kBackgroundKey || rng.Uniform() < 0.005) continue;
    f.depth_mm.pixels()[i] = KeyDepth(keys[i]);
    f.skin.pixels()[i] = (KeyLabel(keys[i]) & kNonSkinLabelBit) == 0;
  }
  return f;
}

// Arg: 1 = with the skin mask, 0 = depth only.
void SelectHand(benchmark::State& state) {
  static const PersonFrame frame = MakePersonFrame();
  const bool skin = state.range(0) != 0;
  HandSelectionOptions options;
  const auto first = SelectHandCandidates(frame.depth_mm, skin ? &frame.skin : nullptr, frame.camera, options);
  // The hand (palm at z = 650, left of the face) must win, or the benchmark times a failure.
  if (first.empty() || std::abs(first[0].palm_mm.z() - 650) > 40 || first[0].palm_mm.x() > 0) {
    state.SkipWithError("the hand was not selected");
    return;
  }
  for (auto _ : state) {
    auto candidates = SelectHandCandidates(frame.depth_mm, skin ? &frame.skin : nullptr, frame.camera, options);
    benchmark::DoNotOptimize(candidates.data());
  }
}
BENCHMARK(SelectHand)->Arg(1)->Arg(0)->ArgName("skin")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mbtrack
