// Progress on stderr for the long steps (parse, grid, solve, outputs): shown only when
// stderr is a terminal and --quiet is not given, so logs and pipes stay clean.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace shankcal::cli {

class Progress {
 public:
  explicit Progress(bool quiet) : enabled_(!quiet && ::isatty(STDERR_FILENO) == 1) {}
  ~Progress() { Clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Starts step `index` of `count`; the line shows the share of steps done and the time.
  void Step(int index, int count, const std::string& what) {
    if (!enabled_) return;
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K[%3d%%] %s ... (%.1f s)", 100 * index / count, what.c_str(),
                 elapsed_s);
    std::fflush(stderr);
    shown_ = true;
  }

  void Clear() {
    if (!enabled_ || !shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace shankcal::cli
