// The grid cross-check (src/estimators/cross_check.h).
#include "estimators/cross_check.h"

#include <cmath>
#include <cstdio>

#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

CrossCheck ComputeCrossCheck(const std::vector<WindowEstimate>& estimates) {
  CrossCheck check;
  std::vector<double> differences;
  std::size_t within = 0;
  struct Sample { double t, d; };
  std::vector<Sample> samples;
  for (const WindowEstimate& e : estimates) {
    if (e.role != WindowRole::kInformative || !e.grid_deg) continue;
    const double d = WrapHalfTurnDeg(*e.grid_deg - e.offset_deg);
    differences.push_back(d);
    samples.push_back({e.t_center_s, d});
    if (std::abs(d) <= 5.0) ++within;
  }
  if (differences.empty()) return check;
  check.within_5deg_fraction = static_cast<double>(within) / static_cast<double>(differences.size());
  check.median_difference_deg = Median(differences);
  std::size_t i = 0;
  while (i < samples.size()) {
    if (std::abs(samples[i].d) <= 5.0) {
      ++i;
      continue;
    }
    std::size_t last = i, agreeing = 0;
    std::vector<double> run = {samples[i].d};
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      if (std::abs(samples[j].d) > 5.0) {
        last = j;
        agreeing = 0;
        run.push_back(samples[j].d);
      } else if (++agreeing > 2) {
        break;
      }
    }
    if (samples[last].t - samples[i].t >= 30.0) {
      check.disagreeing_spans.push_back({samples[i].t, samples[last].t, Median(run)});
    }
    i = last + 1;
  }
  check.systematic_disagreement =
      std::abs(check.median_difference_deg) > 2.0 || check.within_5deg_fraction < 0.7;
  if (check.systematic_disagreement) {
    // In the summary line's form (+0.23 deg, 89.6%), with the bounds it broke.
    char message[200];
    std::snprintf(message, sizeof message,
                  "the grid and the calibration disagree systematically: median difference "
                  "%+.2f deg, %.1f%% of informative windows within 5 deg (expected: at most "
                  "2 deg, at least 70%%)",
                  check.median_difference_deg, 100.0 * check.within_5deg_fraction);
    check.warning = message;
  }
  return check;
}

}  // namespace shankcal::internal
