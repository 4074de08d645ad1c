// Per-window weighted rate moments: everything the calibration's window residual needs,
// so that a solver iteration touches each sample once per reweighting, not once per
// evaluation.
//
// The window's smoothed STL (rate form, pseudo-Huber with scale eps):
//
//   S(theta, b) = sum_k dt_k ( sqrt(|P_u (g_k - b)|^2 + eps^2) - eps ),
//   P_u = I - u u^T,  u = u(theta),  so |P_u w| = |w x u|.
//
// sqrt(x + eps^2) is concave in x, so at the current (theta0, b0) it lies below its tangent:
//
//   sqrt(x + eps^2) <= sqrt(x0 + eps^2) + (x - x0) c,   c = 1 / (2 sqrt(x0 + eps^2)).
//
// Minimising the tangent bound (a majorizer) never increases S. The bound is a weighted
// quadratic form, sum_k c_k dt_k |P_u (g_k - b)|^2 = tr(P_u C(b)), with
//
//   C(b) = sum_k c_k dt_k (g_k - b)(g_k - b)^T = C0 + m0 (b - m)(b - m)^T,
//   m0 = sum c_k dt_k,  m = sum c_k dt_k g_k / m0,  C0 = sum c_k dt_k (g_k - m)(g_k - m)^T.
//
// The moments (m0, m, C0) are all a window contributes. They are in the sensor frame; only
// the weights c_k depend on the axis, which a tilt (--estimate-tilt) moves out of the x-z
// plane: u = u(theta, tilt) (shankcal/leg_frame.h), tilt 0 unless said.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "calibration/moment_kernels.h"
#include "shankcal/angles.h"
#include "shankcal/leg_frame.h"
#include "shankcal/recording.h"
#include "shankcal/stl.h"
#include "shankcal/windows.h"

namespace shankcal::problems {

// The kernels read the rates as interleaved x, y, z.
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be unpadded");
static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be unpadded");

struct WindowMoments {
  double m0 = 0.0;                                  // s^2/rad (sum of c dt)
  Eigen::Vector3d mean_rate_rad_s = Eigen::Vector3d::Zero();  // m
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();          // C0, rad/s
  double smoothed_stl_rad = 0.0;                    // S at (theta0, b0)
};

// One pass over the window's samples at the current estimate (theta0, b0, tilt), in
// eight lanes (calibration/moment_kernels.h: AVX-512 or AVX2 when the CPU has them, the
// same digits without).
inline WindowMoments ReweightedMoments(const Recording& recording, const Window& window,
                                       double theta_rad, const Eigen::Vector3d& bias_rad_s,
                                       double epsilon_rad_s, double tilt_rad = 0.0) {
  const Eigen::Vector3d u =
      tilt_rad == 0.0 ? FlexionAxis(theta_rad) : TiltedFlexionAxis(theta_rad, tilt_rad);
  // Moments about the window's first rate keep the scatter free of cancellation.
  const Eigen::Vector3d pivot = recording.Gyro(window.first_step);
  internal::MomentInputs inputs;
  inputs.t_s = recording.t_s.data();
  if (recording.gyro_f32_rad_s.empty()) {
    inputs.gyro_f64 = reinterpret_cast<const double*>(recording.gyro_rad_s.data());
  } else {
    inputs.gyro_f32 = reinterpret_cast<const float*>(recording.gyro_f32_rad_s.data());
  }
  inputs.first_step = window.first_step;
  inputs.end_step = window.end_step;
  for (int i = 0; i < 3; ++i) {
    inputs.axis[i] = u[i];
    inputs.bias_rad_s[i] = bias_rad_s[i];
    inputs.pivot_rad_s[i] = pivot[i];
  }
  inputs.epsilon_rad_s = epsilon_rad_s;
  const internal::MomentSums sums =
      internal::SumWindowMoments(internal::FastestMomentPath(), inputs);
  const double m0 = sums.m0;
  const Eigen::Vector3d first(sums.first[0], sums.first[1], sums.first[2]);
  Eigen::Matrix3d second;
  second << sums.second[0], sums.second[1], sums.second[2],  //
      sums.second[1], sums.second[3], sums.second[4],         //
      sums.second[2], sums.second[4], sums.second[5];
  const double stl = sums.smoothed_stl_rad;
  WindowMoments moments;
  moments.m0 = m0;
  moments.smoothed_stl_rad = stl;
  if (m0 <= 0.0) return moments;
  const Eigen::Vector3d mean_centred = first / m0;
  moments.mean_rate_rad_s = pivot + mean_centred;
  moments.scatter = second - m0 * mean_centred * mean_centred.transpose();
  return moments;
}

// A symmetric square root L with L L^T = C0 (C0 is positive semi-definite up to rounding).
inline Eigen::Matrix3d SymmetricSquareRoot(const Eigen::Matrix3d& c0) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (c0 + c0.transpose()));
  const Eigen::Vector3d roots = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return solver.eigenvectors() * roots.asDiagonal() * solver.eigenvectors().transpose();
}

