// The worker pool and the parallel loops on it: every index runs exactly once, whoever
// calls, however often, nested or from two threads at once, and in a forked child.
#include "core/worker_pool.h"

#include <atomic>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/parallel_for.h"

namespace shankcal::internal {
namespace {

// Runs RunOnThreads(count) and returns how often each index ran.
std::vector<int> TimesEachIndexRan(std::size_t count) {
  std::vector<std::atomic<int>> runs(count);
  RunOnThreads(count, [&](std::size_t i) { runs[i].fetch_add(1); });
  std::vector<int> out;
  for (const auto& r : runs) out.push_back(r.load());
  return out;
}

TEST(WorkerPool, EveryIndexRunsOnceAndIndexZeroOnTheCaller) {
  for (std::size_t count : {1, 2, 3, 8}) {
    EXPECT_EQ(TimesEachIndexRan(count), std::vector<int>(count, 1)) << count << " threads";
  }
  std::thread::id ran_on;
  RunOnThreads(2, [&](std::size_t i) {
    if (i == 0) ran_on = std::this_thread::get_id();
  });
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST(WorkerPool, ManySectionsInARowRunEachIndexOnceAndEndTogether) {
  // Each index counts its runs: a worker that ran a section twice, missed one, or was
  // still running when the call returned would leave the two counts apart.
  std::vector<long> runs(2, 0);
  for (long section = 1; section <= 20000; ++section) {
    RunOnThreads(2, [&](std::size_t i) { runs[i] += 1; });
    ASSERT_EQ(runs, std::vector<long>(2, section)) << "section " << section;
  }
}

TEST(WorkerPool, WorkersWakeFromSleepAfterALongPause) {
  for (int pause = 0; pause < 5; ++pause) {
    // Far longer than the workers yield before they sleep.
    std::this_thread::sleep_for(std::chrono::microseconds(kWorkerSpinMicroseconds * 10));
    EXPECT_EQ(TimesEachIndexRan(2), std::vector<int>(2, 1));
  }
}

TEST(WorkerPool, ACallFromInsideARunGetsThreadsOfItsOwn) {
  std::vector<std::atomic<int>> inner(4);
  RunOnThreads(2, [&](std::size_t i) {
    RunOnThreads(2, [&](std::size_t j) { inner[2 * i + j].fetch_add(1); });
  });
  for (const auto& r : inner) EXPECT_EQ(r.load(), 1);
}

TEST(WorkerPool, TwoCallersAtOnceBothFinishEverySection) {
  std::atomic<long> total{0};
  const auto caller = [&] {
    for (int section = 0; section < 2000; ++section) {
      RunOnThreads(2, [&](std::size_t) { total.fetch_add(1); });
    }
  };
  std::thread other(caller);
  caller();
  other.join();
  EXPECT_EQ(total.load(), 2 * 2000 * 2);
}

TEST(WorkerPool, AForkedChildRunsSectionsWithAPoolOfItsOwn) {
  EXPECT_EQ(TimesEachIndexRan(2), std::vector<int>(2, 1));  // the parent's pool is started
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The parent's workers do not exist here: a section on them would never finish.
    const bool ok = TimesEachIndexRan(2) == std::vector<int>(2, 1);
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ParallelForBlocks, GivesEachThreadOneContiguousBlockInOrder) {
  // The blocks are what per-block sums depend on: the same for any run.
  std::vector<std::pair<std::size_t, std::size_t>> blocks(3);
  std::atomic<int> calls{0};
  ParallelForBlocks(10, 3, [&](std::size_t begin, std::size_t end) {
    blocks[begin / 4] = {begin, end};
    calls.fetch_add(1);
  });
  EXPECT_EQ(calls.load(), 3);
  EXPECT_EQ(blocks, (std::vector<std::pair<std::size_t, std::size_t>>{{0, 4}, {4, 8}, {8, 10}}));
}

}  // namespace
}  // namespace shankcal::internal
