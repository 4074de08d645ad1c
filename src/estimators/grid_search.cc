#include "shankcal/angles.h"
#include "shankcal/grid_search.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/parallel_for.h"
#include "shankcal/errors.h"
#include "shankcal/stl.h"
#include "core/half_chord_sweep.h"

namespace shankcal {

void GridOptions::Validate() const {
  if (step_deg <= 0 || 180 % step_deg != 0) {
    throw UsageError("--step must be a positive number of degrees that divides 180, got " +
                     std::to_string(step_deg));
  }
  if (threads < 1) throw UsageError("--threads must be at least 1");
}

std::vector<int> SweepAnglesDeg(int step_deg) {
  std::vector<int> angles_deg;
  for (int a = -90 + step_deg; a <= 90; a += step_deg) angles_deg.push_back(a);
  return angles_deg;
}

namespace {


struct SweepTable {
  int step_deg;
  std::vector<int> angles_deg;
  std::vector<double> sin_theta, cos_theta;
  explicit SweepTable(int step) : step_deg(step), angles_deg(SweepAnglesDeg(step)) {
    for (int a : angles_deg) {
      sin_theta.push_back(std::sin(a * kPi / 180.0));
      cos_theta.push_back(std::cos(a * kPi / 180.0));
    }
  }
};

// The exact argmin of the full sweep, from a coarse pass every 5 degrees and the fine
// angles only where the slope bound says that a lower STL could hide. Every angle left
// out is provably above an evaluated one, so the minimum and its tie rule (the first
// angle in sweep order wins) are the full sweep's. stl_mean is over the coarse angles.
// Angles are evaluated two at a time (HalfChordSweep::StlRadPair): a fine angle is
// judged against the best value known when it is queued, which is never below the
// final minimum, so at most one more angle is evaluated and none is wrongly left out.
GridWindowResult PrunedSweep(const HalfChordSweep& sweep, const SweepTable& table,
                             std::vector<double>& stl_rad, std::vector<char>& evaluated) {
  const std::size_t count = table.angles_deg.size();
  stl_rad.assign(count, 0.0);
  evaluated.assign(count, 0);
  // Queued angles, evaluated in pairs; `flush` evaluates a lone one.
  std::size_t queued = count;
  double best = INFINITY;
  auto evaluate = [&](std::size_t i, bool flush) {
    if (queued == count && !flush) {
      queued = i;
      return;
    }
    if (queued == count) {
      stl_rad[i] = sweep.StlRad(table.sin_theta[i], table.cos_theta[i]);
    } else {
      const double sin_theta[2] = {table.sin_theta[queued], table.sin_theta[i]};
      const double cos_theta[2] = {table.cos_theta[queued], table.cos_theta[i]};
      double pair_rad[2];
      sweep.StlRadPair(sin_theta, cos_theta, pair_rad);
      stl_rad[queued] = pair_rad[0];
      stl_rad[i] = pair_rad[1];
      best = std::min(best, stl_rad[queued]);
      queued = count;
    }
    best = std::min(best, stl_rad[i]);
  };
  // Coarse angles are the multiples of 5 degrees; with a step that does not divide 5,
  // every angle is coarse.
  const int coarse_deg = (table.step_deg < 5 && 5 % table.step_deg == 0) ? 5 : table.step_deg;
  const auto half_span = static_cast<long long>(coarse_deg / table.step_deg / 2);
  std::vector<std::size_t> coarse;
  for (std::size_t i = 0; i < count; ++i) {
    if (table.angles_deg[i] % coarse_deg == 0) coarse.push_back(i);
  }
  for (std::size_t n = 0; n < coarse.size(); ++n) {
    evaluated[coarse[n]] = 1;
    evaluate(coarse[n], n + 1 == coarse.size());
  }
  double coarse_sum = 0.0;
  for (std::size_t i : coarse) coarse_sum += stl_rad[i];
  // Refine around the lowest coarse angles first, so that the bound prunes the most.
  std::vector<std::size_t> order = coarse;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return stl_rad[a] < stl_rad[b] || (stl_rad[a] == stl_rad[b] && a < b);
  });
  const double step_rad = table.step_deg * kPi / 180.0;
  const auto n = static_cast<long long>(count);
  for (std::size_t c : order) {
    for (long long offset = -half_span; offset <= half_span; ++offset) {
      // The sweep is periodic: -89 follows 90.
      const auto i = static_cast<std::size_t>(((static_cast<long long>(c) + offset) % n + n) % n);
      if (evaluated[i]) continue;
      // No angle within d of another has an STL lower by more than slope_bound * d.
      const double distance_rad = static_cast<double>(std::llabs(offset)) * step_rad;
      if (stl_rad[c] - sweep.slope_bound() * distance_rad > best) {
        continue;
      }
      evaluated[i] = 1;
      evaluate(i, false);
    }
  }
  if (queued != count) {
    const std::size_t last = queued;
    queued = count;
    evaluate(last, true);
  }
  std::size_t argmin = count;
  for (std::size_t i = 0; i < count; ++i) {
    if (evaluated[i] && (argmin == count || stl_rad[i] < stl_rad[argmin])) argmin = i;
  }
  GridWindowResult result;
  result.grid_deg = table.angles_deg[argmin];
  result.stl_min_rad = stl_rad[argmin];
  result.stl_mean_rad = coarse_sum / static_cast<double>(coarse.size());
  return result;
}

}  // namespace

std::vector<double> WindowStlCurveRad(const Recording& recording, const Window& window,
                                      const GridOptions& options) {
  options.Validate();
  const SweepTable table(options.step_deg);
  HalfChordSweep sweep;
  sweep.Assign(recording, window, options.bias_rad_s);
  std::vector<double> stl_rad(table.angles_deg.size());
  for (std::size_t i = 0; i < stl_rad.size(); ++i) {
    stl_rad[i] = sweep.StlRad(table.sin_theta[i], table.cos_theta[i]);
  }
  return stl_rad;
}

std::vector<GridWindowResult> RunGridSearch(const Recording& recording,
                                            const Segmentation& segmentation,
                                            const GridOptions& options) {
  options.Validate();
  const SweepTable table(options.step_deg);
  const std::vector<Window>& windows = segmentation.windows;
  std::vector<GridWindowResult> results(windows.size());
  // Each window's result depends on that window alone: identical for any thread count.
  internal::ParallelForBlocks(windows.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    HalfChordSweep sweep;
    std::vector<double> stl_rad;
    std::vector<char> evaluated;
    for (std::size_t w = begin; w < end; ++w) {
      sweep.Assign(recording, windows[w], options.bias_rad_s);
      results[w] = PrunedSweep(sweep, table, stl_rad, evaluated);
      results[w].t_center_s = windows[w].t_center_s();
    }
  });
  return results;
}

RecordingGrid GridRecording(const std::string& source, const Recording& recording,
                            const WindowOptions& window_options,
                            const GridOptions& grid_options) {
  grid_options.Validate();  // before the windows are cut: a bad --step costs no work
  RecordingGrid out;
  out.segmentation = SegmentIntoWindows(recording.t_s, window_options);
  RequireAtLeastOneWindow(source, recording.t_s, out.segmentation, window_options.length_s);
  out.grid = RunGridSearch(recording, out.segmentation, grid_options);
  return out;
}

}  // namespace shankcal
