#include "mbtrack/objective/depth_skin_objective.h"

#include <cmath>
#include <stdexcept>

namespace mbtrack {

std::string DepthSkinObjectiveOptions::Validate() const {
  if (auto msg = depth.Validate(); !msg.empty()) return msg;
  if (!(lambda >= 0 && std::isfinite(lambda))) return "lambda must be finite and >= 0";
  if (!(lambda_k >= 0 && std::isfinite(lambda_k))) return "lambda_k must be finite and >= 0";
  if (!(epsilon > 0 && std::isfinite(epsilon))) return "epsilon must be > 0";
  return {};
}

DepthSkinObjective::DepthSkinObjective(const std::shared_ptr<const Decoder>& decoder, ThreadTeam* team,
                                       DepthSkinObjectiveOptions options, Penalty penalty)
    : evaluator_(decoder, team, options.depth),
      options_(options),
      penalty_(std::move(penalty)),
      dim_(decoder->num_params()) {
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
}

void DepthSkinObjective::SetObservations(std::vector<Camera> tile_cameras, std::vector<ObservationTile> observations) {
  evaluator_.SetObservations(std::move(tile_cameras), std::move(observations));
}

void DepthSkinObjective::EvaluateTerms(std::span<const double> params, std::span<DepthSkinTerms> terms) {
  const size_t n = terms.size();
  const int views = evaluator_.num_views();
  if (params.size() != n * dim_) {
    throw std::invalid_argument("DepthSkinObjective: " + std::to_string(params.size()) + " parameters for " +
                                std::to_string(n) + " candidates of " + std::to_string(dim_));
  }
  sums_.resize(n * views);
  penalties_.assign(n, 0.0);
  // Each penalty is computed by the worker that renders its hypothesis, on the collision
  // spheres of the same decoding.
  HypothesisSink penalty;
  if (penalty_) {
    penalty = [&](int i, std::span<const Sphere> spheres, int) {
      penalties_[i] = penalty_(params.subspan(i * dim_, dim_), spheres);
    };
  }
  evaluator_.ComputeSums(params, sums_, penalty);
  for (size_t i = 0; i < n; ++i) {
    DepthSkinTerms& t = terms[i];
    t = {};
    for (int v = 0; v < views; ++v) {
      const TileSums& s = sums_[i * views + v];
      t.depth += DepthTerm(s, options_.epsilon);
      t.skin += SkinTerm(s, options_.epsilon);
    }
    t.penalty = penalties_[i];
    t.total = t.depth + options_.lambda * t.skin + options_.lambda_k * t.penalty;
  }
  evaluations_ += static_cast<std::int64_t>(n);
}

void DepthSkinObjective::Evaluate(std::span<const double> params, std::span<double> scores) {
  terms_.resize(scores.size());
  EvaluateTerms(params, terms_);
  for (size_t i = 0; i < scores.size(); ++i) scores[i] = terms_[i].total;
}

}  // namespace mbtrack
