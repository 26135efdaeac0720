#include "mbtrack/io/multiview.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mbtrack/io/image_io.h"
#include "mbtrack/io/sequence.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

const std::string kRealData = std::string(MBTRACK_SOURCE_DIR) + "/../shared/realdata/hand-object/19";

std::string FreshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("mbtrack_mv_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

template <typename Fn>
void ExpectErrorMentions(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning " << parts.front();
  } catch (const std::exception& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what() << " lacks " << part;
    }
  }
}

// Three small cameras on a ring around (0, 0, 500), looking at it.
CameraRig SmallRig(int n = 3, int width = 8, int height = 6) {
  CameraRig rig;
  for (int i = 0; i < n; ++i) {
    Camera c;
    c.intrinsics = {width, height, 500.0 + i, 501.0, 3.5, 2.5};
    const double a = 0.7 * i;
    Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
    world_from_cam.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    world_from_cam.translation() = Eigen::Vector3d(0, 0, 500) - world_from_cam.linear() * Eigen::Vector3d(0, 0, 500);
    c.cam_from_world = world_from_cam.inverse();
    rig.names.push_back("cam" + std::to_string(i));
    rig.cameras.push_back(c);
  }
  return rig;
}

MultiViewFrame MakeFrame(int index, const CameraRig& rig, bool depth) {
  MultiViewFrame f;
  f.index = index;
  for (int v = 0; v < rig.size(); ++v) {
    const Intrinsics& k = rig.cameras[v].intrinsics;
    Image<Rgb8> c(k.width, k.height);
    Image<float> d(k.width, k.height, 0.0f);
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        c(x, y) = {static_cast<std::uint8_t>(10 * x + v), static_cast<std::uint8_t>(20 * y),
                   static_cast<std::uint8_t>(index)};
        if (x > 0) d(x, y) = static_cast<float>(400 + 10 * x + y + 100 * v + index);
      }
    }
    f.color.push_back(c);
    if (depth) f.depth_mm.push_back(d);
  }
  return f;
}

// A folder of `frames` frames for SmallRig.
std::string WriteFolder(const std::string& name, int frames, bool depth) {
  const std::string dir = FreshDir(name);
  const CameraRig rig = SmallRig();
  WriteCameraRig(dir + "/cameras.json", rig);
  for (int i = 0; i < frames; ++i) WriteMultiViewFrame(dir, MakeFrame(i, rig, depth));
  return dir;
}

TEST(MultiView, RigRoundTrips) {
  const std::string dir = FreshDir("rig");
  const CameraRig rig = SmallRig();
  WriteCameraRig(dir + "/cameras.json", rig);
  EXPECT_TRUE(IsMultiViewFolder(dir));
  EXPECT_FALSE(IsMultiViewFolder(dir + "/nothing"));
  const CameraRig back = ReadCameraRig(dir + "/cameras.json");
  ASSERT_EQ(back.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back.names[i], rig.names[i]);
    EXPECT_EQ(back.cameras[i].intrinsics.fx, rig.cameras[i].intrinsics.fx);
    EXPECT_EQ(back.cameras[i].intrinsics.width, 8);
    EXPECT_TRUE(back.cameras[i].cam_from_world.matrix().isApprox(rig.cameras[i].cam_from_world.matrix(), 1e-12));
  }
}

