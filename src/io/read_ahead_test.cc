#include "mbtrack/io/read_ahead.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

namespace mbtrack {
namespace {

TEST(ReadAhead, ReturnsEveryItemInOrderReadOnAnotherThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> on_caller{0}, reads{0};
  ReadAhead<int> items(5, [&](int i) {
    if (std::this_thread::get_id() == caller) ++on_caller;
    ++reads;
    return 10 * i;
  });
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

TEST(ReadAhead, AFailedReadSurfacesAtItsItemAndTheNextGoesOn) {
  ReadAhead<std::string> items(4, [](int i) {
    if (i == 1) throw std::runtime_error("item 1 is corrupt");
    return std::to_string(i);
  });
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

TEST(ReadAhead, NoItemsAndAnAbandonedReadAreSafe) {
  ReadAhead<int> none(0, [](int) -> int { throw std::logic_error("never called"); });
  EXPECT_TRUE(none.done());
  std::atomic<int> reads{0};
  {
    ReadAhead<int> items(3, [&](int i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ++reads;
      return i;
    });
    EXPECT_EQ(items.Next(), 0);
  }  // destroyed with item 1's read in flight: it is waited for, not left running
  EXPECT_EQ(reads.load(), 2);
}

}  // namespace
}  // namespace mbtrack
