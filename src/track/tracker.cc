#include "mbtrack/track/tracker.h"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace mbtrack {

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracked:
      return "tracking";
    case TrackStatus::kInitialized:
      return "reinitialized";
    case TrackStatus::kLost:
      return "lost";
    case TrackStatus::kNoHand:
      return "no_hand";
    case TrackStatus::kNoDepth:
      return "no_depth";
  }
  return "?";
}

Tracker::Tracker(std::unique_ptr<TrackingMode> mode) : mode_(std::move(mode)) {
  if (!mode_) throw std::invalid_argument("Tracker: no mode");
  loop_ = TrackingLoop<TrackResult>(mode_->reinit_after());
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

void Tracker::SetPose(std::span<const double> params) {
  std::vector<double> pose = mode_->CheckPose(params);
  Reset();
  loop_.SetPose(std::move(pose));
}

void Tracker::Reset() {
  loop_.Reset();
  mode_->Reset();
}

TrackResult Tracker::Track(const MultiFrame& frame) {
  using Clock = std::chrono::steady_clock;
  const auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  const std::int64_t before = mode_->evaluations();
  const auto t0 = Clock::now();
  const std::optional<TrackStatus> nothing = mode_->Begin(frame, frames_++, loop_.pose());
  const double begin_ms = ms_since(t0);
  std::optional<TrackingStep<TrackResult>> step;
  bool tracking = false;
  if (!nothing) {
    tracking = loop_.pose().has_value();
    step = tracking ? std::optional(loop_.Track(*mode_)) : loop_.Start(*mode_);
  }
  TrackResult result;
  if (step) {
    mode_->End(*step, tracking, loop_);
    result = std::move(step->fit);
    result.started = step->started;
    result.observe_ms = begin_ms + step->observe_ms;
  } else {  // nothing in view, or a start that found nothing: start afresh when it comes back
    Reset();
    result = mode_->Empty(nothing.value_or(TrackStatus::kNoHand));
    result.observe_ms = begin_ms;
  }
  result.search_ms = ms_since(t0) - result.observe_ms;
  result.evaluations += mode_->evaluations() - before;
  return result;
}

}  // namespace mbtrack
