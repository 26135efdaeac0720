#include "mbtrack/track/tracker.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace mbtrack {
namespace {

// A one-parameter mode: the search moves the pose by 1 (E 0.5, good), a start gives 100 (E 0.2;
// none when `can_start` is false). A frame whose view has no depth has nothing to track; one
// with no views is invalid. Every hook is logged with what it was given.
class FakeMode : public TrackingMode {
 public:
  bool can_start = true;
  std::int64_t scored = 0;     // evaluations() reports it
  std::int64_t end_extra = 0;  // added by End to the result's evaluations
  std::string log;

  int num_params() const override { return 1; }
  int reinit_after() const override { return 2; }
  std::vector<LabelInfo> Labels() const override { return {}; }
  std::vector<Primitive> Primitives(std::span<const double>) const override { return {}; }
  std::vector<double> CheckPose(std::span<const double> params) const override {
    if (params.size() != 1) throw std::invalid_argument("one parameter");
    return {params[0]};
  }
  void Reset() override { log += "reset "; }
  std::optional<TrackStatus> Begin(const MultiFrame& frame, std::int64_t index,
                                   const std::optional<std::vector<double>>& pose) override {
    if (frame.views.empty()) throw std::invalid_argument("no view");
    log += "begin" + std::to_string(index) + (pose ? "@" + std::to_string(static_cast<int>((*pose)[0])) : "") + " ";
    if (frame.views[0].depth_mm.empty()) return TrackStatus::kNoDepth;
    return std::nullopt;
  }
  void End(TrackingStep<TrackResult>& step, bool tracking, TrackingLoop<TrackResult>&) override {
    log += tracking ? "end-tracked " : "end-started ";
    step.fit.status = step.started ? TrackStatus::kInitialized : TrackStatus::kTracked;
    step.fit.evaluations = end_extra;
  }
  TrackResult Empty(TrackStatus status) const override {
    TrackResult r;
    r.status = status;
    r.parts.resize(1);
    r.parts[0].status = status;
    return r;
  }
  std::int64_t evaluations() const override { return scored; }

 private:
  void Observe(std::span<const double>) override {}
  TrackResult Search(std::span<const double> pose) override { return Fit(pose[0] + 1, 0.5, 10); }
  std::optional<TrackResult> Start(std::span<const double>) override {
    if (!can_start) return std::nullopt;
    return Fit(100, 0.2, 50);
  }
  void Rescore(TrackResult*) override {}
  double Objective(const TrackResult& fit) const override { return fit.objective; }
  std::span<const double> ParamsOf(const TrackResult& fit) const override { return fit.params; }
  LoopVerdict Judge(TrackResult* fit) override {
    return fit->objective < 1 ? LoopVerdict::kGood : LoopVerdict::kDoubtful;
  }

  TrackResult Fit(double param, double objective, int cost) {
    scored += cost;
    TrackResult r;
    r.params = {param};
    r.objective = objective;
    r.parts.resize(1);
    r.parts[0].has_pose = true;
    r.parts[0].params = r.params;
    return r;
  }
};

MultiFrame WithDepth() { return DepthFrame(Image<float>(4, 4, 1000.0f)); }
MultiFrame WithoutDepth() { return DepthFrame(Image<float>()); }

TEST(Tracker, StartsWithoutAPoseThenTracksFromIt) {
  auto owned = std::make_unique<FakeMode>();
  FakeMode& mode = *owned;
  Tracker tracker(std::move(owned));
  mode.end_extra = 3;
  const TrackResult first = tracker.Track(WithDepth());
  EXPECT_EQ(first.status, TrackStatus::kInitialized);
  EXPECT_TRUE(first.started);
  EXPECT_EQ(first.params, std::vector<double>{100});
  EXPECT_EQ(first.evaluations, 50 + 3);  // the mode's count over the frame, plus End's own
  ASSERT_TRUE(tracker.pose());
  EXPECT_EQ(*tracker.pose(), std::vector<double>{100});
  const TrackResult second = tracker.Track(WithDepth());
  EXPECT_EQ(second.status, TrackStatus::kTracked);
  EXPECT_EQ(second.params, std::vector<double>{101});
  EXPECT_EQ(second.evaluations, 10 + 3);
  EXPECT_FALSE(second.started);
  EXPECT_EQ(mode.log, "begin0 end-started begin1@100 end-tracked ");
  EXPECT_GE(second.observe_ms, 0);
  EXPECT_GE(second.search_ms, 0);
}

TEST(Tracker, AFrameWithNothingToTrackForgetsThePose) {
  auto owned = std::make_unique<FakeMode>();
  FakeMode& mode = *owned;
  Tracker tracker(std::move(owned));
  tracker.SetPose(std::vector<double>{7});
  mode.log.clear();
  const TrackResult none = tracker.Track(WithoutDepth());
  EXPECT_EQ(none.status, TrackStatus::kNoDepth);
  EXPECT_FALSE(none.has_pose());
  ASSERT_EQ(none.parts.size(), 1u);
  EXPECT_EQ(none.parts[0].status, TrackStatus::kNoDepth);
  EXPECT_FALSE(tracker.pose());
  EXPECT_EQ(mode.log, "begin0@7 reset ");
  // A start that finds nothing: no hand, nothing to track from.
  mode.can_start = false;
  EXPECT_EQ(tracker.Track(WithDepth()).status, TrackStatus::kNoHand);
  EXPECT_FALSE(tracker.pose());
  mode.can_start = true;
  EXPECT_EQ(tracker.Track(WithDepth()).status, TrackStatus::kInitialized);
}

TEST(Tracker, SetPoseChecksBeforeItForgets) {
  auto owned = std::make_unique<FakeMode>();
  FakeMode& mode = *owned;
  Tracker tracker(std::move(owned));
  tracker.SetPose(std::vector<double>{7});
  EXPECT_THROW(tracker.SetPose(std::vector<double>{1, 2}), std::invalid_argument);
  ASSERT_TRUE(tracker.pose());  // a bad pose leaves the good one
  EXPECT_EQ(*tracker.pose(), std::vector<double>{7});
  EXPECT_THROW(tracker.Track(MultiFrame{}), std::invalid_argument);
  EXPECT_EQ(mode.log, "reset ");
  EXPECT_THROW(Tracker(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace mbtrack
