#include "mbtrack/model/hand_model.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <numbers>
#include <set>

#include "mbtrack/model/composite_decoder.h"
#include "mbtrack/model/hand_pose_sampling.h"
#include "mbtrack/model/object_model.h"
#include "mbtrack_testing/matchers.h"

namespace mbtrack {
namespace {

using testing::NearInf;

std::array<double, kHandParams> IdentityPose() {
  std::array<double, kHandParams> p{};
  p[kHandQuaternion] = 1.0;
  return p;
}

TEST(HandModel, CountsMatchThePaper) {
  HandModel model;
  HandKinematics k;
  model.Compute(IdentityPose(), &k);
  EXPECT_EQ(k.primitives.size(), 37u);
  EXPECT_EQ(k.collision_spheres.size(), 25u);
  EXPECT_EQ(HandModel::ParamBounds().dim(), 27);
  EXPECT_EQ(HandModel::ParamNames().size(), 27u);
  int spheres = 0, cones = 0, ellipsoids = 0;
  for (const Primitive& p : k.primitives) {
    if (p.kind == PrimitiveKind::kCone) {
      ++cones;
      continue;
    }
    const Eigen::Vector3d axes = Eigen::JacobiSVD<Eigen::Matrix3d>(p.world_from_unit.linear()).singularValues();
    (axes.maxCoeff() - axes.minCoeff() < 1e-9 ? spheres : ellipsoids)++;
  }
  // Palm cylinder + 4 fingers x 3 cones + thumb 2 cones; palm caps + thumb metacarpal.
  EXPECT_EQ(cones, 1 + 12 + 2);
  EXPECT_EQ(spheres, 16 + 3);
  EXPECT_EQ(ellipsoids, 3);
}

TEST(HandModel, ZeroAnglesGiveTheSpecGeometry) {
  const HandSpec spec = HandSpec::Default();
  HandModel model(spec);
  auto p = IdentityPose();
  p[0] = 10;
  p[1] = -20;
  p[2] = 500;
  // Undo rest spread of the index finger: then its joints lie straight along +y.
  p[DigitParam(1)] = -spec.digits[1].rest_abduction_rad;
  const auto kp = model.Keypoints(p);
  const Eigen::Vector3d origin(10, -20, 500);
  EXPECT_TRUE(NearInf(kp[0], origin + Eigen::Vector3d(0, -48, 0), 1e-9));  // wrist
  const auto& index = spec.digits[1];
  Eigen::Vector3d joint = origin + index.base_mm;
  EXPECT_TRUE(NearInf(kp[5], joint, 1e-9));
  for (int k = 0; k < 3; ++k) {
    joint += Eigen::Vector3d(0, index.lengths_mm[k], 0);
    EXPECT_TRUE(NearInf(kp[6 + k], joint, 1e-9)) << "index joint " << k + 1;
  }
}

TEST(HandModel, FlexionBendsTowardsThePalm) {
  HandModel model;
  auto p = IdentityPose();
  p[DigitParam(2) + 1] = std::numbers::pi / 2;  // middle MCP flexed 90 degrees
  const auto kp = model.Keypoints(p);
  // The proximal phalanx now points along +z (palmar) from the MCP joint.
  const Eigen::Vector3d dir = (kp[10] - kp[9]).normalized();
  EXPECT_TRUE(NearInf(dir, Eigen::Vector3d(0, 0, 1), 1e-9));
  // Positive abduction moves the index tip towards the thumb (+x).
  auto q = IdentityPose();
  q[DigitParam(1)] = 0.2;
  EXPECT_GT(model.Keypoints(q)[8].x(), model.Keypoints(IdentityPose())[8].x());
}

TEST(HandModel, BoneLengthsAreConstantUnderRandomPoses) {
  HandModel model;
  const auto ref = model.Keypoints(IdentityPose());
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const auto p = RandomHandPose(rng, {rng.Uniform(-300, 300), rng.Uniform(-300, 300), 800});
    const auto kp = model.Keypoints(p);
    for (int d = 0; d < kNumDigits; ++d) {
      for (int k = 0; k < 3; ++k) {
        const int a = 1 + 4 * d + k;
        EXPECT_NEAR((kp[a + 1] - kp[a]).norm(), (ref[a + 1] - ref[a]).norm(), 1e-9);
      }
      // The base joints are rigid with the palm (and the wrist).
      EXPECT_NEAR((kp[1 + 4 * d] - kp[0]).norm(), (ref[1 + 4 * d] - ref[0]).norm(), 1e-9);
    }
  }
}

// The partial variants (the decoder's and the collision penalties' inner loops) compute the
// same numbers as Compute, bit for bit, for both sides and random poses and sizes.
TEST(HandModel, PrimitivesAndSpheresAloneAreBitIdenticalToCompute) {
  Rng rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    HandSpec spec = HandSpec::Default();
    spec.scale = rng.Uniform(0.8, 1.2);
    const HandModel model(spec, trial % 2 ? Side::kLeft : Side::kRight);
    const auto p = RandomHandPose(rng, {rng.Uniform(-300, 300), rng.Uniform(-300, 300), rng.Uniform(300, 1500)});
    HandKinematics k;
    model.Compute(p, &k);
    std::vector<Primitive> prims(kHandPrimitives);
    model.ComputePrimitives(p, prims);
    for (int i = 0; i < kHandPrimitives; ++i) {
      EXPECT_EQ(prims[i].kind, k.primitives[i].kind);
      EXPECT_EQ(prims[i].label, k.primitives[i].label);
      EXPECT_EQ(prims[i].taper, k.primitives[i].taper);
      EXPECT_TRUE(prims[i].world_from_unit.matrix() == k.primitives[i].world_from_unit.matrix()) << "primitive " << i;
    }
    const CollisionSpheres spheres = model.ComputeCollisionSpheres(p);
    for (int i = 0; i < kHandCollisionSpheres; ++i) {
      EXPECT_TRUE(spheres[i].centre == k.collision_spheres[i].centre) << "sphere " << i;
      EXPECT_EQ(spheres[i].radius, k.collision_spheres[i].radius);
    }
  }
  std::vector<Primitive> too_few(kHandPrimitives - 1);
  EXPECT_THROW(HandModel().ComputePrimitives(IdentityPose(), too_few), std::invalid_argument);
}

// A composite decoder's spheres are its hands' collision spheres in child order (an object has
// none), from the same kinematics as its primitives: bit-identical to Compute's.
TEST(HandModel, CompositeDecodesTheHandsCollisionSpheres) {
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  const CompositeDecoder decoder({std::make_shared<HandDecoder>(left),
                                  std::make_shared<ObjectDecoder>(ObjectShape::kCuboid),
                                  std::make_shared<HandDecoder>(right)});
  ASSERT_EQ(decoder.num_spheres(), 2 * kHandCollisionSpheres);
  EXPECT_EQ(decoder.sphere_offset(2), kHandCollisionSpheres);
  Rng rng(3);
  const auto pl = RandomHandPose(rng, {-60, 0, 600}), pr = RandomHandPose(rng, {60, 0, 600});
  std::vector<double> params(pl.begin(), pl.end());
  params.insert(params.end(), {0, 0, 600, 1, 0, 0, 0, 40, 40, 40});
  params.insert(params.end(), pr.begin(), pr.end());
  std::vector<Primitive> prims(decoder.num_primitives()), plain(decoder.num_primitives());
  std::vector<Sphere> spheres(decoder.num_spheres());
  decoder.DecodeWithSpheres(params, prims, spheres);
  decoder.Decode(params, plain);
  for (size_t i = 0; i < prims.size(); ++i) {
    EXPECT_TRUE(prims[i].world_from_unit.matrix() == plain[i].world_from_unit.matrix());
    EXPECT_EQ(prims[i].label, plain[i].label);
  }
  HandKinematics kl, kr;
  left.Compute(pl, &kl);
  right.Compute(pr, &kr);
  for (int i = 0; i < kHandCollisionSpheres; ++i) {
    EXPECT_TRUE(spheres[i].centre == kl.collision_spheres[i].centre &&
                spheres[i].radius == kl.collision_spheres[i].radius);
    const Sphere& s = spheres[kHandCollisionSpheres + i];
    EXPECT_TRUE(s.centre == kr.collision_spheres[i].centre && s.radius == kr.collision_spheres[i].radius);
  }
  std::vector<Sphere> too_few(kHandCollisionSpheres);
  EXPECT_THROW(decoder.DecodeWithSpheres(params, prims, too_few), std::invalid_argument);
}

TEST(HandModel, QuaternionIsNormalised) {
  HandModel model;
  Rng rng(3);
  auto p = RandomHandPose(rng, {0, 0, 600});
  auto scaled = p;
  for (int i = 0; i < 4; ++i) scaled[kHandQuaternion + i] *= 0.37;
  const auto a = model.Keypoints(p), b = model.Keypoints(scaled);
  for (int i = 0; i < kHandKeypoints; ++i) EXPECT_TRUE(NearInf(a[i], b[i], 1e-9));
  // A zero quaternion (a search can propose one) means identity, not NaN.
  auto zero = p;
  for (int i = 0; i < 4; ++i) zero[kHandQuaternion + i] = 0;
  for (const auto& k : model.Keypoints(zero)) EXPECT_TRUE(k.allFinite());
}

TEST(HandModel, BoundsFollowTheTable) {
  const Bounds b = HandModel::ParamBounds();
  EXPECT_TRUE(b.Validate().empty());
  for (int d = 0; d < kNumDigits; ++d) {
    for (int a = 0; a < 4; ++a) {
      EXPECT_NEAR(b.lower[DigitParam(d) + a], kHandAngleBoundsDeg[d][a][0] * std::numbers::pi / 180, 1e-12);
      EXPECT_NEAR(b.upper[DigitParam(d) + a], kHandAngleBoundsDeg[d][a][1] * std::numbers::pi / 180, 1e-12);
    }
  }
  Rng rng(5);
  for (int t = 0; t < 100; ++t) {
    const auto p = RandomHandPose(rng, {0, 0, 500});
    for (int i = 0; i < kHandParams; ++i) {
      EXPECT_GE(p[i], b.lower[i]);
      EXPECT_LE(p[i], b.upper[i]);
    }
  }
}

