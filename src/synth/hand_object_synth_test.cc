#include "mbtrack/synth/hand_object_synth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mbtrack/io/image_io.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/observe/skin_detector.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("mbtrack_hos_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

HandObjectSynthOptions Small(ObjectShape shape) {
  HandObjectSynthOptions o;
  o.shape = shape;
  o.frames = 12;
  o.views = 4;
  o.width = 320;
  o.height = 240;
  o.focal_px = 262.5;
  return o;
}

TEST(HandObjectSynth, OptionsValidation) {
  HandObjectSynthOptions o;
  EXPECT_EQ(o.Validate(), "");
  EXPECT_EQ(o.EffectiveSize(), (std::vector<double>{60, 80, 100}));
  o.shape = ObjectShape::kCylinder;
  EXPECT_EQ(o.EffectiveSize(), (std::vector<double>{35, 120}));
  o.size_mm = {30, 40, 50};
  EXPECT_NE(o.Validate().find("cylinder"), std::string::npos) << o.Validate();
  o = HandObjectSynthOptions();
  o.size_mm = {60, 80, 2};
  EXPECT_NE(o.Validate().find("size"), std::string::npos);
  o = HandObjectSynthOptions();
  o.views = 0;
  EXPECT_NE(o.Validate().find("views"), std::string::npos);
  o = HandObjectSynthOptions();
  o.frames = 0;
  EXPECT_NE(o.Validate().find("frames"), std::string::npos);
  o = HandObjectSynthOptions();
  o.ring_radius_mm = 10;
  EXPECT_NE(o.Validate().find("ring_radius_mm"), std::string::npos);
  o = HandObjectSynthOptions();
  o.focal_px = -1;
  EXPECT_NE(o.Validate().find("focal_px"), std::string::npos);
  EXPECT_THROW(SynthesizeHandObjectScene(o), std::invalid_argument);
  EXPECT_EQ(ParseObjectShape("ellipsoid"), ObjectShape::kEllipsoid);
  EXPECT_THROW(ParseObjectShape("sphere"), std::invalid_argument);
}

TEST(HandObjectSynth, RingCamerasLookAtTheObject) {
  HandObjectSynthOptions o;
  const HandObjectScene s = SynthesizeHandObjectScene(o);
  ASSERT_EQ(s.rig.size(), 8);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : s.object_params) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= static_cast<double>(s.object_params.size());
  std::vector<Eigen::Vector3d> centres;
  for (const Camera& c : s.rig.cameras) {
    const Eigen::Vector3d m = c.cam_from_world * mean;
    EXPECT_NEAR(m.x(), 0, 1e-6);
    EXPECT_NEAR(m.y(), 0, 1e-6);
    EXPECT_NEAR(m.z(), 600, 1e-6);
    const Eigen::Vector3d centre = c.cam_from_world.inverse().translation();
    EXPECT_NEAR(mean.y() - centre.y(), 300, 1e-6);  // 30 degrees above
    // Image up is world up (-y): the camera's y axis has no sideways part.
    EXPECT_NEAR((c.cam_from_world.linear().transpose() * Eigen::Vector3d::UnitX()).y(), 0, 1e-9);
    centres.push_back(centre - mean);
  }
  // Views 0 and 1 opposite, 0 and 2 at 90 degrees; view 2 (azimuth 90) on the +x side.
  EXPECT_NEAR(centres[0].x(), -centres[1].x(), 1e-6);
  EXPECT_NEAR(centres[0].z(), -centres[1].z(), 1e-6);
  EXPECT_NEAR(centres[0].x() * centres[2].x() + centres[0].z() * centres[2].z(), 0, 1e-6);
  EXPECT_LT(centres[0].z(), -500);
  EXPECT_GT(centres[2].x(), 500);
}

TEST(HandObjectSynth, NoInterpenetrationAndBoundedMotion) {
  for (ObjectShape shape : {ObjectShape::kCuboid, ObjectShape::kEllipsoid, ObjectShape::kCylinder}) {
    HandObjectSynthOptions o;
    o.shape = shape;
    o.frames = 100;
    const HandObjectScene s = SynthesizeHandObjectScene(o);
    const HandModel model;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int f = 0; f < o.frames; ++f) {
      EXPECT_EQ(HandObjectPenetrationMm(model, s.hand_params[f], shape, s.object_params[f]), 0.0)
          << ObjectShapeName(shape) << " frame " << f;
      mean += Eigen::Vector3d(s.object_params[f][0], s.object_params[f][1], s.object_params[f][2]);
    }
    mean /= o.frames;
    // The object moves within 60 mm of (0, 0, 500); the hand holds it: palm within 120 mm.
    for (int f = 0; f < o.frames; ++f) {
      const Eigen::Vector3d c(s.object_params[f][0], s.object_params[f][1], s.object_params[f][2]);
      EXPECT_LE((c - Eigen::Vector3d(0, 0, 500)).norm(), 60.0 + 1e-9);
      const Eigen::Vector3d palm(s.hand_params[f][0], s.hand_params[f][1], s.hand_params[f][2]);
      EXPECT_LT((palm - c).norm(), 120.0);
    }
    // Fingers are flexed around the object: the mean finger flexion is clearly above the open pose.
    double flexion = 0;
    for (int d = 1; d < kNumDigits; ++d)
      flexion += s.hand_params[0][DigitParam(d) + 1] + s.hand_params[0][DigitParam(d) + 2];
    EXPECT_GT(flexion / 8, 0.3) << ObjectShapeName(shape);
  }
}

