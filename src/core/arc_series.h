// The arcsine series behind a step's arc, shared by the scalar form
// (src/stl.cc) and the SIMD sweep (src/half_chord_sweep.cc), so that both
// compute the same digits.
#pragma once

#include <cmath>

namespace shankcal::internal {

// A step's half chord is small (sin(|w| dt / 2) <= 0.1 up to 20 rad/s at 100
// Hz), where the arcsine's Maclaurin series to x^15 is exact to double rounding
// (the next term is below 1e-17 relative) and costs a fraction of std::asin.
constexpr double kSeriesMaxHalfChord2 = 0.01;
constexpr int kAsinSeriesTerms = 8;
// Its coefficients, highest power first, for Horner's rule in x^2.
constexpr double kAsinSeries[kAsinSeriesTerms] = {
    143.0 / 10240.0, 231.0 / 13312.0, 63.0 / 2816.0, 35.0 / 1152.0,
    5.0 / 112.0,     3.0 / 40.0,      1.0 / 6.0,     1.0};

// 2 asin(sqrt(half_chord2)) for half_chord2 <= kSeriesMaxHalfChord2.
inline double SeriesArcRad(double half_chord2) {
  double p = kAsinSeries[0];
  for (int i = 1; i < kAsinSeriesTerms; ++i) p = p * half_chord2 + kAsinSeries[i];
  return 2.0 * std::sqrt(half_chord2) * p;
}

}  // namespace shankcal::internal
