// Batched rendering of model hypotheses (attachment E's tiled rendering, on CPU threads):
// n parameter vectors x v views -> n * v tiles of depth + label keys.
//
// Tiles are rendered one at a time into per-thread scratch and handed to a TileSink in the same
// thread, right away, so a fused comparison stage reads each tile while it is still in L1 and
// tiles never reach main memory (the deferred-shading + differentiation + reduction of the seed
// framework, without the big tiled texture).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/parallel.h"
#include "mbtrack/model/decoder.h"
#include "mbtrack/render/tile.h"

namespace mbtrack {

/// Receives each rendered tile: hypothesis index, view index, the tile, the worker's slot.
/// Called concurrently from several threads (for different hypotheses).
using TileSink = std::function<void(int hypothesis, int view, const TileView& tile, int slot)>;
/// Receives each hypothesis once, before its tiles, with the collision spheres of its decoding
/// (decoder().num_spheres() of them): what a penalty needs, without a second forward kinematics.
/// Called concurrently from several threads (for different hypotheses).
using HypothesisSink = std::function<void(int hypothesis, std::span<const Sphere> spheres, int slot)>;

/// Renders batches of hypotheses of one decoder. Thread-safe for one caller at a time.
class BatchRenderer {
 public:
  /// `team` must outlive the renderer.
  BatchRenderer(std::shared_ptr<const Decoder> decoder, ThreadTeam* team);

  const Decoder& decoder() const { return *decoder_; }
  ThreadTeam& team() const { return *team_; }

  /// params: n x decoder().num_params() row-major. views: one tile camera per view (its
  /// intrinsics size is the tile size, 1..4096 each side). Calls sink for every (hypothesis,
  /// view), and `per_hypothesis`, when given, for every hypothesis. Deterministic: the same
  /// tiles for any thread count.
  void Render(std::span<const double> params, std::span<const Camera> views, const TileSink& sink,
              const HypothesisSink& per_hypothesis = {});

  /// Renders into `out`: for hypothesis i and view j, the tile at offset
  /// (i * v + j) * max_tile_pixels, where max_tile_pixels is the largest view's pixel count.
  void RenderToBuffer(std::span<const double> params, std::span<const Camera> views, std::vector<std::uint32_t>* out);

  /// Pixel-primitive tests performed by the last Render (work measure for benchmarks).
  std::int64_t last_pixel_tests() const { return last_pixel_tests_; }

 private:
  // A cache line (or more) each: one thread's per-hypothesis count must not share a line with
  // the vectors another thread reads for every hypothesis.
  struct alignas(64) Scratch {
    std::vector<Primitive> primitives;
    std::vector<Sphere> spheres;
    std::vector<std::uint32_t> keys;
    std::int64_t pixel_tests = 0;
  };
  std::shared_ptr<const Decoder> decoder_;
  ThreadTeam* team_;
  std::vector<Scratch> scratch_;  // one per thread slot
  std::int64_t last_pixel_tests_ = 0;
};

}  // namespace mbtrack
