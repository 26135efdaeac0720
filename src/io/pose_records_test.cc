#include "mbtrack/io/pose_records.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mbtrack {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mbtrack_poses_" + name)).string();
}

HandPoseRecord MakeHand(Side side, double offset, bool with_params) {
  HandPoseRecord h;
  h.side = side;
  for (int i = 0; i < kHandKeypoints; ++i) h.keypoints_mm[i] = {offset + i, -0.125 * i, 500.0 + i / 3.0};
  if (with_params) {
    const auto p = HandModel::OpenPalmPose({offset, 0, 500});
    h.params.assign(p.begin(), p.end());
  }
  return h;
}

void ExpectSame(const PoseRecord& a, const PoseRecord& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.ms, b.ms);
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.hands.size(), b.hands.size());
  for (size_t h = 0; h < a.hands.size(); ++h) {
    EXPECT_EQ(a.hands[h].side, b.hands[h].side);
    EXPECT_EQ(a.hands[h].params, b.hands[h].params);
    EXPECT_EQ(a.hands[h].status, b.hands[h].status);
    EXPECT_EQ(a.hands[h].fit_explained, b.hands[h].fit_explained);
    EXPECT_EQ(a.hands[h].fit_confirmed, b.hands[h].fit_confirmed);
    EXPECT_EQ(a.hands[h].fit_unexplained_core, b.hands[h].fit_unexplained_core);
    for (int i = 0; i < kHandKeypoints; ++i) EXPECT_EQ(a.hands[h].keypoints_mm[i], b.hands[h].keypoints_mm[i]);
  }
}

TEST(PoseRecords, EveryFormRoundTripsExactly) {
  std::vector<PoseRecord> records(5);
  records[0].frame = 0;  // ground truth: keypoints and params
  records[0].hands = {MakeHand(Side::kRight, 1.0 / 3.0, true)};
  records[1].frame = 1;  // tracker output
  records[1].hands = {MakeHand(Side::kRight, 2, true)};
  records[1].objective = 0.4125;
  records[1].ms = 31.7;
  records[2].frame = 2;  // lost, still with the last estimate; a left hand
  records[2].hands = {MakeHand(Side::kLeft, 3, false)};
  records[2].status = "lost";
  records[3].frame = 3;  // no hand at all
  records[3].status = "no_hand";
  records[4].frame = 4;  // two hands, each with its status and fit
  records[4].hands = {MakeHand(Side::kLeft, 4, true), MakeHand(Side::kRight, 5, true)};
  records[4].objective = 1.5;
  records[4].status = "tracking";
  records[4].hands[0].status = "reinitialized";
  records[4].hands[1].status = "lost";
  records[4].hands[1].fit_explained = 0.625;
  records[4].hands[1].fit_confirmed = 0.5;
  records[4].hands[1].fit_unexplained_core = 0.125;
  const std::string path = TempPath("roundtrip.jsonl");
  WritePoseRecords(path, records);
  const std::vector<PoseRecord> back = ReadPoseRecords(path);
  ASSERT_EQ(back.size(), records.size());
  for (size_t i = 0; i < records.size(); ++i) ExpectSame(records[i], back[i]);
  EXPECT_FALSE(back[2].tracked());
  EXPECT_TRUE(back[1].tracked());
  EXPECT_TRUE(back[4].tracked());
  EXPECT_TRUE(back[4].hands[0].has_pose());
  EXPECT_FALSE(back[4].hands[1].has_pose());
  // The written forms are the documented ones.
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.find("\"hands\""), std::string::npos);
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  EXPECT_NE(line.find("\"hands\""), std::string::npos);
  EXPECT_NE(line.find("\"side\":\"left\""), std::string::npos);
}

TEST(PoseRecords, ReaderSortsByFrameAndSkipsBlankLines) {
  const std::string path = TempPath("unsorted.jsonl");
  PoseRecord a = MakePoseRecord(7, HandModel(), HandModel::OpenPalmPose({0, 0, 600}));
  PoseRecord b = a;
  b.frame = 2;
  {
    std::ofstream out(path);
    out << PoseRecordToJson(a).dump() << "\n\n" << PoseRecordToJson(b).dump() << "\n   \n";
  }
  const auto back = ReadPoseRecords(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].frame, 2);
  EXPECT_EQ(back[1].frame, 7);
}

TEST(PoseRecords, MakePoseRecordUsesForwardKinematics) {
  const HandModel model;
  const auto params = HandModel::OpenPalmPose({10, 20, 700});
  const PoseRecord r = MakePoseRecord(3, model, params);
  ASSERT_EQ(r.hands.size(), 1u);
  EXPECT_EQ(r.hands[0].keypoints_mm[8], model.Keypoints(params)[8]);
  EXPECT_EQ(r.hands[0].params.size(), static_cast<size_t>(kHandParams));
}

TEST(PoseRecords, TwoHandRecordKeepsEachHandsForwardKinematics) {
  const std::vector<HandModel> models = {HandModel(HandSpec::Default(), Side::kLeft), HandModel()};
  std::vector<double> params;
  const auto left = HandModel::OpenPalmPose({80, 0, 600}, Side::kLeft);
  auto right = HandModel::OpenPalmPose({-80, 10, 580}, Side::kRight);
  right[DigitParam(2) + 1] = 0.7;
  params.insert(params.end(), left.begin(), left.end());
  params.insert(params.end(), right.begin(), right.end());
  const PoseRecord r = MakePoseRecord(4, models, params);
  ASSERT_EQ(r.hands.size(), 2u);
  EXPECT_EQ(r.hands[0].side, Side::kLeft);
  EXPECT_EQ(r.hands[1].side, Side::kRight);
  for (int k = 0; k < kHandKeypoints; ++k) {
    EXPECT_EQ(r.hands[0].keypoints_mm[k], models[0].Keypoints(left)[k]);
    EXPECT_EQ(r.hands[1].keypoints_mm[k], models[1].Keypoints(right)[k]);
  }
  // The two-hand form round-trips.
  const PoseRecord back = ParsePoseRecord(PoseRecordToJson(r), "test");
  EXPECT_EQ(back.hands[1].params, r.hands[1].params);
  EXPECT_THROW(MakePoseRecord(4, models, std::span<const double>(params).first(27)), std::invalid_argument);
}

