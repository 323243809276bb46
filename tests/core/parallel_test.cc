#include "pipeline/core/parallel.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace rs {
namespace {

TEST(ParallelFor, EverySlotOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(101, 0);
    ParallelFor(hits.size(), threads, [&](size_t i) { hits[i] += static_cast<int>(i) + 1; });
    for (size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], static_cast<int>(i) + 1) << i;
  }
  int calls = 0;
  ParallelFor(0, 2, [&](size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, RethrowsTheFirstErrorByIndexAfterAllThreadsFinish) {
  std::vector<int> done(40, 0);
  try {
    ParallelFor(done.size(), 2, [&](size_t i) {
      if (i == 7 || i == 30) throw std::runtime_error("item " + std::to_string(i));
      done[i] = 1;
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 7");
  }
  EXPECT_EQ(done[6], 1);  // Thread 0 (even indices) ran on until its own failure at 30.
}

}  // namespace
}  // namespace rs
