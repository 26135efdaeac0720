#include "mbtrack/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <thread>

namespace mbtrack {

struct ThreadTeam::Impl {
  explicit Impl(int n) : arena(n) {}
  tbb::task_arena arena;
};

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

ThreadTeam::ThreadTeam(int num_threads)
    : num_threads_(num_threads > 0 ? num_threads : HardwareThreads()), impl_(std::make_unique<Impl>(num_threads_)) {}

ThreadTeam::~ThreadTeam() = default;

void ThreadTeam::ParallelFor(int n, int grain, const std::function<void(int begin, int end, int slot)>& fn) {
  if (n <= 0) return;
  grain = std::max(1, grain);
  if (num_threads_ == 1 || n <= grain) {
    fn(0, n, 0);
    return;
  }
  impl_->arena.execute([&] {
    // Isolated: while waiting for the other chunks the caller may not pick up an enqueued task
    // (a frame being read) and hold the loop up for its whole length.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, n, grain), [&](const tbb::blocked_range<int>& r) {
        const int slot = tbb::this_task_arena::current_thread_index();
        fn(r.begin(), r.end(), slot);
      });
    });
  });
}

void ThreadTeam::Enqueue(std::function<void()> task) {
  if (num_threads_ == 1) {
    std::thread(std::move(task)).detach();
  } else {
    impl_->arena.enqueue(std::move(task));
  }
}

}  // namespace mbtrack
