#include "mbtrack/objective/edge_skin_objective.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr int kMaxTileWidth = 1024;

}  // namespace

EdgeSkinObservationTile EdgeSkinObservationTile::Sample(const Image<std::uint8_t>& skin,
                                                        const Image<float>& edge_distance_px, const Roi& roi,
                                                        int tile_width, int tile_height) {
  if (skin.width() != edge_distance_px.width() || skin.height() != edge_distance_px.height()) {
    throw std::invalid_argument("EdgeSkinObservationTile: skin and edge maps differ in size");
  }
  if (tile_width < 1 || tile_height < 1) throw std::invalid_argument("EdgeSkinObservationTile: empty tile");
  EdgeSkinObservationTile t;
  t.width = tile_width;
  t.height = tile_height;
  t.skin.assign(static_cast<size_t>(tile_width) * tile_height, 0);
  t.edge_distance.assign(t.skin.size(), 0);
  const int w = skin.width(), h = skin.height();
  const double sx = roi.width / tile_width, sy = roi.height / tile_height;
  const float to_reference = static_cast<float>(kEdgeReferenceWindowPx / std::max(roi.width, roi.height));
  for (int ty = 0; ty < tile_height; ++ty) {
    // Footprint of the tile row: the image pixels whose centres lie in [fy0, fy1).
    const double fy0 = roi.y0 + ty * sy, fy1 = fy0 + sy;
    const int y0 = std::max(0, static_cast<int>(std::ceil(fy0)));
    const int y1 = std::min(h, std::max(y0 + 1, static_cast<int>(std::ceil(fy1))));
    const double cy = std::clamp(fy0 + 0.5 * sy, 0.0, h - 1.0);
    for (int tx = 0; tx < tile_width; ++tx) {
      const double fx0 = roi.x0 + tx * sx, fx1 = fx0 + sx;
      const int x0 = std::max(0, static_cast<int>(std::ceil(fx0)));
      const int x1 = std::min(w, std::max(x0 + 1, static_cast<int>(std::ceil(fx1))));
      int on = 0, total = 0;
      for (int y = y0; y < y1; ++y) {
        const std::uint8_t* row = skin.row(y);
        for (int x = x0; x < x1; ++x) on += row[x] != 0;
        total += std::max(0, x1 - x0);
      }
      const size_t i = static_cast<size_t>(ty) * tile_width + tx;
      t.skin[i] = total > 0 && 2 * on > total;
      const double cx = std::clamp(fx0 + 0.5 * sx, 0.0, w - 1.0);
      // cx, cy >= 0 (clamped): adding 0.5 and truncating is the nearest pixel.
      // NOLINTNEXTLINE(bugprone-incorrect-roundings)
      const float d = edge_distance_px(static_cast<int>(cx + 0.5), static_cast<int>(cy + 0.5)) * to_reference;
      t.edge_distance[i] = static_cast<std::int32_t>(std::lround(std::min(d, 1000.0f) * kEdgeDistanceSteps));
    }
  }
  return t;
}

void EdgeSkinObservationTile::SampleDepth(const Image<float>& depth_mm, const Roi& roi) {
  Image<float> tile_depth(width, height, 0.0f);
  Image<std::uint8_t> tile_skin(width, height, 0);
  const double sx = roi.width / width, sy = roi.height / height;
  for (int ty = 0; ty < height; ++ty) {
    const int y = static_cast<int>(std::floor(roi.y0 + (ty + 0.5) * sy + 0.5));
    for (int tx = 0; tx < width; ++tx) {
      const int x = static_cast<int>(std::floor(roi.x0 + (tx + 0.5) * sx + 0.5));
      if (x >= 0 && y >= 0 && x < depth_mm.width() && y < depth_mm.height()) tile_depth(tx, ty) = depth_mm(x, y);
      tile_skin(tx, ty) = skin[static_cast<size_t>(ty) * width + tx];
    }
  }
  depth = ObservationTile::FromImages(tile_depth, tile_skin);
}

