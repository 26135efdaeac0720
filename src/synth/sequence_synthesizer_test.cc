#include "mbtrack/synth/sequence_synthesizer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <vector>

#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/observe/skin_detector.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

SynthOptions Small(int frames) {
  SynthOptions o;
  o.frames = frames;
  o.threads = 1;
  return o;
}

std::string FileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Synth, SameSeedSameFilesWhateverTheThreads) {
  SynthOptions o = Small(4);
  o.depth_noise_mm = 3;
  o.skin_flip_pct = 2;
  const fs::path a = fs::temp_directory_path() / "mbtrack_synth_a";
  const fs::path b = fs::temp_directory_path() / "mbtrack_synth_b";
  fs::remove_all(a);
  fs::remove_all(b);
  WriteSynthSequence(a.string(), o);
  o.threads = 2;
  WriteSynthSequence(b.string(), o);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(FileBytes(e.path()), FileBytes(b / fs::relative(e.path(), a))) << e.path();
  }
  EXPECT_EQ(files, 1 + 3 * 4 + 1);  // camera, depth/color/mask per frame, ground truth
  // Another seed gives another sequence.
  o.seed = 2;
  WriteSynthSequence(b.string(), o);
  EXPECT_NE(FileBytes(a / "groundtruth.jsonl"), FileBytes(b / "groundtruth.jsonl"));
  // The folder reads back as a sequence with matching ground truth.
  const SequenceReader r = SequenceReader::Open(a.string(), SequenceFormat::kMbtrack);
  EXPECT_EQ(r.num_frames(), 4);
  EXPECT_TRUE(r.has_color());
  EXPECT_EQ(ReadPoseRecords(r.groundtruth_path()).size(), 4u);
  // A shorter sequence written over a longer one replaces it.
  o.frames = 2;
  WriteSynthSequence(a.string(), o);
  EXPECT_EQ(SequenceReader::Open(a.string(), SequenceFormat::kMbtrack).num_frames(), 2);
}

// FNV-1a over a frame's sensor depth (float bits), colour and mask.
std::uint64_t FrameHash(const SynthFrame& f) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto eat = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  };
  eat(f.depth_mm.pixels().data(), f.depth_mm.pixels().size() * sizeof(float));
  eat(f.rgb.pixels().data(), f.rgb.pixels().size() * sizeof(Rgb8));
  eat(f.hand_mask.pixels().data(), f.hand_mask.pixels().size());
  return h;
}

// The default sensor and scenes are what the project's recorded results were made with: new
// sensor presets and scenes must leave them bit for bit as they were. The hashes were taken
// before the presets existed (x86-64, this project's toolchain; another libm or compiler may
// legitimately differ: then regenerate them from a commit before the change). The batched
// primitive set-up (render/tile_renderer.cc, session 11) rounds differently: the two-hand and
// the clean cases were regenerated then; over 20 default frames it changed 40 of 6.1M colour
// pixels by one level and no depth or mask pixel (docs/performance.md).
TEST(Synth, DefaultOutputIsUnchanged) {
  struct Case {
    const char* name;
    SynthOptions options;
    std::uint64_t hash;
  };
  std::vector<Case> cases;
  SynthOptions one = Small(3);
  one.depth_noise_mm = 3;
  one.skin_flip_pct = 2;
  cases.push_back({"one hand, noise and flips", one, 0xefbd9364ea7c3028ULL});
  SynthOptions plain = Small(3);
  plain.distance_mm = 1200;
  plain.view_azimuth_deg = 30;
  cases.push_back({"one hand, 1.2 m, view 30", plain, 0x76498a35595607c2ULL});
  SynthOptions two = Small(3);
  two.hands = 2;
  two.motion = HandMotion::kInteraction;
  two.distance_mm = 600;
  cases.push_back({"two hands", two, 0x8790e0af64be24d6ULL});
  SynthOptions clean = Small(3);
  clean.DisableSensorEffects();
  clean.scene = SynthScene::kNone;
  clean.side = Side::kLeft;
  cases.push_back({"clean, no scene, left", clean, 0xbc73b15055fd94f5ULL});
  for (const Case& c : cases) {
    const SequenceSynthesizer synth(c.options);
    std::uint64_t h = 0;
    for (int i = 0; i < 3; ++i) h = h * 31 + FrameHash(synth.Render(i));
    EXPECT_EQ(h, c.hash) << c.name << ": got 0x" << std::hex << h;
  }
}

