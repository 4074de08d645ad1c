// Window roles (src/estimators/window_classification.h).
#include "estimators/window_classification.h"

#include <algorithm>
#include <cmath>

#include "core/median.h"
#include "core/parallel_for.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

constexpr int kClipRunSamples = 3;
constexpr double kMinRailRadS = 4.0;

}  // namespace

WindowFeature ComputeWindowFeature(const Recording& recording, const Window& window) {
  WindowFeature feature;
  double duration_s = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    sum += dt_s * recording.Gyro(k);
    duration_s += dt_s;
  }
  feature.mean_rate_rad_s = sum / duration_s;
  double deviation2 = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    deviation2 += dt_s * (recording.Gyro(k) - feature.mean_rate_rad_s).squaredNorm();
  }
  feature.spread_rad_s = std::sqrt(deviation2 / duration_s);
  return feature;
}

namespace {

// Marks in `clipped` the samples of every run of kClipRunSamples or more equal rates at
// the rail (within 1 % of the axis' largest |rate|), on each axis whose rail is at least
// kMinRailRadS. Reads the rates as stored (float32 or double), one component at a time.
template <typename Rates>
void MarkClippedRuns(const Rates& rates, std::vector<bool>& clipped) {
  const std::size_t n = rates.size();
  double rail[3] = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < n; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      rail[axis] = std::max(rail[axis], std::abs(static_cast<double>(rates[k][axis])));
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (rail[axis] < kMinRailRadS) continue;
    std::size_t run_start = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      if (k < n && rates[k][axis] == rates[run_start][axis]) continue;
      const bool at_rail =
          std::abs(static_cast<double>(rates[run_start][axis])) >= 0.99 * rail[axis];
      if (at_rail && k - run_start >= static_cast<std::size_t>(kClipRunSamples)) {
        for (std::size_t j = run_start; j < k; ++j) clipped[j] = true;
      }
      run_start = k;
    }
  }
}

}  // namespace

std::vector<bool> FindSaturatedWindows(const Recording& recording, const Segmentation& segmentation) {
  std::vector<bool> clipped(recording.size(), false);
  if (recording.gyro_f32_rad_s.empty()) {
    MarkClippedRuns(recording.gyro_rad_s, clipped);
  } else {
    MarkClippedRuns(recording.gyro_f32_rad_s, clipped);
  }
  std::vector<bool> saturated(segmentation.windows.size(), false);
  for (std::size_t w = 0; w < segmentation.windows.size(); ++w) {
    const Window& window = segmentation.windows[w];
    for (std::size_t k = window.first_step; k < window.end_step && !saturated[w]; ++k) {
      saturated[w] = clipped[k];
    }
  }
  return saturated;
}

WindowClasses ClassifyWindows(const Recording& recording, const Segmentation& segmentation,
                              const std::vector<GridWindowResult>& grid,
                              const CalibrationOptions& options) {
  const auto& windows = segmentation.windows;
  WindowClasses classes;
  classes.features.resize(windows.size());
  classes.roles.assign(windows.size(), WindowRole::kUninformative);
  ParallelForBlocks(windows.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t w = begin; w < end; ++w) {
      classes.features[w] = ComputeWindowFeature(recording, windows[w]);
    }
  });
  const std::vector<bool> saturated = FindSaturatedWindows(recording, segmentation);
  std::vector<double> rest_spreads;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const WindowFeature& f = classes.features[w];
    if (saturated[w]) {
      classes.roles[w] = WindowRole::kSaturated;
      ++classes.saturated_count;
    } else if (f.spread_rad_s < options.rest_spread_max_deg_s * kDegToRad &&
               f.mean_rate_rad_s.norm() < options.rest_mean_max_deg_s * kDegToRad) {
      classes.roles[w] = WindowRole::kRest;
      classes.rest.push_back(w);
      // The spread of |g - mean| over three axes: per axis, a third of its square.
      rest_spreads.push_back(f.spread_rad_s / std::sqrt(3.0));
    } else if (grid[w].single_axis_score() >= options.min_single_axis_score &&
               grid[w].stl_mean_rad >= options.min_motion_deg * kDegToRad) {
      classes.roles[w] = WindowRole::kInformative;
      classes.informative.push_back(w);
    }
  }
  classes.rest_noise_rad_s = std::max(Median(rest_spreads), 1e-4 * kDegToRad);
  return classes;
}

}  // namespace shankcal::internal
