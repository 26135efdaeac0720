#include "mbtrack/io/read_ahead.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mbtrack {
namespace {

// Each test runs with the reads on threads of their own (0) and as tasks of a team of 1 or 2.
class ReadAheadTest : public ::testing::TestWithParam<int> {
 protected:
  std::shared_ptr<ThreadTeam> team() const { return GetParam() ? std::make_shared<ThreadTeam>(GetParam()) : nullptr; }
};

TEST_P(ReadAheadTest, ReturnsEveryItemInOrderReadOnAnotherThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> on_caller{0}, reads{0};
  ReadAhead<int> items(
      5,
      [&](int i) {
        if (std::this_thread::get_id() == caller) ++on_caller;
        ++reads;
        return 10 * i;
      },
      team());
  EXPECT_EQ(items.count(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(items.next_index(), i);
    EXPECT_EQ(items.Next(), 10 * i);
  }
  EXPECT_TRUE(items.done());
  EXPECT_THROW(items.Next(), std::out_of_range);
  EXPECT_EQ(reads.load(), 5);  // each item read once, none beyond the last
  EXPECT_EQ(on_caller.load(), 0);
}

TEST_P(ReadAheadTest, AFailedReadSurfacesAtItsItemAndTheNextGoesOn) {
  ReadAhead<std::string> items(
      4,
      [](int i) {
        if (i == 1) throw std::runtime_error("item 1 is corrupt");
        return std::to_string(i);
      },
      team());
  EXPECT_EQ(items.Next(), "0");
  try {
    items.Next();
    ADD_FAILURE() << "expected the read error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 1 is corrupt");
  }
  EXPECT_EQ(items.Next(), "2");
  EXPECT_EQ(items.Next(), "3");
}

TEST_P(ReadAheadTest, NoItemsAndAnAbandonedReadAreSafe) {
  ReadAhead<int> none(
      0, [](int) -> int { throw std::logic_error("never called"); }, team());
  EXPECT_TRUE(none.done());
  std::atomic<int> reads{0};
  {
    ReadAhead<int> items(
        3,
        [&](int i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
          ++reads;
          return i;
        },
        team());
    EXPECT_EQ(items.Next(), 0);
  }  // destroyed with item 1's read in flight: it is waited for, not left running
  EXPECT_EQ(reads.load(), 2);
}

// Reads start in item order, one after the other, on a team of two as well (whose task queue
// alone would not keep the order).
TEST_P(ReadAheadTest, ReadsRunOneAtATimeInOrder) {
  std::mutex mutex;
  std::vector<int> started;
  std::atomic<int> in_flight{0}, most_in_flight{0};
  ReadAhead<int> items(
      50,
      [&](int i) {
        const int now = ++in_flight;
        int most = most_in_flight;
        while (now > most && !most_in_flight.compare_exchange_weak(most, now)) {
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          started.push_back(i);
        }
        --in_flight;
        return i;
      },
      team());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(items.Next(), i);
  std::vector<int> order(50);
  for (int i = 0; i < 50; ++i) order[i] = i;
  EXPECT_EQ(started, order);
  EXPECT_EQ(most_in_flight.load(), 1);
}

// The point of reading on the team: the caller's ParallelFor goes on while a read holds a
// worker (or, in a team of one, its own thread), and both give their results.
TEST(ReadAhead, TheTeamSearchesWhileItReads) {
  for (int threads : {1, 2}) {
    const auto team = std::make_shared<ThreadTeam>(threads);
    std::atomic<bool> release{false}, first_read{false};
    ReadAhead<int> items(
        2,
        [&](int i) {
          // Item 1 holds its thread until the search below is done. It starts only once item 0
          // is read (ReadsRunOneAtATimeInOrder); the guard keeps a regression of that order a
          // failure of that test rather than a deadlock of this one (real reads never wait for
          // the caller).
          if (i == 0) first_read = true;
          if (i == 1 && first_read) {
            while (!release) std::this_thread::yield();
          }
          return i;
        },
        team);
    EXPECT_EQ(items.Next(), 0);  // item 1 is now being read, and waits for the search below
    std::vector<int> covered(1000, 0);
    team->ParallelFor(1000, 10, [&](int begin, int end, int /*slot*/) {
      for (int i = begin; i < end; ++i) ++covered[i];
    });
    EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), 1000) << threads << " threads";
    release = true;
    EXPECT_EQ(items.Next(), 1);
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, ReadAheadTest, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return param_info.param ? "team_of_" + std::to_string(param_info.param)
                                                   : std::string("own_thread");
                         });

}  // namespace
}  // namespace mbtrack
