// Hand selection (observe/hand_selection.h) on synthetic person scenes (synth/sequence_synthesizer.h): the test
// lives in the io layer because it needs the synthesizer.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mbtrack/observe/hand_selection.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/synth/sequence_synthesizer.h"

namespace mbtrack {
namespace {

SkinDetectorOptions AllBlobs() {
  SkinDetectorOptions d;
  d.keep_largest_blob = false;
  d.dilation_radius_px = 0;
  return d;
}

struct Scored {
  double palm_error_mm = 1e9;
  double precision = 0;  // of the chosen mask, the hand's share
  SceneEntity majority = SceneEntity::kNothing;
  bool cut = false;
};

Scored Judge(const HandCandidate& c, const SynthFrame& f, std::span<const double> params) {
  Scored s;
  s.palm_error_mm = (c.palm_mm - Eigen::Vector3d(params[0], params[1], params[2])).norm();
  std::array<int, 256> count{};
  int n = 0, hand = 0;
  for (size_t i = 0; i < c.mask.pixels().size(); ++i) {
    if (!c.mask.pixels()[i]) continue;
    ++n;
    hand += f.hand_mask.pixels()[i] != 0;
    ++count[f.scene_labels.pixels()[i]];
  }
  s.precision = n > 0 ? static_cast<double>(hand) / n : 0;
  s.majority = static_cast<SceneEntity>(std::max_element(count.begin(), count.end()) - count.begin());
  s.cut = c.forearm_cut;
  return s;
}

// Twelve person scenes (Kinect v1 sensor, 0.5 to 1 m, hands in front of the body or beside the
// face): the hand's region is chosen every time, never the face, the forearm is cut and the
// palm estimate lies within ~20 mm of the true palm centre.
TEST(PersonSelection, HandChosenFaceRejectedForearmCut) {
  const SkinModel model = DefaultSkinModel();
  std::vector<double> errors;
  int cut = 0;
  for (std::uint64_t seed = 201; seed <= 212; ++seed) {
    SynthOptions o;
    o.seed = seed;
    o.frames = 1;
    o.threads = 1;
    o.scene = SynthScene::kPerson;
    o.distance_mm = 500 + 40.0 * static_cast<double>(seed - 200);
    o.ApplySensorPreset(SensorPreset::kKinect1);
    const SequenceSynthesizer synth(o);
    const SynthFrame f = synth.Render(0);
    const Image<std::uint8_t> skin = DetectSkin(model, f.rgb, AllBlobs());
    const std::vector<HandCandidate> c = SelectHandCandidates(f.depth_mm, &skin, synth.camera(), {});
    ASSERT_FALSE(c.empty()) << "seed " << seed;
    const Scored s = Judge(c[0], f, synth.params(0));
    EXPECT_EQ(s.majority, SceneEntity::kHand) << "seed " << seed << ": " << c[0].Describe();
    EXPECT_GT(s.precision, 0.8) << "seed " << seed << ": " << c[0].Describe();
    EXPECT_LT(s.palm_error_mm, 40) << "seed " << seed << ": " << c[0].Describe();
    for (const HandCandidate& other : c) {
      EXPECT_NE(Judge(other, f, synth.params(0)).majority, SceneEntity::kHead)
          << "seed " << seed << ": " << other.Describe();
    }
    errors.push_back(s.palm_error_mm);
    cut += s.cut;
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 20.0);  // median
  EXPECT_GE(cut, 10);  // the forearm is in view in every scene; a cut may be unneeded when short
}

// The same people with no hand shown (arms hanging at the sides, forearms partly in view at the
// bottom): only the face, neck, torso, arms and wall remain, and nothing is taken for a hand.
TEST(PersonSelection, NoHandInViewNoCandidate) {
  const SkinModel model = DefaultSkinModel();
  for (std::uint64_t seed = 201; seed <= 212; ++seed) {
    SynthOptions o;
    o.seed = seed;
    o.frames = 1;
    o.threads = 1;
    o.scene = SynthScene::kPerson;
    o.show_hands = false;
    o.distance_mm = 500 + 40.0 * static_cast<double>(seed - 200);
    o.ApplySensorPreset(SensorPreset::kKinect1);
    const SequenceSynthesizer synth(o);
    const SynthFrame f = synth.Render(0);
    for (std::uint8_t m : f.hand_mask.pixels()) ASSERT_EQ(m, 0);
    const Image<std::uint8_t> skin = DetectSkin(model, f.rgb, AllBlobs());
    const std::vector<HandCandidate> c = SelectHandCandidates(f.depth_mm, &skin, synth.camera(), {});
    EXPECT_TRUE(c.empty()) << "seed " << seed << ": " << (c.empty() ? "" : c[0].Describe());
  }
}

}  // namespace
}  // namespace mbtrack
