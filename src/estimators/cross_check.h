// The grid as a cross-check of the calibration (internal): how often, and where, each
// informative window's own grid minimiser disagrees with the fitted spline.
#pragma once

#include <vector>

#include "shankcal/calibration_result.h"

namespace shankcal::internal {

// Over the informative windows with a grid minimiser: the share within 5 degrees, the
// median difference (grid minus spline, modulo 180), runs of at least 30 s that differ by
// more than 5 degrees (tolerating two agreeing windows inside a run), and a warning when
// the median difference exceeds 2 degrees or fewer than 70 % agree.
CrossCheck ComputeCrossCheck(const std::vector<WindowEstimate>& estimates);

}  // namespace shankcal::internal
