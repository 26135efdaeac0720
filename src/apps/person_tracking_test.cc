// The whole chain on a person facing the camera (face, neck, torso, the arm with its skin-
// coloured forearm): skin detection, hand selection, the tracker's start and the forearm cut.
// Before selection the largest skin region (the face, or the forearm) was taken for the hand.
#include <gtest/gtest.h>

#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/observe/skin_model.h"
#include "mbtrack/synth/sequence_synthesizer.h"
#include "mbtrack/track/hand_mode.h"

namespace mbtrack {
namespace {

TEST(PersonScene, TheTrackerStartsOnTheHandNotTheFaceAndKeepsIt) {
  for (std::uint64_t seed : {1, 3}) {
    SynthOptions o;
    o.scene = SynthScene::kPerson;
    o.frames = 8;
    o.seed = seed;
    o.threads = 2;
    const SequenceSynthesizer synth(o);
    Tracker tracker(std::make_unique<HandMode>(synth.camera(), synth.model(), HandTrackerOptions{}, 2));
    SkinDetectorOptions skin;  // the raw mask, as the track command passes it
    skin.keep_largest_blob = false;
    skin.dilation_radius_px = 0;
    int verified = 0;
    double worst = 0;
    for (int i = 0; i < synth.num_frames(); ++i) {
      const SynthFrame f = synth.Render(i);
      const TrackResult r = tracker.Track(DepthFrame(f.depth_mm, DetectSkin(DefaultSkinModel(), f.rgb, skin)));
      ASSERT_TRUE(r.has_pose()) << "seed " << seed << " frame " << i;
      const auto truth = synth.model().Keypoints(synth.params(i));
      double error = 0;
      for (int k = 2; k < kHandKeypoints; ++k) error += (r.parts[0].keypoints_mm[k] - truth[k]).norm();
      error /= kHandKeypoints - 2;
      worst = std::max(worst, error);
      verified += r.status != TrackStatus::kLost;
    }
    std::printf("seed %d: worst frame %.1f mm, %d of %d frames verified\n", static_cast<int>(seed), worst, verified,
                synth.num_frames());
    EXPECT_LT(worst, 20.0) << "seed " << seed;  // the face is 150-400 mm away from the hand
    EXPECT_GE(verified, synth.num_frames() - 2) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mbtrack
