// Which windows inform what (internal to the estimators and the calibration): rest windows
// measure the bias, informative (single-axis swinging) windows the offset, saturated ones
// are left out, and the rest is ignored (README, "OFF.csv": role).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct WindowFeature {
  Eigen::Vector3d mean_rate_rad_s = Eigen::Vector3d::Zero();  // dt-weighted
  double spread_rad_s = 0.0;  // rms deviation of |g - mean| over the window
};

WindowFeature ComputeWindowFeature(const Recording& recording, const Window& window);

// A clipped gyro repeats its rail value: a window holding a run of at least 3 identical
// samples within 1 % of an axis's largest magnitude, when that is a plausible rail (at
// least 4 rad/s, below any body-worn gyro's range, never a quiet sensor's quantisation).
// The same windows for any thread count.
std::vector<bool> FindSaturatedWindows(const Recording& recording,
                                       const Segmentation& segmentation, int threads = 1);

struct WindowClasses {
  std::vector<WindowRole> roles;          // one per window
  std::vector<WindowFeature> features;    // one per window
  std::vector<std::size_t> informative;   // window indices, in time order
  std::vector<std::size_t> rest;          // window indices, in time order
  std::size_t saturated_count = 0;
  // Per-axis white noise of the gyro, rad/s, from the rest windows' spreads (floored at
  // 1e-4 deg/s, so that an ideal, noise-free rest does not weigh infinitely).
  double rest_noise_rad_s = 0.0;
};

// Rest: spread below rest_spread_max_deg_s and mean rate below rest_mean_max_deg_s (by
// spread, not magnitude: a bias shifts the magnitude, DESIGN.md). Informative: the grid's
// single-axis score at least min_single_axis_score and its mean STL at least
// min_motion_deg.
WindowClasses ClassifyWindows(const Recording& recording, const Segmentation& segmentation,
                              const std::vector<GridWindowResult>& grid,
                              const CalibrationOptions& options);

}  // namespace shankcal::internal
