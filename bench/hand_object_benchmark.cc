// Google Benchmark of attachment A's inner loop: a batch of hand + cuboid hypotheses rendered
// in every view and compared with skin and edge-distance observations (EdgeSkinObjective,
// interpenetration W included), and the edge/skin tile comparison alone.
//   build/mbtrack_benchmarks --benchmark_filter='HandObject|EdgeSkin'
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/object_model.h"
#include "mbtrack/model/penetration.h"
#include "mbtrack/objective/benchmark_scene.h"
#include "mbtrack/objective/edge_skin_objective.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

struct HandObjectScene {
  std::shared_ptr<const CompositeDecoder> decoder;
  std::vector<Camera> tile_cameras;
  std::vector<EdgeSkinObservationTile> observations;
  std::vector<std::vector<double>> batches;
};

// The hand scene of MakeHandBenchmarkScene with a cuboid in front of the palm; observations:
// skin where the base pose's hand shows, random edge distances (the cost does not depend on them).
HandObjectScene MakeScene(int tile, int batch, int views) {
  const HandBenchmarkScene hands = MakeHandBenchmarkScene(tile, batch, views, 600, 1);
  HandObjectScene s;
  auto hand = std::make_shared<HandDecoder>(HandModel());
  s.decoder = std::make_shared<CompositeDecoder>(
      std::vector<std::shared_ptr<const Decoder>>{hand, std::make_shared<ObjectDecoder>(ObjectShape::kCuboid)});
  s.tile_cameras = hands.tile_cameras;
  std::mt19937 rng(3);
  for (const auto& b : hands.batches) {
    std::vector<double> joint;
    for (int i = 0; i < batch; ++i) {
      joint.insert(joint.end(), b.begin() + i * kHandParams, b.begin() + (i + 1) * kHandParams);
      const double* h = b.data() + i * kHandParams;
      joint.insert(joint.end(), {h[0] + 10, h[1] - 20, h[2] - 40, 1, 0, 0, 0, 50, 70, 40});
    }
    s.batches.push_back(std::move(joint));
  }
  for (int v = 0; v < views; ++v) {
    EdgeSkinObservationTile o;
    o.width = o.height = tile;
    for (int i = 0; i < tile * tile; ++i) {
      o.skin.push_back(hands.observations[v].skin[i]);
      o.edge_distance.push_back(static_cast<std::int32_t>(rng() % (20 * kEdgeDistanceSteps)));
    }
    s.observations.push_back(std::move(o));
  }
  return s;
}

// Args: tile side, views, threads.
void HandObjectBatch(benchmark::State& state) {
  const int tile = static_cast<int>(state.range(0)), views = static_cast<int>(state.range(1));
  const int batch = 64;
  const HandObjectScene scene = MakeScene(tile, batch, views);
  ThreadTeam team(static_cast<int>(state.range(2)));
  const HandModel model;
  const HandPenetration penetration(model);
  EdgeSkinObjective objective(scene.decoder, &team, {}, [&](std::span<const double> p, std::span<const Sphere> s) {
    const HandSpheres k = s.first<kHandCollisionSpheres>();
    return std::max(penetration.SelfMm(k),
                    penetration.ObjectMm(k, ObjectGeometry::FromParams(ObjectShape::kCuboid, p.subspan(kHandParams))));
  });
  objective.SetObservations(scene.tile_cameras, scene.observations);
  std::vector<double> scores(batch);
  size_t i = 0;
  for (auto _ : state) {
    objective.Evaluate(scene.batches[i++ % scene.batches.size()], scores);
    benchmark::DoNotOptimize(scores.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);  // hypotheses (all views) per second
  state.counters["tiles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * batch * views, benchmark::Counter::kIsRate);
}
BENCHMARK(HandObjectBatch)
    ->ArgsProduct({{64}, {1, 2, 8}, {1, 2}})
    ->ArgNames({"tile", "views", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The comparison stage alone on one rendered 64 x 64 tile.
void EdgeSkinCompare(benchmark::State& state) {
  const HandObjectScene scene = MakeScene(64, 1, 1);
  std::vector<Primitive> prims(scene.decoder->num_primitives());
  scene.decoder->Decode(scene.batches[0], prims);
  std::vector<std::uint32_t> keys(64 * 64);
  RenderTile(prims, scene.tile_cameras[0], keys);
  const TileView tile{64, 64, keys, std::nullopt};
  for (auto _ : state) benchmark::DoNotOptimize(CompareEdgeSkinTile(tile, scene.observations[0], 20.0f));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(EdgeSkinCompare)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbtrack
