#include "mbtrack/eval/object_evaluation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(*rng), n(*rng), n(*rng), n(*rng));
  return q.normalized().toRotationMatrix();
}

ObjectPoseRecord Object(const std::string& type, const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
                        std::vector<double> size) {
  ObjectPoseRecord o;
  o.type = type;
  o.name = "thing";
  o.world_from_object.linear() = r;
  o.world_from_object.translation() = t;
  o.size_mm = std::move(size);
  return o;
}

// The 24 proper signed axis permutations as matrices P (R * P relabels R's axes).
std::vector<Eigen::Matrix3d> ProperPermutationMatrices() {
  std::vector<Eigen::Matrix3d> out;
  std::array<int, 3> axis = {0, 1, 2};
  do {
    for (int s = 0; s < 8; ++s) {
      Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
      for (int j = 0; j < 3; ++j) p(axis[j], j) = (s >> j) & 1 ? -1 : 1;
      if (p.determinant() > 0) out.push_back(p);
    }
  } while (std::next_permutation(axis.begin(), axis.end()));
  return out;
}

// The truth's solid described with relabelled axes: estimate axis i = truth axis j (signed)
// where P(i, j) = ±1, so the estimate's size i is the truth's size j.
ObjectPoseRecord Relabelled(const ObjectPoseRecord& truth, const Eigen::Matrix3d& p) {
  ObjectPoseRecord e = truth;
  e.world_from_object.linear() = truth.world_from_object.rotation() * p.transpose();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (p(i, j) != 0) e.size_mm[i] = truth.size_mm[j];
    }
  }
  return e;
}

TEST(CompareObject, RelabelledBoxesAndEllipsoidsScoreZero) {
  std::mt19937 rng(11);
  const auto perms = ProperPermutationMatrices();
  ASSERT_EQ(perms.size(), 24u);
  for (const char* type : {"cuboid", "ellipsoid"}) {
    for (int trial = 0; trial < 5; ++trial) {
      const ObjectPoseRecord truth = Object(type, RandomRotation(&rng), Eigen::Vector3d(10, -20, 500), {30, 50, 80});
      for (const Eigen::Matrix3d& p : perms) {
        const ObjectError e = CompareObject(Relabelled(truth, p), truth);
        EXPECT_TRUE(e.type_matches);
        EXPECT_NEAR(e.position_mm, 0, 1e-9);
        EXPECT_NEAR(e.orientation_deg, 0, 1e-4) << type;
        EXPECT_NEAR(e.size_mm, 0, 1e-12) << type;
        ASSERT_EQ(e.estimated_size_mm.size(), 3u);
        EXPECT_EQ(e.estimated_size_mm, truth.size_mm);
      }
    }
  }
}

TEST(CompareObject, TenDegreesAboutADistinctAxisScoresTen) {
  std::mt19937 rng(12);
  const auto perms = ProperPermutationMatrices();
  for (const char* type : {"cuboid", "ellipsoid"}) {
    for (int axis = 0; axis < 3; ++axis) {
      const ObjectPoseRecord truth = Object(type, RandomRotation(&rng), Eigen::Vector3d::Zero(), {30, 50, 80});
      ObjectPoseRecord turned = truth;
      turned.world_from_object.linear() = truth.world_from_object.rotation() *
                                          Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      turned.world_from_object.translation() = Eigen::Vector3d(3, 4, 0);
      // Also with the axes relabelled: still the same 10°.
      const ObjectError e = CompareObject(Relabelled(turned, perms[(axis * 7 + 5) % 24]), truth);
      EXPECT_NEAR(e.orientation_deg, 10, 1e-6) << type << " axis " << axis;
      EXPECT_NEAR(e.position_mm, 5, 1e-9);
      EXPECT_NEAR(e.size_mm, 0, 1e-12);
    }
  }
}

