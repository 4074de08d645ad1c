// The paper's estimator: for each window, sweep theta in 1 degree steps over (-90, 90]
// and take the STL minimiser. No smoothing: that belongs to the calibration.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal {

struct GridOptions {
  // Sweep step, degrees; must divide 180. Default: 1 (the paper's).
  int step_deg = 1;
  // Bias removed from every sample before the sweep, rad/s. Default: zero (the paper's).
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  // Worker threads (>= 1). The result does not depend on it.
  int threads = 1;

  void Validate() const;  // throws UsageError
};

struct GridWindowResult {
  double t_center_s = 0.0;
  double grid_deg = 0.0;      // the STL minimiser in (-90, 90]
  double stl_min_rad = 0.0;   // STL at the minimiser
  double stl_mean_rad = 0.0;  // STL averaged over theta, sampled every 5 degrees
  // 1 - stl_min / stl_mean: near 1 for single-axis swinging, near 0 for motion without
  // a preferred axis (or no motion). Derived, kept for weighting.
  double single_axis_score() const {
    return stl_mean_rad > 0.0 ? 1.0 - stl_min_rad / stl_mean_rad : 0.0;
  }
};

// The sweep angles, deg: -90 + step, ..., 90.
std::vector<int> SweepAnglesDeg(int step_deg);

// One result per window of `segmentation`, in order.
std::vector<GridWindowResult> RunGridSearch(const Recording& recording,
                                            const Segmentation& segmentation,
                                            const GridOptions& options = {});

// STL of one window at every sweep angle (for Fig. 2 style curves).
std::vector<double> WindowStlCurveRad(const Recording& recording, const Window& window,
                                      const GridOptions& options = {});

}  // namespace shankcal
