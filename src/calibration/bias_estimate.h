// The gyro bias from the sources that gait does not bias (internal).
//
// Why not the STL. Real walking has a mean off-axis body rate of 6-11 deg/s (coning,
// turning, asymmetric twist; DESIGN.md, "Measured on real gait"), and the summed STL gets
// smaller by calling it bias: with the rest cut out of real recordings a free bias came
// out 2-9 deg/s wrong. So the STL does not inform the bias at all: the offset is fit
// at the bias (each window's bound is evaluated at it), but its pull on the bias is cut.
// The bias comes from:
//  - rest windows, every rest second weighted alike (the plain mean rate over the rest:
//    sway that turns back integrates out over a pause, bias_estimate.cc); a window of T
//    seconds counts as T / tau samples of the recording's rest noise (tau, the
//    correlation time of sway, kRestCorrelationTimeS);
//  - without any rest, the quiet pauses in the same way (runs of 3 s or more of standing or
//    sitting with sway: CalibrationOptions::quiet_axis_spread_max_deg_s), whose means
//    are the bias to each pause's net turn over its length;
//  - without either, the zero-mean prior on the recording's mean bias
//    (bias_prior_deg_s); and the bias spline's random walk.
// These terms do not depend on theta, so the bias is one linear least-squares problem
// (3 unknowns per bias knot), solved once, before the offset, with its covariance in
// closed form.
//
//   minimise  sum_w I_w |m_w - b(t_w)|^2 + sum_j |b_{j+1} - b_j|^2 / s_step^2
//             [+ |mean_t b(t)|^2 / s_prior^2 without rest],  I_w = min(n_w, T_w / tau) / sigma^2.
//
// The sigma of the mean bias is the largest of three: the model's, scaled by the rest
// windows' a-posteriori variance factor (at least 1), so real rest, which sways more than
// white noise, reports the spread it shows; a sandwich over the pauses (runs of
// consecutive rest windows), whose windows share their sway; and each pause's net turn,
// about 1 deg (kPauseTurnDeg), over its length.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "calibration/parameter_layout.h"
#include "estimators/window_classification.h"
#include "shankcal/calibration_options.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct BiasEstimate {
  BiasState bias;  // the estimate, in the layout the offset solve uses
  Eigen::Vector3d mean_rad_s = Eigen::Vector3d::Zero();   // mean of b over the windows
  Eigen::Vector3d sigma_rad_s = Eigen::Vector3d::Zero();  // 1-sigma of that mean, per axis
  // Per axis, what decided the mean: "rest" (there are rest windows: they alone decide),
  // "quiet" (no rest: the quiet pauses alone decide) or "prior" (neither).
  std::array<std::string, 3> source = {"prior", "prior", "prior"};
  std::size_t quiet_windows = 0;  // the quiet pauses' windows, when they decided
  std::size_t quiet_pauses = 0;
};

BiasEstimate EstimateBias(const Segmentation& segmentation, const WindowClasses& classes,
                          const CalibrationOptions& options);

}  // namespace shankcal::internal
