// The hand-tracking objective of attachment B (Eq. 1-2), for any decoder and any number of views:
//
//   E(h) = sum over views of D(O_v, h, C_v) + lambda_k * penalty(h)
//   D    = sum min(|o_d - r_d|, d_M) / (sum(o_s OR r_m) + eps)
//          + lambda * (1 - 2 sum(o_s AND r_m) / (sum(o_s AND r_m) + sum(o_s OR r_m) + eps))
//
// Rendering and comparison run batched on the thread team; the penalty (e.g. the adjacent-finger
// abduction penalty kc of attachment B, or both hands' for attachment C) is evaluated per
// candidate on the team too, so it must be thread-safe.
//
// Attachment C writes E = P + lambda_k D with D = lambda depth + skin, lambda = 0.05 and
// lambda_k = 2: that is exactly 0.1 x (depth + 20 skin + 10 P), attachment B's E with its
// constants, so both papers' trackers minimise the same function; E is reported in B's units.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/objective/hypothesis_evaluator.h"
#include "mbtrack/optimize/batch_objective.h"

namespace mbtrack {

struct DepthSkinObjectiveOptions {
  TileComparisonOptions depth;  // d_m = 10 mm, d_M = 40 mm
  double lambda = 20.0;         // weight of the skin/matched-depth term (paper B)
  double lambda_k = 10.0;       // weight of the penalty (paper B)
  double epsilon = 1e-6;        // keeps the ratios finite on empty maps

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// The terms of E for one candidate, for reports and tests.
struct DepthSkinTerms {
  double depth = 0;    // sum over views of the first term of Eq. 2, mm
  double skin = 0;     // sum over views of the second term without lambda, in [0, views]
  double penalty = 0;  // penalty(h) without lambda_k
  double total = 0;    // E
};

/// Scores batches of hypotheses against the observations of the current frame.
class DepthSkinObjective final : public BatchObjective {
 public:
  /// A prior on a candidate: its parameters and the collision spheres of its decoding
  /// (Decoder::DecodeWithSpheres; empty when the decoder has none).
  using Penalty = std::function<double(std::span<const double> params, std::span<const Sphere> spheres)>;

  /// `penalty` may be empty (no penalty); it is called from the team's threads. `team` must
  /// outlive the objective.
  DepthSkinObjective(const std::shared_ptr<const Decoder>& decoder, ThreadTeam* team, DepthSkinObjectiveOptions options,
                     Penalty penalty);

  /// One tile camera and one observation tile (same size) per view.
  void SetObservations(std::vector<Camera> tile_cameras, std::vector<ObservationTile> observations);

  int dim() const override { return dim_; }
  void Evaluate(std::span<const double> params, std::span<double> scores) override;
  /// The terms of each candidate (n = terms.size()).
  void EvaluateTerms(std::span<const double> params, std::span<DepthSkinTerms> terms);
  /// Candidates scored so far.
  std::int64_t evaluations() const { return evaluations_; }

 private:
  HypothesisEvaluator evaluator_;
  DepthSkinObjectiveOptions options_;
  Penalty penalty_;
  int dim_;
  std::vector<TileSums> sums_;     // n x views scratch, kept between calls
  std::vector<double> penalties_;  // per candidate, computed by the worker that renders it
  std::vector<DepthSkinTerms> terms_;
  std::int64_t evaluations_ = 0;
};

}  // namespace mbtrack