TEST(HandModel, LeftHandIsTheMirrorImage) {
  HandModel right(HandSpec::Default(), Side::kRight), left(HandSpec::Default(), Side::kLeft);
  Rng rng(11);
  auto p = RandomHandPose(rng, {0, 0, 0});
  // With identity orientation and the origin at the palm centre, mirroring is x -> -x.
  p[kHandQuaternion] = 1;
  p[kHandQuaternion + 1] = p[kHandQuaternion + 2] = p[kHandQuaternion + 3] = 0;
  const auto r = right.Keypoints(p), l = left.Keypoints(p);
  for (int i = 0; i < kHandKeypoints; ++i) {
    EXPECT_TRUE(NearInf(l[i], Eigen::Vector3d(-r[i].x(), r[i].y(), r[i].z()), 1e-9));
  }
}

TEST(HandModel, ScaleMultipliesAllLengths) {
  HandSpec big = HandSpec::Default();
  big.scale = 1.2;
  HandModel a, b(big);
  const auto ka = a.Keypoints(IdentityPose()), kb = b.Keypoints(IdentityPose());
  for (int i = 0; i < kHandKeypoints; ++i) EXPECT_TRUE(NearInf(kb[i], 1.2 * ka[i], 1e-9));
}

TEST(HandSpec, InvalidSpecsAreRejectedWithAMessage) {
  HandSpec s = HandSpec::Default();
  s.digits[2].lengths_mm[1] = -3;
  EXPECT_NE(s.Validate().find("middle"), std::string::npos);
  EXPECT_THROW(HandModel{s}, std::invalid_argument);
  s = HandSpec::Default();
  s.scale = std::nan("");
  EXPECT_FALSE(s.Validate().empty());
}

TEST(CompositeDecoder, TwoHandsDecodeLikeTwoSingleHands) {
  auto right = std::make_shared<HandDecoder>(HandModel(HandSpec::Default(), Side::kRight));
  auto left = std::make_shared<HandDecoder>(HandModel(HandSpec::Default(), Side::kLeft));
  CompositeDecoder both({left, right});
  EXPECT_EQ(both.num_params(), 54);
  EXPECT_EQ(both.num_primitives(), 74);
  Rng rng(2);
  const auto pl = RandomHandPose(rng, {-100, 0, 600}), pr = RandomHandPose(rng, {100, 0, 600});
  std::vector<double> params(pl.begin(), pl.end());
  params.insert(params.end(), pr.begin(), pr.end());
  std::vector<Primitive> prims(74), single(37);
  both.Decode(params, prims);
  right->Decode(pr, single);
  std::set<int> labels;
  for (int i = 0; i < 37; ++i) {
    EXPECT_TRUE(prims[37 + i].world_from_unit.isApprox(single[i].world_from_unit, 1e-12));
  }
  for (const Primitive& p : prims) labels.insert(p.label);
  EXPECT_EQ(labels.size(), 74u);  // labels stay unique
  const auto infos = both.Labels();
  ASSERT_EQ(infos.size(), 74u);
  EXPECT_EQ(infos[0].entity, "left_hand");
  EXPECT_EQ(infos[40].entity, "right_hand");
}

TEST(CompositeDecoder, HandAndObjectKeepTheObjectNonSkin) {
  auto hand = std::make_shared<HandDecoder>(HandModel());
  auto cyl = std::make_shared<ObjectDecoder>(ObjectShape::kCylinder);
  CompositeDecoder scene({hand, cyl});
  EXPECT_EQ(scene.num_params(), 27 + 7 + 2);
  EXPECT_EQ(scene.num_primitives(), 38);
  const auto labels = scene.Labels();
  EXPECT_TRUE(labels[0].skin());
  EXPECT_FALSE(labels.back().skin());
  const Bounds b = scene.ParamBounds();
  EXPECT_TRUE(b.Validate().empty());
  EXPECT_EQ(b.lower[34], 5.0);
}

TEST(ObjectDecoder, CuboidMapsTheUnitCubeToItsEdges) {
  ObjectDecoder box(ObjectShape::kCuboid);
  const std::vector<double> p = {1, 2, 3, 1, 0, 0, 0, 40, 60, 80};
  Primitive out[1];
  box.Decode(p, out);
  EXPECT_EQ(out[0].kind, PrimitiveKind::kBox);
  EXPECT_TRUE(NearInf(out[0].world_from_unit * Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(21, 32, 43), 1e-12));
}

}  // namespace
}  // namespace mbtrack
