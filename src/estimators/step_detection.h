// Re-seat step detection (internal): where the windows' own optima jump and stay jumped.
#pragma once

#include <vector>

namespace shankcal::internal {

// One informative window, in time order: its span, its own optimum theta*_w and the
// fitted offset there (both rad; theta* unwrapped near the fit).
struct StepEvidence {
  double t_start_s = 0.0, t_end_s = 0.0;
  double theta_star_rad = 0.0;
  double theta_fit_rad = 0.0;
};

// Step times, s: where the median of the windows' own optima changes by more than
// min_step_deg (and by more than five times the noise of a difference of two medians)
// between the `side_windows` windows before and after, and also between the 2 x
// side_windows windows before and after, which an excursion such as a stairs bout
// between two stretches of walking does not. A median of 120 windows stays put under a
// stairs bout of up to 40 windows. Each step goes into the longest pause between
// informative windows within 5 windows of the jump, since a band is re-seated when the
// leg is not swinging. Fewer than 2 x side_windows windows: no steps.
std::vector<double> DetectStepTimes(const std::vector<StepEvidence>& windows, int side_windows,
                                    double min_step_deg);

}  // namespace shankcal::internal
