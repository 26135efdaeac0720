// Google Benchmark of the inner loop (decode + render + compare a batch of hand hypotheses),
// linked without OpenCV so valgrind can count its instructions (scripts/count_instructions.sh).
//   build/mbtrack_benchmarks --benchmark_filter=EvaluateHandBatch
#include <benchmark/benchmark.h>

#include "mbtrack/objective/benchmark_scene.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/objective/hypothesis_evaluator.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

// Args: tile side, batch size, threads, hands.
void EvaluateHandBatch(benchmark::State& state) {
  const int tile = static_cast<int>(state.range(0)), batch = static_cast<int>(state.range(1));
  const int hands = static_cast<int>(state.range(3));
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(tile, batch, 1, 600, 1, 8, hands);
  ThreadTeam team(static_cast<int>(state.range(2)));
  HypothesisEvaluator evaluator(scene.decoder, &team);
  evaluator.SetObservations(scene.tile_cameras, scene.observations);
  std::vector<TileSums> sums(batch);
  evaluator.ComputeSums(scene.batches[0], sums);  // warm-up
  size_t i = 0;
  for (auto _ : state) {
    evaluator.ComputeSums(scene.batches[i++ % scene.batches.size()], sums);
    benchmark::DoNotOptimize(sums.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);  // items/s = hypotheses per second
}
BENCHMARK(EvaluateHandBatch)
    ->ArgsProduct({{16, 32, 64, 128, 256}, {64}, {1, 2}, {1}})
    ->ArgNames({"tile", "batch", "threads", "hands"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
// Attachment C's joint two-hand hypotheses (74 primitives, 54 parameters).
BENCHMARK(EvaluateHandBatch)
    ->Name("EvaluateTwoHandBatch")
    ->ArgsProduct({{64, 96}, {64}, {1, 2}, {2}})
    ->ArgNames({"tile", "batch", "threads", "hands"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
// A fixed amount of work (100 batches of 64 at 64x64, one thread) for instruction counting.
BENCHMARK(EvaluateHandBatch)->Name("EvaluateHandBatchFixed")->Args({64, 64, 1, 1})->Iterations(100);
BENCHMARK(EvaluateHandBatch)->Name("EvaluateTwoHandBatchFixed")->Args({64, 64, 1, 2})->Iterations(100);

// The rasterizers alone (the tile's primitives decoded beforehand, one thread), with 8- and
// 16-pixel chunks (render/tile_renderer.h; 16 only on AVX-512 CPUs). Args: tile side, chunk.
void RenderHandTile(benchmark::State& state) {
  const int tile = static_cast<int>(state.range(0));
  const RasterChunk chunk = state.range(1) == 16 ? RasterChunk::k16 : RasterChunk::k8;
  if (!RasterChunkAvailable(chunk)) {
    state.SkipWithError("16-pixel chunks need AVX-512");
    return;
  }
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(tile, 64, 1, 600, 1, 1, 1);
  const Decoder& decoder = *scene.decoder;
  const int n = decoder.num_params(), batch = static_cast<int>(scene.batches[0].size()) / n;
  std::vector<std::vector<Primitive>> hypotheses(batch, std::vector<Primitive>(decoder.num_primitives()));
  for (int h = 0; h < batch; ++h) decoder.Decode({scene.batches[0].data() + h * n, size_t(n)}, hypotheses[h]);
  std::vector<std::uint32_t> keys(tile * tile);
  std::int64_t tests = 0;
  int h = 0;
  for (auto _ : state) {
    tests += RenderTile(hypotheses[h], scene.tile_cameras[0], keys, chunk);
    h = (h + 1) % batch;
    benchmark::DoNotOptimize(keys.data());
  }
  state.SetItemsProcessed(state.iterations());  // items/s = tiles per second
  state.counters["pixel_tests"] = benchmark::Counter(double(tests) / state.iterations());
}
BENCHMARK(RenderHandTile)
    ->ArgsProduct({{24, 32, 48, 64, 96, 128}, {8, 16}})
    ->ArgNames({"tile", "chunk"})
    ->Unit(benchmark::kMicrosecond);

// The comparison alone (Eq. 2's sums) of rendered 64 x 64 hand tiles with the scene's
// observation, one thread: over every row (rows 0), or only over the rows each tile was drawn
// in, the others' sums from the observation's BackgroundRows (rows 1; what the trackers run).
// items/s = tiles compared per second.
void CompareHandTile(benchmark::State& state) {
  const bool rows_only = state.range(0) != 0;
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(64, 64, 1, 600, 1, 1, 1);
  const Decoder& decoder = *scene.decoder;
  const int n = decoder.num_params(), batch = static_cast<int>(scene.batches[0].size()) / n;
  const Camera& camera = scene.tile_cameras[0];
  const int pixels = camera.intrinsics.width * camera.intrinsics.height;
  std::vector<std::vector<std::uint32_t>> keys(batch, std::vector<std::uint32_t>(pixels));
  std::vector<TileRows> rows(batch);
  std::vector<Primitive> primitives(decoder.num_primitives());
  for (int h = 0; h < batch; ++h) {
    decoder.Decode({scene.batches[0].data() + h * n, size_t(n)}, primitives);
    RenderTile(primitives, camera, keys[h], RasterChunk::kAuto, &rows[h]);
  }
  const TileComparisonOptions options;
  const BackgroundRows background(scene.observations[0], options);
  int h = 0;
  for (auto _ : state) {
    const TileView tile{camera.intrinsics.width, camera.intrinsics.height, keys[h],
                        rows_only ? std::optional(rows[h]) : std::nullopt};
    benchmark::DoNotOptimize(CompareTile(tile, scene.observations[0], options, &background));
    h = (h + 1) % batch;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(CompareHandTile)->Arg(0)->Arg(1)->ArgName("rows")->Unit(benchmark::kMicrosecond);

// Decoding alone: forward kinematics and the primitives of a batch of hypotheses (one thread).
// Args: hands (1, or 2 for the composite). items/s = hypotheses decoded per second.
void DecodeHands(benchmark::State& state) {
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(64, 64, 1, 600, 1, 1, static_cast<int>(state.range(0)));
  const Decoder& decoder = *scene.decoder;
  const int n = decoder.num_params(), batch = static_cast<int>(scene.batches[0].size()) / n;
  std::vector<Primitive> primitives(decoder.num_primitives());
  int h = 0;
  for (auto _ : state) {
    decoder.Decode({scene.batches[0].data() + h * n, size_t(n)}, primitives);
    h = (h + 1) % batch;
    benchmark::DoNotOptimize(primitives.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(DecodeHands)->Arg(1)->Arg(2)->ArgName("hands")->Unit(benchmark::kMicrosecond);

// The per-primitive set-up alone, over one hypothesis's 37 primitives and the tile camera of a
// 64 x 64 tile: one at a time (PreparePrimitive, batched 0) or eight at a time in vector
// registers (PreparePrimitives, batched 1; what RenderTile runs). items/s = hypotheses set up
// per second.
void PrepareHandPrimitives(benchmark::State& state) {
  const bool batched = state.range(0) != 0;
  const HandBenchmarkScene scene = MakeHandBenchmarkScene(64, 64, 1, 600, 1, 1, 1);
  const Decoder& decoder = *scene.decoder;
  const int n = decoder.num_params(), batch = static_cast<int>(scene.batches[0].size()) / n;
  std::vector<std::vector<Primitive>> hypotheses(batch, std::vector<Primitive>(decoder.num_primitives()));
  for (int h = 0; h < batch; ++h) decoder.Decode({scene.batches[0].data() + h * n, size_t(n)}, hypotheses[h]);
  std::vector<PreparedPrimitive> prepared(decoder.num_primitives());
  std::int64_t drawn = 0;
  int h = 0;
  for (auto _ : state) {
    if (batched) {
      drawn += PreparePrimitives(hypotheses[h], scene.tile_cameras[0], prepared);
    } else {
      for (const Primitive& p : hypotheses[h]) drawn += PreparePrimitive(p, scene.tile_cameras[0], &prepared[0]);
    }
    benchmark::DoNotOptimize(prepared.data());
    h = (h + 1) % batch;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["drawn"] = benchmark::Counter(double(drawn) / state.iterations());
}
BENCHMARK(PrepareHandPrimitives)->Arg(0)->Arg(1)->ArgName("batched")->Unit(benchmark::kMicrosecond);

// The optional collision term of the two-hand tracker, per candidate: both hands' forward
// kinematics and the interpenetration of their collision spheres, for hands in contact.
void TwoHandCollisionPenalty(benchmark::State& state) {
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  const auto pl = HandModel::OpenPalmPose({40, 0, 600}, Side::kLeft);
  const auto pr = HandModel::OpenPalmPose({-40, 0, 590}, Side::kRight);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        HandInterpenetrationMm(left.ComputeCollisionSpheres(pl), right.ComputeCollisionSpheres(pr)));
  }
}
BENCHMARK(TwoHandCollisionPenalty)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbtrack

BENCHMARK_MAIN();
