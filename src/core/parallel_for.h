// Running the indices [0, count) on threads (internal), the process's workers
// (core/worker_pool.h).
#pragma once

#include <algorithm>
#include <cstddef>

#include "core/worker_pool.h"

namespace shankcal::internal {

// Splits [0, count) into one contiguous block per thread. Each block is processed in
// order by one thread, so results written per index, and sums taken per block, are the
// same for any thread count.
template <typename BlockFunction>
void ParallelForBlocks(std::size_t count, int threads, const BlockFunction& process_block) {
  const std::size_t thread_count =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)),
                            std::max<std::size_t>(1, count));
  if (thread_count <= 1) {
    process_block(std::size_t{0}, count);
    return;
  }
  const std::size_t block = (count + thread_count - 1) / thread_count;
  RunOnThreads(thread_count, [&](std::size_t t) {
    const std::size_t begin = std::min(count, t * block);
    process_block(begin, std::min(count, begin + block));
  });
}

}  // namespace shankcal::internal
