// Hand size from the first verified frames. Real hands are not the default model's size, and a
// model of the wrong size fits its fingers and palm where the real ones are not. The tracker keeps
// the observation tiles and verified poses of a few frames, spaced apart so the poses differ; the
// calibration refits every kept frame's pose with each candidate size (a short PSO from the kept
// pose, the same seeds for every candidate) and keeps the size whose refits explain the frames
// best (lowest total E), one factor at a time over a grid (the global scale, then the palm's
// width, then the fingers' length), in rounds until the size stops changing; after the first
// round the scale moves with the palm's width and the fingers' length held in millimetres. Depth makes all three
// observable: a bigger hand farther away covers the same pixels, but not at the same depths.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/hand_size.h"
#include "mbtrack/objective/tile_comparison.h"

namespace mbtrack {

struct HandTrackerOptions;

struct HandSizeCalibrationOptions {
  int frames = 6;       // verified frames the estimate uses
  int spacing = 3;      // keep every spacing-th verified frame (varied poses)
  int generations = 8;  // PSO generations of each refit (frame x candidate size)
  int rounds = 3;       // at most, of the one-factor-at-a-time search
  std::vector<double> scales = {0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.12};
  std::vector<double> palm_widths = {0.9, 1.0, 1.1, 1.2, 1.3};
  std::vector<double> finger_lengths = {0.92, 0.96, 1.0, 1.04, 1.08};

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// One kept frame: its observation tile, the tile's camera and the verified pose.
struct CalibrationFrame {
  Camera tile_camera;
  ObservationTile observation;
  std::array<double, kHandParams> params{};
};

struct HandSizeEstimate {
  HandSize size;
  double objective = 0;        // total E of the refits at `size`
  double start_objective = 0;  // ... at the default size (1, 1, 1)
  /// The frames' poses refitted at `size` (the last one continues the tracking).
  std::vector<std::array<double, kHandParams>> params;
  std::int64_t evaluations = 0;
};

/// The size of the hand `base`/`side` (base scaled by the result) that best explains `frames`,
/// scored with the tracker's objective and PSO settings. Reproducible for a given seed and any
/// thread count. Throws std::invalid_argument for invalid options or no frames.
HandSizeEstimate EstimateHandSize(const HandSpec& base, Side side, std::span<const CalibrationFrame> frames,
                                  const HandTrackerOptions& tracker, const HandSizeCalibrationOptions& options,
                                  ThreadTeam* team, std::uint64_t seed);

}  // namespace mbtrack
