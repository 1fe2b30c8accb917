#include "common/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ffd {
namespace {

TEST(ParallelForTest, CallsEveryIndexOnce) {
  for (int threads : {0, 1, 3, 16}) {
    std::vector<std::atomic<int>> calls(101);
    ParallelFor(calls.size(), threads, [&](size_t i) { ++calls[i]; });
    for (size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i], 1) << i << " " << threads;
  }
  ParallelFor(0, 4, [](size_t) { FAIL() << "no index to call"; });
}

TEST(ParallelForTest, OneThreadRunsInOrderOnTheCaller) {
  std::vector<size_t> order;
  const std::thread::id caller = std::this_thread::get_id();
  ParallelFor(5, 1, [&](size_t i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
}

// On one thread the first failure stops the loop at once: index 3 throws, 4.. never run.
TEST(ParallelForTest, FirstExceptionStopsHandingOutWorkAndIsRethrown) {
  std::vector<size_t> ran;
  try {
    ParallelFor(10, 1, [&](size_t i) {
      ran.push_back(i);
      if (i == 3) throw std::runtime_error("index 3");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 3");
  }
  EXPECT_EQ(ran, (std::vector<size_t>{0, 1, 2, 3}));
}

// Many threads: every index throws, one exception comes back, and far fewer than all 10000
// indices ran (each thread stops after its first failure).
TEST(ParallelForTest, ManyThreadsRethrowOneExceptionAfterJoining) {
  std::atomic<int> ran{0};
  EXPECT_THROW(ParallelFor(10000, 4,
                           [&](size_t) {
                             ++ran;
                             throw std::invalid_argument("bad");
                           }),
               std::invalid_argument);
  EXPECT_LE(ran.load(), 4);
}

}  // namespace
}  // namespace ffd
