#include "mbtrack/apps/manifest_track.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

// A dataset of folders a, b, c and a manifest that also names a missing folder.
struct Dataset {
  fs::path root;
  std::string manifest;
};

Dataset MakeDataset(const std::string& name) {
  Dataset d;
  d.root = fs::temp_directory_path() / ("mbtrack_manifest_track_" + name);
  fs::remove_all(d.root);
  for (const char* s : {"a", "b", "c"}) fs::create_directories(d.root / "data" / s);
  d.manifest = (d.root / "list.txt").string();
  std::ofstream(d.manifest) << "data/a\ndata/missing\ndata/b\ndata/c\n";
  return d;
}

// Writes the input folder's name as the "poses" and counts its runs.
struct FakeJob {
  std::map<std::string, int> runs;
  std::string fail_on;
  std::string operator()(const std::string& input, const std::string& poses, const std::string&) {
    const std::string name = fs::path(input).filename().string();
    ++runs[name];
    if (name == fail_on) throw std::runtime_error(input + ": corrupt");
    std::ofstream(poses) << name << "\n";
    return "frames: 3\nlost: 1\nframes_per_second: 10.0\n";
  }
};

std::string Contents(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(ManifestTrack, TracksEachSequenceIntoItsFolderAndReportsTheMissingOne) {
  const Dataset d = MakeDataset("all");
  ManifestTrackOptions o;
  o.manifest_path = d.manifest;
  o.out_dir = (d.root / "out").string();
  o.settings = "--seed 2";
  FakeJob job;
  const ManifestSummary s = RunManifestTrack(o, std::ref(job));
  ASSERT_EQ(s.rows.size(), 4u);
  EXPECT_EQ(s.Count(ManifestOutcome::kTracked), 3);
  EXPECT_EQ(s.Count(ManifestOutcome::kFailed), 1);
  EXPECT_EQ(s.rows[1].name, "missing");
  EXPECT_NE(s.rows[1].error.find("no such sequence folder (manifest line 2)"), std::string::npos) << s.rows[1].error;
  EXPECT_EQ(Contents(d.root / "out/b/poses.jsonl"), "b\n");
  const std::string report = Contents(d.root / "out/b/report.txt");
  EXPECT_EQ(ReportValue(report, "settings"), "--seed 2");
  EXPECT_EQ(ReportValue(report, "frames"), "3");
  const std::string table = FormatManifestSummary(s);
  EXPECT_NE(table.find("tracked: 3\n"), std::string::npos) << table;
  EXPECT_NE(table.find("failed: 1\n"), std::string::npos) << table;
  EXPECT_NE(table.find("frames: 9\n"), std::string::npos) << table;
}

TEST(ManifestTrack, ShardsTogetherRunEverySequenceOnce) {
  const Dataset d = MakeDataset("shards");
  FakeJob job;
  for (int i = 1; i <= 3; ++i) {
    ManifestTrackOptions o;
    o.manifest_path = d.manifest;
    o.out_dir = (d.root / "out").string();
    o.shard = {i, 3};
    RunManifestTrack(o, std::ref(job));
  }
  EXPECT_EQ(job.runs, (std::map<std::string, int>{{"a", 1}, {"b", 1}, {"c", 1}}));
}

TEST(ManifestTrack, ResumeRedoesOnlyUnfinishedSequencesAndRefusesOtherSettings) {
  const Dataset d = MakeDataset("resume");
  ManifestTrackOptions o;
  o.manifest_path = d.manifest;
  o.out_dir = (d.root / "out").string();
  o.settings = "defaults";
  FakeJob first;
  first.fail_on = "c";
  RunManifestTrack(o, std::ref(first));
  // A killed run: b's poses written, its report not; litter from the killed writer.
  fs::remove(d.root / "out/b/report.txt");
  std::ofstream(d.root / "out/b/.poses.tmp-123-0.jsonl") << "partial";
  o.resume = true;
  FakeJob second;
  const ManifestSummary s = RunManifestTrack(o, std::ref(second));
  EXPECT_EQ(second.runs, (std::map<std::string, int>{{"b", 1}, {"c", 1}}));
  EXPECT_EQ(s.rows[0].outcome, ManifestOutcome::kSkipped);
  EXPECT_EQ(ReportValue(s.rows[0].report, "frames"), "3");  // the finished run's report
  EXPECT_FALSE(fs::exists(d.root / "out/b/.poses.tmp-123-0.jsonl"));
  // Other settings: a finished sequence is not silently redone or kept.
  o.settings = "--seed 3";
  FakeJob third;
  const ManifestSummary other = RunManifestTrack(o, std::ref(third));
  EXPECT_TRUE(third.runs.empty());
  EXPECT_EQ(other.rows[0].outcome, ManifestOutcome::kFailed);
  EXPECT_NE(other.rows[0].error.find("other settings (defaults)"), std::string::npos) << other.rows[0].error;
}

TEST(ManifestTrack, ASequenceAnotherRunIsWritingIsLeftAlone) {
  const Dataset d = MakeDataset("locked");
  fs::create_directories(d.root / "out/b");
  const int fd = open((d.root / "out/b/.mbtrack.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // the other run
  std::ofstream(d.root / "out/b/.poses.tmp-999-0.jsonl") << "the other run's";
  ManifestTrackOptions o;
  o.manifest_path = d.manifest;
  o.out_dir = (d.root / "out").string();
  FakeJob job;
  const ManifestSummary s = RunManifestTrack(o, std::ref(job));
  close(fd);
  EXPECT_EQ(s.rows[2].outcome, ManifestOutcome::kFailed);
  EXPECT_NE(s.rows[2].error.find("another mbtrack run"), std::string::npos) << s.rows[2].error;
  EXPECT_EQ(job.runs.count("b"), 0u);
  EXPECT_TRUE(fs::exists(d.root / "out/b/.poses.tmp-999-0.jsonl"));  // its file untouched
  EXPECT_EQ(s.Count(ManifestOutcome::kTracked), 2);
}

TEST(ManifestTrack, ABadManifestOrOutputFolderStopsTheRun) {
  const Dataset d = MakeDataset("bad");
  FakeJob job;
  ManifestTrackOptions o;
  o.manifest_path = (d.root / "nope.txt").string();
  o.out_dir = (d.root / "out").string();
  EXPECT_THROW(RunManifestTrack(o, std::ref(job)), std::runtime_error);
  o.manifest_path = d.manifest;
  std::ofstream(d.root / "file") << "x";
  o.out_dir = (d.root / "file/out").string();
  EXPECT_THROW(RunManifestTrack(o, std::ref(job)), std::runtime_error);
  EXPECT_TRUE(job.runs.empty());
}

}  // namespace
}  // namespace mbtrack
