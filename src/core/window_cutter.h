// Cutting windows as a recording's times arrive (internal): SegmentIntoWindows' rule, a
// piece at a time, for `calibrate`'s single read of a week (README, "A week in bounded
// memory"), which classifies each window as soon as its samples are in.
#pragma once

#include <cstddef>
#include <vector>

#include "shankcal/windows.h"

namespace shankcal::internal {

// The median of the steps of `t_s` (at least 2 times), from a strided sample of them.
double MedianStepS(const std::vector<double>& t_s);

// The samples a long step is given to catch up in (a phone's burst, not a dropout).
inline constexpr std::size_t kCatchUpSteps = 8;

// Whether step k of `t_s` (from sample k to k + 1, with k + 1 < t_s.size()) is a dropout
// under `median_dt_s`: longer than gap_factor medians, and the samples do not catch up
// within kCatchUpSteps steps of it (more than one interval lost). Decided by t_s[k] to
// t_s[min(k + kCatchUpSteps, t_s.size() - 1)].
inline bool IsDropout(const std::vector<double>& t_s, std::size_t k, double gap_factor,
                      double median_dt_s) {
  if (!(t_s[k + 1] - t_s[k] > gap_factor * median_dt_s)) return false;
  const std::size_t last_step = t_s.size() - 1;
  const std::size_t caught_up_at = k + kCatchUpSteps < last_step ? k + kCatchUpSteps : last_step;
  return t_s[caught_up_at] - t_s[k] > static_cast<double>(caught_up_at - k + 1) * median_dt_s;
}

class WindowCutter {
 public:
  // `options` validated; `t0_s`, the recording's first time (the grid's origin).
  WindowCutter(const WindowOptions& options, double median_dt_s, double t0_s);

  // Cuts the steps of `t_s` (every time so far, in order, from the recording's first) that
  // can be decided: each whose catch-up is in t_s, or with `at_end` every step, closing
  // the last window. Appends the windows it closes to out.windows and counts out's
  // gap_count and dropped_windows. Call again with more times appended.
  void Cut(const std::vector<double>& t_s, bool at_end, Segmentation& out);

  // The first step not yet cut (after the end, the number of samples): every window of
  // the steps before it is closed, or open.
  std::size_t next_step() const { return next_step_; }
  // The first sample of a window not yet closed: the open window's, else next_step().
  std::size_t first_unclosed_step() const { return is_open_ ? open_.first_step : next_step_; }
  double median_dt_s() const { return median_dt_s_; }
  // The steps found longer than gap_factor medians (dropouts or bursts), each decided
  // under the median this cutter was given.
  const std::vector<std::size_t>& long_steps() const { return long_steps_; }

 private:
  WindowOptions options_;
  double median_dt_s_, t0_s_;
  std::size_t next_step_ = 0;
  Window open_;
  bool is_open_ = false;
  long long open_cell_ = 0;
  double open_cell_below_s_ = 0.0;
  std::vector<std::size_t> long_steps_;
};

}  // namespace shankcal::internal