TEST(Synth, GroundTruthKeypointsProjectOntoTheRenderedHand) {
  for (HandMotion m : {HandMotion::kEveryday, HandMotion::kFingers}) {
    for (const char* view : {"0,0", "60,30"}) {
      SynthOptions o = Small(90);
      o.motion = m;
      o.view_azimuth_deg = view[0] == '6' ? 60 : 0;
      o.view_elevation_deg = view[0] == '6' ? 30 : 0;
      const SequenceSynthesizer synth(o);
      for (int i = 0; i < synth.num_frames(); i += 15) {
        const SynthFrame f = synth.Render(i);
        const auto keypoints = synth.model().Keypoints(synth.params(i));
        for (int k = 0; k < kHandKeypoints; ++k) {
          const Eigen::Vector2d uv = synth.camera().ProjectCam(keypoints[k]);
          const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
          ASSERT_TRUE(u >= 1 && v >= 1 && u < 639 && v < 479) << "keypoint out of view";
          bool on_hand = false;
          for (int dv = -1; dv <= 1; ++dv)
            for (int du = -1; du <= 1; ++du) on_hand |= f.hand_mask(u + du, v + dv) != 0;
          EXPECT_TRUE(on_hand) << HandMotionName(m) << " view " << view << " frame " << i << " keypoint " << k;
        }
        // The palm centre's depth is close to the rendered surface in front of it.
        const Eigen::Vector3d palm(synth.params(i)[0], synth.params(i)[1], synth.params(i)[2]);
        const Eigen::Vector2d c = synth.camera().ProjectCam(palm);
        const float z = f.clean_depth_mm(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
        EXPECT_GT(z, palm.z() - 60);
        EXPECT_LT(z, palm.z() + 1);
      }
    }
  }
}

TEST(Synth, MotionsAreSmoothAtRealisticSpeedsAndWithinBounds) {
  const Bounds bounds = HandModel::ParamBounds();
  for (HandMotion m : {HandMotion::kWaving, HandMotion::kPalmRotation, HandMotion::kFingers, HandMotion::kGrasp,
                       HandMotion::kEveryday}) {
    for (double distance : {500.0, 2500.0}) {
      SynthOptions o = Small(300);
      o.motion = m;
      o.distance_mm = distance;
      o.seed = 7;
      const auto params = SynthesizeMotion(o);
      const HandModel model;
      double max_step = 0, mean_z = 0;
      auto previous = model.Keypoints(params[0]);
      for (const auto& p : params) {
        for (int j = 7; j < kHandParams; ++j) {
          ASSERT_GE(p[j], bounds.lower[j] - 1e-12);
          ASSERT_LE(p[j], bounds.upper[j] + 1e-12);
        }
        const auto k = model.Keypoints(p);
        for (int i = 0; i < kHandKeypoints; ++i) max_step = std::max(max_step, (k[i] - previous[i]).norm());
        previous = k;
        mean_z += p[2] / params.size();
      }
      // 30 fps: 35 mm per frame is ~1 m/s, a brisk but everyday hand speed.
      EXPECT_LT(max_step, 35.0) << HandMotionName(m);
      EXPECT_GT(max_step, 1.0) << HandMotionName(m) << " does not move";
      EXPECT_NEAR(mean_z, distance, 60.0) << HandMotionName(m);
    }
  }
}

TEST(Synth, ViewPutsTheCameraOnTheSphereAroundTheHand) {
  SynthOptions o = Small(1);
  o.motion = HandMotion::kGrasp;
  o.distance_mm = 1000;
  const auto front = SynthesizeMotion(o)[0];
  o.view_azimuth_deg = 90;
  const auto side = SynthesizeMotion(o)[0];
  const Eigen::Vector3d pf(front[0], front[1], front[2]), ps(side[0], side[1], side[2]);
  // The palm keeps its distance from the camera, and the camera turned about the vertical.
  EXPECT_NEAR((pf - Eigen::Vector3d(0, 0, 1000)).norm(), (ps - Eigen::Vector3d(0, 0, 1000)).norm(), 1e-6);
  EXPECT_NEAR(pf.y(), ps.y(), 1e-6);
  const Eigen::Quaterniond qf(front[3], front[4], front[5], front[6]), qs(side[3], side[4], side[5], side[6]);
  EXPECT_NEAR(qf.angularDistance(qs), 3.14159265 / 2, 1e-6);
}

TEST(Synth, DepthNoiseHasTheRequestedStatistics) {
  SynthOptions o = Small(1);
  o.DisableSensorEffects();
  o.depth_noise_mm = 5;
  const SynthFrame f = SequenceSynthesizer(o).Render(0);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (size_t i = 0; i < f.depth_mm.pixels().size(); ++i) {
    if (f.clean_depth_mm.pixels()[i] <= 0) continue;
    const double r = f.depth_mm.pixels()[i] - f.clean_depth_mm.pixels()[i];
    sum += r;
    sum2 += r * r;
    ++n;
  }
  ASSERT_GT(n, 100000);  // wall, desk and hand
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(sd, 5.0, 0.05);
}

TEST(Synth, KinectQuantisationFollowsTheDisparityModel) {
  SynthOptions o = Small(1);
  o.DisableSensorEffects();
  o.disparity_step_px = 0.125;
  o.distance_mm = 1500;
  const SynthFrame f = SequenceSynthesizer(o).Render(0);
  const double fb = o.intrinsics.fx * o.baseline_mm;
  double max_step_seen = 0;
  for (size_t i = 0; i < f.depth_mm.pixels().size(); ++i) {
    const double z = f.clean_depth_mm.pixels()[i];
    if (z <= 0) continue;
    const double step = z * z * 0.125 / fb;  // ~2.9e-6 z^2
    const double err = std::abs(f.depth_mm.pixels()[i] - z);
    ASSERT_LE(err, 0.5 * step * 1.01 + 1e-3) << "z = " << z;
    max_step_seen = std::max(max_step_seen, err);
  }
  EXPECT_GT(max_step_seen, 1.0);  // at 1.5-2.2 m the steps are several mm
}

TEST(Synth, SensorLossesAreWhereAKinectLosesDepth) {
  SynthOptions o = Small(1);
  o.DisableSensorEffects();
  o.silhouette_band_px = 1;
  const SynthFrame band = SequenceSynthesizer(o).Render(0);
  const int w = band.depth_mm.width(), h = band.depth_mm.height();
  int lost_hand = 0, hand = 0;
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const float z = band.clean_depth_mm(x, y);
      if (z <= 0) continue;
      bool interior = true;
      for (auto [dx, dy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        const float zn = band.clean_depth_mm(x + dx, y + dy);
        interior &= zn > 0 && std::abs(zn - z) <= 30;
      }
      if (interior) {
        ASSERT_GT(band.depth_mm(x, y), 0.0f) << x << "," << y;
      }
      if (band.hand_mask(x, y)) {
        ++hand;
        lost_hand += band.depth_mm(x, y) == 0;
      }
    }
  }
  EXPECT_GT(lost_hand, 0.01 * hand);
  EXPECT_LT(lost_hand, 0.3 * hand);

  // Projector shadows fall on the wall to the left of the hand, never to its right.
  o.silhouette_band_px = 0;
  o.projector_shadows = true;
  const SynthFrame shadow = SequenceSynthesizer(o).Render(0);
  int shadowed = 0;
  for (int y = 0; y < h; ++y) {
    int rightmost_hand = -1;
    for (int x = 0; x < w; ++x)
      if (shadow.hand_mask(x, y)) rightmost_hand = x;
    for (int x = 0; x < w; ++x) {
      if (shadow.hand_mask(x, y) || shadow.clean_depth_mm(x, y) <= 0 || shadow.depth_mm(x, y) > 0) continue;
      ++shadowed;
      EXPECT_LT(x, rightmost_hand) << "shadow right of the hand at " << x << "," << y;
    }
  }
  EXPECT_GT(shadowed, 1000);

  // Random dropouts hit the requested fraction.
  o.projector_shadows = false;
  o.dropout_pct = 5;
  const SynthFrame drop = SequenceSynthesizer(o).Render(0);
  int valid = 0, dropped = 0;
  for (size_t i = 0; i < drop.depth_mm.pixels().size(); ++i) {
    if (drop.clean_depth_mm.pixels()[i] <= 0) continue;
    ++valid;
    dropped += drop.depth_mm.pixels()[i] == 0;
  }
  EXPECT_NEAR(100.0 * dropped / valid, 5.0, 0.3);
}

