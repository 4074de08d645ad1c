#include "shankcal/windows.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/window_cutter.h"
#include "shankcal/errors.h"

namespace shankcal {

void WindowOptions::Validate() const {
  // A day at most: the windows are counted in int64 nanoseconds, and a sub-centisecond
  // window holds no step at any logging rate worn on a leg.
  if (!(length_s >= 0.01 && length_s <= 86400.0)) {
    throw UsageError("--window must be a number of seconds in [0.01, 86400], got " +
                     std::to_string(length_s));
  }
  // No flag sets the other two: the messages name the fields.
  if (!(gap_factor > 1.0) || !std::isfinite(gap_factor)) {
    throw UsageError("WindowOptions::gap_factor must be a finite number greater than 1, got " +
                     std::to_string(gap_factor));
  }
  if (!(min_fraction > 0.0 && min_fraction <= 1.0)) {
    throw UsageError("WindowOptions::min_fraction must be in (0, 1], got " +
                     std::to_string(min_fraction));
  }
}

namespace internal {

double MedianStepS(const std::vector<double>& t_s) {
  // A strided sample of the steps is enough for the median and keeps a 7-day file cheap.
  const std::size_t step_count = t_s.size() - 1;
  const std::size_t stride = std::max<std::size_t>(1, step_count / 200000);
  std::vector<double> dt_s;
  dt_s.reserve(step_count / stride + 1);
  for (std::size_t k = 0; k < step_count; k += stride) dt_s.push_back(t_s[k + 1] - t_s[k]);
  auto middle = dt_s.begin() + static_cast<std::ptrdiff_t>(dt_s.size() / 2);
  std::nth_element(dt_s.begin(), middle, dt_s.end());
  return *middle;
}

// A phone delivers its samples in bursts: on RealWorld's shin recording (50 Hz), 357 of
// its 376 steps longer than 3 intervals (mostly 63-71 ms) are followed by steps of 1 ms
// that bring the samples back onto the clock within 8 steps, while its dropouts of
// 0.85-1.5 s lose 40-75 samples (benchmarks/README.md, "A phone's bursts are not
// dropouts"). A long step after which the samples catch up loses nothing: a burst, not a
// dropout (internal::IsDropout: over the next kCatchUpSteps steps, at most one interval
// lost). Cutting at every long step (until stop 31) cut that recording's windows at each
// burst into pieces, mostly under half a second and dropped. The 8 is a bound, not a
// horizon that grows with the step: that phone's stalls of 0.85-1.5 s are followed by
// 44-51 samples 1 ms apart (delivered late, not lost), so they too catch up over their
// own length, but a step of a second integrated with one sample's rate measures nothing.
// Counted over 8 steps they stay dropouts.

WindowCutter::WindowCutter(const WindowOptions& options, double median_dt_s, double t0_s)
    : options_(options), median_dt_s_(median_dt_s), t0_s_(t0_s) {}

void WindowCutter::Cut(const std::vector<double>& t_s, bool at_end, Segmentation& out) {
  if (t_s.size() < 2) return;
  const std::size_t step_count = t_s.size() - 1;
  // A step is decided once its catch-up is in: as the whole recording decides it.
  const std::size_t decided_end =
      at_end ? step_count : (step_count > kCatchUpSteps ? step_count - kCatchUpSteps : 0);
  const double gap_threshold_s = options_.gap_factor * median_dt_s_;
  const double min_span_s = options_.min_fraction * options_.length_s;
  const double length_s = options_.length_s, t0_s = t0_s_;
  // Guards against t = 1.0 landing in cell 0 through rounding of (t - t0) / length.
  const double cell_epsilon = 1e-9;
  auto cell_of = [&](double t) {
    return static_cast<long long>(std::floor((t - t0_s) / length_s + cell_epsilon));
  };
  // The state in locals for the loop (it took 3-5 ns a sample, 15-25 ms of a 14 h day's
  // serial work).
  Window open = open_;
  bool is_open = is_open_;
  long long open_cell = open_cell_;
  // A sample at or after the open window's first, less than (open_cell + 1 - 1e-6)
  // windows after t0, is in open_cell: cell_of is non-decreasing in t, and that margin is
  // far above cell_of's rounding and its epsilon. It saves a division per sample.
  double open_cell_below_s = open_cell_below_s_;
  auto close = [&]() {
    if (!is_open) return;
    open.t_end_s = t_s[open.end_step];
    if (open.t_end_s - open.t_start_s >= min_span_s - 1e-12) {
      out.windows.push_back(open);
    } else {
      ++out.dropped_windows;
    }
    is_open = false;
  };
  for (std::size_t k = next_step_; k < decided_end; ++k) {
    const double dt_s = t_s[k + 1] - t_s[k];
    if (dt_s > gap_threshold_s) {
      long_steps_.push_back(k);
      if (IsDropout(t_s, k, options_.gap_factor, median_dt_s_)) {
        ++out.gap_count;
        close();
        continue;
      }
    }
    const bool in_open_cell =
        is_open && t_s[k] >= open.t_start_s && t_s[k] - t0_s < open_cell_below_s;
    const long long cell = in_open_cell ? open_cell : cell_of(t_s[k]);
    if (is_open && cell != open_cell) close();
    if (!is_open) {
      open = Window{};
      open.first_step = k;
      open.t_start_s = t_s[k];
      open_cell = cell;
      open_cell_below_s = (static_cast<double>(cell) + 1.0 - 1e-6) * length_s;
      is_open = true;
    }
    open.end_step = k + 1;
  }
  // At the end every sample is decided, the last one (no step) too.
  next_step_ = at_end ? t_s.size() : std::max(next_step_, decided_end);
  if (at_end) close();
  open_ = open;
  is_open_ = is_open;
  open_cell_ = open_cell;
  open_cell_below_s_ = open_cell_below_s;
}

}  // namespace internal

Segmentation SegmentIntoWindows(const std::vector<double>& t_s, const WindowOptions& options) {
  options.Validate();
  Segmentation result;
  if (t_s.size() < 2) return result;
  result.median_dt_s = internal::MedianStepS(t_s);
  // At most one window per grid cell (and one more per gap that splits a cell), and never
  // more than the steps: reserved, rather than grown by doubling (a week's 604800 windows
  // held 34 MB for their 19).
  const double t0_s = t_s.front();
  const double cells = std::floor((t_s.back() - t0_s) / options.length_s) + 2.0;
  result.windows.reserve(
      static_cast<std::size_t>(std::min(cells, static_cast<double>(t_s.size() - 1))));
  internal::WindowCutter(options, result.median_dt_s, t0_s).Cut(t_s, true, result);
  if (result.windows.capacity() > result.windows.size() + result.windows.size() / 8) {
    result.windows.shrink_to_fit();  // sparse recordings: cells without samples
  }
  return result;
}

void RequireAtLeastOneWindow(const std::string& source, const std::vector<double>& t_s,
                             const Segmentation& segmentation, double window_s) {
  const double span_s = t_s.size() < 2 ? 0.0 : t_s.back() - t_s.front();
  RequireAtLeastOneWindow(source, t_s.size(), span_s, segmentation, window_s);
}

void RequireAtLeastOneWindow(const std::string& source, std::size_t samples, double span_s,
                             const Segmentation& segmentation, double window_s) {
  if (span_s < window_s || segmentation.windows.empty()) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "too short: %zu samples over %.3g s, %s one window of %.3g s", samples,
                  span_s, segmentation.windows.empty() ? "not enough for" : "less than",
                  window_s);
    throw InputError(source, 0, "", what);
  }
}

}  // namespace shankcal
