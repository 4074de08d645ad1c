// Giving a large array's consumed memory back to the kernel while the array lives on.
#pragma once

#include <cstdint>

#include <sys/mman.h>
#include <unistd.h>

namespace shankcal::internal {

// Gives the physical pages wholly inside [begin, end) back to the kernel (madvise
// MADV_DONTNEED): the memory stays allocated, and reads as zeros when touched again. For
// the part of a large array that a stream has read and will not read again (a week's
// times, 0.48 GB, of which a third is kept), and for a block about to be freed: the CLI
// keeps freed heap for reuse (src/cli/main.cc), so freeing alone would not lower the
// resident set. Only a hint where madvise is unsupported.
inline void ReleasePages(const void* begin, const void* end) {
  static const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t first = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page * page;
  const std::uintptr_t last = reinterpret_cast<std::uintptr_t>(end) / page * page;
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

}  // namespace shankcal::internal