TEST(Synth, SensorPresetsSetTheSensorAlone) {
  SynthOptions o = Small(1);
  o.distance_mm = 800;
  o.ApplySensorPreset(SensorPreset::kKinect1);
  EXPECT_EQ(o.depth_noise_mm, 1.5);
  EXPECT_EQ(o.silhouette_band_px, 2);
  EXPECT_EQ(o.silhouette_drop_probability, 0.6);
  EXPECT_GT(o.grazing_angle_deg, 0);
  EXPECT_GT(o.holes_per_frame, 0);
  EXPECT_EQ(o.distance_mm, 800);  // not a sensor field
  EXPECT_TRUE(o.Validate().empty());
  // The default preset is the default sensor: the same frame, bit for bit.
  o.ApplySensorPreset(SensorPreset::kDefault);
  SynthOptions d = Small(1);
  d.distance_mm = 800;
  EXPECT_EQ(FrameHash(SequenceSynthesizer(o).Render(0)), FrameHash(SequenceSynthesizer(d).Render(0)));
  // Clean is the paper's clean setting: sensor depth = rendered depth.
  o.ApplySensorPreset(SensorPreset::kClean);
  const SynthFrame clean = SequenceSynthesizer(o).Render(0);
  for (size_t i = 0; i < clean.depth_mm.pixels().size(); ++i) {
    ASSERT_EQ(clean.depth_mm.pixels()[i], clean.clean_depth_mm.pixels()[i]);
  }
  EXPECT_EQ(ParseSensorPreset("kinect1"), SensorPreset::kKinect1);
  EXPECT_THROW(ParseSensorPreset("kinect2"), std::invalid_argument);
}

