#include "mbtrack/track/tracking_loop.h"

#include <gtest/gtest.h>

#include <string>

namespace mbtrack {
namespace {

struct FakeFit {
  std::vector<double> params;
  double objective = 0;
  bool rescored = false;
};

// A one-parameter problem: the search returns the pose moved by `step` with E `search_e`, a
// start returns `start_param` with E `start_e` (none when `can_start` is false). A fit is good
// when its E is below 1. Every call is logged.
class FakeProblem : public TrackingProblem<FakeFit> {
 public:
  double step = 1, search_e = 0.5, start_e = 0.2, start_param = 100, rescore_e = -1;
  bool can_start = true, part_lost = false;
  std::string log;

  void Observe(std::span<const double> pose) override {
    log += 'O';
    log += std::to_string(static_cast<int>(pose[0]));
    log += ' ';
  }
  FakeFit Search(std::span<const double> pose) override {
    log += "S ";
    return {{pose[0] + step}, search_e};
  }
  std::optional<FakeFit> Start(std::span<const double> tracked) override {
    if (!tracked.empty()) log += "T ";
    log += "B ";
    if (!can_start) return std::nullopt;
    return FakeFit{{start_param}, start_e};
  }
  void Rescore(FakeFit* tracked) override {
    log += "R ";
    tracked->rescored = true;
    if (rescore_e >= 0) tracked->objective = rescore_e;
  }
  double Objective(const FakeFit& fit) const override { return fit.objective; }
  std::span<const double> ParamsOf(const FakeFit& fit) const override { return fit.params; }
  LoopVerdict Judge(FakeFit* fit) override {
    log += "J ";
    return fit->objective < 1 ? LoopVerdict::kGood : part_lost ? LoopVerdict::kPartLost : LoopVerdict::kDoubtful;
  }
};

TEST(TrackingLoop, TracksFromThePoseAndRejectsTrackingWithoutOne) {
  FakeProblem p;
  TrackingLoop<FakeFit> loop(3);
  EXPECT_THROW(loop.Track(p), std::logic_error);
  loop.SetPose(std::vector<double>{10});
  for (int f = 0; f < 3; ++f) {
    const TrackingStep<FakeFit> s = loop.Track(p);
    EXPECT_TRUE(s.good());
    EXPECT_FALSE(s.started || s.kept);
    EXPECT_EQ(s.doubtful_before, 0);
    EXPECT_EQ(s.fit.params[0], 11 + f);
  }
  EXPECT_EQ(p.log, "O10 S J O11 S J O12 S J ");  // a good fit never starts afresh
  EXPECT_EQ(*loop.pose(), std::vector<double>{13});
}

TEST(TrackingLoop, ADoubtfulFitIsComparedWhenDueAndTheLowerEKept) {
  FakeProblem p;
  p.search_e = 5;  // doubtful every frame
  TrackingLoop<FakeFit> loop(2);
  loop.SetPose(std::vector<double>{0});
  EXPECT_FALSE(loop.Track(p).started);  // the first doubtful frame: not due yet
  EXPECT_EQ(p.log, "O0 S J ");
  const TrackingStep<FakeFit> s = loop.Track(p);  // the second: compared, the start wins
  EXPECT_EQ(p.log, "O0 S J O1 S J T B R J ");     // the start is given the tracked fit, then judged
  EXPECT_EQ(s.doubtful_before, 1);
  EXPECT_TRUE(s.started);
  EXPECT_TRUE(s.good());
  EXPECT_EQ(*loop.pose(), std::vector<double>{100});
  EXPECT_EQ(loop.schedule().doubtful(), 0);  // the good start restarts the count
}

TEST(TrackingLoop, TheTrackedFitIsKeptWhenItsRescoredEIsLowerAndTheWaitDoubles) {
  FakeProblem p;
  p.search_e = 5;
  p.start_e = 3;
  p.rescore_e = 2;  // on the start's observation the tracked fit explains the frame better
  TrackingLoop<FakeFit> loop(1);
  loop.SetPose(std::vector<double>{0});
  std::string due;
  for (int f = 0; f < 8; ++f) {
    const TrackingStep<FakeFit> s = loop.Track(p);
    due += s.kept ? 'K' : '.';
    EXPECT_FALSE(s.started);
    if (s.kept) {
      EXPECT_TRUE(s.fit.rescored);
      EXPECT_EQ(s.fit.objective, 2);
      EXPECT_EQ(s.fit.params[0], f + 1);  // the tracked fit
    }
  }
  EXPECT_EQ(due, "K.K...K.");  // due after 1 doubtful frame, then after waits of 2 and 4
}

TEST(TrackingLoop, NoStartCountsAsKeptAStartIsJudgedAndRecorded) {
  FakeProblem p;
  p.search_e = 5;
  p.can_start = false;
  TrackingLoop<FakeFit> loop(1);
  EXPECT_FALSE(loop.Start(p).has_value());
  EXPECT_FALSE(loop.pose().has_value());
  loop.SetPose(std::vector<double>{0});
  const TrackingStep<FakeFit> s = loop.Track(p);
  EXPECT_FALSE(s.started || s.kept);
  EXPECT_FALSE(s.good());
  EXPECT_EQ(p.log, "B O0 S J T B ");    // no Rescore without a start to compare with
  EXPECT_FALSE(loop.schedule().Due());  // the next try waits longer
  p.can_start = true;
  p.start_e = 3;  // a doubtful start: the schedule goes on, one more doubtful frame
  const std::optional<TrackingStep<FakeFit>> start = loop.Start(p);
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(start->started);
  EXPECT_FALSE(start->good());
  EXPECT_EQ(start->doubtful_before, 1);
  EXPECT_EQ(*loop.pose(), std::vector<double>{100});
  EXPECT_EQ(loop.schedule().doubtful(), 2);
  loop.SetPose(std::vector<double>{7});  // a mode's refit: the schedule goes on
  EXPECT_EQ(*loop.pose(), std::vector<double>{7});
  EXPECT_EQ(loop.schedule().doubtful(), 2);
  loop.SetPose(std::nullopt);
  EXPECT_FALSE(loop.pose().has_value());
  EXPECT_EQ(loop.schedule().doubtful(), 2);
  loop.Reset();
  EXPECT_EQ(loop.schedule().doubtful(), 0);
}

TEST(TrackingLoop, APartLostIsDoubtfulButNeverComparedWithAWholeStart) {
  FakeProblem p;
  p.search_e = 5;
  p.part_lost = true;
  TrackingLoop<FakeFit> loop(1);
  loop.SetPose(std::vector<double>{0});
  for (int f = 0; f < 3; ++f) {
    const TrackingStep<FakeFit> s = loop.Track(p);
    EXPECT_EQ(s.verdict, LoopVerdict::kPartLost);
    EXPECT_FALSE(s.good() || s.started || s.kept);
  }
  EXPECT_EQ(p.log, "O0 S J O1 S J O2 S J ");
  EXPECT_EQ(loop.schedule().doubtful(), 3);
}

}  // namespace
}  // namespace mbtrack