TEST(MultiView, FramesRoundTripWithDepthAndLabels) {
  const std::string dir = FreshDir("frames");
  const CameraRig rig = SmallRig();
  WriteCameraRig(dir + "/cameras.json", rig);
  std::vector<Image<std::uint8_t>> labels(3, Image<std::uint8_t>(8, 6, 0));
  labels[1](2, 3) = 129;
  for (int i = 0; i < 4; ++i) WriteMultiViewFrame(dir, MakeFrame(i, rig, true), &labels);
  EXPECT_TRUE(fs::exists(dir + "/view1/label/000003.png"));
  const MultiViewReader r = MultiViewReader::Open(dir);
  EXPECT_EQ(r.num_frames(), 4);
  EXPECT_EQ(r.num_views(), 3);
  EXPECT_TRUE(r.has_depth());
  EXPECT_EQ(r.groundtruth_path(), "");
  for (int i = 0; i < 4; ++i) {
    const MultiViewFrame f = r.Read(i);
    const MultiViewFrame want = MakeFrame(i, rig, true);
    EXPECT_EQ(f.index, i);
    ASSERT_EQ(f.color.size(), 3u);
    ASSERT_EQ(f.depth_mm.size(), 3u);
    for (int v = 0; v < 3; ++v) {
      for (int p = 0; p < 48; ++p) {
        EXPECT_EQ(f.color[v].pixels()[p], want.color[v].pixels()[p]);
        EXPECT_EQ(f.depth_mm[v].pixels()[p], want.depth_mm[v].pixels()[p]);
      }
    }
  }
  EXPECT_THROW(r.Read(4), std::out_of_range);
}

TEST(MultiView, ViewSubsetKeepsTheGivenOrder) {
  const std::string dir = WriteFolder("subset", 2, false);
  const MultiViewReader r = MultiViewReader::Open(dir, {2, 0});
  EXPECT_FALSE(r.has_depth());
  ASSERT_EQ(r.num_views(), 2);
  EXPECT_EQ(r.rig().names[0], "cam2");
  EXPECT_EQ(r.rig().names[1], "cam0");
  EXPECT_EQ(r.view_indices(), (std::vector<int>{2, 0}));
  const MultiViewFrame f = r.Read(1);
  EXPECT_TRUE(f.depth_mm.empty());
  EXPECT_EQ(f.color[0](1, 0)[0], 12);  // view 2's colour: 10 x + v
}

TEST(MultiView, ParseViewList) {
  EXPECT_EQ(ParseViewList("0,3,5", 8), (std::vector<int>{0, 3, 5}));
  EXPECT_EQ(ParseViewList("7", 8), (std::vector<int>{7}));
  ExpectErrorMentions([] { ParseViewList("0,3,3", 8); }, {"0,3,3", "twice"});
  ExpectErrorMentions([] { ParseViewList("0,8", 8); }, {"out of range"});
  ExpectErrorMentions([] { ParseViewList("0,x", 8); }, {"\"x\""});
  ExpectErrorMentions([] { ParseViewList("0,,1", 8); }, {"0,,1"});
  ExpectErrorMentions([] { ParseViewList("-1", 8); }, {"-1"});
  ExpectErrorMentions([] { ParseViewList("", 8); }, {"empty"});
  ExpectErrorMentions([] { ParseViewList("1 ,2", 8); }, {"1 "});
}

// cameras.json with one camera whose fields are `camera`.
std::string RigWith(const std::string& name, const std::string& camera) {
  const std::string dir = FreshDir(name);
  WriteText(dir + "/cameras.json", "[" + camera + "]");
  return dir + "/cameras.json";
}

const char* const kGoodPose = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";

std::string CameraJson(const std::string& pose, const std::string& fx = "500") {
  return std::string(R"({"name": "front", "width": 8, "height": 6, "fx": )") + fx +
         R"(, "fy": 500, "cx": 3.5, "cy": 2.5, "cam_from_world": )" + pose + "}";
}

