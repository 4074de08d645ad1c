// Window roles (src/estimators/window_classification.h).
#include "estimators/window_classification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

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
  feature.steps = window.step_count();
  double duration_s = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    sum += dt_s * recording.Gyro(k);
    duration_s += dt_s;
  }
  feature.mean_rate_rad_s = sum / duration_s;
  Eigen::Vector3d deviation2 = Eigen::Vector3d::Zero();
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    deviation2 += dt_s * (recording.Gyro(k) - feature.mean_rate_rad_s).cwiseAbs2();
  }
  feature.axis_spread_rad_s = (deviation2 / duration_s).cwiseSqrt();
  return feature;
}

namespace {

// Marks in `clipped` the samples of every run of kClipRunSamples or more equal rates at
// the rail (within 1 % of the axis' largest |rate|), on each axis whose rail is at least
// kMinRailRadS. Reads the rates as stored (float32 or double): the rails on the threads
// (a maximum is the same in any order), then the three axes' runs in one pass.
template <typename Rates>
void MarkClippedRuns(const Rates& rates, int threads, std::vector<bool>& clipped) {
  const std::size_t n = rates.size();
  const std::size_t blocks = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::array<double, 3>> block_rail(blocks, {0.0, 0.0, 0.0});
  ParallelForBlocks(blocks, threads, [&](std::size_t first_block, std::size_t end_block) {
    for (std::size_t b = first_block; b < end_block; ++b) {
      for (std::size_t k = b * n / blocks; k < (b + 1) * n / blocks; ++k) {
        for (int axis = 0; axis < 3; ++axis) {
          block_rail[b][axis] =
              std::max(block_rail[b][axis], std::abs(static_cast<double>(rates[k][axis])));
        }
      }
    }
  });
  double rail[3] = {0.0, 0.0, 0.0};
  for (const auto& r : block_rail) {
    for (int axis = 0; axis < 3; ++axis) rail[axis] = std::max(rail[axis], r[axis]);
  }
  bool watched[3];
  for (int axis = 0; axis < 3; ++axis) watched[axis] = rail[axis] >= kMinRailRadS;
  if (!watched[0] && !watched[1] && !watched[2]) return;
  std::size_t run_start[3] = {0, 0, 0};
  for (std::size_t k = 1; k <= n; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      if (!watched[axis]) continue;
      const std::size_t start = run_start[axis];
      if (k < n && rates[k][axis] == rates[start][axis]) continue;
      const bool at_rail = std::abs(static_cast<double>(rates[start][axis])) >= 0.99 * rail[axis];
      if (at_rail && k - start >= static_cast<std::size_t>(kClipRunSamples)) {
        for (std::size_t j = start; j < k; ++j) clipped[j] = true;
      }
      run_start[axis] = k;
    }
  }
}

}  // namespace