// Kinect v1 losses: a probabilistic silhouette band, grazing angles, holes.
TEST(Synth, Kinect1LosesDepthAlongSilhouettesAtGrazingAnglesAndInHoles) {
  SynthOptions o = Small(1);
  o.DisableSensorEffects();
  o.silhouette_band_px = 2;
  o.silhouette_drop_probability = 0.6;
  const SynthFrame f = SequenceSynthesizer(o).Render(0);
  const int w = f.depth_mm.width(), h = f.depth_mm.height();
  const auto is_edge = [&](int x, int y) {
    const float z = f.clean_depth_mm(x, y);
    if (z <= 0) return false;
    for (auto [dx, dy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      const float zn = f.clean_depth_mm(x + dx, y + dy);
      if (zn <= 0 || std::abs(zn - z) > 30) return true;
    }
    return false;
  };
  int band = 0, band_lost = 0, far_lost = 0;
  for (int y = 4; y + 4 < h; ++y) {  // is_edge reads a pixel's 4-neighbours, 3 px away at most
    for (int x = 4; x + 4 < w; ++x) {
      if (f.clean_depth_mm(x, y) <= 0) continue;
      int near_edge = 0;  // Chebyshev distance to the nearest edge pixel: 0, 1 or more
      bool on_edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near_edge += is_edge(x + dx, y + dy);
      on_edge = near_edge > 0;
      bool within3 = false;
      for (int dy = -3; dy <= 3 && !within3; ++dy)
        for (int dx = -3; dx <= 3 && !within3; ++dx) within3 = is_edge(x + dx, y + dy);
      const bool lost = f.depth_mm(x, y) == 0;
      if (on_edge) {
        ++band;
        band_lost += lost;
      } else if (!within3) {
        far_lost += lost;
      }
    }
  }
  ASSERT_GT(band, 2000);
  EXPECT_NEAR(static_cast<double>(band_lost) / band, 0.6, 0.03);
  EXPECT_EQ(far_lost, 0);

  // Grazing angles: the desk, seen ever more obliquely with distance, loses depth far away;
  // the wall, facing the camera, keeps it.
  o.silhouette_band_px = 0;
  o.grazing_angle_deg = 72;
  const SynthFrame g = SequenceSynthesizer(o).Render(0);
  int wall = 0, wall_lost = 0, graze_lost = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (g.clean_depth_mm(x, y) <= 0 || g.hand_mask(x, y)) continue;
      const bool lost = g.depth_mm(x, y) == 0;
      if (std::abs(g.clean_depth_mm(x, y) - 1200.0f) < 1 && std::abs(x - w / 2) < 100) {
        ++wall;
        wall_lost += lost;
      }
      graze_lost += lost;
    }
  }
  EXPECT_GT(wall, 1000);
  EXPECT_EQ(wall_lost, 0);
  EXPECT_GT(graze_lost, 500);

  // Holes: discs of missing depth, about holes_per_frame of them.
  o.grazing_angle_deg = 0;
  o.holes_per_frame = 20;
  o.scene = SynthScene::kWallAndDesk;
  int lost = 0;
  const SynthFrame hf = SequenceSynthesizer(o).Render(0);
  for (size_t p = 0; p < hf.depth_mm.pixels().size(); ++p) {
    lost += hf.clean_depth_mm.pixels()[p] > 0 && hf.depth_mm.pixels()[p] == 0;
  }
  // 20 discs of radius 1-4 px: 5 to 49 px each, mostly on the wall and desk.
  EXPECT_GT(lost, 100);
  EXPECT_LT(lost, 2000);
}

