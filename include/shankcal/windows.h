// Cutting a recording into the estimator's windows (1 s by default, the paper's).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace shankcal {

struct WindowOptions {
  // Window length, s. Default: 1.0 (the paper's).
  double length_s = 1.0;
  // A step longer than gap_factor times the median sample interval is a dropout (no
  // window integrates across it), unless the samples catch up within the 8 steps from
  // it, losing at most one interval: a burst, as phones deliver them. Default: 3.0.
  double gap_factor = 3.0;
  // A window cut short by a gap or by the end of the recording is kept only if it spans
  // at least this fraction of length_s. Default: 0.5.
  double min_fraction = 0.5;

  void Validate() const;  // throws UsageError
};

// One window: the integration steps k in [first_step, end_step), each from sample k to
// sample k+1 over dt_k = t_{k+1} - t_k. No step crosses a gap.
struct Window {
  std::size_t first_step = 0;
  std::size_t end_step = 0;
  double t_start_s = 0.0;   // t of the first sample
  double t_end_s = 0.0;     // t of the sample after the last step
  double t_center_s() const { return 0.5 * (t_start_s + t_end_s); }
  std::size_t step_count() const { return end_step - first_step; }
};

struct Segmentation {
  std::vector<Window> windows;
  double median_dt_s = 0.0;
  std::size_t gap_count = 0;       // dropouts found (steps longer than the gap threshold)
  std::size_t dropped_windows = 0; // windows shorter than min_fraction, left out
};

// Windows are aligned to a fixed grid t_0 + j * length_s, so that two runs over the same
// file (or a file and its rotated copy) see the same windows; a grid cell that a gap splits
// gives up to two windows. Throws UsageError for invalid options.
Segmentation SegmentIntoWindows(const std::vector<double>& t_s, const WindowOptions& options);

// Throws InputError naming `source` (a file, or the Python call) when the samples `t_s`
// span less than one window of `window_s`, or `segmentation` of them has no window at all:
// they hold no data to estimate anything from.
void RequireAtLeastOneWindow(const std::string& source, const std::vector<double>& t_s,
                             const Segmentation& segmentation, double window_s);
// The same for `samples` samples spanning `span_s` (a recording not held whole).
void RequireAtLeastOneWindow(const std::string& source, std::size_t samples, double span_s,
                             const Segmentation& segmentation, double window_s);

}  // namespace shankcal