std::vector<bool> FindSaturatedWindows(const Recording& recording, const Segmentation& segmentation,
                                       int threads) {
  std::vector<bool> clipped(recording.size(), false);
  if (recording.gyro_f32_rad_s.empty()) {
    MarkClippedRuns(recording.gyro_rad_s, threads, clipped);
  } else {
    MarkClippedRuns(recording.gyro_f32_rad_s, threads, clipped);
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

// The run of `axis` that ends before sample samples_ is a candidate when it is long
// enough and large enough to be at a plausible rail.
void SaturationStream::CloseRun(int axis) {
  const Run run{run_begin_[axis], samples_, std::abs(static_cast<double>(run_value_[axis])),
                axis};
  if (run.end - run.begin >= static_cast<std::size_t>(kClipRunSamples) &&
      run.magnitude_rad_s >= 0.99 * kMinRailRadS) {
    candidates_.push_back(run);
  }
}

void SaturationStream::Add(const Eigen::Vector3f& rate_rad_s) {
  for (int axis = 0; axis < 3; ++axis) {
    const float value = rate_rad_s[axis];
    rail_rad_s_[axis] = std::max(rail_rad_s_[axis], std::abs(static_cast<double>(value)));
    if (samples_ > 0 && value == run_value_[axis]) continue;
    if (samples_ > 0) CloseRun(axis);
    run_begin_[axis] = samples_;
    run_value_[axis] = value;
  }
  ++samples_;
}

std::vector<bool> SaturationStream::SaturatedWindows(const Segmentation& segmentation) {
  const std::vector<Window>& windows = segmentation.windows;
  std::vector<bool> saturated(windows.size(), false);
  if (samples_ == 0) return saturated;
  for (int axis = 0; axis < 3; ++axis) CloseRun(axis);
  for (const Run& run : candidates_) {
    const double rail = rail_rad_s_[run.axis];
    if (rail < kMinRailRadS || run.magnitude_rad_s < 0.99 * rail) continue;
    // The windows whose steps [first_step, end_step) meet the run's samples.
    const auto before_run = [](const Window& window, std::size_t k) {
      return window.end_step <= k;
    };
    auto w = std::lower_bound(windows.begin(), windows.end(), run.begin, before_run);
    for (; w != windows.end() && w->first_step < run.end; ++w) {
      if (w->end_step > w->first_step) {
        saturated[static_cast<std::size_t>(w - windows.begin())] = true;
      }
    }
  }
  return saturated;
}

bool MayInform(const WindowFeature& f, const GridWindowResult& grid,
               const CalibrationOptions& options) {
  return !IsRestFeature(f, options) &&
         grid.single_axis_score() >= options.min_single_axis_score &&
         grid.stl_mean_rad >= options.min_motion_deg * kDegToRad;
}

bool IsRestFeature(const WindowFeature& f, const CalibrationOptions& options) {
  return f.spread_rad_s() < options.rest_spread_max_deg_s * kDegToRad &&
         f.axis_spread_rad_s.maxCoeff() < options.rest_axis_spread_max_deg_s * kDegToRad &&
         f.mean_rate_rad_s.norm() < options.rest_mean_max_deg_s * kDegToRad;
}

bool IsQuietFeature(const WindowFeature& f, const CalibrationOptions& options) {
  return f.axis_spread_rad_s.maxCoeff() < options.quiet_axis_spread_max_deg_s * kDegToRad &&
         f.mean_rate_rad_s.norm() < options.rest_mean_max_deg_s * kDegToRad;
}

double PerAxisNoiseRadS(const std::vector<WindowFeature>& features,
                        const std::vector<std::size_t>& windows) {
  std::vector<double> spreads;
  spreads.reserve(windows.size());
  for (std::size_t w : windows) spreads.push_back(features[w].spread_rad_s() / std::sqrt(3.0));
  return std::max(Median(std::move(spreads)), 1e-4 * kDegToRad);
}

WindowClasses ClassesFromFeatures(std::vector<WindowFeature> features,
                                  const std::vector<bool>& saturated,
                                  const std::vector<GridWindowResult>& grid,
                                  const CalibrationOptions& options) {
  WindowClasses classes;
  classes.features = std::move(features);
  classes.roles.assign(classes.features.size(), WindowRole::kUninformative);
  for (std::size_t w = 0; w < classes.features.size(); ++w) {
    const WindowFeature& f = classes.features[w];
    if (saturated[w]) {
      classes.roles[w] = WindowRole::kSaturated;
      ++classes.saturated_count;
    } else if (IsRestFeature(f, options)) {
      classes.roles[w] = WindowRole::kRest;
      classes.rest.push_back(w);
    } else if (MayInform(f, grid[w], options)) {
      classes.roles[w] = WindowRole::kInformative;
      classes.informative.push_back(w);
    }
  }
  classes.rest_noise_rad_s = PerAxisNoiseRadS(classes.features, classes.rest);
  return classes;
}

WindowClasses ClassifyWindows(const Recording& recording, const Segmentation& segmentation,
                              const std::vector<GridWindowResult>& grid,
                              const CalibrationOptions& options) {
  const auto& windows = segmentation.windows;
  std::vector<WindowFeature> features(windows.size());
  ParallelForBlocks(windows.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t w = begin; w < end; ++w) {
      features[w] = ComputeWindowFeature(recording, windows[w]);
    }
  });
  const std::vector<bool> saturated =
      FindSaturatedWindows(recording, segmentation, options.threads);
  return ClassesFromFeatures(std::move(features), saturated, grid, options);
}

}  // namespace shankcal::internal