// A person facing the camera: face, neck, torso and forearm in view; the hand mask is the hand
// alone; the forearm meets the hand at the wrist; the face is 150-400 mm behind the hand or
// beside it at a similar depth; skin where there is skin, clothes are not.
TEST(SynthPerson, FaceTorsoAndForearmAroundTheHand) {
  const SkinModel model = DefaultSkinModel();
  int beside = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    SynthOptions o = Small(1);
    o.seed = seed;
    o.scene = SynthScene::kPerson;
    o.distance_mm = 500 + 40.0 * seed;
    const SequenceSynthesizer synth(o);
    const SynthFrame f = synth.Render(0);
    const PersonLayout& person = synth.person();
    ASSERT_EQ(person.forearm_dir.size(), 1u);
    beside += person.beside_face;
    const int w = f.rgb.width(), h = f.rgb.height();
    ASSERT_EQ(f.scene_labels.width(), w);
    std::array<int, 17> count{};
    int forearm_touching_hand = 0, skin_right = 0, skin_total = 0, cloth_skin = 0, cloth_total = 0;
    for (int y = 1; y + 1 < h; ++y) {
      for (int x = 1; x + 1 < w; ++x) {
        const auto e = static_cast<SceneEntity>(f.scene_labels(x, y));
        ++count[static_cast<int>(e)];
        ASSERT_EQ(f.hand_mask(x, y) != 0, e == SceneEntity::kHand) << x << "," << y;
        if (e == SceneEntity::kForearm &&
            (f.hand_mask(x - 1, y) || f.hand_mask(x + 1, y) || f.hand_mask(x, y - 1) || f.hand_mask(x, y + 1))) {
          ++forearm_touching_hand;
        }
        const bool skin = model.Probability(f.rgb(x, y)) > 0.5;
        if (e == SceneEntity::kHead || e == SceneEntity::kForearm || e == SceneEntity::kHand) {
          ++skin_total;
          skin_right += skin;
        } else if (e == SceneEntity::kTorso || e == SceneEntity::kSleeve) {  // dark brown hair is skin-like
          ++cloth_total;
          cloth_skin += skin;
        }
      }
    }
    EXPECT_GT(count[static_cast<int>(SceneEntity::kHead)], 400) << "seed " << seed;  // the hand may hide it
    EXPECT_GT(count[static_cast<int>(SceneEntity::kTorso)], 5000) << "seed " << seed;
    EXPECT_GT(count[static_cast<int>(SceneEntity::kForearm)], 2000) << "seed " << seed;
    EXPECT_GT(count[static_cast<int>(SceneEntity::kHand)], 3000) << "seed " << seed;
    EXPECT_GT(forearm_touching_hand, 10) << "seed " << seed;
    EXPECT_GT(skin_right, 0.97 * skin_total) << "seed " << seed;
    EXPECT_LT(cloth_skin, 0.01 * cloth_total) << "seed " << seed;
    // Where the face is relative to the hand.
    const std::span<const double> p = synth.params(0);
    const double face_front = person.head_mm.z() - person.head_radii_mm.z();
    if (person.beside_face) {
      EXPECT_NEAR(face_front - p[2], 20, 61) << "seed " << seed;
    } else {
      EXPECT_GE(face_front - p[2], 149) << "seed " << seed;
      EXPECT_LE(face_front - p[2], 401) << "seed " << seed;
    }
    // The forearm goes back towards the body.
    EXPECT_GT(person.forearm_dir[0].z(), 0.1) << "seed " << seed;
  }
  EXPECT_GT(beside, 0);
  EXPECT_LT(beside, 12);
}

TEST(SynthPerson, TwoHandsEachWithAForearmAndLabelsWritten) {
  SynthOptions o = Small(2);
  o.hands = 2;
  o.motion = HandMotion::kInteraction;
  o.scene = SynthScene::kPerson;
  o.distance_mm = 650;
  const SequenceSynthesizer synth(o);
  ASSERT_EQ(synth.person().forearm_dir.size(), 2u);
  const SynthFrame f = synth.Render(1);
  std::array<int, 17> count{};
  for (size_t i = 0; i < f.scene_labels.pixels().size(); ++i) {
    const auto e = static_cast<SceneEntity>(f.scene_labels.pixels()[i]);
    ++count[static_cast<int>(e)];
    ASSERT_EQ(f.hand_mask.pixels()[i], e == SceneEntity::kHand ? 1 : e == SceneEntity::kSecondHand ? 2 : 0);
  }
  EXPECT_GT(count[static_cast<int>(SceneEntity::kHand)], 2000);
  EXPECT_GT(count[static_cast<int>(SceneEntity::kSecondHand)], 2000);
  EXPECT_GT(count[static_cast<int>(SceneEntity::kForearm)], 4000);
  EXPECT_GT(count[static_cast<int>(SceneEntity::kHead)], 2000);
  // Written: label/ beside depth/, color/ and mask/; other scenes write no label/.
  const fs::path dir = fs::temp_directory_path() / ("mbtrack_synth_person_" + std::to_string(getpid()));
  fs::remove_all(dir);
  WriteSynthSequence(dir.string(), o);
  EXPECT_TRUE(fs::exists(dir / "label" / "000001.png"));
  o.scene = SynthScene::kWallAndDesk;
  WriteSynthSequence(dir.string(), o);
  EXPECT_FALSE(fs::exists(dir / "label" / "000001.png"));
  fs::remove_all(dir);
  EXPECT_EQ(ParseSynthScene("person"), SynthScene::kPerson);
  EXPECT_THROW(ParseSynthScene("beach"), std::invalid_argument);
}

