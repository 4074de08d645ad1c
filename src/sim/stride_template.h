// The shank's sagittal swing over one stride, as a tabulated template per kind of gait
// (level walking, stairs up, stairs down).
//
// Shape of the shank's sagittal angular rate over one stride (heel strike at phase 0,
// toe-off near 0.6), in fractions of the mid-swing peak: a short dip as the foot lands,
// a slow negative rate while the shank rotates over the stance foot, a faster negative
// trough as the knee flexes before toe-off, and the large positive mid-swing peak.
// The rate is made zero-mean by the stance level (the shank angle is periodic) and
// integrated once into an angle, which Angle() reads by cubic Hermite interpolation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace shankcal::sim {

// The rate's shape over one stride (phase in [0, 1), heel strike at 0).
struct StrideShape {
  double swing_peak_phase;
  double swing_width;      // Gaussian sigma, stride fractions
  double heel_dip;         // fraction of the peak
  double preswing_trough;  // fraction of the peak
  double preswing_phase;
  double preswing_width;
};

inline constexpr StrideShape kLevelShape{0.80, 0.065, 0.20, 0.40, 0.56, 0.045};
inline constexpr StrideShape kStairsUpShape{0.82, 0.075, 0.10, 0.30, 0.60, 0.050};
inline constexpr StrideShape kStairsDownShape{0.78, 0.060, 0.35, 0.50, 0.55, 0.040};

// Sagittal angle over one stride, tabulated once and read by cubic Hermite
// interpolation (C1, so the derived rate has no steps). Units: the peak of
// d(angle)/d(phase) is 1, so angle * peak_rate / cadence is an angle in radians whose
// rate peaks at peak_rate.
class StrideTemplate {
 public:
  explicit StrideTemplate(const StrideShape& shape);

  // The angle at a stride phase (any real number; the template repeats every stride).
  double Angle(double phase) const {
    const double x = (phase - std::floor(phase)) * kNodes;
    const int i = std::min(static_cast<int>(x), kNodes - 1);
    const double s = x - i, h = 1.0 / kNodes;
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * angle_[i] + (s3 - 2 * s2 + s) * h * rate_[i] +
           (-2 * s3 + 3 * s2) * angle_[i + 1] + (s3 - s2) * h * rate_[i + 1];
  }

 private:
  static constexpr int kNodes = 512;
  static constexpr int kRefine = 16;

  static double PeriodicGaussian(double p, double mean, double sigma);

  std::array<double, kNodes + 1> angle_{};
  std::array<double, kNodes + 1> rate_{};
};

}  // namespace shankcal::sim
