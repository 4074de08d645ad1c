// Re-seat step detection (src/estimators/step_detection.h).
#include "estimators/step_detection.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

std::vector<double> DetectStepTimes(const std::vector<StepEvidence>& windows, int side_windows,
                                    double min_step_deg) {
  const int n = side_windows;
  const std::size_t count = windows.size();
  std::vector<double> steps;
  if (count < static_cast<std::size_t>(2 * n)) return steps;
  std::vector<double> x(count), deviations(count);
  for (std::size_t i = 0; i < count; ++i) {
    x[i] = windows[i].theta_star_rad;
    deviations[i] = std::abs(x[i] - windows[i].theta_fit_rad);
  }
  // The jump of the medians over `side` windows on each side (fewer at the ends).
  auto median_jump = [&](std::size_t i, std::size_t side) {
    const std::size_t begin = i >= side ? i - side : 0;
    const std::size_t end = std::min(count, i + side);
    const std::vector<double> left(x.begin() + static_cast<std::ptrdiff_t>(begin),
                                   x.begin() + static_cast<std::ptrdiff_t>(i));
    const std::vector<double> right(x.begin() + static_cast<std::ptrdiff_t>(i),
                                    x.begin() + static_cast<std::ptrdiff_t>(end));
    return Median(right) - Median(left);
  };
  // Both scales must see different windows, so each side needs more than n windows: a
  // short stretch at either end (a stairs bout after the last walk, say) cannot pose as
  // a re-seat. A step closer to an end than that is left to the spline.
  const auto side = static_cast<std::size_t>(n);
  std::vector<double> jump(count, 0.0);
  for (std::size_t i = side + 1; i + side < count; ++i) {
    const double near = median_jump(i, side);
    const double far = median_jump(i, 2 * side);
    jump[i] = (near * far > 0.0) ? std::copysign(std::min(std::abs(near), std::abs(far)), near) : 0.0;
  }
  // The noise of a difference of two medians of n windows (a median's variance is pi/2
  // times the mean's).
  const double sigma = 1.4826 * Median(deviations);
  const double threshold = std::max(min_step_deg * kDegToRad,
                                    5.0 * 1.2533 * sigma * std::sqrt(2.0 / n));
  for (std::size_t i = side + 1; i + side < count; ++i) {
    if (std::abs(jump[i]) < threshold) continue;
    bool is_peak = true;
    for (std::size_t j = i >= static_cast<std::size_t>(n) ? i - n : 0; j < i + n && j < count; ++j) {
      if (std::abs(jump[j]) > std::abs(jump[i]) || (std::abs(jump[j]) == std::abs(jump[i]) && j < i)) {
        is_peak = false;
        break;
      }
    }
    if (!is_peak) continue;
    std::size_t best = i;
    double longest_pause_s = -1.0;
    for (std::size_t j = std::max<std::size_t>(1, i - std::min<std::size_t>(i, 5));
         j <= std::min(count - 1, i + 5); ++j) {
      const double pause_s = windows[j].t_start_s - windows[j - 1].t_end_s;
      if (pause_s > longest_pause_s) {
        longest_pause_s = pause_s;
        best = j;
      }
    }
    steps.push_back(0.5 * (windows[best - 1].t_end_s + windows[best].t_start_s));
  }
  return steps;
}

}  // namespace shankcal::internal