// The default skin model finds the synthetic hand: the colour images are realistic enough.
TEST(Synth, DefaultSkinDetectorFindsTheHand) {
  SkinDetectorOptions d;
  d.dilation_radius_px = 0;
  const SkinModel model = DefaultSkinModel();
  for (SkinTone tone : {SkinTone::kLight, SkinTone::kMedium, SkinTone::kDark}) {
    for (double distance : {500.0, 1500.0}) {
      SynthOptions o = Small(60);
      o.skin_tone = tone;
      o.distance_mm = distance;
      const SequenceSynthesizer synth(o);
      for (int i = 0; i < 60; i += 20) {
        const SynthFrame f = synth.Render(i);
        const MaskAgreement a = CompareMasks(DetectSkin(model, f.rgb, d), f.hand_mask);
        EXPECT_GT(a.precision(), 0.9) << SkinToneName(tone) << " at " << distance << " frame " << i;
        EXPECT_GT(a.recall(), 0.9) << SkinToneName(tone) << " at " << distance << " frame " << i;
      }
    }
  }
}

TEST(Synth, SkinFlipsReachTheColourImage) {
  SynthOptions o = Small(1);
  o.skin_flip_pct = 10;
  o.color_noise = 0;
  const SynthFrame flipped = SequenceSynthesizer(o).Render(0);
  const SkinModel model = DefaultSkinModel();
  int hand = 0, hand_not_skin = 0, other = 0, other_skin = 0;
  for (int y = 0; y < flipped.rgb.height(); ++y) {
    for (int x = 0; x < flipped.rgb.width(); ++x) {
      const bool skin = model.Probability(flipped.rgb(x, y)) > 0.5;
      if (flipped.hand_mask(x, y)) {
        ++hand;
        hand_not_skin += !skin;
      } else {
        ++other;
        other_skin += skin;
      }
    }
  }
  EXPECT_NEAR(100.0 * hand_not_skin / hand, 10.0, 2.0);
  EXPECT_NEAR(100.0 * other_skin / other, 10.0, 1.0);
}

TEST(Synth, InvalidOptionsAreNamed) {
  auto message = [](auto change) {
    SynthOptions o;
    change(o);
    return o.Validate();
  };
  EXPECT_NE(message([](SynthOptions& o) { o.frames = 0; }).find("--frames"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.distance_mm = 100; }).find("--distance-mm"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.depth_noise_mm = -1; }).find("--depth-noise-mm"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.skin_flip_pct = 101; }).find("--skin-flip-pct"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.view_elevation_deg = 90; }).find("--view"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.distance_mm = std::nan(""); }).find("--distance-mm"), std::string::npos);
  EXPECT_TRUE(SynthOptions().Validate().empty());
  SynthOptions none = Small(1);
  none.frames = -1;
  EXPECT_THROW(SequenceSynthesizer{none}, std::invalid_argument);
  EXPECT_THROW(ParseHandMotion("juggling"), std::invalid_argument);
  EXPECT_EQ(ParseHandMotion("palm_rotation"), HandMotion::kPalmRotation);
  EXPECT_EQ(ParseSkinTone("dark"), SkinTone::kDark);
  EXPECT_THROW(ParseSkinTone("green"), std::invalid_argument);
  // Hand counts and motions that do not go together.
  EXPECT_NE(message([](SynthOptions& o) { o.hands = 3; }).find("--hands must be 1 or 2"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.motion = HandMotion::kClasping; }).find("--hands 2"), std::string::npos);
  EXPECT_NE(message([](SynthOptions& o) { o.hands = 2; }).find("--motion everyday moves one hand"), std::string::npos);
  SynthOptions two;
  two.hands = 2;
  two.motion = DefaultMotion(2);
  EXPECT_TRUE(two.Validate().empty());
  EXPECT_EQ(DefaultMotion(1), HandMotion::kEveryday);
  EXPECT_EQ(ParseHandMotion("interleaved_fingers"), HandMotion::kInterleaved);
  EXPECT_TRUE(IsTwoHandMotion(HandMotion::kInteraction));
  EXPECT_FALSE(IsTwoHandMotion(HandMotion::kGrasp));
}

