#include "mbtrack/io/openni_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#ifdef MBTRACK_HAVE_OPENNI2
#include "mbtrack_testing/dummy_oni.h"
#include "mbtrack_testing/openni_leaks.h"
#endif

#include "mbtrack_testing/errors.h"
#include "mbtrack_testing/temp_dir.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;
using testing::TempPath;

TEST(IntrinsicsFromFieldOfView, PinholeOfTheFieldOfViewWithPixelCentresAtIntegers) {
  // The Kinect v1 depth camera of core/camera.h: 640x480, f = 575.8 px.
  const double hfov = 2 * std::atan(320 / 575.8), vfov = 2 * std::atan(240 / 575.8);
  const Intrinsics k = IntrinsicsFromFieldOfView(640, 480, hfov, vfov);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, 575.8, 1e-9);
  EXPECT_NEAR(k.fy, 575.8, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  EXPECT_EQ(k.Validate(), "");
  // A 90 degree field of view: the image edge is as far from the centre as the focal length.
  const Intrinsics wide = IntrinsicsFromFieldOfView(320, 240, std::numbers::pi / 2, std::numbers::pi / 2);
  EXPECT_NEAR(wide.fx, 160, 1e-9);
  EXPECT_NEAR(wide.fy, 120, 1e-9);
}

TEST(IntrinsicsFromFieldOfView, RejectsBadSizesAndFieldsOfView) {
  EXPECT_THROW(IntrinsicsFromFieldOfView(0, 480, 1, 0.8), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(640, 480, 0, 0.8), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(640, 480, 1, std::numbers::pi), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(640, 480, NAN, 0.8), std::invalid_argument);
}

TEST(NominalFieldOfView, GivesBackTheDefaultKinectIntrinsics) {
  const auto [hfov, vfov] = NominalFieldOfView();
  const Intrinsics k = IntrinsicsFromFieldOfView(640, 480, hfov, vfov);
  const Intrinsics kinect;
  EXPECT_NEAR(k.fx, kinect.fx, 1e-9);
  EXPECT_NEAR(k.fy, kinect.fy, 1e-9);
  EXPECT_NEAR(hfov * 180 / std::numbers::pi, 58.1, 0.1);
}

TEST(DepthPixelsToMillimetres, HonoursStrideUnitsAndMirroring) {
  // 3x2 pixels in rows of 4 (the last one padding).
  const std::vector<std::uint16_t> pixels = {1000, 0, 1200, 9, 2000, 2100, 2200, 9};
  Image<float> mm;
  DepthPixelsToMillimetres(pixels.data(), 3, 2, 8, 1.0, false, &mm);
  ASSERT_EQ(mm.width(), 3);
  ASSERT_EQ(mm.height(), 2);
  EXPECT_EQ(mm(0, 0), 1000);
  EXPECT_EQ(mm(1, 0), 0);  // no measurement stays 0
  EXPECT_EQ(mm(2, 1), 2200);
  DepthPixelsToMillimetres(pixels.data(), 3, 2, 8, 0.1, true, &mm);  // DEPTH_100_UM, mirrored
  EXPECT_FLOAT_EQ(mm(0, 0), 120);
  EXPECT_FLOAT_EQ(mm(2, 0), 100);
  EXPECT_FLOAT_EQ(mm(0, 1), 220);
  EXPECT_THROW(DepthPixelsToMillimetres(pixels.data(), 3, 2, 4, 1.0, false, &mm), std::invalid_argument);
}

TEST(Rgb888PixelsToImage, KeepsChannelOrderAndMirrors) {
  const std::vector<std::uint8_t> pixels = {1, 2, 3, 4,  5,  6,  0, 0,  // a row of 2 pixels + padding
                                            7, 8, 9, 10, 11, 12, 0, 0};
  Image<Rgb8> rgb;
  Rgb888PixelsToImage(pixels.data(), 2, 2, 8, false, &rgb);
  EXPECT_EQ(rgb(0, 0), (Rgb8{1, 2, 3}));
  EXPECT_EQ(rgb(1, 1), (Rgb8{10, 11, 12}));
  Rgb888PixelsToImage(pixels.data(), 2, 2, 8, true, &rgb);
  EXPECT_EQ(rgb(0, 0), (Rgb8{4, 5, 6}));
  EXPECT_EQ(rgb(1, 1), (Rgb8{7, 8, 9}));
}

TEST(OpenNiSource, MissingRecordingIsNamed) {
  const std::string path = TempPath("missing.oni");
  ExpectErrorMentions([&] { OpenNiSource::Open(path); },
                      OpenNiAvailable() ? path + ": no such file" : "built without OpenNI2");
}

TEST(OpenNiSource, WithoutOpenNiTheBuildSaysSo) {
  if (OpenNiAvailable()) GTEST_SKIP() << "built with OpenNI2";
  ExpectErrorMentions([] { OpenNiSource::Open("openni:"); },
                      "openni: mbtrack was built without OpenNI2 (install libopenni2-dev and rebuild)");
}

#ifdef MBTRACK_HAVE_OPENNI2

