#include "mbtrack/objective/depth_skin_objective.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mbtrack/core/parallel.h"
#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

// The Dice denominator (AND + OR) on hand-made sums: equal maps score 0, disjoint maps 1.
TEST(SkinTerm, IsOneMinusDiceWithTheAndPlusOrDenominator) {
  TileSums s;
  s.skin_and_matched = 30;  // |A and B|
  s.skin_or_matched = 50;   // |A or B|: |A| + |B| = 80
  EXPECT_NEAR(SkinTerm(s, 0), 1 - 60.0 / 80.0, 1e-15);
  s.skin_and_matched = s.skin_or_matched = 40;
  EXPECT_NEAR(SkinTerm(s, 0), 0.0, 1e-15);
  s.skin_and_matched = 0;
  EXPECT_NEAR(SkinTerm(s, 0), 1.0, 1e-15);
  s.depth_diff_mm = 125;
  EXPECT_NEAR(DepthTerm(s, 0), 125.0 / 40.0, 1e-15);
  EXPECT_NEAR(SkinTerm(TileSums{}, 1e-6), 1.0, 1e-12);  // empty maps stay finite
}

struct Scene {
  std::shared_ptr<HandDecoder> decoder = std::make_shared<HandDecoder>(HandModel());
  std::vector<Camera> views;
  std::vector<ObservationTile> observations;
  std::vector<double> params;  // n x 27
};

// Two views of a random hand; candidates are random poses nearby (the first is the truth).
Scene MakeScene(int n) {
  Scene s;
  Rng rng(21);
  const auto truth = RandomHandPose(rng, {0, 0, 650});
  std::vector<Primitive> prims(kHandPrimitives);
  s.decoder->Decode(truth, prims);
  for (int v = 0; v < 2; ++v) {
    Camera cam;
    if (v == 1) {
      cam.cam_from_world = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(300, 0, 0);
    }
    double box[4];
    EXPECT_TRUE(ProjectedBox(prims, cam, box));
    const Camera tile_cam = ZoomToRoi(cam, SquareRoiAround(box[0], box[1], box[2], box[3], 0.1), 48, 48);
    const RenderedImages img = RenderImages(prims, tile_cam);
    s.views.push_back(tile_cam);
    s.observations.push_back(ObservationTile::FromImages(img.depth_mm, img.labels));
  }
  for (int i = 0; i < n; ++i) {
    auto p = i == 0 ? truth : RandomHandPose(rng, {rng.Normal(0, 15), rng.Normal(0, 15), 650});
    s.params.insert(s.params.end(), p.begin(), p.end());
  }
  return s;
}

// Eq. 1-2: E = sum over views of (depth term + lambda * skin term) + lambda_k * penalty, with
// the terms computed independently from the evaluator's sums, for several weights.
TEST(DepthSkinObjective, CombinesTheTermsAsEquationsOneAndTwo) {
  const int n = 12;
  Scene s = MakeScene(n);
  ThreadTeam team(2);
  HypothesisEvaluator evaluator(s.decoder, &team);
  evaluator.SetObservations(s.views, s.observations);
  std::vector<TileSums> sums(n * 2);
  evaluator.ComputeSums(s.params, sums);
  const HandModel model;
  const auto penalty = [&model](std::span<const double> p, std::span<const Sphere>) {
    return AdjacentFingerPenalty(model, p);
  };
  for (const auto& [lambda, lambda_k] :
       {std::pair{20.0, 10.0}, std::pair{0.0, 10.0}, std::pair{20.0, 0.0}, std::pair{3.5, 250.0}}) {
    DepthSkinObjectiveOptions o;
    o.lambda = lambda;
    o.lambda_k = lambda_k;
    DepthSkinObjective objective(s.decoder, &team, o, penalty);
    objective.SetObservations(s.views, s.observations);
    std::vector<DepthSkinTerms> terms(n);
    objective.EvaluateTerms(s.params, terms);
    std::vector<double> scores(n);
    objective.Evaluate(s.params, scores);
    int with_penalty = 0;
    for (int i = 0; i < n; ++i) {
      double depth = 0, skin = 0;
      for (int v = 0; v < 2; ++v) {
        depth += DepthTerm(sums[2 * i + v], o.epsilon);
        skin += SkinTerm(sums[2 * i + v], o.epsilon);
      }
      const double kc =
          AdjacentFingerPenalty(model, std::span<const double>(s.params).subspan(i * kHandParams, kHandParams));
      with_penalty += kc > 0;
      EXPECT_NEAR(terms[i].depth, depth, 1e-9 * (1 + depth));
      EXPECT_NEAR(terms[i].skin, skin, 1e-12);
      EXPECT_DOUBLE_EQ(terms[i].penalty, kc);
      const double e = depth + lambda * skin + lambda_k * kc;
      EXPECT_NEAR(terms[i].total, e, 1e-9 * (1 + e)) << "lambda " << lambda << " lambda_k " << lambda_k;
      EXPECT_EQ(scores[i], terms[i].total);
    }
    EXPECT_GT(with_penalty, 0) << "no candidate exercises the penalty";
  }
}

// Attachment C's E = P + lambda_k' (lambda' depth + skin) with lambda' = 0.05, lambda_k' = 2 is
// 0.1 x attachment B's E (lambda 20, lambda_k 10): both rank candidates identically.
TEST(DepthSkinObjective, AttachmentCWeightsAreATenthOfAttachmentB) {
  const int n = 8;
  Scene s = MakeScene(n);
  ThreadTeam team(1);
  const HandModel model;
  DepthSkinObjective b(s.decoder, &team, {}, [&model](std::span<const double> p, std::span<const Sphere>) {
    return AdjacentFingerPenalty(model, p);
  });
  b.SetObservations(s.views, s.observations);
  std::vector<DepthSkinTerms> terms(n);
  b.EvaluateTerms(s.params, terms);
  for (const DepthSkinTerms& t : terms) {
    const double c = t.penalty + 2 * (0.05 * t.depth + t.skin);
    EXPECT_NEAR(c, 0.1 * t.total, 1e-9 * (1 + t.total));
  }
  EXPECT_NEAR(terms[0].depth, 0.0, 1e-3);  // the first candidate is the truth
}

}  // namespace
}  // namespace mbtrack
