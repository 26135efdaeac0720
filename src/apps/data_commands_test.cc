#include "mbtrack/apps/data_commands.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/io/skin_model_io.h"

namespace mbtrack {
namespace {

namespace fs = std::filesystem;

std::string LastLine(const std::string& s) { return s.substr(s.rfind('\n') + 1); }

// One small sequence shared by the tests of this file, in a folder of this process: ctest runs
// each test in its own process, in parallel.
const std::string& Sequence() {
  static const std::string dir = [] {
    const std::string d =
        (fs::temp_directory_path() / ("mbtrack_data_commands_seq_" + std::to_string(getpid()))).string();
    fs::remove_all(d);
    SynthCommandOptions o;
    o.out_dir = d;
    o.synth.frames = 3;
    o.synth.threads = 1;
    o.motion = "grasp";
    o.view = "10,5";
    RunSynth(o);
    return d;
  }();
  return dir;
}

TEST(DataCommands, SynthWritesASequenceAndReportsItsRate) {
  const SequenceReader r = SequenceReader::Open(Sequence(), SequenceFormat::kMbtrack);
  EXPECT_EQ(r.num_frames(), 3);
  EXPECT_TRUE(fs::exists(SequenceFramePath(Sequence(), "mask", 2)));
  SynthCommandOptions o;
  o.out_dir = (fs::temp_directory_path() / "mbtrack_data_commands_clean").string();
  o.synth.frames = 1;
  o.clean = true;
  o.scene = "none";
  o.side = "left";
  o.skin_tone = "dark";
  EXPECT_EQ(LastLine(RunSynth(o)).rfind("frames_per_second: ", 0), 0u);
  const auto gt = ReadPoseRecords(o.out_dir + "/groundtruth.jsonl");
  EXPECT_EQ(gt[0].hands[0].side, Side::kLeft);
}

TEST(DataCommands, SynthRejectsBadOptions) {
  SynthCommandOptions o;
  o.out_dir = (fs::temp_directory_path() / "mbtrack_data_commands_bad").string();
  o.motion = "juggling";
  EXPECT_THROW(RunSynth(o), std::invalid_argument);
  o.motion = "waving";
  o.scene = "beach";
  EXPECT_THROW(RunSynth(o), std::invalid_argument);
  o.scene = "none";
  o.side = "middle";
  EXPECT_THROW(RunSynth(o), std::invalid_argument);
  o.side = "right";
  o.synth.frames = 0;
  EXPECT_THROW(RunSynth(o), std::invalid_argument);
  o.out_dir.clear();
  EXPECT_THROW(RunSynth(o), std::invalid_argument);
}

TEST(DataCommands, ParseView) {
  SynthOptions o;
  ParseView("45,-10.5", &o);
  EXPECT_EQ(o.view_azimuth_deg, 45);
  EXPECT_EQ(o.view_elevation_deg, -10.5);
  for (const char* bad : {"45", "45,", ",3", "a,b", "1,2,3", "1e999,0", "4 5"}) {
    EXPECT_THROW(ParseView(bad, &o), std::invalid_argument) << bad;
  }
}

TEST(DataCommands, EvalOfTheGroundTruthAgainstItselfIsPerfect) {
  EvalCommandOptions o;
  o.poses_path = Sequence() + "/groundtruth.jsonl";
  o.groundtruth_path = o.poses_path;
  o.per_frame_csv = Sequence() + "/errors.csv";
  const std::string report = RunEval(o);
  EXPECT_EQ(LastLine(report), "frames_within_40mm_max_error_pct: 100.00");
  EXPECT_NE(report.find("mean_keypoint_error_mm: 0.00\n"), std::string::npos);
  EXPECT_TRUE(fs::exists(o.per_frame_csv));
  o.poses_path = Sequence() + "/missing.jsonl";
  EXPECT_THROW(RunEval(o), std::runtime_error);
}

TEST(DataCommands, SkinTrainAndDetectOnSyntheticFrames) {
  SkinTrainCommandOptions t;
  for (int i = 0; i < 2; ++i) {
    t.images.push_back(SequenceFramePath(Sequence(), "color", i));
    t.masks.push_back(SequenceFramePath(Sequence(), "mask", i));
  }
  t.out_path = Sequence() + "/trained.json";
  EXPECT_NE(RunSkinTrain(t).find("trained on 2 image(s)"), std::string::npos);
  const SkinModel trained = ReadSkinModel(t.out_path);
  EXPECT_EQ(trained.bins(), 32);

  SkinDetectCommandOptions d;
  d.image_path = SequenceFramePath(Sequence(), "color", 2);
  d.truth_path = SequenceFramePath(Sequence(), "mask", 2);
  d.out_path = Sequence() + "/detected.png";
  d.model_path = t.out_path;
  d.detector.dilation_radius_px = 0;
  const std::string out = RunSkinDetect(d);
  const double precision = std::stod(out.substr(out.find("precision: ") + 11));
  const double recall = std::stod(out.substr(out.find("recall: ") + 8));
  EXPECT_GT(precision, 0.95);
  EXPECT_GT(recall, 0.95);
  EXPECT_EQ(ReadMaskPng(d.out_path).width(), 640);

  t.images.pop_back();
  EXPECT_THROW(RunSkinTrain(t), std::invalid_argument);   // one mask too many
  t.masks = {SequenceFramePath(Sequence(), "depth", 0)};  // a 16-bit image is no mask
  EXPECT_THROW(RunSkinTrain(t), std::runtime_error);
  SkinTrainCommandOptions p;
  p.prior_only = true;
  p.train.bins = 64;
  p.out_path = Sequence() + "/prior.json";
  RunSkinTrain(p);
  EXPECT_EQ(ReadSkinModel(p.out_path).skin_prior(), kDefaultSkinPrior);
  p.images = {"x.png"};
  EXPECT_THROW(RunSkinTrain(p), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