TEST(CompareObject, ATurnWithoutRelabelledSizesIsAnError) {
  // Turning a box by 90° about z without swapping its x and y edges makes a different solid.
  std::mt19937 rng(18);
  ObjectPoseRecord truth = Object("cuboid", RandomRotation(&rng), Eigen::Vector3d::Zero(), {30, 50, 80});
  ObjectPoseRecord e = truth;
  e.world_from_object.linear() =
      truth.world_from_object.rotation() * Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(CompareObject(e, truth).orientation_deg, 90, 1e-6);
  e.type = truth.type = "ellipsoid";
  EXPECT_NEAR(CompareObject(e, truth).orientation_deg, 90, 1e-6);
}

TEST(CompareObject, SizeErrorUsesTheMatchedAxes) {
  std::mt19937 rng(13);
  const ObjectPoseRecord truth = Object("cuboid", RandomRotation(&rng), Eigen::Vector3d::Zero(), {30, 50, 80});
  ObjectPoseRecord e = truth;
  e.size_mm = {33, 50, 74};  // 3 and 6 mm off
  const ObjectError err = CompareObject(Relabelled(e, ProperPermutationMatrices()[9]), truth);
  EXPECT_NEAR(err.size_mm, 3.0, 1e-12);
  EXPECT_NEAR(err.orientation_deg, 0, 1e-4);
  EXPECT_EQ(err.estimated_size_mm, (std::vector<double>{33, 50, 74}));
}

TEST(CompareObject, SphereHasNoOrientationError) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 10; ++trial) {
    const ObjectPoseRecord truth = Object("ellipsoid", RandomRotation(&rng), Eigen::Vector3d::Zero(), {21, 21, 21});
    const ObjectPoseRecord estimate =
        Object("ellipsoid", RandomRotation(&rng), Eigen::Vector3d::Zero(), {21.1, 20.9, 21.15});
    const ObjectError e = CompareObject(estimate, truth);
    EXPECT_EQ(e.orientation_deg, 0);
    EXPECT_NEAR(e.size_mm, (0.1 + 0.1 + 0.15) / 3, 1e-12);
  }
}

TEST(CompareObject, CubeUsesAll24Symmetries) {
  std::mt19937 rng(15);
  const auto perms = ProperPermutationMatrices();
  for (int trial = 0; trial < 24; ++trial) {
    const ObjectPoseRecord truth = Object("cuboid", RandomRotation(&rng), Eigen::Vector3d::Zero(), {53, 53, 53});
    ObjectPoseRecord estimate = truth;
    const Eigen::Vector3d axis = RandomRotation(&rng).col(0);
    estimate.world_from_object.linear() =
        truth.world_from_object.rotation() * perms[trial] * Eigen::AngleAxisd(10 * kDeg, axis).toRotationMatrix();
    EXPECT_NEAR(CompareObject(estimate, truth).orientation_deg, 10, 1e-6);
    estimate.world_from_object.linear() = truth.world_from_object.rotation() * perms[trial];
    EXPECT_NEAR(CompareObject(estimate, truth).orientation_deg, 0, 1e-4);
  }
}

TEST(CompareObject, SpheroidAndCylinderIgnoreTheSpinAboutTheirAxis) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d r = RandomRotation(&rng);
    // Spheroid with the distinct axis y.
    const ObjectPoseRecord spheroid = Object("ellipsoid", r, Eigen::Vector3d::Zero(), {20, 40, 20});
    ObjectPoseRecord e = spheroid;
    e.world_from_object.linear() = r * Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_NEAR(CompareObject(e, spheroid).orientation_deg, 0, 1e-4);
    e.world_from_object.linear() = r * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(CompareObject(e, spheroid).orientation_deg, 0, 1e-4);  // flipped
    e.world_from_object.linear() = r * Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_NEAR(CompareObject(e, spheroid).orientation_deg, 10, 1e-6);

    const ObjectPoseRecord cylinder = Object("cylinder", r, Eigen::Vector3d::Zero(), {30, 100});
    ObjectPoseRecord c = cylinder;
    c.size_mm = {32, 96};
    c.world_from_object.linear() = r * Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ObjectError ce = CompareObject(c, cylinder);
    EXPECT_NEAR(ce.orientation_deg, 0, 1e-4);  // spun
    EXPECT_NEAR(ce.size_mm, 3, 1e-12);
    c.world_from_object.linear() = r * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_NEAR(CompareObject(c, cylinder).orientation_deg, 0, 1e-4);  // flipped
    c.world_from_object.linear() = r * Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(CompareObject(c, cylinder).orientation_deg, 10, 1e-6);
  }
}

