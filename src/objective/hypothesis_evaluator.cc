#include "mbtrack/objective/hypothesis_evaluator.h"

#include <stdexcept>
#include <string>

namespace mbtrack {

HypothesisEvaluator::HypothesisEvaluator(std::shared_ptr<const Decoder> decoder, ThreadTeam* team,
                                         TileComparisonOptions options)
    : renderer_(std::move(decoder), team), options_(options) {
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
}

void HypothesisEvaluator::SetObservations(std::vector<Camera> tile_cameras, std::vector<ObservationTile> observations) {
  if (tile_cameras.size() != observations.size() || tile_cameras.empty()) {
    throw std::invalid_argument("need one observation per view and at least one view");
  }
  for (size_t j = 0; j < tile_cameras.size(); ++j) {
    const Intrinsics& k = tile_cameras[j].intrinsics;
    const ObservationTile& o = observations[j];
    if (k.width != o.width || k.height != o.height || o.depth.size() != static_cast<size_t>(o.width) * o.height ||
        o.skin.size() != o.depth.size()) {
      throw std::invalid_argument("view " + std::to_string(j) + ": observation tile " + std::to_string(o.width) + "x" +
                                  std::to_string(o.height) + " does not match the tile camera " +
                                  std::to_string(k.width) + "x" + std::to_string(k.height));
    }
  }
  views_ = std::move(tile_cameras);
  observations_ = std::move(observations);
  backgrounds_.clear();
  for (const ObservationTile& o : observations_) backgrounds_.emplace_back(o, options_);
}

void HypothesisEvaluator::ComputeSums(std::span<const double> params, std::span<TileSums> sums,
                                      const HypothesisSink& per_hypothesis) {
  const size_t n = params.size() / renderer_.decoder().num_params();
  if (sums.size() != n * views_.size()) {
    throw std::invalid_argument("ComputeSums: output has " + std::to_string(sums.size()) + " entries, expected " +
                                std::to_string(n * views_.size()));
  }
  renderer_.Render(
      params, views_,
      [&](int i, int j, const TileView& tile, int) {
        sums[static_cast<size_t>(i) * views_.size() + j] =
            CompareTile(tile, observations_[j], options_, &backgrounds_[j]);
      },
      per_hypothesis);
}

}  // namespace mbtrack
