// Which way the leg frame points: the half turns the offset cannot tell, and the band's
// tilt (README, "Bring your own device", "OUT.json" leg_frame).
//
// The leg frame L: x forward, y up the shank, z = x cross y, to the subject's right, for
// either leg; the forward swing is a large positive rate about z. The offset theta is a
// half-turn quantity (u and -u draw the same trace), and the sensor's y may point down
// the leg, so the sensor's own frame rotated by theta, L0 = R_y(theta)^T S, may be L
// turned by a half turn about one of its axes. Two signs pick it:
//
//   z_sign: the swing about L0's z (its skewness: a short 300-400 deg/s forward peak
//           against a slower stance) is positive (+1) or negative (-1);
//   y_sign: gravity (the mean specific force, +9.8 m/s^2 up when still) along L0's y,
//           which is the sensor's y.
//
//   turn = diag(x_sign, y_sign, z_sign), x_sign = y_sign z_sign (a proper rotation):
//     identity; diag(-1, 1, -1) a half turn about y (z pointed left: a left leg, or a
//     sensor on the front whose x points left); diag(-1, -1, 1) a half turn about the
//     flexion axis z (the sensor upside down); diag(1, -1, -1) about x (both).
//
// The tilt: a band that sits tilted about the sensor's x by tilt_rad (a constant
// rotation between the sensor and the band, which turns by theta about the shank) puts
// the flexion axis at
//
//   u(theta, tilt) = R_x(-tilt) (sin theta, 0, cos theta)
//                  = (sin theta, sin tilt cos theta, cos tilt cos theta),
//
// so a positive tilt gives u a positive y part where theta is near 0 (a sensor on the
// lateral side); where theta is near 90 degrees (the flexion axis along x) a tilt about
// x does not move it. With it, and the turn,
//
//   leg_from_sensor(t) = turn R_y(theta(t))^T R_x(tilt).
#pragma once

#include <string>

#include <Eigen/Core>

namespace shankcal {

struct LegFrame {
  // The half turn from L0 onto L: +1 or -1 each (x_sign = y_sign z_sign).
  int y_sign = 1;
  int z_sign = 1;
  // The tilt that leg_from_sensor applies, rad: 0 unless it was estimated
  // (CalibrationOptions::estimate_tilt).
  double tilt_rad = 0.0;

  // Evidence for z_sign: the third standardised moment of the bias-free rate about the
  // flexion axis u(theta(t), tilt) over the walking seconds (RMS rate above 50 deg/s),
  // and how many there were. Resolved when at least 10 and |skewness| >= 0.3; else
  // z_sign is +1, as --axes said.
  double swing_skewness = 0.0;
  int walking_blocks = 0;
  bool forward_resolved = false;
  // Evidence for y_sign: the mean specific force's component along the sensor's y over
  // its norm (signed; still seconds when there are 3 or more, else walking ones), and
  // where it came from: "still", "walking" or "none" (no accelerometer). Resolved when
  // |gravity_alignment| >= 0.8; else y_sign is +1, as --axes said.
  double gravity_alignment = 0.0;
  std::string gravity_from = "none";
  bool up_resolved = false;

  int x_sign() const { return y_sign * z_sign; }
  // diag(x_sign, y_sign, z_sign).
  Eigen::Matrix3d Turn() const;
  // "none", "half turn about y", "half turn about z (the flexion axis)" or "half turn
  // about x".
  std::string TurnName() const;
  // turn R_y(theta)^T R_x(tilt): the rotation that takes a sensor-frame vector into L.
  Eigen::Matrix3d LegFromSensor(double theta_rad) const;
};

// The flexion axis u(theta, tilt) in sensor coordinates (above); tilt 0 is FlexionAxis.
Eigen::Vector3d TiltedFlexionAxis(double theta_rad, double tilt_rad);

}  // namespace shankcal
