// The hand-object objective of attachment A (Eq. 1-2), for any decoder and any number of views:
//
//   O(m) = sum over views of D(I, m) + lambda_k W(m)
//   D    = 1 - 2 sum(o_s AND r_s) / (sum(o_s AND r_s) + sum(o_s OR r_s))
//          + lambda sum(o_d . r_e) / (sum(r_e) + eps)
//
// o_s: the observed skin map; r_s: rendered skin (hand) pixels, which objects (non-skin
// labels) occlude; o_d: the distance transform of the observed Canny edges; r_e: rendered edges,
// pixels whose right or lower neighbour belongs to another entity class (background, skin,
// non-skin) or lies more than `depth_edge_mm` away in depth. W is the caller's penalty (the
// interpenetration of model/penetration.h); lambda = 0.02, lambda_k = 0.1 as in the paper.
//
// With depth (an option beyond the paper, for views that have it), each view adds
// depth_weight x the depth term of attachment B's Eq. 2 (objective/tile_comparison.h: clamped
// depth differences over the union of observed skin and depth-matched rendered hand pixels);
// depth_weight = 0.05 per mm keeps B's balance of depth against skin (1 : 20).
//
// Distances o_d are measured in pixels of a 256-pixel reference window over the view's region
// of interest (the paper's 256 x 256 windows), so the edge term does not depend on the tile size
// or on how large the hand appears.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/objective/tile_comparison.h"
#include "mbtrack/optimize/batch_objective.h"
#include "mbtrack/render/batch_renderer.h"

namespace mbtrack {

inline constexpr double kEdgeReferenceWindowPx = 256.0;
/// Observed edge distances are kept in fixed point, 1/kEdgeDistanceSteps reference pixels, so
/// the sums are exact integers (identical for any vectorisation or thread count).
inline constexpr int kEdgeDistanceSteps = 64;

/// One view's skin and edge-distance maps resampled into a tile over a region of interest.
struct EdgeSkinObservationTile {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> skin;           // o_s: 1 = skin
  std::vector<std::int32_t> edge_distance;  // o_d, 1/kEdgeDistanceSteps reference-window pixels
  /// Depth and skin for the depth term; empty (width 0) when the view's depth is not used.
  ObservationTile depth;

  /// Samples full-image maps (skin: nonzero = skin; edge distances in image pixels) over `roi`
  /// into a tile_width x tile_height tile: skin by majority over each tile pixel's footprint,
  /// distances at its centre. Pixels outside the image are not skin and as far from edges as
  /// the image border is.
  static EdgeSkinObservationTile Sample(const Image<std::uint8_t>& skin, const Image<float>& edge_distance_px,
                                        const Roi& roi, int tile_width, int tile_height);
  /// Adds the depth observation: `depth_mm` (0 = none, the maps' size) sampled at each tile
  /// pixel's centre, with this tile's skin.
  void SampleDepth(const Image<float>& depth_mm, const Roi& roi);
};

struct EdgeSkinSums {
  std::int64_t skin_and = 0;        // sum(o_s AND r_s)
  std::int64_t skin_or = 0;         // sum(o_s OR r_s)
  std::int64_t rendered_skin = 0;   // sum(r_s)
  std::int64_t rendered_edges = 0;  // sum(r_e)
  std::int64_t edge_distance = 0;   // sum(o_d . r_e), 1/kEdgeDistanceSteps reference pixels
};

/// One view's skin term of Eq. 2: 1 - 2 |o_s AND r_s| / (|o_s AND r_s| + |o_s OR r_s| + eps), 0 when
/// model and observed skin coincide, 1 when they do not overlap.
inline double SkinTerm(const EdgeSkinSums& s, double epsilon) {
  return 1.0 - 2.0 * s.skin_and / (s.skin_and + s.skin_or + epsilon);
}

/// Compares a rendered tile with an observation tile of the same size.
EdgeSkinSums CompareEdgeSkinTile(const TileView& rendered, const EdgeSkinObservationTile& observed,
                                 float depth_edge_mm);

struct EdgeSkinObjectiveOptions {
  double lambda = 0.02;   // weight of the edge term
  double lambda_k = 0.1;  // weight of the penalty (mm of penetration)
  double depth_edge_mm = 20.0;
  double depth_weight = 0.05;   // per mm, for views with a depth observation
  TileComparisonOptions depth;  // d_m, d_M of the depth term
  double epsilon = 1e-6;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// The terms of O for one candidate.
struct EdgeSkinTerms {
  double skin = 0;     // sum over views of the skin term, in [0, views]
  double edge = 0;     // sum over views of the mean edge distance, reference pixels
  double depth = 0;    // sum over views with depth of B's depth term, mm
  double penalty = 0;  // W without lambda_k
  double total = 0;    // O
};

/// Scores batches of hypotheses against one multiframe's observations.
class EdgeSkinObjective final : public BatchObjective {
 public:
  /// A prior on a candidate: its parameters and the collision spheres of its decoding
  /// (Decoder::DecodeWithSpheres; empty when the decoder has none).
  using Penalty = std::function<double(std::span<const double> params, std::span<const Sphere> spheres)>;

  /// `penalty` may be empty; it is called from the team's threads. `team` must outlive this.
  EdgeSkinObjective(std::shared_ptr<const Decoder> decoder, ThreadTeam* team, EdgeSkinObjectiveOptions options,
                    Penalty penalty);

  /// One tile camera and one observation tile (same size) per view.
  void SetObservations(std::vector<Camera> tile_cameras, std::vector<EdgeSkinObservationTile> observations);
  int num_views() const { return static_cast<int>(views_.size()); }

  int dim() const override { return renderer_.decoder().num_params(); }
  void Evaluate(std::span<const double> params, std::span<double> scores) override;
  void EvaluateTerms(std::span<const double> params, std::span<EdgeSkinTerms> terms);
  /// Per-view sums of the last evaluation (n x views), for reports.
  std::span<const EdgeSkinSums> last_sums() const { return sums_; }
  std::int64_t evaluations() const { return evaluations_; }

 private:
  BatchRenderer renderer_;
  EdgeSkinObjectiveOptions options_;
  Penalty penalty_;
  std::vector<Camera> views_;
  std::vector<EdgeSkinObservationTile> observations_;
  std::vector<BackgroundRows> depth_backgrounds_;  // per view with depth, from its depth tile
  std::vector<EdgeSkinSums> sums_;
  std::vector<TileSums> depth_sums_;
  std::vector<double> penalties_;  // per candidate, computed by the worker that renders it
  std::vector<EdgeSkinTerms> terms_;
  std::int64_t evaluations_ = 0;
};

}  // namespace mbtrack
