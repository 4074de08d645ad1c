#include "shankcal/stl.h"
#include "core/half_chord_sweep.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/arc_series.h"

namespace shankcal {

Eigen::Vector3d FlexionAxis(double theta_rad) {
  return {std::sin(theta_rad), 0.0, std::cos(theta_rad)};
}

Eigen::Matrix3d SensorFromLeg(double theta_rad) {
  return Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector) {
  const double angle_rad = rotation_vector.norm();
  if (angle_rad < 1e-12) {
    // First order; the error is far below double rounding at this angle.
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    r(0, 1) = -rotation_vector.z();
    r(0, 2) = rotation_vector.y();
    r(1, 0) = rotation_vector.z();
    r(1, 2) = -rotation_vector.x();
    r(2, 0) = -rotation_vector.y();
    r(2, 1) = rotation_vector.x();
    return r;
  }
  return Eigen::AngleAxisd(angle_rad, rotation_vector / angle_rad).toRotationMatrix();
}

StepHalfChord MakeStepHalfChord(const Eigen::Vector3d& rate_rad_s, double dt_s) {
  const double rate_norm = rate_rad_s.norm();
  if (rate_norm == 0.0) return {0.0, 0.0, 0.0};
  const double scale = std::sin(0.5 * rate_norm * dt_s) / rate_norm;
  const Eigen::Vector3d v = scale * rate_rad_s;
  return {v.x(), v.z(), v.squaredNorm()};
}

double ArcFromHalfChordRad(double half_chord2) {
  if (half_chord2 <= internal::kSeriesMaxHalfChord2) return internal::SeriesArcRad(half_chord2);
  return 2.0 * std::asin(std::min(1.0, std::sqrt(half_chord2)));
}

double StepArcRad(const StepHalfChord& step, double sin_theta, double cos_theta) {
  const double along = step.vx * sin_theta + step.vz * cos_theta;
  return ArcFromHalfChordRad(std::max(0.0, step.v_norm2 - along * along));
}

double StepArcRad(const Eigen::Vector3d& u, const Eigen::Vector3d& rate_rad_s, double dt_s) {
  const double rate_norm = rate_rad_s.norm();
  if (rate_norm == 0.0) return 0.0;
  const double half_angle_sin = std::sin(0.5 * rate_norm * dt_s);
  const double half_chord = half_angle_sin * (rate_rad_s / rate_norm).cross(u).norm();
  return 2.0 * std::asin(std::min(1.0, half_chord));
}

double WindowStlRad(const Recording& recording, const Window& window, double theta_rad,
                    const Eigen::Vector3d& bias_rad_s) {
  const Eigen::Vector3d u = FlexionAxis(theta_rad);
  double stl_rad = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    stl_rad += StepArcRad(u, recording.Gyro(k) - bias_rad_s, dt_s);
  }
  return stl_rad;
}

namespace {

// Gram-Schmidt on the columns: keeps R a rotation despite rounding, as the paper does.
void Reorthonormalize(Eigen::Matrix3d& r) {
  Eigen::Vector3d c0 = r.col(0).normalized();
  Eigen::Vector3d c1 = (r.col(1) - c0.dot(r.col(1)) * c0).normalized();
  r.col(0) = c0;
  r.col(1) = c1;
  r.col(2) = c0.cross(c1);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

double WindowStlByAttitudeTrackingRad(const Recording& recording, const Window& window,
                                      double theta_rad, const Eigen::Vector3d& bias_rad_s,
                                      const Eigen::Matrix3d& world_from_sensor_start) {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  Eigen::Matrix3d world_from_sensor = world_from_sensor_start;
  // z' = a cos(theta) + b sin(theta), with a, b the world directions of sensor z and x.
  auto corrected_z = [&](const Eigen::Matrix3d& r) -> Eigen::Vector3d {
    return r.col(2) * c + r.col(0) * s;
  };
  Eigen::Vector3d previous = corrected_z(world_from_sensor);
  double stl_rad = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    world_from_sensor = world_from_sensor * ExpSO3((recording.Gyro(k) - bias_rad_s) * dt_s);
    Reorthonormalize(world_from_sensor);
    const Eigen::Vector3d current = corrected_z(world_from_sensor);
    stl_rad += AngleBetween(previous, current);
    previous = current;
  }
  return stl_rad;
}

}  // namespace shankcal
