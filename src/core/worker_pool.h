// The process's persistent worker threads, for ParallelForBlocks (internal).
//
// Why not a std::thread per parallel section. On the project's virtual machines an idle
// vCPU goes back to the host, and a thread started on it waits until the host runs it
// again: in the week's rates' read (`--low-memory`), a sweep's second thread began 1.3 ms
// late on average, right after the main thread's millisecond of serial work (501 sweeps
// of about 4 ms: 0.64 s of their 2.07 s). The workers here wait for the next section by
// yielding for up to kWorkerSpinMicroseconds before they sleep, so a section that follows
// a short serial stretch starts at once, and a long pause costs no CPU. Measured (3
// interleaved rounds against the std::thread build, the week of run_scaling.sh): `grid`
// 5.91 -> 5.35 s, `calibrate` 11.46 -> 10.92 s (medians); the 14 h day, read at once,
// unchanged (0.68 s and 0.34 s). 300, 1000 and 3000 us of yielding could not be told
// apart on the week's `grid`; 300 spends the least.
#pragma once

#include <cstddef>
#include <functional>

namespace shankcal::internal {

// How long a worker, and the caller waiting for the workers, yield before sleeping.
inline constexpr long kWorkerSpinMicroseconds = 300;

// Runs run(0), ..., run(count - 1) at once and returns when all have returned: run(0) on
// the calling thread, the others on the pool's workers (started on first use, kept until
// the process ends). When the pool is in use (a call from inside a run, or from a second
// thread at the same time), each run(i) with i > 0 gets a std::thread of its own instead.
// A run that throws ends the process (std::terminate), as a std::thread's would.
void RunOnThreads(std::size_t count, const std::function<void(std::size_t)>& run);

}  // namespace shankcal::internal
