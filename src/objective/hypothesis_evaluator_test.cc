#include "mbtrack/objective/hypothesis_evaluator.h"

#include <gtest/gtest.h>

#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

struct Scene {
  std::vector<Camera> views;
  std::vector<ObservationTile> observations;
  std::vector<double> params;  // n x 27
};

// Two views of a random hand, observed as its own rendering; hypotheses are random poses nearby.
Scene MakeScene(const HandDecoder& decoder, int n, int tile) {
  Rng rng(4);
  Scene s;
  const auto truth = RandomHandPose(rng, {20, -10, 700});
  std::vector<Primitive> prims(kHandPrimitives);
  decoder.Decode(truth, prims);
  for (int v = 0; v < 2; ++v) {
    Camera cam;
    if (v == 1) {  // a second camera 400 mm to the side, looking at the hand
      cam.cam_from_world = Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-400, 0, 0);
    }
    double box[4];
    EXPECT_TRUE(ProjectedBox(prims, cam, box));
    const Camera tile_cam = ZoomToRoi(cam, SquareRoiAround(box[0], box[1], box[2], box[3], 0.1), tile, tile);
    const RenderedImages img = RenderImages(prims, tile_cam);
    s.views.push_back(tile_cam);
    s.observations.push_back(ObservationTile::FromImages(img.depth_mm, img.labels));
  }
  for (int i = 0; i < n; ++i) {
    auto p = RandomHandPose(rng, {20 + rng.Normal(0, 10), -10 + rng.Normal(0, 10), 700});
    if (i == 0) p = truth;
    s.params.insert(s.params.end(), p.begin(), p.end());
  }
  return s;
}

TEST(HypothesisEvaluator, TruthScoresZeroAndOthersWorse) {
  auto decoder = std::make_shared<HandDecoder>(HandModel());
  ThreadTeam team(2);
  HypothesisEvaluator eval(decoder, &team);
  Scene s = MakeScene(*decoder, 16, 48);
  eval.SetObservations(s.views, s.observations);
  std::vector<TileSums> sums(16 * 2);
  eval.ComputeSums(s.params, sums);
  for (int v = 0; v < 2; ++v) EXPECT_NEAR(DepthTerm(sums[v]), 0.0, 1e-3);
  for (int i = 1; i < 16; ++i) EXPECT_GT(DepthTerm(sums[2 * i]), 1.0);
}

TEST(HypothesisEvaluator, TilesAndSumsAreBitIdenticalForOneAndTwoThreads) {
  auto decoder = std::make_shared<HandDecoder>(HandModel());
  Scene s = MakeScene(*decoder, 37, 64);
  std::vector<std::vector<std::uint32_t>> tiles(2);
  std::vector<std::vector<TileSums>> sums(2, std::vector<TileSums>(37 * 2));
  for (int t = 0; t < 2; ++t) {
    ThreadTeam team(t + 1);
    HypothesisEvaluator eval(decoder, &team);
    eval.SetObservations(s.views, s.observations);
    eval.ComputeSums(s.params, sums[t]);
    BatchRenderer renderer(decoder, &team);
    renderer.RenderToBuffer(s.params, s.views, &tiles[t]);
  }
  EXPECT_EQ(tiles[0], tiles[1]);
  for (size_t i = 0; i < sums[0].size(); ++i) {
    EXPECT_EQ(sums[0][i].depth_diff_mm, sums[1][i].depth_diff_mm);
    EXPECT_EQ(sums[0][i].skin_or_matched, sums[1][i].skin_or_matched);
    EXPECT_EQ(sums[0][i].skin_and_matched, sums[1][i].skin_and_matched);
  }
}

TEST(HypothesisEvaluator, RejectsMismatchedObservations) {
  auto decoder = std::make_shared<HandDecoder>(HandModel());
  ThreadTeam team(1);
  HypothesisEvaluator eval(decoder, &team);
  Scene s = MakeScene(*decoder, 1, 32);
  s.views[1].intrinsics.width = 31;
  EXPECT_THROW(eval.SetObservations(s.views, s.observations), std::invalid_argument);
  EXPECT_THROW(eval.SetObservations({}, {}), std::invalid_argument);
  EXPECT_THROW(HypothesisEvaluator(decoder, &team, {50, 40}), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
