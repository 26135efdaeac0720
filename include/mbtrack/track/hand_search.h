// Pieces shared by the one- and two-hand trackers: reproducible per-search seeds, quaternion
// normalisation, per-frame perturbation spreads, the PSO set-up of a tracking search, and the
// multi-start search of single-frame initialization (orientations screened, the best refined).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "mbtrack/core/bounds.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/observe/hand_segmentation.h"
#include "mbtrack/optimize/batch_objective.h"
#include "mbtrack/optimize/particle_swarm.h"

namespace mbtrack {

struct HandTrackerOptions;

/// A seed per (user seed, frame, search) so every search draws its own reproducible stream.
std::uint64_t SearchSeed(std::uint64_t seed, std::int64_t frame, int search);

/// Normalises the quaternion of one hand's 27 parameters in place, canonical sign w >= 0
/// (identity for a degenerate one).
void NormalizeHandQuaternion(std::span<double> hand_params);

/// Per-parameter perturbation spreads of `hands` hands (27 each), the options' spreads x scale.
std::vector<double> HandSpreads(const HandTrackerOptions& options, int hands, double scale);

/// PSO options of a tracking search: the tracker's constants, `generations`, a start population
/// and partial randomization over the finger angles of the hands whose `free` flag is set.
/// With a `coarse` objective, the first options.coarse_generations are scored by it.
PsoOptions TrackingPso(const HandTrackerOptions& options, int generations, std::uint64_t seed,
                       std::vector<double> initial_population, std::span<const bool> free_hands,
                       BatchObjective* coarse = nullptr);

/// Start orientation k of `count` for single-frame initialization: palm towards the camera,
/// then the back of the hand, each turned about the viewing axis in equal steps.
Eigen::Quaterniond InitialOrientation(int k, int count);

/// One PSO search of a tracking objective over all hands' parameters: the population is
/// `center` perturbed by `spread` (seeded by `population_seed`), particle 0 `center` itself.
/// `free_hands` (one flag per hand) selects the hands that move: partial randomization may
/// redraw their finger angles and their quaternions are normalised in the result; the others
/// must be frozen by `bounds` (FreezeHand). `coarse`, when given, is the objective on the
/// coarse tile (options.coarse_generations; see TrackingPso).
std::vector<double> SearchHands(BatchObjective& objective, const Bounds& bounds, const HandTrackerOptions& options,
                                std::span<const double> center, std::span<const double> spread, int generations,
                                std::uint64_t population_seed, std::uint64_t pso_seed, std::span<const bool> free_hands,
                                double* score, BatchObjective* coarse = nullptr);

/// A candidate start of single-frame initialization.
struct HandStart {
  double score = 0;
  int model = 0;               // which model (objective) it belongs to, for callers with several
  std::vector<double> params;  // all hands' parameters
};

/// Screening stage of initialization: hand `hand` of `params` (the other hands left as they
/// are, e.g. frozen by `bounds`) placed open at `palm_centre_mm` in each of
/// options.init_orientations orientations, each searched for options.init_screen_generations.
/// Appends the results, tagged with `model`, to *starts. Seeds derive from `seed` and `search`.
/// `frame` rotates the orientations: a camera's world_from_camera rotation makes them relative
/// to that camera (multi-view starts); identity = the world frame is the camera's.
void ScreenHandStarts(BatchObjective& objective, const Bounds& bounds, const HandTrackerOptions& options,
                      std::span<const double> params, int hand, Side side, const Eigen::Vector3d& palm_centre_mm,
                      std::uint64_t seed, int search, int model, std::vector<HandStart>* starts,
                      const Eigen::Quaterniond& frame = Eigen::Quaterniond::Identity());

/// Refinement stage: the options.init_refine lowest-score starts (ties in order), each searched
/// for options.init_generations by the objective `objective_of(start.model)`; the best result.
HandStart RefineHandStarts(std::vector<HandStart> starts, const std::function<BatchObjective&(int model)>& objective_of,
                           const Bounds& bounds, const HandTrackerOptions& options, std::uint64_t seed, int search,
                           std::span<const bool> free_hands);

/// When to compare a doubtful fit with a fresh start: after `after` consecutive doubtful
/// frames, then (while the fresh starts keep losing) after 2x, 4x, ... that many more, up to 64;
/// a good frame starts the count again. So a fit the model cannot make good (a real hand that
/// differs from it) costs a start every few seconds, not every few frames.
class ReinitSchedule {
 public:
  explicit ReinitSchedule(int after = 0) : after_(after) { Reset(); }
  void Reset() {
    doubtful_ = 0;
    interval_ = next_ = after_;
  }
  /// Whether this frame, the next doubtful one in a row, is due for a comparison.
  bool Due() const { return after_ > 0 && doubtful_ + 1 >= next_; }
  /// The comparison's outcome on this frame.
  void Replaced() { next_ = doubtful_ + 1 + after_; }
  void Kept() {
    interval_ = std::min(2 * interval_, 64);
    next_ = doubtful_ + 1 + interval_;
  }
  /// The frame's verdict, after any comparison.
  void Record(bool good) {
    if (good) {
      Reset();
    } else {
      ++doubtful_;
    }
  }
  /// Consecutive doubtful frames before this one.
  int doubtful() const { return doubtful_; }

 private:
  int after_;
  int doubtful_ = 0, interval_ = 0, next_ = 0;
};

/// The E of the recent good frames, to notice a fit that got much worse than it was (see
/// FitVerdictOptions::max_objective_jump).
class ObjectiveTrend {
 public:
  explicit ObjectiveTrend(double max_jump = 0) : max_jump_(max_jump) {}
  void Reset() { recent_.clear(); }
  /// A good frame's E (the last kWindow are kept).
  void RecordGood(double objective);
  /// Whether `objective` exceeds max_jump x the recent good frames' median; never when off or
  /// with fewer than kMinFrames recorded.
  bool Jumped(double objective) const;

  static constexpr int kWindow = 15;
  static constexpr int kMinFrames = 5;

 private:
  double max_jump_;
  std::vector<double> recent_;  // oldest first
};

/// The wrist plane of a hand at `params` (keypoint 0, towards the middle finger's MCP), where
/// the segmentation cuts its forearm.
WristPlane WristPlaneOf(const HandModel& model, std::span<const double> params);

/// `bounds` with hand h's 27 parameters fixed at `params` (lower = upper), so a search moves
/// only the other hand while still rendering this one.
void FreezeHand(Bounds* bounds, int hand, std::span<const double> params);

}  // namespace mbtrack
