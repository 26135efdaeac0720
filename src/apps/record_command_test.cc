#include "mbtrack/apps/record_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mbtrack/apps/track_command.h"
#include "mbtrack/io/openni_source.h"
#include "mbtrack/io/sequence.h"

#ifdef MBTRACK_HAVE_OPENNI2
#include "mbtrack_testing/openni_leaks.h"
#endif

#include "mbtrack_testing/errors.h"
#include "mbtrack_testing/temp_dir.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
using testing::MessageOf;
using testing::TempPath;

TEST(RecordOptions, ValidateNamesTheOption) {
  RecordOptions o;
  EXPECT_NE(o.Validate().find("--input"), std::string::npos);
  o.input = "openni:";
  EXPECT_NE(o.Validate().find("--out"), std::string::npos);
  o.out_dir = TempPath("validate");
  o.frames = -1;
  EXPECT_NE(o.Validate().find("--frames"), std::string::npos);
  o.frames = 0;
  EXPECT_EQ(o.Validate(), "");
}

TEST(RunRecord, RefusesFoldersAndUsedOutputFolders) {
  RecordOptions o;
  o.input = TempPath("some_folder");
  o.out_dir = TempPath("out_folder");
  EXPECT_THROW(RunRecord(o), std::invalid_argument);
  o.input = "foo:bar";
  EXPECT_NE(MessageOf([&] { RunRecord(o); }).find("unknown input scheme \"foo:\""), std::string::npos);
  o.input = "openni:Dummy";
  fs::create_directories(o.out_dir);
  std::ofstream(o.out_dir + "/old.txt") << "x";
  EXPECT_EQ(MessageOf([&] { RunRecord(o); }),
            o.out_dir + ": exists and is not an empty folder (record writes a new sequence folder)");
  o.input = TempPath("missing.oni");
  o.out_dir = TempPath("out_missing");
  EXPECT_NE(MessageOf([&] { RunRecord(o); }).find(o.input + ": "), std::string::npos);
  EXPECT_FALSE(fs::exists(o.out_dir));  // nothing written when the input cannot be opened
}

TEST(RunRecord, DummyDeviceToSequenceFolderThatTracks) {
  if (!OpenNiAvailable()) GTEST_SKIP() << "built without OpenNI2";
  RecordOptions o;
  o.input = "openni:Dummy";
  o.out_dir = TempPath("dummy");
  o.frames = 4;
  int calls = 0;
  const RecordSummary s = RunRecord(o, [&](int) { ++calls; });
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(s.color, "unregistered");
  EXPECT_EQ(s.intrinsics_origin, "nominal");
  const std::string report = s.Report();
  EXPECT_EQ(report.rfind("frames: 4\n", 0), 0u) << report;
  EXPECT_NE(report.find("sequence: " + o.out_dir + "\n"), std::string::npos) << report;
  EXPECT_TRUE(fs::exists(o.out_dir + "/recording.json"));

  const SequenceReader r = SequenceReader::Open(o.out_dir, SequenceFormat::kMbtrack);
  EXPECT_EQ(r.num_frames(), 4);
  EXPECT_EQ(r.first_index(), 0);
  EXPECT_TRUE(r.has_color());
  EXPECT_EQ(r.camera().intrinsics.width, 320);
  EXPECT_NEAR(r.camera().intrinsics.fx, s.intrinsics.fx, 1e-9);
  EXPECT_EQ(r.Read(0).depth_mm(10, 0), 2000);

  TrackOptions t;
  t.input_dir = o.out_dir;
  t.poses_path = o.out_dir + "/poses.jsonl";
  t.threads = 1;
  const TrackSummary ts = RunTrack(t);
  EXPECT_EQ(ts.frames, 4);
  EXPECT_EQ(ts.with_pose, 0);  // a moving disk is no hand
}

TEST(RunTrack, LiveCameraStopsAtMaxFrames) {
  if (!OpenNiAvailable()) GTEST_SKIP() << "built without OpenNI2";
  TrackOptions t;
  t.input_dir = "openni:Dummy";
  t.poses_path = TempPath("live.jsonl");
  t.threads = 1;
  t.max_frames = 3;
  std::vector<std::pair<int, int>> progress;
  const TrackSummary s = RunTrack(t, [&](int done, int total) { progress.emplace_back(done, total); });
  EXPECT_EQ(s.frames, 3);
  ASSERT_EQ(progress.size(), 3u);
  EXPECT_EQ(progress.back(), std::make_pair(3, 3));
  std::ifstream in(t.poses_path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace mbtrack
