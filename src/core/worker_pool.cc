// The process's persistent worker threads (src/core/worker_pool.h).
#include "core/worker_pool.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include <pthread.h>

namespace shankcal::internal {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kSpin = std::chrono::microseconds(kWorkerSpinMicroseconds);

thread_local bool t_is_pool_worker = false;

// One section at a time: the caller publishes it by advancing `generation_` (under the
// mutex, so that no sleeping worker misses it), runs its own share, and waits until every
// worker has acknowledged it, so that no worker can still read a section's fields when
// the next one is published.
class WorkerPool {
 public:
  // Returns false, having run nothing, when the pool is in use.
  bool TryRun(std::size_t count, const std::function<void(std::size_t)>& run) {
    if (t_is_pool_worker) return false;
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acquire)) return false;
    while (workers_.size() + 1 < count) {
      const std::size_t index = workers_.size() + 1;
      const std::uint64_t seen = generation_.load(std::memory_order_relaxed);
      workers_.emplace_back([this, index, seen] { Work(index, seen); });
    }
    run_ = &run;
    count_ = count;
    unacknowledged_.store(workers_.size(), std::memory_order_relaxed);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    [&]() noexcept { run(0); }();
    if (!SpinUntil([this] { return unacknowledged_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return unacknowledged_.load(std::memory_order_acquire) == 0; });
    }
    busy_.store(false, std::memory_order_release);
    return true;
  }

 private:
  // Yields until done() or kSpin has passed; whether done() came true.
  template <typename Done>
  static bool SpinUntil(const Done& done) {
    const Clock::time_point give_up = Clock::now() + kSpin;
    while (!done()) {
      if (Clock::now() >= give_up) return false;
      std::this_thread::yield();
    }
    return true;
  }

  [[noreturn]] void Work(std::size_t index, std::uint64_t seen) {
    t_is_pool_worker = true;
    for (;;) {
      const auto published = [&] { return generation_.load(std::memory_order_acquire) != seen; };
      if (!SpinUntil(published)) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, published);
      }
      seen = generation_.load(std::memory_order_acquire);
      if (index < count_) [&]() noexcept { (*run_)(index); }();
      if (unacknowledged_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        // Under the mutex: the caller may be between its check and its wait.
        const std::lock_guard<std::mutex> lock(mutex_);
        done_.notify_one();
      }
    }
  }

  std::atomic<bool> busy_{false};
  std::vector<std::thread> workers_;  // worker i runs run(i), i >= 1
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<std::uint64_t> generation_{0};
  const std::function<void(std::size_t)>* run_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> unacknowledged_{0};
};

// Never destroyed: its workers wait for work until the process ends. A forked child has
// none of them, so it starts a pool of its own; the parent's stays reachable, unused (a
// leak checker in the child sees no leak).
std::atomic<WorkerPool*> g_pool{nullptr};
std::atomic<WorkerPool*> g_pool_of_parent{nullptr};

WorkerPool& Pool() {
  WorkerPool* pool = g_pool.load(std::memory_order_acquire);
  if (pool != nullptr) return *pool;
  static std::once_flag at_fork;
  std::call_once(at_fork, [] {
    ::pthread_atfork(nullptr, nullptr, [] {
      g_pool_of_parent.store(g_pool.exchange(nullptr), std::memory_order_release);
    });
  });
  auto* fresh = new WorkerPool;  // NOLINT(cppcoreguidelines-owning-memory): lives to the end
  if (g_pool.compare_exchange_strong(pool, fresh, std::memory_order_acq_rel)) return *fresh;
  delete fresh;  // another thread's came first
  return *pool;
}

}  // namespace

void RunOnThreads(std::size_t count, const std::function<void(std::size_t)>& run) {
  if (count == 0) return;
  if (count == 1) {
    [&]() noexcept { run(0); }();
    return;
  }
  if (Pool().TryRun(count, run)) return;
  std::vector<std::thread> threads;
  threads.reserve(count - 1);
  for (std::size_t i = 1; i < count; ++i) {
    threads.emplace_back([&run, i]() noexcept { run(i); });
  }
  [&]() noexcept { run(0); }();
  for (std::thread& thread : threads) thread.join();
}

}  // namespace shankcal::internal
