#include "mbtrack/physics/ball_synth.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mbtrack {
namespace {

TEST(BallSynth, SameSeedSameSceneAndEveryThrowBounces) {
  BallSynthOptions o;
  o.noise_m = 0.03;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    o.seed = seed;
    const BallSynthScene a = SynthesizeBallScene(o);
    const BallSynthScene b = SynthesizeBallScene(o);
    EXPECT_EQ(a.observations3d.positions_m, b.observations3d.positions_m);
    EXPECT_FALSE(a.truth_trajectory.bounces.empty()) << seed;
    EXPECT_EQ(a.truth.Validate(), "");
    EXPECT_EQ(a.observations3d.Validate(), "");
    ASSERT_EQ(a.observations2d.size(), a.cameras.size());
    for (const BallObservations2d& obs : a.observations2d) EXPECT_EQ(obs.Validate(), "");
  }
}

TEST(BallSynth, NoiseHasTheRequestedSpread) {
  BallSynthOptions o;
  o.seed = 11;
  const BallSynthScene clean = SynthesizeBallScene(o);
  o.noise_m = 0.05;
  const BallSynthScene noisy = SynthesizeBallScene(o);
  ASSERT_EQ(clean.observations3d.times_s, noisy.observations3d.times_s);
  double sum2 = 0;
  const size_t n = clean.observations3d.times_s.size();
  for (size_t i = 0; i < n; ++i) {
    sum2 += (noisy.observations3d.positions_m[i] - clean.observations3d.positions_m[i]).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * n)), 0.05, 0.005);
}

TEST(BallSynth, OcclusionRemovesTheWindowOnly) {
  BallSynthOptions o;
  o.seed = 2;
  o.noise_m = 0.01;
  const BallSynthScene full = SynthesizeBallScene(o);
  o.occlusion_s = std::make_pair(1.0, 2.0);
  const BallSynthScene occluded = SynthesizeBallScene(o);
  size_t kept = 0;
  for (size_t i = 0; i < full.observations3d.times_s.size(); ++i) {
    const double t = full.observations3d.times_s[i];
    if (t >= 1.0 && t <= 2.0) continue;
    ASSERT_LT(kept, occluded.observations3d.times_s.size());
    EXPECT_EQ(occluded.observations3d.times_s[kept], t);
    EXPECT_EQ(occluded.observations3d.positions_m[kept], full.observations3d.positions_m[i]);
    ++kept;
  }
  EXPECT_EQ(kept, occluded.observations3d.times_s.size());
  for (const BallObservations2d& obs : occluded.observations2d) {
    for (double t : obs.times_s) EXPECT_FALSE(t >= 1.0 && t <= 2.0);
  }
}

TEST(BallSynth, CamerasSeeTheTableAndAreOutOfPhase) {
  const std::vector<BallCamera> cams = DefaultBallCameras(100.0);
  ASSERT_EQ(cams.size(), 4u);
  for (size_t c = 0; c < cams.size(); ++c) {
    EXPECT_EQ(cams[c].Validate(), "");
    const Eigen::Vector2d centre = cams[c].camera.Project(Eigen::Vector3d(0, 0, 0.15));
    EXPECT_NEAR(centre.x(), 639.5, 1e-9);
    EXPECT_NEAR(centre.y(), 479.5, 1e-9);
    // Up in the world is up in the image.
    EXPECT_LT(cams[c].camera.Project(Eigen::Vector3d(0, 0, 0.5)).y(), centre.y());
    EXPECT_DOUBLE_EQ(cams[c].FrameTime(1) - cams[c].FrameTime(0), 0.01);
  }
  EXPECT_DOUBLE_EQ(cams[1].phase_s, 0.0025);
}

TEST(BallSynth, InvalidOptionsAreNamed) {
  BallSynthOptions o;
  o.duration_s = -1;
  EXPECT_NE(o.Validate().find("duration_s"), std::string::npos);
  o = {};
  o.occlusion_s = std::make_pair(2.0, 1.0);
  EXPECT_NE(o.Validate().find("occlusion"), std::string::npos);
  EXPECT_THROW(SynthesizeBallScene(o), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
