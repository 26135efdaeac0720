#include "mbtrack/model/keypoint_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mbtrack/core/random.h"
#include "mbtrack/model/hand_pose_sampling.h"

namespace mbtrack {
namespace {

// A random pose with every angle in the middle 60% of its range (moderate flexions).
std::array<double, kHandParams> ModeratePose(Rng& rng) {
  std::array<double, kHandParams> p =
      RandomHandPose(rng, Eigen::Vector3d(rng.Uniform(-100, 100), rng.Uniform(-100, 100), rng.Uniform(400, 800)));
  const Bounds b = HandModel::ParamBounds();
  for (int i = 7; i < kHandParams; ++i) {
    const double span = b.upper[i] - b.lower[i];
    p[i] = rng.Uniform(b.lower[i] + 0.2 * span, b.upper[i] - 0.2 * span);
  }
  return p;
}

TEST(FitHandToKeypoints, RecoversRandomPoses) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandModel model(HandSpec::Default(), side);
    Rng rng(side == Side::kRight ? 101 : 202);
    double worst_mean = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const auto truth = ModeratePose(rng);
      const auto keypoints = model.Keypoints(truth);
      const KeypointFit fit = FitHandToKeypoints(model, keypoints);
      worst_mean = std::max(worst_mean, fit.mean_error_mm);
      EXPECT_LT(fit.mean_error_mm, 1.0) << "trial " << trial << " max " << fit.max_error_mm;
      const Eigen::Vector4d q(fit.params[3], fit.params[4], fit.params[5], fit.params[6]);
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
      const Bounds b = HandModel::ParamBounds();
      for (int i = 7; i < kHandParams; ++i) {
        EXPECT_GE(fit.params[i], b.lower[i]);
        EXPECT_LE(fit.params[i], b.upper[i]);
      }
    }
    std::printf("[ keypoint fit ] %s hand, 20 random poses: worst mean error %.4f mm\n", SideName(side), worst_mean);
  }
}

TEST(FitHandToKeypoints, IsDeterministicAndRejectsBadInput) {
  const HandModel model;
  Rng rng(7);
  const auto keypoints = model.Keypoints(ModeratePose(rng));
  const KeypointFit a = FitHandToKeypoints(model, keypoints);
  const KeypointFit b = FitHandToKeypoints(model, keypoints);
  EXPECT_EQ(a.params, b.params);
  auto bad = keypoints;
  bad[3].x() = std::nan("");
  EXPECT_THROW(FitHandToKeypoints(model, bad), std::invalid_argument);
  KeypointFitOptions o;
  o.max_iterations = 0;
  EXPECT_FALSE(o.Validate().empty());
  EXPECT_THROW(FitHandToKeypoints(model, keypoints, o), std::invalid_argument);
}

// The first "keypoints_mm" list of a JSON-lines file (the model layer has no JSON library).
bool FirstKeypoints(const std::string& path, std::array<Eigen::Vector3d, kHandKeypoints>* out) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  size_t pos = line.find("\"keypoints_mm\"");
  if (pos == std::string::npos) return false;
  const char* c = line.c_str() + pos + 14;
  for (int i = 0; i < kHandKeypoints; ++i) {
    for (int k = 0; k < 3; ++k) {
      while (*c != '\0' && !(std::isdigit(static_cast<unsigned char>(*c)) || *c == '-' || *c == '.')) ++c;
      char* end = nullptr;
      (*out)[i][k] = std::strtod(c, &end);
      if (end == c) return false;
      c = end;
    }
  }
  return true;
}

TEST(FitHandToKeypoints, CapturedHandsOfTheRealData) {
  const std::string root = std::string(MBTRACK_SOURCE_DIR) + "/../shared/realdata/hand-object/";
  int found = 0;
  for (const char* seq : {"19", "21"}) {
    const std::string path = root + seq + "/groundtruth.jsonl";
    if (!std::filesystem::exists(path)) continue;
    std::array<Eigen::Vector3d, kHandKeypoints> keypoints;
    ASSERT_TRUE(FirstKeypoints(path, &keypoints)) << path;
    ++found;
    const KeypointFit fit = FitHandToKeypoints(HandModel(), keypoints);
    std::printf(
        "[ keypoint fit ] hand-object/%s frame 0: keypoints 2-20 mean %.2f mm, max %.2f mm; "
        "all 21 mean %.2f mm; %d iterations\n",
        seq, fit.mean_error_mm, fit.max_error_mm, fit.mean_error_all_mm, fit.iterations);
    EXPECT_LT(fit.mean_error_mm, 6.0) << seq;  // measured 3.8 (19) and 3.4 mm (21)
  }
  if (found == 0) GTEST_SKIP() << "no real data under " << root;
}

}  // namespace
}  // namespace mbtrack
