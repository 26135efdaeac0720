// The unit of work every tracker calls in its inner loop: decode a batch of hypotheses, render
// each in every view and compare it with that view's observation, fused, on all threads.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "mbtrack/objective/tile_comparison.h"
#include "mbtrack/render/batch_renderer.h"

namespace mbtrack {

/// Holds the views and observations of one frame; scores batches against them. Thread-safe for
/// one caller at a time.
class HypothesisEvaluator {
 public:
  /// `team` must outlive the evaluator.
  HypothesisEvaluator(std::shared_ptr<const Decoder> decoder, ThreadTeam* team, TileComparisonOptions options = {});

  /// One tile camera and one observation tile (same size) per view. Throws
  /// std::invalid_argument on mismatched sizes or invalid options.
  void SetObservations(std::vector<Camera> tile_cameras, std::vector<ObservationTile> observations);

  int num_views() const { return static_cast<int>(views_.size()); }
  const BatchRenderer& renderer() const { return renderer_; }

  /// params: n x num_params row-major; sums: n x num_views(), row-major. `per_hypothesis`, when
  /// given, gets every hypothesis and its collision spheres on the worker that renders it (a
  /// penalty's work, in the same parallel pass and on the same kinematics).
  void ComputeSums(std::span<const double> params, std::span<TileSums> sums, const HypothesisSink& per_hypothesis = {});

 private:
  BatchRenderer renderer_;
  TileComparisonOptions options_;
  std::vector<Camera> views_;
  std::vector<ObservationTile> observations_;
  std::vector<BackgroundRows> backgrounds_;  // one per view, from its observation
};

}  // namespace mbtrack