TEST(MultiView, BadRigsNameTheFileAndCamera) {
  {
    const std::string path = RigWith("ok", CameraJson(kGoodPose));
    EXPECT_EQ(ReadCameraRig(path).size(), 1);
  }
  ExpectErrorMentions([] { ReadCameraRig("/nonexistent/cameras.json"); }, {"/nonexistent/cameras.json"});
  {
    const std::string dir = FreshDir("badjson");
    WriteText(dir + "/cameras.json", "[{\"name\": ");
    ExpectErrorMentions([&] { ReadCameraRig(dir + "/cameras.json"); }, {"cameras.json", "invalid JSON"});
    WriteText(dir + "/cameras.json", "{}");
    ExpectErrorMentions([&] { ReadCameraRig(dir + "/cameras.json"); }, {"cameras.json", "list"});
    WriteText(dir + "/cameras.json", "[]");
    ExpectErrorMentions([&] { ReadCameraRig(dir + "/cameras.json"); }, {"cameras.json", "no cameras"});
  }
  const std::vector<std::string> names = {"cameras.json", "camera 0", "\"front\""};
  auto expect = [&](const std::string& camera, const std::string& what) {
    const std::string path = RigWith("bad", camera);
    std::vector<std::string> parts = names;
    parts.push_back(what);
    ExpectErrorMentions([&] { ReadCameraRig(path); }, parts);
  };
  expect(R"({"name": "front", "width": 8, "height": 6, "fx": 500, "fy": 500, "cx": 3.5, "cy": 2.5})", "cam_from_world");
  expect(R"({"name": "front", "height": 6, "fx": 500, "fy": 500, "cx": 3.5, "cy": 2.5, "cam_from_world": )" +
             std::string(kGoodPose) + "}",
         "width");
  expect(CameraJson("[[1,0,0],[0,1,0],[0,0,1]]"), "4x4");
  expect(CameraJson("[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]"), "last row");
  expect(CameraJson("[[0,0,0,0],[0,0,0,0],[0,0,0,0],[0,0,0,1]]"), "singular");
  expect(CameraJson("[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"), "det < 0");
  expect(CameraJson("[[1.01,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"), "not rigid");
  expect(CameraJson(kGoodPose, "-5"), "fx");
  {
    const std::string path = RigWith("noname", R"({"width": 8})");
    ExpectErrorMentions([&] { ReadCameraRig(path); }, {"cameras.json", "camera 0", "name"});
  }
  // Slightly off the rotation group (4 digits): accepted and made exactly rigid.
  const std::string path = RigWith("nearly", CameraJson("[[0.9999,0,0,0],[0,1,0,0],[0,0,1.0001,0],[0,0,0,1]]"));
  const Eigen::Matrix3d r = ReadCameraRig(path).cameras[0].cam_from_world.linear();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(MultiView, BadLayoutsNameTheFolderOrFile) {
  ExpectErrorMentions([] { MultiViewReader::Open("/nonexistent/mv"); }, {"/nonexistent/mv"});
  {
    const std::string dir = FreshDir("nocameras");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/cameras.json"});
  }
  {
    const std::string dir = WriteFolder("noview", 2, false);
    fs::remove_all(dir + "/view1");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view1", "no such view folder"});
    EXPECT_EQ(MultiViewReader::Open(dir, {0, 2}).num_views(), 2);  // view 1 not needed
    ExpectErrorMentions([&] { MultiViewReader::Open(dir, {0, 3}); }, {"view 3", "out of range"});
    ExpectErrorMentions([&] { MultiViewReader::Open(dir, {0, 0}); }, {"twice"});
  }
  {
    const std::string dir = WriteFolder("nocolor", 2, false);
    fs::remove_all(dir + "/view2/color");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view2/color"});
  }
  {
    const std::string dir = WriteFolder("missing", 3, false);
    fs::remove(dir + "/view2/color/000001.png");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view2/color/000001.png", "missing"});
  }
  {
    const std::string dir = WriteFolder("gap", 3, false);
    for (int v = 0; v < 3; ++v) fs::remove(dir + "/view" + std::to_string(v) + "/color/000001.png");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view0/color/000001.png", "missing"});
  }
  {
    const std::string dir = WriteFolder("extra", 2, false);
    fs::copy_file(dir + "/view1/color/000001.png", dir + "/view1/color/000002.png");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view1/color/000002.png", "extra"});
  }
  {
    const std::string dir = WriteFolder("junkname", 2, false);
    WriteText(dir + "/view0/color/notes.txt", "x");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view0/color/notes.txt"});
  }
  {
    const std::string dir = WriteFolder("somedepth", 2, true);
    fs::remove_all(dir + "/view1/depth");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view1/depth", "all or none"});
    EXPECT_FALSE(MultiViewReader::Open(dir, {1}).has_depth());
  }
  {
    const std::string dir = WriteFolder("depthframe", 2, true);
    fs::remove(dir + "/view2/depth/000001.png");
    ExpectErrorMentions([&] { MultiViewReader::Open(dir); }, {dir + "/view2/depth/000001.png"});
  }
}

TEST(MultiView, BadImagesNameTheFileAndSizes) {
  const std::string dir = WriteFolder("badimages", 2, true);
  const MultiViewReader r = MultiViewReader::Open(dir);
  // A colour image of the wrong size.
  WriteRgbPng(dir + "/view1/color/000000.png", Image<Rgb8>(9, 6));
  ExpectErrorMentions([&] { r.Read(0); }, {dir + "/view1/color/000000.png", "9x6", "8x6"});
  // A depth image of the wrong size.
  WriteDepthPng(dir + "/view2/depth/000001.png", Image<float>(8, 5, 500.0f));
  ExpectErrorMentions([&] { r.Read(1); }, {dir + "/view2/depth/000001.png", "8x5", "8x6"});
  // A corrupt colour PNG.
  WriteText(dir + "/view0/color/000001.png", "not a png");
  ExpectErrorMentions([&] { r.Read(1); }, {dir + "/view0/color/000001.png"});
}

TEST(MultiView, WriteRejectsMismatchedImageCounts) {
  const std::string dir = FreshDir("mismatch");
  MultiViewFrame f = MakeFrame(0, SmallRig(), true);
  f.depth_mm.pop_back();
  EXPECT_THROW(WriteMultiViewFrame(dir, f), std::invalid_argument);
  CameraRig rig = SmallRig();
  rig.names.pop_back();
  EXPECT_THROW(WriteCameraRig(dir + "/cameras.json", rig), std::invalid_argument);
}

TEST(MultiView, ReadsTheSharedHandObjectData) {
  if (!fs::exists(kRealData + "/cameras.json")) GTEST_SKIP() << kRealData << " absent";
  ASSERT_TRUE(IsMultiViewFolder(kRealData));
  const MultiViewReader all = MultiViewReader::Open(kRealData);
  EXPECT_EQ(all.num_views(), 8);
  EXPECT_EQ(all.num_frames(), 100);
  EXPECT_TRUE(all.has_depth());
  EXPECT_NE(all.groundtruth_path(), "");
  for (const Camera& c : all.rig().cameras) {
    EXPECT_EQ(c.intrinsics.width, 640);
    EXPECT_EQ(c.intrinsics.height, 480);
  }
  const MultiViewReader some = MultiViewReader::Open(kRealData, ParseViewList("0,3,5", all.num_views()));
  ASSERT_EQ(some.num_views(), 3);
  const int want[] = {0, 3, 5};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(some.rig().names[k], "view" + std::to_string(want[k]));
    EXPECT_TRUE(some.rig().cameras[k].cam_from_world.isApprox(all.rig().cameras[want[k]].cam_from_world));
  }
  const MultiViewFrame f = some.Read(99);
  ASSERT_EQ(f.color.size(), 3u);
  ASSERT_EQ(f.depth_mm.size(), 3u);
  EXPECT_EQ(f.color[1].width(), 640);
  // The hand and ball around z = 500 mm lie within 300 to 1100 mm of every camera.
  int valid = 0;
  for (float d : f.depth_mm[2].pixels()) {
    if (d > 0) {
      ++valid;
      EXPECT_GT(d, 300);
      EXPECT_LT(d, 1100);
    }
  }
  EXPECT_GT(valid, 1000);
}

}  // namespace
}  // namespace mbtrack