EdgeSkinSums CompareEdgeSkinTile(const TileView& rendered, const EdgeSkinObservationTile& observed,
                                 float depth_edge_mm) {
  // Branch-free over rows of int32 so the compiler vectorises it: per pixel its class
  // c (0 background, 1 skin, 2 non-skin) and depth d (the key's fixed point); an edge where the
  // right or lower neighbour's class differs or, within one class, its depth jumps (background
  // keys carry the largest depth, so a class change is an edge either way).
  EdgeSkinSums s;
  const int w = rendered.width, h = rendered.height;
  if (w > kMaxTileWidth)
    throw std::invalid_argument("CompareEdgeSkinTile: tile wider than " + std::to_string(kMaxTileWidth));
  const std::uint32_t* keys = rendered.keys.data();
  const std::int32_t jump = static_cast<std::int32_t>(depth_edge_mm * kKeyStepsPerMm);
  std::int32_t cls[2][kMaxTileWidth + 1], dep[2][kMaxTileWidth + 1];
  auto load = [&](int y, std::int32_t* c, std::int32_t* d) {
    const std::uint32_t* row = keys + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::uint32_t k = row[x];
      const std::int32_t fg = k != kBackgroundKey;
      c[x] = fg + (fg & static_cast<std::int32_t>((k >> 7) & 1u));
      d[x] = static_cast<std::int32_t>(k >> 8);
    }
    c[w] = c[w - 1];  // no neighbour beyond the last column: no edge there
    d[w] = d[w - 1];
  };
  // Rows [y0, y1) are visited: those a tile that says where it drew in drew in, and the row
  // above them (its lower neighbour may differ). The others hold background over background:
  // no skin, no edge; only their observed skin counts, in the OR.
  int y0 = 0, y1 = h;
  if (rendered.drawn_rows) {
    y0 = std::clamp(rendered.drawn_rows->first - 1, 0, h);
    y1 = std::clamp(rendered.drawn_rows->last + 1, y0, h);
  }
  std::int64_t skin_and = 0, skin_or = 0, rendered_skin = 0, edges = 0, distance = 0;
  auto count_skin = [&](int from, int to) {
    std::int32_t n = 0;
    for (size_t i = static_cast<size_t>(from) * w; i < static_cast<size_t>(to) * w; ++i) n += observed.skin[i];
    skin_or += n;
  };
  count_skin(0, y0);
  count_skin(y1, h);
  if (y0 < y1) load(y0, cls[y0 & 1], dep[y0 & 1]);
  for (int y = y0; y < y1; ++y) {
    const std::int32_t* c = cls[y & 1];
    const std::int32_t* d = dep[y & 1];
    std::int32_t* cb = cls[(y + 1) & 1];
    std::int32_t* db = dep[(y + 1) & 1];
    if (y + 1 < h) {
      load(y + 1, cb, db);
    } else {
      std::copy_n(c, w + 1, cb);  // no row below the last: no edge there
      std::copy_n(d, w + 1, db);
    }
    const std::uint8_t* os = observed.skin.data() + static_cast<size_t>(y) * w;
    const std::int32_t* od = observed.edge_distance.data() + static_cast<size_t>(y) * w;
    std::int32_t row_and = 0, row_or = 0, row_skin = 0, row_edges = 0, row_distance = 0;
    for (int x = 0; x < w; ++x) {
      const std::int32_t rs = c[x] == 1;
      const std::int32_t o = os[x];
      row_skin += rs;
      row_and += rs & o;
      row_or += rs | o;
      const std::int32_t dr = d[x] - d[x + 1], dd = d[x] - db[x];
      const std::int32_t edge = (c[x] != c[x + 1]) | (c[x] != cb[x]) |
                                ((c[x] != 0) & (((dr > jump) | (-dr > jump)) | ((dd > jump) | (-dd > jump))));
      row_edges += edge;
      row_distance += edge * od[x];
    }
    skin_and += row_and;
    skin_or += row_or;
    rendered_skin += row_skin;
    edges += row_edges;
    distance += row_distance;
  }
  s.skin_and = skin_and;
  s.skin_or = skin_or;
  s.rendered_skin = rendered_skin;
  s.rendered_edges = edges;
  s.edge_distance = distance;
  return s;
}

std::string EdgeSkinObjectiveOptions::Validate() const {
  if (!(lambda >= 0 && std::isfinite(lambda))) return "lambda must be finite and >= 0";
  if (!(lambda_k >= 0 && std::isfinite(lambda_k))) return "lambda_k must be finite and >= 0";
  if (!(depth_edge_mm > 0 && depth_edge_mm < 10000)) return "depth_edge_mm must be in (0, 10000)";
  if (!(depth_weight >= 0 && std::isfinite(depth_weight))) return "depth weight must be finite and >= 0";
  if (auto m = depth.Validate(); !m.empty()) return m;
  if (!(epsilon > 0 && std::isfinite(epsilon))) return "epsilon must be > 0";
  return {};
}