// The window's own optimum of the quadratic bound at bias b. With
// f(theta) = u^T C(b) u = mean + A cos(2 theta - phi), the bound tr(C) - f has its minimum
// at theta* = phi / 2 with curvature 4 A. With a tilt, u = T u0(theta), so the same holds
// for T^T C T (T = R_x(-tilt)).
struct WindowAxisFit {
  double theta_rad = 0.0;
  double curvature = 0.0;  // d^2 bound / d theta^2 at theta*
};
// C(b) = C0 + m0 (b - m)(b - m)^T, the bound's matrix at bias b.
inline Eigen::Matrix3d BoundMatrix(const WindowMoments& moments, const Eigen::Vector3d& bias) {
  const Eigen::Vector3d offset = bias - moments.mean_rate_rad_s;
  return moments.scatter + moments.m0 * offset * offset.transpose();
}

inline WindowAxisFit FitWindowAxis(const WindowMoments& moments, const Eigen::Vector3d& bias,
                                   double tilt_rad = 0.0) {
  Eigen::Matrix3d c = BoundMatrix(moments, bias);
  if (tilt_rad != 0.0) {
    const Eigen::Matrix3d t =
        Eigen::AngleAxisd(-tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
    c = (t.transpose() * c * t).eval();
  }
  const double half_difference = 0.5 * (c(2, 2) - c(0, 0));
  const double cross = c(0, 2);
  WindowAxisFit fit;
  fit.theta_rad = 0.5 * std::atan2(cross, half_difference);
  fit.curvature = 4.0 * std::hypot(half_difference, cross);
  return fit;
}

// The window's own optimum of the smoothed STL, by majorize-minimize on that window alone
// from theta_start_rad (its grid minimiser: within half a degree, where a few iterations
// settle it). Unlike the reweighting's theta*, which is the bound's optimum at the spline,
// it does not depend on the spline: a window 5 degrees from a fit that missed a step is
// found where it is.
inline double OwnOptimumRad(const Recording& recording, const Window& window,
                            double theta_start_rad, const Eigen::Vector3d& bias_rad_s,
                            double epsilon_rad_s, int iterations = 4, double tilt_rad = 0.0) {
  double theta_rad = theta_start_rad;
  for (int k = 0; k < iterations; ++k) {
    const double fit_rad =
        FitWindowAxis(ReweightedMoments(recording, window, theta_rad, bias_rad_s, epsilon_rad_s,
                                        tilt_rad),
                      bias_rad_s, tilt_rad)
            .theta_rad;
    // The axis is a half-turn quantity: stay on the branch next to the start.
    theta_rad += WrapHalfTurnRad(fit_rad - theta_rad);
  }
  return theta_rad;
}

}  // namespace shankcal::problems
