// Small maths that the simulator's modules share: a full turn, rotations about the
// coordinate axes, Exp and Log on SO(3), and smooth steps.
//
// ExpSO3 here is Rodrigues' formula with its own small-angle series; it is not
// shankcal::ExpSO3 (core, via Eigen::AngleAxis), which rounds differently: the
// simulated recordings, and so the datasets' checksums, depend on these roundings.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "shankcal/angles.h"

namespace shankcal::sim {

inline constexpr double kTwoPi = 2.0 * kPi;

// Rotations by angle_rad about the x, y and z axis.
inline Eigen::Matrix3d RotX(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

inline Eigen::Matrix3d RotY(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

inline Eigen::Matrix3d RotZ(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

// Rodrigues' formula: the rotation by |rotation_vector| about its direction.
inline Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector) {
  const double angle2 = rotation_vector.squaredNorm();
  double sin_term = 0.0, cos_term = 0.0;  // sin(a)/a and (1 - cos a)/a^2
  if (angle2 < 1e-10) {
    sin_term = 1.0 - angle2 / 6.0;
    cos_term = 0.5 - angle2 / 24.0;
  } else {
    const double angle = std::sqrt(angle2);
    sin_term = std::sin(angle) / angle;
    cos_term = (1.0 - std::cos(angle)) / angle2;
  }
  Eigen::Matrix3d k;
  k << 0, -rotation_vector.z(), rotation_vector.y(), rotation_vector.z(), 0,
      -rotation_vector.x(), -rotation_vector.y(), rotation_vector.x(), 0;
  return Eigen::Matrix3d::Identity() + sin_term * k + cos_term * (k * k);
}

// Rotation vector of r. Accurate for the small per-sample steps it is used on (and for
// any angle short of pi).
inline Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d twice_sin_axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0),
                                       r(1, 0) - r(0, 1));
  const double sin_angle = 0.5 * twice_sin_axis.norm();
  const double cos_angle = 0.5 * (r.trace() - 1.0);
  const double angle = std::atan2(sin_angle, cos_angle);
  const double scale =
      angle < 1e-5 ? 0.5 * (1.0 + angle * angle / 6.0) : 0.5 * angle / sin_angle;
  return scale * twice_sin_axis;
}

// 0 -> 0 and 1 -> 1 with zero first and second derivatives at both ends.
inline double Smootherstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

// 0 -> 0 and 1 -> 1 with zero first derivatives at both ends.
inline double Smoothstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace shankcal::sim
