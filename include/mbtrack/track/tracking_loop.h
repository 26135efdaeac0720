// The per-frame loop that the tracking modes share (docs/one_tracker_plan.md).
//
// With a pose to track from, every frame is: observe around the previous solution; search from
// it; judge the fit; when the fit is doubtful and its ReinitSchedule says a comparison is due,
// start afresh on the same frame, score both on the same observation and keep the lower E;
// record the verdict. Without a pose, the frame is a start, judged and recorded alike. A mode
// supplies what differs (its cues, objective, search, start and verdict) as a TrackingProblem;
// the loop owns the order of the steps, the schedule and the pose.
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mbtrack/track/hand_search.h"

namespace mbtrack {

/// A mode's verdict on a frame's fit.
enum class LoopVerdict {
  kGood,
  /// Not to be trusted: compared with a fresh start when the schedule says so.
  kDoubtful,
  /// A part (one of two hands) is lost: doubtful, but the mode starts that part again on the
  /// next frame, with the others held, rather than the whole model now.
  kPartLost,
};

/// What a mode supplies to TrackingLoop, over the frame it was last given (the mode sets the
/// frame before it calls the loop). `Fit` is the mode's per-frame solution: its parameters and
/// whatever the mode measures of them (terms, keypoints, quality, statuses).
template <class Fit>
class TrackingProblem {
 public:
  virtual ~TrackingProblem() = default;
  /// Observes the frame around `pose`, the previous solution.
  virtual void Observe(std::span<const double> pose) = 0;
  /// The frame's search from `pose`, on the observation Observe made.
  virtual Fit Search(std::span<const double> pose) = 0;
  /// A start on the frame; it observes the frame in its own way and leaves that observation
  /// current. `tracked` is empty without a pose, else the doubtful fit's parameters the start
  /// will be compared with (a mode may take them as a prior). Empty when the frame cannot give
  /// one (no hand found).
  virtual std::optional<Fit> Start(std::span<const double> tracked) = 0;
  /// Scores `tracked` on the current observation (the one the last Start left), so that a
  /// tracked fit and a fresh start are compared alike; a mode whose E are comparable across
  /// observations may leave it as it is.
  virtual void Rescore(Fit* tracked) = 0;
  virtual double Objective(const Fit& fit) const = 0;
  virtual std::span<const double> ParamsOf(const Fit& fit) const = 0;
  /// The verdict on the current observation; what it measured may be kept in the fit. Asked
  /// after a search or start, and again after a comparison.
  virtual LoopVerdict Judge(Fit* fit) = 0;
};

/// One frame of TrackingLoop::Track or Start.
template <class Fit>
struct TrackingStep {
  Fit fit;
  LoopVerdict verdict = LoopVerdict::kDoubtful;  // recorded in the schedule (good or not)
  bool good() const { return verdict == LoopVerdict::kGood; }
  /// The fit is a start: Start's, or a fresh one that replaced the doubtful tracked fit.
  bool started = false;
  /// A fresh start was compared with the doubtful tracked fit and lost to it.
  bool kept = false;
  /// Doubtful frames in a row before this one.
  int doubtful_before = 0;
  double observe_ms = 0;  // Observe
  double search_ms = 0;   // everything after it: search, verdicts, any start and rescoring
};

/// The loop. Holds the pose to track from and the re-initialization schedule.
template <class Fit>
class TrackingLoop {
 public:
  /// `reinit_after`: doubtful frames in a row before a fresh start is compared (ReinitSchedule).
  explicit TrackingLoop(int reinit_after = 0) : schedule_(reinit_after) {}

  const std::optional<std::vector<double>>& pose() const { return pose_; }
  /// The pose to track from, or none (the next frame is a start); the schedule goes on. For a
  /// mode's own changes: a refit of the frame's fit, a part lost.
  void SetPose(std::optional<std::vector<double>> params) { pose_ = std::move(params); }
  /// A new sequence, or the hands gone from view: no pose, and the schedule starts over.
  void Reset() {
    pose_.reset();
    schedule_.Reset();
  }
  const ReinitSchedule& schedule() const { return schedule_; }

  /// A start on the problem's frame, judged and its verdict recorded (the schedule goes on: a
  /// doubtful start after a loss is one more doubtful frame); it becomes the pose to track
  /// from. Empty, the pose and the schedule left as they were, when the frame cannot give one.
  std::optional<TrackingStep<Fit>> Start(TrackingProblem<Fit>& problem) {
    const auto t0 = Clock::now();
    std::optional<Fit> fit = problem.Start({});
    if (!fit) return std::nullopt;
    TrackingStep<Fit> step{std::move(*fit)};
    step.started = true;
    step.doubtful_before = schedule_.doubtful();
    Finish(problem, &step);
    step.search_ms = MsSince(t0);
    return step;
  }

  /// One frame from the pose (std::logic_error without one).
  TrackingStep<Fit> Track(TrackingProblem<Fit>& problem) {
    if (!pose_) throw std::logic_error("TrackingLoop::Track: no pose to track from");
    const auto t0 = Clock::now();
    problem.Observe(*pose_);
    const auto t1 = Clock::now();
    TrackingStep<Fit> step{problem.Search(*pose_)};
    step.doubtful_before = schedule_.doubtful();
    step.verdict = problem.Judge(&step.fit);
    if (step.verdict == LoopVerdict::kDoubtful && schedule_.Due()) {
      std::optional<Fit> fresh = problem.Start(problem.ParamsOf(step.fit));
      if (fresh) {
        problem.Rescore(&step.fit);
        if (problem.Objective(*fresh) < problem.Objective(step.fit)) {
          step.fit = std::move(*fresh);
          step.started = true;
          schedule_.Replaced();
        } else {
          step.kept = true;
          schedule_.Kept();
        }
      } else {
        schedule_.Kept();  // nothing to compare with: wait longer before the next try
      }
    }
    if (step.started || step.kept) {
      Finish(problem, &step);
    } else {
      Record(problem, &step);
    }
    step.observe_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    step.search_ms = MsSince(t1);
    return step;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double MsSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  }
  // Judges the fit on the current observation, then records it.
  void Finish(TrackingProblem<Fit>& problem, TrackingStep<Fit>* step) {
    step->verdict = problem.Judge(&step->fit);
    Record(problem, step);
  }
  // The verdict into the schedule; the fit becomes the pose.
  void Record(TrackingProblem<Fit>& problem, TrackingStep<Fit>* step) {
    schedule_.Record(step->good());
    const std::span<const double> p = problem.ParamsOf(step->fit);
    pose_.emplace(p.begin(), p.end());
  }

  ReinitSchedule schedule_;
  std::optional<std::vector<double>> pose_;
};

}  // namespace mbtrack
