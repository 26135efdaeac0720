#include "mbtrack/io/ball_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "mbtrack/physics/ball_synth.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

class BallFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mbtrack_ball_files_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // The message of the exception `fn` throws (empty if it does not throw).
  template <typename Fn>
  static std::string ErrorOf(Fn fn) {
    try {
      fn();
    } catch (const std::exception& e) {
      return e.what();
    }
    return {};
  }
  fs::path dir_;
};

TEST_F(BallFilesTest, ObservationsRoundTrip) {
  BallSynthOptions o;
  o.noise_m = 0.01;
  const BallSynthScene scene = SynthesizeBallScene(o);
  const std::string p3 = (dir_ / "obs.csv").string();
  WriteBallObservations3d(p3, scene.observations3d);
  const BallObservations3d back = ReadBallObservations3d(p3);
  ASSERT_EQ(back.times_s.size(), scene.observations3d.times_s.size());
  for (size_t i = 0; i < back.times_s.size(); ++i) {
    EXPECT_NEAR(back.times_s[i], scene.observations3d.times_s[i], 1e-9);
    EXPECT_LT((back.positions_m[i] - scene.observations3d.positions_m[i]).norm(), 1e-8);
  }
  const std::string p2 = (dir_ / "cam1.csv").string();
  WriteBallObservations2d(p2, scene.observations2d[1]);
  const BallObservations2d back2 = ReadBallObservations2d(p2, 1);
  EXPECT_EQ(back2.camera, 1);
  ASSERT_EQ(back2.pixels.size(), scene.observations2d[1].pixels.size());
  EXPECT_LT((back2.pixels[5] - scene.observations2d[1].pixels[5]).norm(), 1e-6);
}

