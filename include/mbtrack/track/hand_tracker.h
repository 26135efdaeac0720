// Single-hand 26-DOF tracking from depth (+ skin) frames: attachment B end to end.
//
// Per frame: segment the hand (observe) -> zoom a virtual camera on the previous solution ->
// resample the observation into its tile -> PSO over the 27 parameters, particle 0 the previous
// solution and the rest perturbations of it, every generation one batched evaluation of Eq. 1-2
// -> the best pose. Automatic initialization (single-frame pose estimation: PSO runs from
// several orientations near the hand region, the best kept) on the first frame and after loss.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/objective/depth_skin_objective.h"
#include "mbtrack/observe/hand_segmentation.h"

namespace mbtrack {

enum class TrackStatus {
  kTracked,      // pose estimated from the previous one
  kInitialized,  // pose estimated from scratch (first frame or after loss)
  kLost,         // a pose was estimated but fits badly; the next frame re-initializes
  kNoHand,       // too few hand pixels; no pose
  kNoDepth,      // the frame has no valid depth; no pose
};
/// "tracked", "initialized", "lost", "no_hand", "no_depth".
const char* TrackStatusName(TrackStatus status);

struct HandTrackerOptions {
  int particles = 64;
  int generations = 25;
  double c1 = 2.8;             // PSO cognitive component
  double c2 = 1.3;             // PSO social component (c1 + c2 > 4)
  int randomize_every = 3;     // partial randomization of the finger angles (0 = off)
  int tile = 64;               // side of the zoomed observation tile, pixels
  double roi_margin = 0.2;     // ROI = previous hand box enlarged by this fraction per side
  std::uint64_t seed = 1;
  /// Standard deviations of the per-frame perturbations: position (mm), quaternion components,
  /// finger angles (rad). Tuned for 30 fps everyday motion.
  double spread_position_mm = 12.0;
  double spread_quaternion = 0.06;
  double spread_angle_rad = 0.15;
  /// E above this (after a frame's search) means the hand is lost.
  double lost_objective = 25.0;
  /// Single-frame initialization: number of starting orientations and PSO budget per start.
  int init_orientations = 12;
  int init_generations = 40;
  DepthSkinObjectiveOptions objective;
  HandSegmentationOptions segmentation;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// What the tracker saw in a frame: depth in mm (0 = none) and, when colour is available, the
/// skin mask (nonzero = skin; the skin detector's largest dilated blob). Empty skin = depth only.
struct HandFrame {
  Image<float> depth_mm;
  Image<std::uint8_t> skin;
};

struct HandTrackResult {
  TrackStatus status = TrackStatus::kNoHand;
  bool has_pose = false;  // false for kNoHand / kNoDepth
  std::array<double, kHandParams> params{};
  std::array<Eigen::Vector3d, kHandKeypoints> keypoints_mm;  // camera frame
  double objective = 0;
  std::int64_t evaluations = 0;
  double segmentation_ms = 0;  // time spent isolating the hand
  double search_ms = 0;        // time spent in the PSO searches (rendering + comparison)
};

/// Tracks one hand through a sequence. Not thread-safe; uses `num_threads` workers internally.
class HandTracker {
 public:
  /// Throws std::invalid_argument for invalid options or camera.
  HandTracker(const Camera& camera, HandModel model, const HandTrackerOptions& options,
              int num_threads = 0);
  ~HandTracker();

  /// Sets the pose to track from (e.g. ground truth of the first frame).
  void SetPose(std::span<const double> params);
  /// Forgets the pose: the next frame initializes automatically.
  void Reset();
  /// Processes one frame. Throws std::invalid_argument if its size does not match the camera.
  HandTrackResult Track(const HandFrame& frame);

  const HandModel& model() const { return decoder_->model(); }

 private:
  std::array<double, kHandParams> Optimize(const std::vector<double>& initial_population,
                                           const Bounds& bounds, int generations,
                                           std::uint64_t seed, double* best_score);
  void SetObservation(const HandSegmentation& seg, const double box[4]);
  bool Initialize(const HandSegmentation& seg, HandTrackResult* result);

  Camera camera_;
  HandTrackerOptions options_;
  ThreadTeam team_;
  std::shared_ptr<const HandDecoder> decoder_;
  std::unique_ptr<DepthSkinObjective> objective_;
  std::optional<std::array<double, kHandParams>> pose_;
  std::int64_t frame_ = 0;
};

}  // namespace mbtrack
