// A test hook, not part of the API: the objective the calibration minimises, evaluated
// at a (possibly edited) result, for checking that a solution is stationary.
#pragma once

#include "shankcal/calibration.h"

namespace shankcal::internal {

// The offset part of the objective J at `result`'s spline, with the weights of its last
// reweighting: 1/2 sum_w lambda_w S_w(theta(t_w), b(t_w)) plus the offset random-walk
// prior. For checking that a solution is stationary; `result` may be edited first.
double OffsetObjective(const Recording& recording, const Segmentation& segmentation,
                       const CalibrationResult& result, const CalibrationOptions& options);

}  // namespace shankcal::internal
