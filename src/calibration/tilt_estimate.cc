// The tilt at a calibrated offset (src/calibration/tilt_estimate.h).
#include "calibration/tilt_estimate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "calibration/problems/window_moments.h"
#include "core/median.h"
#include "core/parallel_for.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

constexpr double kSearchRad = 45.0 * kDegToRad;
constexpr double kMaxWindowOffsetRad = 60.0 * kDegToRad;
constexpr int kRounds = 4;

// f(tilt) - const = a1 sin t + b1 cos t + a2 sin 2t + b2 cos 2t.
using Trig = std::array<double, 4>;

Trig Coefficients(const problems::WindowMoments& moments, const Eigen::Vector3d& bias,
                  double theta_rad) {
  const Eigen::Matrix3d c = problems::BoundMatrix(moments, bias);
  const double s = std::sin(theta_rad), k = std::cos(theta_rad);
  return {2.0 * s * k * c(0, 1), 2.0 * s * k * c(0, 2), k * k * c(1, 2),
          0.5 * k * k * (c(2, 2) - c(1, 1))};
}

double Value(const Trig& f, double t) {
  return f[0] * std::sin(t) + f[1] * std::cos(t) + f[2] * std::sin(2 * t) + f[3] * std::cos(2 * t);
}

// The maximiser of f over [-45, 45] degrees: the best of a grid of `step_rad`, then Newton.
double Maximise(const Trig& f, double step_rad) {
  double best = -kSearchRad, best_value = Value(f, best);
  for (double t = -kSearchRad; t <= kSearchRad + 1e-12; t += step_rad) {
    const double value = Value(f, t);
    if (value > best_value) {
      best = t;
      best_value = value;
    }
  }
  for (int k = 0; k < 4; ++k) {
    const double d1 = f[0] * std::cos(best) - f[1] * std::sin(best) +
                      2 * f[2] * std::cos(2 * best) - 2 * f[3] * std::sin(2 * best);
    const double d2 = -f[0] * std::sin(best) - f[1] * std::cos(best) -
                      4 * f[2] * std::sin(2 * best) - 4 * f[3] * std::cos(2 * best);
    if (!(d2 < 0.0)) break;
    const double next = std::clamp(best - d1 / d2, -kSearchRad, kSearchRad);
    if (Value(f, next) < best_value) break;
    best = next;
    best_value = Value(f, next);
  }
  return best;
}

}  // namespace

TiltReport EstimateTiltAtOffset(const Recording& recording, const Segmentation& segmentation,
                                const CalibrationResult& result, const CalibrationOptions& options,
                                const double* joint_tilt_rad) {
  TiltReport report;
  report.estimated = joint_tilt_rad != nullptr;
  std::vector<std::size_t> used;
  for (std::size_t w = 0; w < result.windows.size(); ++w) {
    if (result.windows[w].objective_weight > 0.0) used.push_back(w);
  }
  if (used.empty()) return report;
  const double epsilon_rad_s = options.smoothing_deg_s * kDegToRad;
  std::vector<Trig> window_trig(used.size());
  // The windows' coefficients with the weights c_k at `tilt_rad`.
  const auto refresh = [&](double tilt_rad) {
    ParallelForBlocks(used.size(), options.threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const WindowEstimate& e = result.windows[used[i]];
        const double theta_rad = e.offset_deg * kDegToRad;
        const auto moments = problems::ReweightedMoments(
            recording, segmentation.windows[used[i]], theta_rad, e.bias_rad_s, epsilon_rad_s,
            tilt_rad);
        window_trig[i] = Coefficients(moments, e.bias_rad_s, theta_rad);
      }
    });
  };
  double tilt_rad = 0.0;
  if (joint_tilt_rad != nullptr) {
    // Estimated with the offset: only the windows' own tilts at it.
    tilt_rad = *joint_tilt_rad;
    refresh(tilt_rad);
  } else {
    for (int round = 0; round < kRounds; ++round) {
      refresh(tilt_rad);
      Trig total = {0, 0, 0, 0};
      for (std::size_t i = 0; i < used.size(); ++i) {  // in index order: any thread count
        for (int d = 0; d < 4; ++d) {
          total[d] += result.windows[used[i]].objective_weight * window_trig[i][d];
        }
      }
      tilt_rad = Maximise(total, 0.1 * kDegToRad);
    }
  }
  report.tilt_deg = tilt_rad * kRadToDeg;
  // Each window's own tilt (a search per window: in parallel, kept in window order).
  std::vector<double> window_own_deg(used.size(), 0.0);
  std::vector<char> in_range(used.size(), 0);
  ParallelForBlocks(used.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const double theta_rad = WrapHalfTurnRad(result.windows[used[i]].offset_deg * kDegToRad);
      if (std::abs(theta_rad) > kMaxWindowOffsetRad) continue;
      in_range[i] = 1;
      window_own_deg[i] = Maximise(window_trig[i], 1.0 * kDegToRad) * kRadToDeg;
    }
  });
  std::vector<double> own_deg;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (in_range[i]) own_deg.push_back(window_own_deg[i]);
  }
  report.windows = own_deg.size();
  if (!own_deg.empty()) {
    report.window_median_deg = Median(own_deg);
    std::vector<double> deviation;
    for (double d : own_deg) deviation.push_back(std::abs(d - report.window_median_deg));
    report.window_mad_deg = Median(deviation);
  }
  return report;
}

}  // namespace shankcal::internal
