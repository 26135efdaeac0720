#include "mbtrack/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace mbtrack {
namespace {

TEST(ThreadTeam, ParallelForCoversEveryIndexOnceWithValidSlots) {
  for (int threads : {1, 2, 4}) {
    ThreadTeam team(threads);
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<bool> slot_ok{true};
    team.ParallelFor(1000, 7, [&](int begin, int end, int slot) {
      if (slot < 0 || slot >= team.num_threads()) slot_ok = false;
      for (int i = begin; i < end; ++i) ++hits[i];
    });
    EXPECT_TRUE(slot_ok);
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
}

TEST(ThreadTeam, ExceptionsReachTheCaller) {
  ThreadTeam team(2);
  EXPECT_THROW(team.ParallelFor(100, 1,
                                [](int begin, int, int) {
                                  if (begin == 0) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
  team.ParallelFor(0, 1, [](int, int, int) { FAIL() << "no work for n = 0"; });
}

}  // namespace
}  // namespace mbtrack
