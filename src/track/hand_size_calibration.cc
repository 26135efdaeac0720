#include "mbtrack/track/hand_size_calibration.h"

#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "mbtrack/objective/depth_skin_objective.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/track/hand_mode.h"
#include "mbtrack/track/hand_search.h"

namespace mbtrack {
namespace {

// Refits of every frame at one size: their total E and poses.
struct SizeScore {
  double objective = 0;
  std::vector<std::array<double, kHandParams>> params;
};

SizeScore ScoreSize(const HandSpec& base, Side side, const HandSize& size, std::span<const CalibrationFrame> frames,
                    const HandTrackerOptions& tracker, const HandSizeCalibrationOptions& options, ThreadTeam* team,
                    std::uint64_t seed, std::int64_t* evaluations) {
  auto decoder = std::make_shared<const HandDecoder>(HandModel(ResizeHandSpec(base, size), side));
  DepthSkinObjective objective(decoder, team, tracker.objective,
                               [decoder](std::span<const double> p, std::span<const Sphere>) {
                                 return AdjacentFingerPenalty(decoder->model(), p);
                               });
  const Bounds bounds = HandModel::ParamBounds();
  const std::vector<double> spread = HandSpreads(tracker, 1, 0.5);
  const bool free_hand[1] = {true};
  SizeScore score;
  for (size_t k = 0; k < frames.size(); ++k) {
    const CalibrationFrame& f = frames[k];
    objective.SetObservations({f.tile_camera}, {f.observation});
    double e = 0;
    // The same seeds for every size: the sizes' totals differ by the size, not by the draws.
    const std::vector<double> best = SearchHands(objective, bounds, tracker, f.params, spread, options.generations,
                                                 SearchSeed(seed, static_cast<std::int64_t>(k), 1),
                                                 SearchSeed(seed, static_cast<std::int64_t>(k), 2), free_hand, &e);
    score.objective += e;
    auto& p = score.params.emplace_back();
    std::copy(best.begin(), best.end(), p.begin());
  }
  *evaluations += objective.evaluations();
  return score;
}

}  // namespace

std::string HandSizeCalibrationOptions::Validate() const {
  if (frames < 1 || frames > 100) return "size calibration: frames must be in [1, 100]";
  if (spacing < 1) return "size calibration: spacing must be >= 1";
  if (generations < 1) return "size calibration: generations must be >= 1";
  if (rounds < 1) return "size calibration: rounds must be >= 1";
  for (const auto* grid : {&scales, &palm_widths, &finger_lengths}) {
    if (grid->empty()) return "size calibration: every grid needs at least one value";
    for (double v : *grid) {
      if (!HandSize{v, v, v}.Validate().empty()) return "size calibration: grid values must be in [0.5, 2]";
    }
  }
  return {};
}

HandSizeEstimate EstimateHandSize(const HandSpec& base, Side side, std::span<const CalibrationFrame> frames,
                                  const HandTrackerOptions& tracker, const HandSizeCalibrationOptions& options,
                                  ThreadTeam* team, std::uint64_t seed) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (frames.empty()) throw std::invalid_argument("size calibration needs at least one frame");
  HandSizeEstimate estimate;
  std::map<std::tuple<double, double, double>, SizeScore> scored;
  const auto score_of = [&](const HandSize& s) -> const SizeScore& {
    const auto key = std::make_tuple(s.scale, s.palm_width, s.finger_length);
    auto it = scored.find(key);
    if (it == scored.end()) {
      it = scored.emplace(key, ScoreSize(base, side, s, frames, tracker, options, team, seed, &estimate.evaluations))
               .first;
    }
    return it->second;
  };
  HandSize best;
  estimate.start_objective = score_of(best).objective;
  // One factor at a time, each over its grid with the others at their best so far, in rounds.
  // The factors trade off (a larger scale stands in for a wider palm), so after the first round
  // the scale moves with the palm's absolute width and the fingers' absolute length held: it then
  // changes only the palm's length and thickness and the radii.
  for (int round = 0; round < options.rounds; ++round) {
    const HandSize before = best;
    for (int factor = 0; factor < 3; ++factor) {
      const std::vector<double>& grid = factor == 0   ? options.scales
                                        : factor == 1 ? options.palm_widths
                                                      : options.finger_lengths;
      HandSize factor_best = best;
      for (double v : grid) {
        HandSize s = best;
        if (factor == 0) {
          s.scale = v;
          if (round > 0) {
            s.palm_width = best.palm_width * best.scale / v;
            s.finger_length = best.finger_length * best.scale / v;
            if (!s.Validate().empty()) continue;
          }
        } else if (factor == 1) {
          s.palm_width = v;
        } else {
          s.finger_length = v;
        }
        if (score_of(s).objective < score_of(factor_best).objective) factor_best = s;
      }
      best = factor_best;
    }
    if (best.scale == before.scale && best.palm_width == before.palm_width &&
        best.finger_length == before.finger_length) {
      break;
    }
  }
  const SizeScore& s = score_of(best);
  estimate.size = best;
  estimate.objective = s.objective;
  estimate.params = s.params;
  return estimate;
}

}  // namespace mbtrack
