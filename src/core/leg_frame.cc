// The leg frame's half turn and tilt (include/shankcal/leg_frame.h).
#include "shankcal/leg_frame.h"

#include <cmath>

#include <Eigen/Geometry>

#include "shankcal/stl.h"

namespace shankcal {

Eigen::Matrix3d LegFrame::Turn() const {
  return Eigen::Vector3d(x_sign(), y_sign, z_sign).asDiagonal();
}

std::string LegFrame::TurnName() const {
  if (y_sign > 0 && z_sign > 0) return "none";
  if (y_sign > 0) return "half turn about y";
  if (z_sign > 0) return "half turn about z (the flexion axis)";
  return "half turn about x";
}

Eigen::Matrix3d LegFrame::LegFromSensor(double theta_rad) const {
  Eigen::Matrix3d leg_from_sensor = Turn() * SensorFromLeg(theta_rad).transpose();
  if (tilt_rad != 0.0) {
    leg_from_sensor = leg_from_sensor * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX());
  }
  return leg_from_sensor;
}

Eigen::Vector3d TiltedFlexionAxis(double theta_rad, double tilt_rad) {
  return {std::sin(theta_rad), std::sin(tilt_rad) * std::cos(theta_rad),
          std::cos(tilt_rad) * std::cos(theta_rad)};
}

}  // namespace shankcal
