// Google Benchmark of the inner loop (decode + render + compare a batch of hand hypotheses),
// linked without OpenCV so valgrind can count its instructions (scripts/count_instructions.sh).
//   build/mbtrack_benchmarks --benchmark_filter=EvaluateHandBatch
#include <benchmark/benchmark.h>

#include "mbtrack/objective/benchmark_scene.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/objective/hypothesis_evaluator.h"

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

// The optional collision term of the two-hand tracker, per candidate: both hands' forward
// kinematics and the interpenetration of their collision spheres, for hands in contact.
void TwoHandCollisionPenalty(benchmark::State& state) {
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  const auto pl = HandModel::OpenPalmPose({40, 0, 600}, Side::kLeft);
  const auto pr = HandModel::OpenPalmPose({-40, 0, 590}, Side::kRight);
  HandKinematics a, b;
  for (auto _ : state) {
    left.Compute(pl, &a);
    right.Compute(pr, &b);
    benchmark::DoNotOptimize(HandInterpenetrationMm(a, b));
  }
}
BENCHMARK(TwoHandCollisionPenalty)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mbtrack

BENCHMARK_MAIN();