// ---------------------------------------------------------------------------------------------
// Two hands.

constexpr HandMotion kPairMotions[] = {HandMotion::kCrossing,    HandMotion::kOneInFront, HandMotion::kClasping,
                                       HandMotion::kInterleaved, HandMotion::kPalmTouch,  HandMotion::kInteraction};

SynthOptions SmallPair(int frames, HandMotion motion) {
  SynthOptions o = Small(frames);
  o.hands = 2;
  o.motion = motion;
  return o;
}

std::array<HandKinematics, 2> PairKinematics(std::span<const double> p) {
  std::array<HandKinematics, 2> k;
  HandModel(HandSpec::Default(), Side::kLeft).Compute(p.subspan(0, kHandParams), &k[0]);
  HandModel(HandSpec::Default(), Side::kRight).Compute(p.subspan(kHandParams, kHandParams), &k[1]);
  return k;
}

// The smallest gap between the two hands' collision spheres (negative: overlap), mm.
double MinGapMm(const std::array<HandKinematics, 2>& k) {
  double gap = 1e300;
  for (const Sphere& a : k[0].collision_spheres)
    for (const Sphere& b : k[1].collision_spheres)
      gap = std::min(gap, (a.centre - b.centre).norm() - a.radius - b.radius);
  return gap;
}