TEST_F(BallFilesTest, BadCsvsNameTheFileAndLine) {
  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_THROW(ReadBallObservations3d(missing), std::runtime_error);
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(missing); }).find("missing.csv"), std::string::npos);
  const std::string empty = Write("empty.csv", "");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(empty); }).find("empty file"), std::string::npos);
  const std::string one = Write("one.csv", "t,x,y,z\n0,1,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(one); }).find("at least 2"), std::string::npos);
  const std::string nan = Write("nan.csv", "t,x,y,z\n0,1,2,3\n0.1,nan,2,3\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(nan); }).find("nan.csv:3"), std::string::npos);
  const std::string unsorted = Write("unsorted.csv", "t,x,y,z\n0.2,1,2,3\n0.1,1,2,3\n");
  const std::string msg = ErrorOf([&] { ReadBallObservations3d(unsorted); });
  EXPECT_NE(msg.find("unsorted.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("increase"), std::string::npos) << msg;
  const std::string header = Write("header.csv", "t,u,v\n0,1,2\n0.1,1,2\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(header); }).find("header"), std::string::npos);
  const std::string columns = Write("columns.csv", "t,u,v\n0,1,2\n0.1,1\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations2d(columns, 0); }).find("expected 3 values"), std::string::npos);
  const std::string text = Write("text.csv", "t,u,v\n0,1,2\n0.1,a,2\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations2d(text, 0); }).find("'a' is not a number"), std::string::npos);
}

TEST_F(BallFilesTest, CamerasRoundTripAndBadOnesAreNamed) {
  const std::vector<BallCamera> cams = DefaultBallCameras(150);
  const std::string path = (dir_ / "cameras.json").string();
  WriteBallCameras(path, cams);
  const std::vector<BallCamera> back = ReadBallCameras(path);
  ASSERT_EQ(back.size(), cams.size());
  for (size_t k = 0; k < cams.size(); ++k) {
    EXPECT_DOUBLE_EQ(back[k].fps, 150);
    EXPECT_DOUBLE_EQ(back[k].phase_s, cams[k].phase_s);
    EXPECT_TRUE(back[k].camera.cam_from_world.isApprox(cams[k].camera.cam_from_world, 1e-12));
  }
  const std::string bad =
      Write("bad.json", R"([{"width": 640, "height": 480, "fx": 500, "fy": 500, "cx": 320, "cy": 240, "fps": 30}])");
  EXPECT_NE(ErrorOf([&] { ReadBallCameras(bad); }).find("cam_from_world"), std::string::npos);
  const std::string notjson = Write("notjson.json", "{");
  EXPECT_NE(ErrorOf([&] { ReadBallCameras(notjson); }).find("invalid JSON"), std::string::npos);
  const std::string empty = Write("emptylist.json", "[]");
  EXPECT_NE(ErrorOf([&] { ReadBallCameras(empty); }).find("non-empty"), std::string::npos);
}

// Fuzzing finding (docs/reliability.md): a number beyond double's range escaped as nlohmann's
// out_of_range without the file's name.
TEST_F(BallFilesTest, NumbersOutOfRangeAreInvalidJsonNamingTheFile) {
  const std::string path = Write("overflow.json", R"({"position_m": [-12.1e3087193225, 0, 0]})");
  const std::string what = ErrorOf([&] { ReadBallThrow(path); });
  EXPECT_NE(what.find("overflow.json: invalid JSON"), std::string::npos) << what;
  EXPECT_NE(ErrorOf([&] { ReadBallCameras(path); }).find("overflow.json"), std::string::npos);
}

// Fuzzing finding: a camera size beyond int's range was converted to int (undefined behaviour).
TEST_F(BallFilesTest, CameraSizesAreCheckedBeforeTheyBecomeIntegers) {
  const std::string path = Write(
      "huge.json",
      R"([{"width": 1e300, "height": 480, "fx": 500, "fy": 500, "cx": 320, "cy": 240, "fps": 30, "cam_from_world": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}])");
  const std::string what = ErrorOf([&] { ReadBallCameras(path); });
  EXPECT_NE(what.find("huge.json: camera 0: width and height must be integers"), std::string::npos) << what;
}

TEST_F(BallFilesTest, ThrowRoundTripKeepsParametersAndTrajectory) {
  const BallSynthScene scene = SynthesizeBallScene({});
  BallThrowFile file{scene.world, scene.truth, scene.truth_trajectory, {{"seed", 1}}};
  const std::string path = (dir_ / "gt.json").string();
  WriteBallThrow(path, file);
  const BallThrowFile back = ReadBallThrow(path);
  EXPECT_DOUBLE_EQ(back.params.scene.restitution, scene.truth.scene.restitution);
  EXPECT_DOUBLE_EQ(back.params.scene.magnus_kg, scene.truth.scene.magnus_kg);
  EXPECT_EQ(back.params.initial.angular_velocity_rad_s, scene.truth.initial.angular_velocity_rad_s);
  EXPECT_DOUBLE_EQ(back.world.radius_m, scene.world.radius_m);
  ASSERT_EQ(back.trajectory.times_s.size(), scene.truth_trajectory.times_s.size());
  EXPECT_EQ(back.trajectory.states[10].position_m, scene.truth_trajectory.states[10].position_m);
  EXPECT_EQ(back.extra["seed"], 1);
  const std::string bad = Write("badthrow.json", R"({"position_m": [0, 0], "velocity_m_s": [0, 0, 0]})");
  EXPECT_NE(ErrorOf([&] { ReadBallThrow(bad); }).find("'position_m' must be a list of 3"), std::string::npos);
}

TEST_F(BallFilesTest, RealFormatsAreReadAndDetected) {
  const std::string tt3d = Write("t.csv", "Timestamp,X,Y,Z\n493.5,0.1,1.1,0.2\n493.51,0.2,1.0,0.21\n");
  const std::string spindoe = Write("s.csv", "0.000;0.002;0.898;0.440\n0.007;0.005;0.846;0.456\n");
  const std::string csv = Write("c.csv", "t,x,y,z\n0,1,2,3\n0.1,1,2,3\n");
  EXPECT_EQ(DetectBallFileFormat(tt3d), BallFileFormat::kTt3d);
  EXPECT_EQ(DetectBallFileFormat(spindoe), BallFileFormat::kSpindoe);
  EXPECT_EQ(DetectBallFileFormat(csv), BallFileFormat::kCsv);
  const BallObservations3d a = ReadBallObservations3d(tt3d, BallFileFormat::kAuto);
  ASSERT_EQ(a.times_s.size(), 2u);
  EXPECT_DOUBLE_EQ(a.times_s[1], 493.51);
  EXPECT_DOUBLE_EQ(a.positions_m[1].z(), 0.21);
  const BallObservations3d b = ReadBallObservations3d(spindoe, BallFileFormat::kSpindoe);
  ASSERT_EQ(b.times_s.size(), 2u);
  EXPECT_DOUBLE_EQ(b.positions_m[0].y(), 0.898);
  // A file read in the wrong layout names what it expected.
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(spindoe, BallFileFormat::kTt3d); }).find("Timestamp,X,Y,Z"),
            std::string::npos);
  const std::string odd = Write("odd.csv", "a b c\n");
  EXPECT_NE(ErrorOf([&] { DetectBallFileFormat(odd); }).find("unknown 3D observation format"), std::string::npos);
  EXPECT_EQ(ParseBallFileFormat("spindoe"), BallFileFormat::kSpindoe);
  EXPECT_NE(ErrorOf([] { ParseBallFileFormat("xyz"); }).find("--format"), std::string::npos);
}

TEST_F(BallFilesTest, RepeatedTimesAreMergedWithAWarningNamingTheLines) {
  const std::string path = Write("dup.csv", "0.000;0;0;0.4\n0.007;0;1;0.5\n0.007;0;3;0.7\n0.014;0;2;0.6\n");
  std::vector<std::string> warnings;
  const BallObservations3d obs = ReadBallObservations3d(path, BallFileFormat::kSpindoe, &warnings);
  ASSERT_EQ(obs.times_s.size(), 3u);
  EXPECT_DOUBLE_EQ(obs.positions_m[1].y(), 2.0);
  EXPECT_DOUBLE_EQ(obs.positions_m[1].z(), 0.6);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("dup.csv: lines 2 3"), std::string::npos) << warnings[0];
  // Time that goes back is an error naming the line; so is NaN.
  const std::string back = Write("back.csv", "0.000;0;0;0.4\n0.007;0;1;0.5\n0.003;0;3;0.7\n");
  const std::string msg = ErrorOf([&] { ReadBallObservations3d(back, BallFileFormat::kSpindoe); });
  EXPECT_NE(msg.find("back.csv:3"), std::string::npos) << msg;
  const std::string nan = Write("nan.csv", "0.000;0;0;0.4\n0.007;nan;1;0.5\n");
  EXPECT_NE(ErrorOf([&] { ReadBallObservations3d(nan, BallFileFormat::kSpindoe); }).find("nan.csv:2"),
            std::string::npos);
}

TEST_F(BallFilesTest, TheSharedSpinDoeRepeatsAreMerged) {
  const std::string path = std::string(MBTRACK_SOURCE_DIR) + "/../shared/realdata/ball/spindoe/109.csv";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not present";
  std::vector<std::string> warnings;
  const BallObservations3d obs = ReadBallObservations3d(path, BallFileFormat::kAuto, &warnings);
  EXPECT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(obs.Validate().empty()) << obs.Validate();
}

TEST_F(BallFilesTest, TheWorldsTableRoundTrips) {
  BallThrowFile file;
  file.world.table_z_m = -0.025;
  file.world.table_min_xy_m = {-0.7625, -1.37};
  file.world.table_max_xy_m = {0.7625, 1.37};
  const BallThrowFile back = BallThrowFromJson(BallThrowToJson(file), "test");
  EXPECT_EQ(back.world.table_z_m, -0.025);
  EXPECT_EQ(back.world.table_min_xy_m, file.world.table_min_xy_m);
  EXPECT_EQ(back.world.table_max_xy_m, file.world.table_max_xy_m);
  // Unbounded stays unbounded (no key written).
  const BallThrowFile open = BallThrowFromJson(BallThrowToJson(BallThrowFile{}), "test");
  EXPECT_FALSE(open.world.TableBounded());
}

}  // namespace
}  // namespace mbtrack
