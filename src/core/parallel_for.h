// Splits [0, count) into one contiguous block per thread. Each block is processed in
// order by one thread, so results written per index are the same for any thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace shankcal::internal {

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
  std::vector<std::thread> workers;
  workers.reserve(thread_count);
  for (std::size_t t = 0; t < thread_count; ++t) {
    const std::size_t begin = std::min(count, t * block);
    const std::size_t end = std::min(count, begin + block);
    workers.emplace_back([&process_block, begin, end] { process_block(begin, end); });
  }
  for (std::thread& worker : workers) worker.join();
}

}  // namespace shankcal::internal