// Each bad line gives a runtime_error naming file:line and what is wrong.
TEST(PoseRecords, BadLinesGiveClearErrors) {
  PoseRecord record;
  record.hands = {MakeHand(Side::kRight, 0, true)};  // keypoint 0 is [0.0, -0.0, 500.0]
  const std::string good = PoseRecordToJson(record).dump();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::pair<std::string, std::string> cases[] = {
      {replace("500.0", "NaN"), ":1: invalid JSON"},
      {replace("500.0", "1e999"), ":1: invalid JSON"},
      {replace("500.0", "\"500\""), "must be a finite number"},
      {replace("\"frame\":0", "\"frame\":-1"), "non-negative integer"},
      {replace("\"frame\":0", "\"frame\":1.5"), "non-negative integer"},
      {replace("\"frame\":0,", ""), "missing \"frame\""},
      {R"({"frame": 0, "keypoints_mm": [[1, 2, 3]]})", "list of 21"},
      {R"({"frame": 0})", "needs a \"status\""},
      {R"({"frame": 0, "hands": [{"keypoints_mm": []}]})", "needs a \"side\""},
      {R"([1, 2])", "must be a JSON object"},
      {replace("\"params\":[", "\"params\":[1,"), "\"params\" must have 27"},
      {good + "\n" + good, "frame 0 appears more than once"},
      {"", "no pose records"},
  };
  for (const auto& [text, message] : cases) {
    const std::string path = TempPath("bad.jsonl");
    std::ofstream(path) << text;
    try {
      ReadPoseRecords(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.jsonl"), std::string::npos) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what << "\nwanted: " << message;
    }
  }
  EXPECT_THROW(ReadPoseRecords(TempPath("missing.jsonl")), std::runtime_error);
  EXPECT_THROW(PoseRecordWriter("/nonexistent/dir/p.jsonl"), std::runtime_error);
}

TEST(PoseRecords, HandObjectRecordsRoundTripInTheHandsForm) {
  PoseRecord r;
  r.frame = 7;
  r.hands = {MakeHand(Side::kRight, 1, true)};
  r.hands[0].status = "tracking";
  ObjectPoseRecord box;
  box.type = "cuboid";
  box.name = "Box";
  box.world_from_object =
      Eigen::Translation3d(1.5, -2, 600) * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  box.size_mm = {53, 54.5, 60};
  r.objects = {box};
  const std::string path = TempPath("objects.jsonl");
  WritePoseRecords(path, {r});
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("\"hands\""), std::string::npos) << line;  // one hand, still the list form
  const PoseRecord back = ReadPoseRecords(path).at(0);
  ExpectSame(r, back);
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].type, "cuboid");
  EXPECT_EQ(back.objects[0].name, "Box");
  EXPECT_EQ(back.objects[0].size_mm, box.size_mm);
  EXPECT_TRUE(back.objects[0].world_from_object.matrix().isApprox(box.world_from_object.matrix(), 1e-15));

  const std::string good = PoseRecordToJson(r).dump();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    return s;
  };
  const std::pair<std::string, std::string> cases[] = {
      {replace("\"size_mm\":[53.0", "\"size_mm\":[-53.0"), "must be positive"},
      {replace("\"type\":\"cuboid\",", ""), "needs a \"type\""},
      {replace("[0.0,0.0,0.0,1.0]", "[0.0,0.0,0.0,2.0]"), "not a rigid transform"},
      {replace("\"world_from_object\":[[", "\"world_from_object\":[[2.0,"), "4 x 4"},
  };
  for (const auto& [text, message] : cases) {
    try {
      ParsePoseRecord(nlohmann::json::parse(text), "x:1");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what() << "\nwanted: " << message;
    }
  }
}

TEST(PoseRecords, TwoHandsOfOneSideAreRejected) {
  PoseRecord r;
  r.hands = {MakeHand(Side::kRight, 0, false), MakeHand(Side::kRight, 1, false)};
  EXPECT_THROW(ParsePoseRecord(PoseRecordToJson(r), "x"), std::invalid_argument);
}

TEST(PoseRecords, WriterFlushesEveryLineAndAppearsOnCommit) {
  const std::string path = TempPath("flush.jsonl");
  std::filesystem::remove(path);
  PoseRecordWriter writer(path);
  writer.Write(MakePoseRecord(0, HandModel(), HandModel::OpenPalmPose({0, 0, 500})));
  // The final name appears only on Commit; the finished lines wait in the temporary file, not
  // in a buffer.
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(ReadPoseRecords(writer.temporary_path()).size(), 1u);
  writer.Commit();
  EXPECT_EQ(ReadPoseRecords(path).size(), 1u);
}

TEST(PoseRecords, WriterWithoutCommitLeavesNothing) {
  const std::string path = TempPath("abandoned.jsonl");
  std::filesystem::remove(path);
  std::string temporary;
  {
    PoseRecordWriter writer(path);
    writer.Write(MakePoseRecord(0, HandModel(), HandModel::OpenPalmPose({0, 0, 500})));
    temporary = writer.temporary_path();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(temporary));
}

}  // namespace
}  // namespace mbtrack