TEST(OpenNiSource, NoDeviceIsOneClearLine) {
  openni::OpenNI::initialize();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  const int found = devices.getSize();
  openni::OpenNI::shutdown();
  if (found > 0) GTEST_SKIP() << "a camera is plugged in";
  try {
    OpenNiSource::Open("openni:");
    ADD_FAILURE() << "opened a device";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "openni: no device found (is the camera plugged in?)");
  }
  ExpectErrorMentions([] { OpenNiSource::Open("openni:no-such-device"); },
                      "openni:no-such-device: cannot open: DeviceOpen: Couldn't open device 'no-such-device'");
}

TEST(OpenNiSource, NotARecordingIsNamedWithOpenNisReason) {
  const std::string path = TempPath("garbage.oni");
  std::ofstream(path) << "not an OpenNI recording";
  try {
    OpenNiSource::Open(path);
    ADD_FAILURE() << "opened " << path;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": cannot open: ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// OpenNI2's DummyDevice: no field of view (nominal intrinsics), no registration, 320x240.
TEST(OpenNiSource, DummyDeviceStreamsDepthAndColour) {
  const std::unique_ptr<OpenNiSource> s = OpenNiSource::Open("openni:Dummy");
  EXPECT_FALSE(s->is_recording());
  EXPECT_EQ(s->num_frames(), -1);
  EXPECT_TRUE(s->has_color());
  EXPECT_FALSE(s->registered());
  EXPECT_EQ(s->intrinsics_origin(), "nominal");
  const Intrinsics& k = s->camera().intrinsics;
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_NEAR(k.fx, Intrinsics{}.fx / 2, 1e-6);  // the Kinect's field of view at half the size
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
  ASSERT_EQ(s->notes().size(), 2u);  // no registration, no field of view
  for (int i = 0; i < 3; ++i) {
    SequenceFrame f;
    ASSERT_TRUE(s->Next(&f));
    EXPECT_EQ(f.index, i);
    ASSERT_EQ(f.depth_mm.width(), 320);
    EXPECT_EQ(f.depth_mm(10, 0), 2000);  // the DummyDevice's first row is at 2 m
    ASSERT_EQ(f.rgb.width(), 320);
    EXPECT_EQ(f.rgb(0, 0), (Rgb8{0, 0, 255}));  // and its first colour pixel blue
  }
}

TEST(OpenNiSource, RecordingPlaysEveryFrameOnceWithItsFieldOfView) {
  const std::string path = TempPath("dummy.oni");
  testing::DummyOniOptions o;
  o.frames = 12;
  o.hfov_rad = 1.0;
  o.vfov_rad = 0.8;
  ASSERT_EQ(testing::RecordDummyOni(path, o), "");
  const std::unique_ptr<OpenNiSource> s = OpenNiSource::Open(path);
  EXPECT_TRUE(s->is_recording());
  // The Recorder starts asynchronously, after the first frames on a busy machine.
  const int recorded = s->num_frames();
  EXPECT_GE(recorded, 4);
  EXPECT_LE(recorded, 12);
  EXPECT_EQ(s->intrinsics_origin(), "device");
  const Intrinsics& k = s->camera().intrinsics;
  EXPECT_NEAR(k.fx, 160 / std::tan(0.5), 1e-3);  // the recorded field of view (float)
  EXPECT_NEAR(k.fy, 120 / std::tan(0.4), 1e-3);
  ASSERT_TRUE(s->has_color());
  SequenceFrame f;
  int frames = 0;
  while (s->Next(&f)) {
    EXPECT_EQ(f.index, frames);
    EXPECT_EQ(f.depth_mm(10, 0), 2000);
    ASSERT_EQ(f.rgb.width(), 320);  // every frame has colour: depth before the first is skipped
    EXPECT_EQ(f.rgb(0, 0), (Rgb8{0, 0, 255}));
    ++frames;
  }
  // Every recorded frame once, but for the first depth frames before the first colour frame.
  EXPECT_GE(frames, recorded - 3);
  EXPECT_LE(frames, recorded);
  EXPECT_FALSE(s->Next(&f));  // the end stays the end
}

TEST(OpenNiSource, RecordingThatPlaysNoFramesTimesOutWithAHint) {
  const std::string path = TempPath("unplayable.oni");
  testing::DummyOniOptions o;
  o.frames = 5;
  o.playable = false;
  ASSERT_EQ(testing::RecordDummyOni(path, o), "");
  OpenNiOptions options;
  options.timeout_s = 0.3;
  const std::unique_ptr<OpenNiSource> s = OpenNiSource::Open(path, options);
  EXPECT_EQ(s->intrinsics_origin(), "nominal");
  SequenceFrame f;
  ExpectErrorMentions([&] { s->Next(&f); }, path + ": no depth frame for 0.3 s after frame 0 of ");
  ExpectErrorMentions([&] { s->Next(&f); }, "OpenNI2 plays no frames of a recording without cropping information");
}

TEST(OpenNiSource, DepthOnlyWhenColourIsNotWanted) {
  OpenNiOptions options;
  options.color = false;
  const std::unique_ptr<OpenNiSource> s = OpenNiSource::Open("openni:Dummy", options);
  EXPECT_FALSE(s->has_color());
  SequenceFrame f;
  ASSERT_TRUE(s->Next(&f));
  EXPECT_TRUE(f.rgb.empty());
  EXPECT_EQ(f.depth_mm.width(), 320);
}

#endif  // MBTRACK_HAVE_OPENNI2

}  // namespace
}  // namespace mbtrack
