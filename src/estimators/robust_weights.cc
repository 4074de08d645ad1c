// Robust weights (src/estimators/robust_weights.h).
#include "estimators/robust_weights.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/median.h"
#include "core/parallel_for.h"

namespace shankcal::internal {
namespace {

// Median of a chi-square variable with one degree of freedom.
constexpr double kChi2Median1 = 0.454936;

}  // namespace

double TukeyWeight(double z, double threshold) {
  if (!(std::abs(z) < threshold)) return 0.0;
  const double r = z / threshold;
  return (1.0 - r * r) * (1.0 - r * r);
}

double HuberWeight(double z, double threshold) {
  return z <= threshold ? 1.0 : threshold / z;
}

double VarianceFactorFromMedian(const std::vector<double>& scaled_residual2) {
  return std::max(Median(scaled_residual2) / kChi2Median1, 1e-300);
}

std::vector<double> RollingMedian(const std::vector<double>& values, const std::vector<double>& t_s,
                                  double half_span_s, int threads) {
  std::vector<double> medians(values.size());
  // Each median is its own: blocks of i on the threads, each sliding its own span.
  ParallelForBlocks(values.size(), threads, [&](std::size_t begin, std::size_t end) {
    if (begin == end) return;
    const auto t_begin = t_s.begin();
    std::size_t first = static_cast<std::size_t>(
        std::lower_bound(t_begin, t_begin + static_cast<std::ptrdiff_t>(values.size()),
                         t_s[begin] - half_span_s) -
        t_begin);
    std::size_t last = first;
    std::vector<double> local;
    for (std::size_t i = begin; i < end; ++i) {
      while (t_s[first] < t_s[i] - half_span_s) ++first;
      while (last < values.size() && t_s[last] <= t_s[i] + half_span_s) ++last;
      local.assign(values.begin() + static_cast<std::ptrdiff_t>(first),
                   values.begin() + static_cast<std::ptrdiff_t>(last));
      medians[i] = Median(local);
    }
  });
  return medians;
}

}  // namespace shankcal::internal
