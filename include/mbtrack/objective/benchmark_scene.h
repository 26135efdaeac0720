// The standard workload of the inner-loop benchmarks (`mbtrack bench render`,
// bench/inner_loop_benchmark.cc): a random valid base pose seen by `views` cameras on a circle
// around it, each tile camera zoomed so the hand fills its tile; the observation is the
// rendering of the base pose; hypotheses are random valid poses (every angle uniform in its
// bounds) within ~15 degrees and ~10 mm of the base pose. With two hands (attachment C's
// workload), a left and a right hand side by side, 140 mm apart, overlapping in the image, each
// drawn so; hypotheses are 54-D.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/objective/tile_comparison.h"

namespace mbtrack {

struct HandBenchmarkScene {
  std::shared_ptr<const Decoder> decoder;     // one hand, or the two-hand composite
  std::vector<Camera> tile_cameras;           // one per view
  std::vector<ObservationTile> observations;  // one per view
  std::vector<std::vector<double>> batches;   // each batch x 27 per hand, pre-drawn
};

/// Throws std::invalid_argument for sizes out of range or hands other than 1 and 2.
HandBenchmarkScene MakeHandBenchmarkScene(int tile, int batch, int views, double distance_mm, std::uint64_t seed,
                                          int num_batches = 8, int hands = 1);

}  // namespace mbtrack