TEST(HandObjectSynth, WritesTheLayoutDeterministically) {
  const std::string a = FreshDir("a"), b = FreshDir("b"), c = FreshDir("c");
  HandObjectSynthOptions o = Small(ObjectShape::kCylinder);
  const HandObjectSynthSummary sa = WriteHandObjectSequence(a, o);
  WriteHandObjectSequence(b, o);
  o.seed = 2;
  WriteHandObjectSequence(c, o);
  EXPECT_NE(sa.Report().find("12 frames x 4 views"), std::string::npos) << sa.Report();
  for (const std::string file : {"cameras.json", "groundtruth.jsonl", "meta.json", "view3/color/000011.png",
                                 "view2/depth/000005.png", "view1/label/000000.png"}) {
    EXPECT_EQ(ReadBytes(a + "/" + file), ReadBytes(b + "/" + file)) << file;
  }
  EXPECT_NE(ReadBytes(a + "/groundtruth.jsonl"), ReadBytes(c + "/groundtruth.jsonl"));

  const MultiViewReader r = MultiViewReader::Open(a);
  EXPECT_EQ(r.num_frames(), 12);
  EXPECT_EQ(r.num_views(), 4);
  EXPECT_TRUE(r.has_depth());
  const std::vector<PoseRecord> truth = ReadPoseRecords(r.groundtruth_path());
  ASSERT_EQ(truth.size(), 12u);
  for (const PoseRecord& rec : truth) {
    ASSERT_EQ(rec.hands.size(), 1u);
    EXPECT_EQ(rec.hands[0].params.size(), static_cast<size_t>(kHandParams));
    ASSERT_EQ(rec.objects.size(), 1u);
    EXPECT_EQ(rec.objects[0].type, "cylinder");
    EXPECT_EQ(rec.objects[0].size_mm, (std::vector<double>{35, 120}));
    // Every keypoint projects inside every image, in front of the camera.
    for (const Camera& cam : r.rig().cameras) {
      for (const Eigen::Vector3d& k : rec.hands[0].keypoints_mm) {
        ASSERT_GT((cam.cam_from_world * k).z(), 100);
        const Eigen::Vector2d px = cam.Project(k);
        EXPECT_GE(px.x(), 0);
        EXPECT_GE(px.y(), 0);
        EXPECT_LT(px.x(), cam.intrinsics.width);
        EXPECT_LT(px.y(), cam.intrinsics.height);
      }
    }
  }
  // The keypoints agree with the parameters.
  const HandModel model;
  const auto k = model.Keypoints(truth[5].hands[0].params);
  for (int i = 0; i < kHandKeypoints; ++i) EXPECT_LT((k[i] - truth[5].hands[0].keypoints_mm[i]).norm(), 0.01);
}

TEST(HandObjectSynth, TheObjectOccludesTheHandInMostFrames) {
  for (ObjectShape shape : {ObjectShape::kCuboid, ObjectShape::kEllipsoid, ObjectShape::kCylinder}) {
    const std::string dir = FreshDir(std::string("occ_") + ObjectShapeName(shape));
    HandObjectSynthOptions o = Small(shape);
    const HandObjectSynthSummary s = WriteHandObjectSequence(dir, o);
    EXPECT_GE(s.frames_with_occlusion, 0.8 * o.frames) << s.Report();
    EXPECT_EQ(s.max_penetration_mm, 0.0);
    // Label images show hand and object in every view.
    const Image<float> labels = ReadDepthPng(dir + "/view0/label/000003.png");
    int hand = 0, object = 0;
    for (float l : labels.pixels()) {
      hand += l == kSynthRightHandLabel;
      object += l == kSynthObjectLabel;
    }
    EXPECT_GT(hand, 200) << ObjectShapeName(shape);
    EXPECT_GT(object, 200) << ObjectShapeName(shape);
  }
}

TEST(HandObjectSynth, SkinDetectorSeesTheHandNotTheObject) {
  const std::string dir = FreshDir("skin");
  HandObjectSynthOptions o = Small(ObjectShape::kCuboid);
  o.frames = 3;
  o.width = 640;
  o.height = 480;
  o.focal_px = 525;
  WriteHandObjectSequence(dir, o);
  const SkinModel model = DefaultSkinModel();
  SkinDetectorOptions d;
  d.keep_largest_blob = false;
  d.dilation_radius_px = 0;
  std::int64_t hand = 0, hand_hit = 0, object = 0, object_hit = 0, background_hit = 0;
  for (int v = 0; v < o.views; ++v) {
    const Image<Rgb8> rgb = ReadRgbPng(dir + "/view" + std::to_string(v) + "/color/000001.png");
    const Image<float> labels = ReadDepthPng(dir + "/view" + std::to_string(v) + "/label/000001.png");
    const Image<std::uint8_t> mask = DetectSkin(model, rgb, d);
    for (size_t i = 0; i < mask.pixels().size(); ++i) {
      const float l = labels.pixels()[i];
      const bool skin = mask.pixels()[i] != 0;
      if (l == kSynthRightHandLabel) {
        ++hand;
        hand_hit += skin;
      } else if (l == kSynthObjectLabel) {
        ++object;
        object_hit += skin;
      } else {
        background_hit += skin;
      }
    }
  }
  ASSERT_GT(hand, 1000);
  ASSERT_GT(object, 1000);
  EXPECT_GT(static_cast<double>(hand_hit) / hand, 0.9);
  EXPECT_LT(static_cast<double>(object_hit) / object, 0.02);
  EXPECT_EQ(background_hit, 0);
}

}  // namespace
}  // namespace mbtrack
