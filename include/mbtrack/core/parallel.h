// A fixed-size thread team and a ParallelFor over index ranges.
//
// Work is split into independent items (hypotheses, DE trial vectors); each item writes only its
// own outputs, so results do not depend on the number of threads or on scheduling. Each running
// task gets a `slot` in [0, num_threads()) that indexes per-thread scratch state (one State per
// slot, allocated once), so no allocation happens per item.
#pragma once

#include <functional>
#include <memory>

namespace mbtrack {

/// A team of `num_threads` workers (oneTBB task arena). Thread-safe to call from one caller
/// thread at a time.
class ThreadTeam {
 public:
  /// num_threads <= 0 means all hardware threads.
  explicit ThreadTeam(int num_threads = 0);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int num_threads() const { return num_threads_; }

  /// Calls fn(begin, end, slot) on disjoint chunks covering [0, n); blocks until all are done.
  /// `grain` is the smallest chunk size. Exceptions thrown by fn propagate to the caller. The
  /// caller's thread runs only this loop's chunks while it waits (never an Enqueue()d task).
  void ParallelFor(int n, int grain, const std::function<void(int begin, int end, int slot)>& fn);

  /// Runs `task` on one of the team's workers, between or beside ParallelFor chunks, and
  /// returns at once; with one thread the team has no worker, and `task` runs on a thread of
  /// its own. A long task (reading the next frame) then takes a worker while the caller's
  /// ParallelFor calls go on with the threads left, instead of the OS time-slicing three
  /// threads on two cores. `task` must not throw; it must finish before the team is destroyed.
  void Enqueue(std::function<void()> task);

 private:
  struct Impl;
  int num_threads_;
  std::unique_ptr<Impl> impl_;
};

/// Number of hardware threads of this machine (at least 1).
int HardwareThreads();

}  // namespace mbtrack
