// `mbtrack render`, `mbtrack bench render` and `mbtrack demo`: looking at the hand model and
// measuring the inner loop (decode + render + compare).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mbtrack {

struct RenderOptions {
  std::string pose_path;    // {"params": [27], "side": ...}
  std::string camera_path;  // {"width", "height", "fx", "fy", "cx", "cy"[, "cam_from_world"]}
  std::string depth_path;   // 16-bit PNG, mm
  std::string labels_path;  // optional colour PNG
  std::string spec_path;    // optional hand spec JSON
};
/// Renders the pose at full camera resolution; returns a one-line summary.
std::string RunRender(const RenderOptions& options);

struct BenchRenderOptions {
  int tile = 64;         // tile side, pixels (16..256)
  int batch = 64;        // hypotheses per batch (1..4096)
  int threads = 2;       // 0 = all cores
  int views = 1;         // cameras per hypothesis
  double seconds = 2.0;  // measuring time
  int batches = 0;       // if > 0: run exactly this many batches instead (instruction counts)
  double distance_mm = 600;
  std::uint64_t seed = 1;
  int hands = 1;  // 2: attachment C's joint two-hand hypotheses

  std::string Validate() const;
};
struct BenchRenderResult {
  double hypotheses_per_second = 0;
  double microseconds_per_batch = 0;
  double pixel_tests_per_hypothesis = 0;  // per view
  double hand_pixels_per_tile = 0;        // mean rendered hand area, pixels
  std::int64_t hypotheses = 0;
  std::string Report() const;
};
/// Renders and scores batches of random valid hand poses (articulation uniform in the bounds,
/// orientation within ~15 degrees and position within ~10 mm of a random base pose) against the
/// rendering of the base pose, in tiles zoomed on the hand, for options.seconds.
BenchRenderResult RunBenchRender(const BenchRenderOptions& options);

/// Renders the model at a few everyday poses (open palm, fist, pointing, pinch) seen by a
/// Kinect-like camera; writes depth and label PNGs into out_dir, returns their paths.
std::vector<std::string> RunModelGallery(const std::string& out_dir);

}  // namespace mbtrack
