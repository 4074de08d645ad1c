// Spherical trace length (STL) of the corrected z axis: the length of the path that the
// flexion-axis candidate u(theta) draws on the unit sphere (DESIGN.md).
//
// Two forms of the same quantity:
// - the paper's: track the attitude R_{k+1} = R_k Exp(w_k dt_k), re-orthonormalize, and sum
//   the angles between z'_k = R_k u and z'_{k+1};
// - the body-frame form: the attitude cancels, and each step's arc is angle(u, Exp(w dt) u).
//   For a rotation by phi = |w| dt about n = w / |w|, the chord |Exp(w dt) u - u| equals
//   2 sin(phi/2) |n x u|, so the arc is exactly 2 asin(sin(phi/2) |n x u|).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal {

// u(theta) = (sin theta, 0, cos theta): the flexion axis in sensor coordinates.
Eigen::Vector3d FlexionAxis(double theta_rad);

// Rotation about the sensor y axis that maps the leg's flexion axis e_z onto u(theta).
Eigen::Matrix3d SensorFromLeg(double theta_rad);

// Rodrigues' formula: the rotation by |rotation_vector| about its direction.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& rotation_vector);

// The arc, rad, that a body-fixed unit vector u draws during one step of rate w over dt.
double StepArcRad(const Eigen::Vector3d& u, const Eigen::Vector3d& rate_rad_s, double dt_s);

// Per-step quantities that make a sweep over theta cheap: with v = sin(phi/2) n, the arc is
// 2 asin(|v x u|) = 2 asin(sqrt(|v|^2 - (v.u)^2)).
struct StepHalfChord {
  double vx, vz;   // the components of v that u(theta) sees
  double v_norm2;  // |v|^2
};
StepHalfChord MakeStepHalfChord(const Eigen::Vector3d& rate_rad_s, double dt_s);
// 2 asin(sqrt(half_chord2)): the arc of a step from its squared half chord.
double ArcFromHalfChordRad(double half_chord2);
double StepArcRad(const StepHalfChord& step, double sin_theta, double cos_theta);

// One window's steps as half chords, laid out for sweeping theta: STL at one angle is the
// sum of the step arcs, taken four steps at a time (lane k % 4, lanes added as
// (0 + 1) + (2 + 3)). The sums are the same bit for bit with or without SIMD (AVX2 or
// SSE2, chosen at run time), so a grid result does not depend on the CPU it ran on.
class HalfChordSweep {
 public:
  // Takes the steps of `window`, the bias removed from each rate.
  void Assign(const Recording& recording, const Window& window,
              const Eigen::Vector3d& bias_rad_s = Eigen::Vector3d::Zero());

  // STL, rad, at the angle whose sine and cosine these are.
  double StlRad(double sin_theta, double cos_theta) const;

  std::size_t step_count() const { return step_count_; }
  // A bound on |d STL / d theta|, rad per rad: each half chord changes no faster than
  // rho = |(vx, vz)|, and d asin(x) / dx = 1 / sqrt(1 - x^2), so each arc no faster than
  // 2 rho / sqrt(1 - |v|^2).
  double slope_bound() const { return slope_bound_; }

 private:
  // Padded with zero steps (arc exactly 0) to a whole number of lanes.
  std::vector<double> vx_, vz_, v_norm2_;
  std::size_t step_count_ = 0;
  double slope_bound_ = 0.0;
  // Every |v|^2 within the arcsine series' range: the whole window takes the SIMD path.
  bool series_exact_ = true;
};

// STL of one window, body-frame form, with the bias removed from each sample.
double WindowStlRad(const Recording& recording, const Window& window, double theta_rad,
                    const Eigen::Vector3d& bias_rad_s = Eigen::Vector3d::Zero());

// STL of one window, the paper's attitude-tracking form. `world_from_sensor_start` is the
// attitude at the window's first sample; STL does not depend on it.
double WindowStlByAttitudeTrackingRad(
    const Recording& recording, const Window& window, double theta_rad,
    const Eigen::Vector3d& bias_rad_s = Eigen::Vector3d::Zero(),
    const Eigen::Matrix3d& world_from_sensor_start = Eigen::Matrix3d::Identity());

}  // namespace shankcal
