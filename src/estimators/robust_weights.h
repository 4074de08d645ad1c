// Robust weights for the calibration's windows (internal). Each window's own optimum is
// read as a measurement of theta; these turn its standardised misfit into a weight.
#pragma once

#include <vector>

namespace shankcal::internal {

// Tukey's biweight: (1 - (z/c)^2)^2 inside |z| < c, else 0 (stairs and sharp turns, whose
// swing axis is not the level one, get no pull at all).
double TukeyWeight(double z, double threshold);

// Huber's weight: 1 up to the threshold, then threshold / |z| (a misread rest window pulls,
// but not hard).
double HuberWeight(double z, double threshold);

// The a-posteriori variance factor from squared standardised residuals that are
// chi-square with one degree of freedom under the model: their median over its median
// (robust to the outliers the weights then remove); at least 1e-300.
double VarianceFactorFromMedian(const std::vector<double>& scaled_residual2);

// For each i, the median of the values whose times lie within t_i +- half_span_s (t_s
// sorted; half_span_s >= 0). The same medians for any thread count.
std::vector<double> RollingMedian(const std::vector<double>& values, const std::vector<double>& t_s,
                                  double half_span_s, int threads = 1);

}  // namespace shankcal::internal