EdgeSkinObjective::EdgeSkinObjective(std::shared_ptr<const Decoder> decoder, ThreadTeam* team,
                                     EdgeSkinObjectiveOptions options, Penalty penalty)
    : renderer_(std::move(decoder), team), options_(options), penalty_(std::move(penalty)) {
  if (auto msg = options_.Validate(); !msg.empty()) throw std::invalid_argument(msg);
}

void EdgeSkinObjective::SetObservations(std::vector<Camera> tile_cameras,
                                        std::vector<EdgeSkinObservationTile> observations) {
  if (tile_cameras.size() != observations.size() || tile_cameras.empty()) {
    throw std::invalid_argument("need one observation per view and at least one view");
  }
  for (size_t j = 0; j < tile_cameras.size(); ++j) {
    const Intrinsics& k = tile_cameras[j].intrinsics;
    const EdgeSkinObservationTile& o = observations[j];
    const size_t n = static_cast<size_t>(o.width) * o.height;
    const bool depth_ok = o.depth.width == 0 || (o.depth.width == o.width && o.depth.height == o.height);
    if (k.width != o.width || k.height != o.height || o.skin.size() != n || o.edge_distance.size() != n || !depth_ok) {
      throw std::invalid_argument("view " + std::to_string(j) + ": observation tile " + std::to_string(o.width) + "x" +
                                  std::to_string(o.height) + " does not match the tile camera " +
                                  std::to_string(k.width) + "x" + std::to_string(k.height));
    }
  }
  views_ = std::move(tile_cameras);
  observations_ = std::move(observations);
  depth_backgrounds_.clear();
  for (const EdgeSkinObservationTile& o : observations_) {
    depth_backgrounds_.push_back(o.depth.width > 0 ? BackgroundRows(o.depth, options_.depth) : BackgroundRows());
  }
}

void EdgeSkinObjective::EvaluateTerms(std::span<const double> params, std::span<EdgeSkinTerms> terms) {
  const size_t n = terms.size();
  const int dim = this->dim();
  const int views = num_views();
  if (params.size() != n * dim) {
    throw std::invalid_argument("EdgeSkinObjective: " + std::to_string(params.size()) + " parameters for " +
                                std::to_string(n) + " candidates of " + std::to_string(dim));
  }
  if (views == 0) throw std::logic_error("EdgeSkinObjective: no observations set");
  sums_.resize(n * views);
  depth_sums_.resize(n * views);
  const float depth_edge = static_cast<float>(options_.depth_edge_mm);
  penalties_.assign(n, 0.0);
  // Each penalty is computed by the worker that renders its hypothesis, on the collision
  // spheres of the same decoding.
  HypothesisSink penalty;
  if (penalty_) {
    penalty = [&](int i, std::span<const Sphere> spheres, int) {
      penalties_[i] = penalty_(params.subspan(static_cast<size_t>(i) * dim, dim), spheres);
    };
  }
  renderer_.Render(
      params, views_,
      [&](int i, int j, const TileView& tile, int) {
        const size_t k = static_cast<size_t>(i) * views + j;
        sums_[k] = CompareEdgeSkinTile(tile, observations_[j], depth_edge);
        if (observations_[j].depth.width > 0)
          depth_sums_[k] = CompareTile(tile, observations_[j].depth, options_.depth, &depth_backgrounds_[j]);
      },
      penalty);
  const double eps = options_.epsilon;
  for (size_t i = 0; i < n; ++i) {
    EdgeSkinTerms& t = terms[i];
    t = {};
    for (int v = 0; v < views; ++v) {
      const EdgeSkinSums& s = sums_[i * views + v];
      t.skin += SkinTerm(s, eps);
      t.edge += static_cast<double>(s.edge_distance) / kEdgeDistanceSteps / (s.rendered_edges + eps);
      if (observations_[v].depth.width > 0) t.depth += DepthTerm(depth_sums_[i * views + v], eps);
    }
    t.penalty = penalties_[i];
    t.total = t.skin + options_.lambda * t.edge + options_.depth_weight * t.depth + options_.lambda_k * t.penalty;
  }
  evaluations_ += static_cast<std::int64_t>(n);
}

void EdgeSkinObjective::Evaluate(std::span<const double> params, std::span<double> scores) {
  terms_.resize(scores.size());
  EvaluateTerms(params, terms_);
  for (size_t i = 0; i < scores.size(); ++i) scores[i] = terms_[i].total;
}

}  // namespace mbtrack
