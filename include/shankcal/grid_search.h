// The paper's estimator: for each window, sweep theta in 1 degree steps over (-90, 90]
// and take the STL minimiser. No smoothing: that belongs to the calibration.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/grid_result.h"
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

// The sweep angles, deg: -90 + step, ..., 90.
std::vector<int> SweepAnglesDeg(int step_deg);

// One result per window of `segmentation`, in order.
std::vector<GridWindowResult> RunGridSearch(const Recording& recording,
                                            const Segmentation& segmentation,
                                            const GridOptions& options = {});

// A recording's windows and the grid over them, as `shankcal grid`, `shankcal calibrate`
// and the Python module compute them.
struct RecordingGrid {
  Segmentation segmentation;
  std::vector<GridWindowResult> grid;  // one per window of segmentation, in order
};

// Cuts `recording` into windows and runs the grid over them. Throws UsageError for invalid
// options and InputError naming `source` (a file, or the Python call) when the recording
// holds not one window (RequireAtLeastOneWindow).
RecordingGrid GridRecording(const std::string& source, const Recording& recording,
                            const WindowOptions& window_options,
                            const GridOptions& grid_options = {});

// STL of one window at every sweep angle (for Fig. 2 style curves).
std::vector<double> WindowStlCurveRad(const Recording& recording, const Window& window,
                                      const GridOptions& options = {});

}  // namespace shankcal