TEST(CompareObject, TypeMismatchAndBadSizes) {
  const ObjectPoseRecord box = Object("cuboid", Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), {1, 2, 3});
  ObjectPoseRecord ball = box;
  ball.type = "ellipsoid";
  const ObjectError e = CompareObject(ball, box);
  EXPECT_FALSE(e.type_matches);
  EXPECT_TRUE(std::isnan(e.position_mm) && std::isnan(e.orientation_deg) && std::isnan(e.size_mm));
  ObjectPoseRecord flat = box;
  flat.size_mm = {1, 2};
  EXPECT_THROW(CompareObject(flat, box), std::invalid_argument);
  ObjectPoseRecord mesh = box;
  mesh.type = "mesh";
  const ObjectError m = CompareObject(mesh, mesh);
  EXPECT_TRUE(m.type_matches);
  EXPECT_EQ(m.position_mm, 0);
  EXPECT_TRUE(std::isnan(m.orientation_deg));
}

PoseRecord Frame(int frame, std::vector<ObjectPoseRecord> objects, std::string status = "") {
  PoseRecord r;
  r.frame = frame;
  r.objects = std::move(objects);
  r.status = std::move(status);
  return r;
}

TEST(EvaluateObjects, MeansFailuresAndReport) {
  std::mt19937 rng(17);
  std::vector<PoseRecord> truth, estimates;
  for (int f = 0; f < 6; ++f) {
    const ObjectPoseRecord t = Object("cuboid", RandomRotation(&rng), Eigen::Vector3d(f, 0, 500), {40, 60, 80});
    truth.push_back(Frame(f, {t}));
    ObjectPoseRecord e = t;
    e.world_from_object.translation() += Eigen::Vector3d(0, 2, 0);
    e.size_mm = {42, 60, 80};
    if (f == 4) e.type = "ellipsoid";  // misclassified
    if (f == 1) continue;              // missing
    estimates.push_back(Frame(f, {Relabelled(e, ProperPermutationMatrices()[f])}, f == 2 ? "lost" : "tracking"));
  }
  const ObjectEvaluationSummary s = EvaluateObjects(estimates, truth);
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.frames_failed, 2);
  EXPECT_EQ(s.compared, 4);
  EXPECT_EQ(s.type_matches, 3);
  EXPECT_NEAR(s.position_mean_mm, 2, 1e-9);
  EXPECT_NEAR(s.worst_position_mm, 2, 1e-9);
  EXPECT_NEAR(s.orientation_mean_deg, 0, 1e-4);
  EXPECT_NEAR(s.size_mean_mm, 2.0 / 3, 1e-9);
  ASSERT_EQ(s.mean_estimated_size_mm.size(), 3u);
  EXPECT_NEAR(s.mean_estimated_size_mm[0], 42, 1e-9);
  EXPECT_NEAR(s.mean_true_size_mm[2], 80, 1e-9);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].estimated_type_counts.at("cuboid"), 3);
  EXPECT_EQ(s.objects[0].estimated_type_counts.at("ellipsoid"), 1);
  const std::string report = s.Report();
  EXPECT_NE(report.find("\nobject_position_error_mm: 2.00\n"), std::string::npos) << report;
  EXPECT_NE(report.find("\nobject_orientation_error_deg: 0.00\n"), std::string::npos) << report;
  EXPECT_NE(report.find("\nobject_size_error_mm: 0.67"), std::string::npos) << report;
  EXPECT_NE(report.find("object0_estimated_types: cuboid=3 ellipsoid=1"), std::string::npos) << report;
  EXPECT_NE(report.find("object0_mean_estimated_size_mm: [42.00, 60.00, 80.00]"), std::string::npos) << report;
  EXPECT_THROW(EvaluateObjects(estimates, {Frame(0, {})}), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
