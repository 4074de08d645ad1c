// Angles: the one definition of pi and the degree conversions, and the wrap that the
// offset needs (theta is defined modulo 180 degrees, DESIGN.md "Frames and signs").
#pragma once

#include <cmath>

namespace shankcal {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Wraps an angle (difference) into (-90, 90] degrees.
inline double WrapHalfTurnDeg(double angle_deg) {
  double wrapped = std::fmod(angle_deg, 180.0);
  if (wrapped > 90.0) wrapped -= 180.0;
  if (wrapped <= -90.0) wrapped += 180.0;
  return wrapped;
}

// The same in radians: into (-pi/2, pi/2].
inline double WrapHalfTurnRad(double angle_rad) {
  double wrapped = std::fmod(angle_rad, kPi);
  if (wrapped > 0.5 * kPi) wrapped -= kPi;
  if (wrapped <= -0.5 * kPi) wrapped += kPi;
  return wrapped;
}

}  // namespace shankcal
