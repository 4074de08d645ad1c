// Medians, the one definition: the mean of the two middle values for an even count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "shankcal/angles.h"

namespace shankcal::internal {

// 0 for no values.
inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                   values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(),
                                         values.begin() + static_cast<std::ptrdiff_t>(middle));
  return 0.5 * (lower + upper);
}

// Median of angles defined modulo 180 degrees, returned near `reference_rad`.
inline double HalfTurnMedianRad(const std::vector<double>& angles_rad, double reference_rad) {
  std::vector<double> near;
  near.reserve(angles_rad.size());
  for (double a : angles_rad) near.push_back(reference_rad + WrapHalfTurnRad(a - reference_rad));
  return Median(std::move(near));
}

// Circular mean of doubled angles: a reference that a half-turn median can unwrap around.
inline double HalfTurnMeanRad(const std::vector<double>& angles_rad) {
  double c = 0.0, s = 0.0;
  for (double a : angles_rad) {
    c += std::cos(2.0 * a);
    s += std::sin(2.0 * a);
  }
  return 0.5 * std::atan2(s, c);
}

}  // namespace shankcal::internal
