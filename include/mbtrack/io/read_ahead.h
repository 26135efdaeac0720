// Reading item i + 1 beside the caller's work on item i (on the caller's thread team, or a
// thread of its own): PNG decoding is a third of a tracked frame's time otherwise. Used by the
// one-camera folder source (io/frame_source.cc) and the multi-view track command.
#pragma once

#include <functional>
#include <future>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "mbtrack/core/parallel.h"

namespace mbtrack {

/// Items 0 .. count - 1 of `read`, in order, each read on another thread one step ahead of the
/// caller. `read` must be safe to run beside the caller's work (e.g. a const, thread-safe
/// reader). A read's exception is rethrown by the Next() that returns its item; the next call
/// goes on with the item after it.
///
/// With a `team` (the one the caller's search runs on), each read is a task of that team
/// (ThreadTeam::Enqueue): its workers share the cores between reading and search. Without, each
/// read gets a thread of its own, which the OS time-slices against the search's workers; these
/// wait for each other at every batch, so a worker descheduled for the reader stalls them all.
template <class T>
class ReadAhead {
 public:
  ReadAhead(int count, std::function<T(int)> read, std::shared_ptr<ThreadTeam> team = nullptr)
      : read_(std::move(read)), team_(std::move(team)), count_(count) {}
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;
  /// Waits for the read in flight, if any (it uses `read`, and perhaps the team).
  ~ReadAhead() {
    if (ahead_.valid()) ahead_.wait();
  }

  int count() const { return count_; }
  /// The index of the item the next Next() returns; count() when all were returned.
  int next_index() const { return next_; }
  bool done() const { return next_ >= count_; }

  /// Item next_index() (waiting for its read), after starting the read of the one after.
  /// std::out_of_range when done().
  T Next() {
    if (done()) throw std::out_of_range("ReadAhead: all " + std::to_string(count_) + " items were read");
    const int i = next_++;
    // One read in flight at a time, each started once the one before is done, so the reads run
    // in order (a team's queue is not strictly FIFO): the first item is waited for before the
    // read of the second starts.
    std::future<T> current = ahead_.valid() ? std::move(ahead_) : Start(i);
    if (next_ < count_) {
      current.wait();
      ahead_ = Start(next_);
    }
    return current.get();
  }

 private:
  std::future<T> Start(int i) {
    if (!team_) return std::async(std::launch::async, [this, i] { return read_(i); });
    auto task = std::make_shared<std::packaged_task<T()>>([this, i] { return read_(i); });
    std::future<T> item = task->get_future();
    team_->Enqueue([task] { (*task)(); });  // the task stores the read's exception, never throws
    return item;
  }

  std::function<T(int)> read_;
  std::shared_ptr<ThreadTeam> team_;
  int count_;
  int next_ = 0;
  std::future<T> ahead_;  // item next_, being read
};

}  // namespace mbtrack
