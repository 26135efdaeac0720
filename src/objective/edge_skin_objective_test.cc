#include "mbtrack/objective/edge_skin_objective.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/model/object_model.h"
#include "mbtrack/observe/edge_cues.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

Camera TileCamera(int side) {
  Camera c;
  c.intrinsics = {side, side, 1.5 * side, 1.5 * side, (side - 1) / 2.0, (side - 1) / 2.0};
  return c;
}

// The observation a rendering would give: skin where a skin label is, edges where the
// rendered classes change (the objective's own rule), their distance transform.
EdgeSkinObservationTile ObservationOf(const CompositeDecoder& decoder, std::span<const double> params,
                                      const Camera& cam) {
  std::vector<Primitive> prims(decoder.num_primitives());
  decoder.Decode(params, prims);
  const RenderedImages r = RenderImages(prims, cam);
  const int w = cam.intrinsics.width, h = cam.intrinsics.height;
  Image<std::uint8_t> skin(w, h, 0), edges(w, h, 0);
  auto cls = [&](int x, int y) { return r.labels(x, y) == 0 ? 0 : (r.labels(x, y) & kNonSkinLabelBit) ? 2 : 1; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      skin(x, y) = cls(x, y) == 1;
      edges(x, y) = (x + 1 < w && cls(x + 1, y) != cls(x, y)) || (y + 1 < h && cls(x, y + 1) != cls(x, y));
    }
  }
  return EdgeSkinObservationTile::Sample(skin, EdgeDistance(edges), Roi{-0.5, -0.5, double(w), double(h)}, w, h);
}

TEST(EdgeSkinObjective, TruthScoresZeroAndOffsetsScoreMore) {
  auto hand = std::make_shared<HandDecoder>(HandModel());
  auto decoder = std::make_shared<CompositeDecoder>(
      std::vector<std::shared_ptr<const Decoder>>{hand, std::make_shared<ObjectDecoder>(ObjectShape::kEllipsoid)});
  const auto h = HandModel::OpenPalmPose({0, 0, 400});
  std::vector<double> truth(h.begin(), h.end());
  truth.insert(truth.end(), {20, 0, 360, 1, 0, 0, 0, 25, 30, 20});  // an ellipsoid in front of the palm
  const Camera cam = TileCamera(96);
  ThreadTeam team(2);
  EdgeSkinObjective objective(decoder, &team, {}, nullptr);
  objective.SetObservations({cam}, {ObservationOf(*decoder, truth, cam)});

  std::vector<double> batch = truth;
  for (double dx : {6.0, 15.0}) {  // the hand moved
    std::vector<double> p = truth;
    p[0] += dx;
    batch.insert(batch.end(), p.begin(), p.end());
  }
  std::vector<double> p = truth;  // the object moved
  p[kHandParams] += 10;
  batch.insert(batch.end(), p.begin(), p.end());
  std::vector<EdgeSkinTerms> terms(4);
  objective.EvaluateTerms(batch, terms);
  EXPECT_NEAR(terms[0].skin, 0.0, 1e-9);
  EXPECT_LT(terms[0].edge, 0.5);  // sampled at tile resolution: edges lie on the rendered ones
  EXPECT_GT(terms[1].total, terms[0].total);
  EXPECT_GT(terms[2].total, terms[1].total);
  EXPECT_GT(terms[3].total, terms[0].total);
  const EdgeSkinSums& s = objective.last_sums()[0];
  EXPECT_GT(s.rendered_edges, 100);
  EXPECT_EQ(s.skin_and, s.skin_or);  // the maps coincide

  // The object occludes the hand: fewer skin pixels than the hand alone renders.
  auto alone = std::make_shared<CompositeDecoder>(std::vector<std::shared_ptr<const Decoder>>{hand});
  EdgeSkinObjective hand_only(alone, &team, {}, nullptr);
  hand_only.SetObservations({cam}, {ObservationOf(*decoder, truth, cam)});
  EdgeSkinTerms t;
  hand_only.EvaluateTerms(std::span<const double>(truth).first(kHandParams), std::span<EdgeSkinTerms>(&t, 1));
  EXPECT_GT(hand_only.last_sums()[0].rendered_skin, s.rendered_skin + 200);
  EXPECT_GT(t.skin, 0.05);
}

