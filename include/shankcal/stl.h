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
