// Tabulates the stride templates (stride_template.h).
#include "sim/stride_template.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/sim_math.h"

namespace shankcal::sim {

StrideTemplate::StrideTemplate(const StrideShape& shape) {
  // The rate on a fine grid, made zero-mean by the stance level (the shank angle is
  // periodic), then integrated with the trapezoid rule, which closes exactly.
  constexpr int kFine = kNodes * kRefine;
  std::vector<double> swing(kFine), dip(kFine), trough(kFine), stance(kFine);
  double swing_sum = 0, dip_sum = 0, trough_sum = 0, stance_sum = 0;
  for (int i = 0; i < kFine; ++i) {
    const double p = static_cast<double>(i) / kFine;
    swing[i] = PeriodicGaussian(p, shape.swing_peak_phase, shape.swing_width);
    dip[i] = PeriodicGaussian(p, 0.02, 0.015);
    trough[i] = PeriodicGaussian(p, shape.preswing_phase, shape.preswing_width);
    stance[i] = Smoothstep((p - 0.02) / 0.06) *
                (1.0 - Smoothstep((p - shape.preswing_phase + 0.03) / 0.06));
    swing_sum += swing[i];
    dip_sum += dip[i];
    trough_sum += trough[i];
    stance_sum += stance[i];
  }
  const double stance_level =
      (swing_sum - shape.heel_dip * dip_sum - shape.preswing_trough * trough_sum) /
      stance_sum;
  std::vector<double> rate(kFine);
  double max_rate = 0.0;
  for (int i = 0; i < kFine; ++i) {
    rate[i] = swing[i] - shape.heel_dip * dip[i] - shape.preswing_trough * trough[i] -
              stance_level * stance[i];
    max_rate = std::max(max_rate, rate[i]);
  }
  double mean_rate = 0.0;
  for (double r : rate) mean_rate += r;
  mean_rate /= kFine;
  std::vector<double> angle(kFine + 1, 0.0);
  const double step = 1.0 / kFine;
  for (int i = 0; i < kFine; ++i) {
    const double r0 = rate[i] - mean_rate, r1 = rate[(i + 1) % kFine] - mean_rate;
    angle[i + 1] = angle[i] + 0.5 * (r0 + r1) * step;
  }
  double mean_angle = 0.0;
  for (int i = 0; i < kFine; ++i) mean_angle += angle[i];
  mean_angle /= kFine;
  for (int node = 0; node <= kNodes; ++node) {
    const int i = (node * kRefine) % kFine;
    angle_[node] = (angle[i] - mean_angle) / max_rate;
    rate_[node] = (rate[i] - mean_rate) / max_rate;
  }
}

// A Gaussian bump of the stride phase, wrapped once each way so it is periodic.
double StrideTemplate::PeriodicGaussian(double p, double mean, double sigma) {
  double sum = 0.0;
  for (int wrap = -1; wrap <= 1; ++wrap) {
    const double z = (p - mean + wrap) / sigma;
    sum += std::exp(-0.5 * z * z);
  }
  return sum;
}

}  // namespace shankcal::sim