TEST(EdgeSkinObjective, SamplingKeepsMajoritySkinAndScalesDistances) {
  Image<std::uint8_t> skin(100, 100, 0);
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 50; ++x) skin(x, y) = 1;
  }
  Image<float> dist(100, 100, 10.0f);
  const auto t = EdgeSkinObservationTile::Sample(skin, dist, Roi{-0.5, -0.5, 100, 100}, 10, 10);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) EXPECT_EQ(t.skin[y * 10 + x], x < 5 ? 1 : 0);
  }
  EXPECT_EQ(t.edge_distance[0], std::lround(10.0 * 256 / 100 * kEdgeDistanceSteps));  // reference-window pixels
  EdgeSkinObjectiveOptions bad;
  bad.lambda = -1;
  EXPECT_NE(bad.Validate(), "");
}

}  // namespace
}  // namespace mbtrack

namespace mbtrack {
namespace {

// The rule of CompareEdgeSkinTile written plainly, per pixel with branches.
EdgeSkinSums ReferenceSums(const TileView& t, const EdgeSkinObservationTile& o, float depth_edge_mm) {
  EdgeSkinSums s;
  auto cls = [&](int x, int y) {
    const std::uint32_t k = t.keys[y * t.width + x];
    return k == kBackgroundKey ? 0 : (k & kNonSkinLabelBit) ? 2 : 1;
  };
  auto depth = [&](int x, int y) { return KeyDepth(t.keys[y * t.width + x]); };
  for (int y = 0; y < t.height; ++y) {
    for (int x = 0; x < t.width; ++x) {
      const int i = y * t.width + x;
      const bool rs = cls(x, y) == 1;
      s.rendered_skin += rs;
      s.skin_and += rs && o.skin[i];
      s.skin_or += rs || o.skin[i];
      bool edge = false;
      for (auto [nx, ny] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
        if (nx >= t.width || ny >= t.height) continue;
        if (cls(nx, ny) != cls(x, y)) edge = true;
        if (cls(x, y) != 0 && cls(nx, ny) == cls(x, y) &&
            std::abs(depth(x, y) - depth(nx, ny)) > depth_edge_mm + 0.01f) {
          edge = true;
        }
      }
      if (edge) {
        ++s.rendered_edges;
        s.edge_distance += o.edge_distance[i];
      }
    }
  }
  return s;
}

TEST(EdgeSkinObjective, VectorisedComparisonMatchesThePlainRuleOnRandomTiles) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 5 + rng() % 70, h = 3 + rng() % 40;
    std::vector<std::uint32_t> keys(w * h);
    EdgeSkinObservationTile o;
    o.width = w;
    o.height = h;
    for (int i = 0; i < w * h; ++i) {
      const int kind = rng() % 4;
      // Depths on a 5 mm grid so no pair sits within float error of the 20 mm threshold.
      const float depth = 400.0f + 5.0f * (rng() % 12);
      keys[i] = kind == 0 ? kBackgroundKey : PackDepthLabel(depth, kind == 1 ? 1 + rng() % 37 : 129 + rng() % 3);
      o.skin.push_back(rng() % 2);
      o.edge_distance.push_back(rng() % 5000);
    }
    const TileView tile{w, h, keys, std::nullopt};
    const EdgeSkinSums a = CompareEdgeSkinTile(tile, o, 20.0f), b = ReferenceSums(tile, o, 20.0f);
    EXPECT_EQ(a.skin_and, b.skin_and);
    EXPECT_EQ(a.skin_or, b.skin_or);
    EXPECT_EQ(a.rendered_skin, b.rendered_skin);
    EXPECT_EQ(a.rendered_edges, b.rendered_edges);
    EXPECT_EQ(a.edge_distance, b.edge_distance);
    // The same tile with only some rows drawn (at the edges, inside, none), saying so: the rows
    // it skips, and the one above them, must not change the sums.
    TileRows rows;
    rows.first = static_cast<int>(rng() % h);
    rows.last = trial % 5 == 0 ? rows.first - 1 : rows.first + static_cast<int>(rng() % (h - rows.first));
    std::vector<std::uint32_t> some = keys;
    for (int i = 0; i < w * h; ++i) {
      if (i / w < rows.first || i / w > rows.last) some[i] = kBackgroundKey;
    }
    const EdgeSkinSums c = CompareEdgeSkinTile({w, h, some, rows}, o, 20.0f);
    const EdgeSkinSums d = ReferenceSums({w, h, some, std::nullopt}, o, 20.0f);
    EXPECT_EQ(c.skin_and, d.skin_and) << trial;
    EXPECT_EQ(c.skin_or, d.skin_or) << trial;
    EXPECT_EQ(c.rendered_skin, d.rendered_skin) << trial;
    EXPECT_EQ(c.rendered_edges, d.rendered_edges) << trial;
    EXPECT_EQ(c.edge_distance, d.edge_distance) << trial;
  }
}

}  // namespace
}  // namespace mbtrack