TEST(SynthTwoHands, GroundTruthHoldsEachHandsModelKeypoints) {
  SynthOptions o = SmallPair(3, HandMotion::kInteraction);
  o.threads = 2;
  const fs::path a = fs::temp_directory_path() / ("mbtrack_synth2_" + std::to_string(::getpid()));
  fs::remove_all(a);
  WriteSynthSequence(a.string(), o);
  const SequenceSynthesizer synth(o);
  ASSERT_EQ(synth.num_hands(), 2);
  EXPECT_EQ(synth.model(0).side(), Side::kLeft);
  EXPECT_EQ(synth.model(1).side(), Side::kRight);
  const std::vector<PoseRecord> records = ReadPoseRecords((a / "groundtruth.jsonl").string());
  ASSERT_EQ(records.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(records[i].hands.size(), 2u);
    ASSERT_EQ(synth.params(i).size(), 2u * kHandParams);
    for (int h = 0; h < 2; ++h) {
      const HandPoseRecord& r = records[i].hands[h];
      EXPECT_EQ(r.side, h == 0 ? Side::kLeft : Side::kRight);
      const auto params = synth.params(i).subspan(h * kHandParams, kHandParams);
      const auto truth = HandModel(HandSpec::Default(), r.side).Keypoints(params);
      for (int k = 0; k < kHandKeypoints; ++k) EXPECT_LT((r.keypoints_mm[k] - truth[k]).norm(), 1e-3);
      ASSERT_EQ(r.params.size(), static_cast<size_t>(kHandParams));
      for (int j = 0; j < kHandParams; ++j) EXPECT_NEAR(r.params[j], params[j], 1e-6);
    }
  }
  // Same seed, one thread: the same files.
  const fs::path b = a.string() + "_1";
  fs::remove_all(b);
  o.threads = 1;
  WriteSynthSequence(b.string(), o);
  for (const char* f : {"groundtruth.jsonl", "depth/000002.png", "color/000001.png", "mask/000000.png"}) {
    EXPECT_EQ(FileBytes(a / f), FileBytes(b / f)) << f;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

// The natural layout: palms to the camera, fingers up, the right hand on the image's left, thumbs
// pointing inwards.
TEST(SynthTwoHands, StartSideBySideFacingTheCamera) {
  const auto p = SynthesizeMotion(SmallPair(1, HandMotion::kCrossing))[0];
  const HandModel left(HandSpec::Default(), Side::kLeft), right(HandSpec::Default(), Side::kRight);
  const auto kl = left.Keypoints(std::span(p).subspan(0, kHandParams));
  const auto kr = right.Keypoints(std::span(p).subspan(kHandParams, kHandParams));
  EXPECT_GT(p[0], 60.0);                   // left palm on the image's right
  EXPECT_LT(p[kHandParams], -60.0);        // right palm on the left
  EXPECT_LT(kl[4].x(), kl[0].x());         // left thumb tip inwards (-x)
  EXPECT_GT(kr[4].x(), kr[0].x());         // right thumb tip inwards (+x)
  EXPECT_LT(kl[12].y(), kl[0].y() - 100);  // fingers up
  EXPECT_LT(kr[12].y(), kr[0].y() - 100);
}

TEST(SynthTwoHands, MotionsAreSmoothBarelyInterpenetratingAndTouchWhenTheyShould) {
  const Bounds bounds = HandModel::ParamBounds();
  for (HandMotion m : kPairMotions) {
    for (double distance : {600.0, 2500.0}) {
      SynthOptions o = SmallPair(m == HandMotion::kInteraction ? 400 : 160, m);
      o.distance_mm = distance;
      o.seed = 11;
      const auto params = SynthesizeMotion(o);
      double max_step = 0, max_pen = 0, mean_z = 0;
      int touching = 0;
      std::array<HandKinematics, 2> previous = PairKinematics(params[0]);
      for (const auto& p : params) {
        ASSERT_EQ(p.size(), 2u * kHandParams);
        for (int h = 0; h < 2; ++h) {
          for (int j = 7; j < kHandParams; ++j) {
            ASSERT_GE(p[h * kHandParams + j], bounds.lower[j] - 1e-12);
            ASSERT_LE(p[h * kHandParams + j], bounds.upper[j] + 1e-12);
          }
          mean_z += p[h * kHandParams + 2] / (2.0 * params.size());
        }
        const auto k = PairKinematics(p);
        for (int h = 0; h < 2; ++h)
          for (int i = 0; i < kHandKeypoints; ++i)
            max_step = std::max(max_step, (k[h].keypoints[i] - previous[h].keypoints[i]).norm());
        previous = k;
        max_pen = std::max(max_pen, HandInterpenetrationMm(k[0].collision_spheres, k[1].collision_spheres));
        touching += MinGapMm(k) < 1.0;
      }
      const std::string name = HandMotionName(m);
      EXPECT_LE(max_pen, kSynthInterpenetrationToleranceMm + 1e-9) << name;
      // ~1.6 m/s at 30 fps: fingertips closing on the other hand, where the push-apart moves them
      // faster than the motion alone.
      EXPECT_LT(max_step, 55.0) << name;
      EXPECT_GT(max_step, 1.0) << name;
      EXPECT_NEAR(mean_z, distance, 60.0) << name;
      const double touching_pct = 100.0 * touching / params.size();
      if (m == HandMotion::kClasping || m == HandMotion::kInterleaved || m == HandMotion::kPalmTouch) {
        EXPECT_GT(touching_pct, 25.0) << name << " at " << distance;  // in contact while held
      }
      if (m == HandMotion::kOneInFront) {
        EXPECT_EQ(touching, 0) << name;
      }
    }
  }
}

// Pixels each hand would cover on its own in frame i (no other hand in front).
std::array<int, 2> UnoccludedPixels(const SequenceSynthesizer& synth, int i) {
  std::array<int, 2> n{};
  const Intrinsics& k = synth.camera().intrinsics;
  std::vector<std::uint32_t> keys(static_cast<size_t>(k.width) * k.height);
  for (int h = 0; h < 2; ++h) {
    std::array<Primitive, kHandPrimitives> prims;
    HandDecoder(synth.model(h)).Decode(synth.params(i).subspan(h * kHandParams, kHandParams), prims);
    RenderTile(prims, synth.camera(), keys);
    for (std::uint32_t key : keys) n[h] += key != kBackgroundKey;
  }
  return n;
}

TEST(SynthTwoHands, BothHandsVisibleAndOccludingEachOther) {
  for (HandMotion m : {HandMotion::kOneInFront, HandMotion::kCrossing, HandMotion::kClasping}) {
    SynthOptions o = SmallPair(120, m);
    o.scene = SynthScene::kNone;
    o.distance_mm = 600;
    const SequenceSynthesizer synth(o);
    int both = 0, frames = 0, hidden = 0;
    for (int i = 0; i < synth.num_frames(); i += 4, ++frames) {
      const SynthFrame f = synth.Render(i);
      std::array<int, 2> visible{};
      for (std::uint8_t v : f.hand_mask.pixels()) {
        if (v) ++visible[v - 1];
      }
      const std::array<int, 2> alone = UnoccludedPixels(synth, i);
      for (int h = 0; h < 2; ++h) ASSERT_LE(visible[h], alone[h]) << HandMotionName(m) << " frame " << i;
      both += visible[0] > 1000 && visible[1] > 1000;
      hidden += std::min(1.0 * visible[0] / alone[0], 1.0 * visible[1] / alone[1]) < 0.5;
    }
    EXPECT_GT(both, 0.8 * frames) << HandMotionName(m);
    if (m == HandMotion::kOneInFront) {
      EXPECT_GT(hidden, 0.2 * frames);  // most of the back hand hidden
    }
    if (m == HandMotion::kCrossing) {
      EXPECT_GT(hidden, 0);
    }
  }
}

}  // namespace
}  // namespace mbtrack
