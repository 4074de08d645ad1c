// The whole-day calibration: one Ceres problem for the drifting mounting offset theta(t)
// (a uniform cubic B-spline, broken at detected re-seat steps) and the gyro bias
// (constant, or a coarse spline), by minimising the summed z-axis STL of the recording.
#pragma once

#include <vector>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal {

// Runs the grid, then the calibration. Does not throw for an unobservable offset: the
// result says so. Throws SolverError when the solver fails.
CalibrationResult Calibrate(const Recording& recording, const CalibrationOptions& options);

// The same from a grid already computed on `segmentation` (bias zero, 1-degree step).
CalibrationResult Calibrate(const Recording& recording, const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationOptions& options);

}  // namespace shankcal
