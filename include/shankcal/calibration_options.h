// Every option of the whole-day calibration, with its unit and default, in one struct
// (the style of VQF's Params). Validate() checks them all (finite; positive spacings,
// priors, scales and thresholds; consistency_half_span_s, min_motion_deg and
// offset_drift_prior_deg_per_h >= 0;
// 0 <= min_single_axis_score < 1; step_window_count >= 5; min_informative_windows,
// max_reweightings and threads >= 1); its messages name the `shankcal calibrate` flag
// where there is one, else the field ("CalibrationOptions::step_window_count"). A
// calibration JSON records every field but threads and verbose, which cannot change a
// result (`calibrate --options-from` reads them back).
#pragma once

#include "shankcal/calibration_model.h"
#include "shankcal/windows.h"

namespace shankcal {

struct CalibrationOptions {
  WindowOptions windows;

  // Offset spline knot spacing, s. Default: 120 s (README, "Choosing the defaults").
  double knot_spacing_s = 120.0;
  // Random-walk smoothness prior of the offset, deg/sqrt(h). Default: 2.
  double offset_random_walk_deg_sqrt_h = 2.0;

  // Bias model. Default: a coarse spline, since a MEMS gyro's bias drifts with
  // temperature over a day (a constant is the rest-weighted mean, which misses the
  // recording's mean by 0.013 deg/s on a simulated 2 h day; the spline by 0.002).
  BiasModel bias_model = BiasModel::kSpline;
  // Bias spline knot spacing, s (kSpline only). Default: 3600 s.
  double bias_knot_spacing_s = 3600.0;
  // Random-walk prior of the bias spline, deg/s per sqrt(h). Default: 0.05.
  double bias_random_walk_deg_s_sqrt_h = 0.05;
  // Zero-mean prior on the recording's mean bias, deg/s, used only when the recording has
  // no rest (with rest, the rest decides every axis). Default: 1.
  double bias_prior_deg_s = 1.0;

  // Pseudo-Huber scale of the smoothed STL, deg/s: |w x u| is replaced by
  // sqrt(|w x u|^2 + eps^2) - eps. Default: 1 (a few times a MEMS gyro's noise).
  double smoothing_deg_s = 1.0;

  // A window is rest when its rate spread (the rms deviation of the rate vector about its
  // mean) is below rest_spread_max_deg_s, the spread of each axis alone below
  // rest_axis_spread_max_deg_s, and its mean rate below rest_mean_max_deg_s, all deg/s.
  // Defaults: 2, 1.5 and 5. The per-axis bound is there because standing sway turns the
  // shank about one axis (mostly along it): windows of 1.5-1.9 deg/s on one axis and
  // quiet on the others passed the 3-axis bound on 9 of 16 real recordings, their means
  // 0.5-2.3 deg/s off the quiet windows' on that axis, and a rest mean is only the bias
  // when the shank does not turn (README, "Real gait").
  double rest_spread_max_deg_s = 2.0;
  double rest_axis_spread_max_deg_s = 1.5;
  double rest_mean_max_deg_s = 5.0;
  // Without any rest, the bias comes from quiet pauses: runs of consecutive windows, at
  // least quiet_min_pause_s long, each with every axis' spread below
  // quiet_axis_spread_max_deg_s and its mean rate below rest_mean_max_deg_s (standing or
  // sitting with sway). Sway turns back, so over a pause the rates integrate to its net
  // turn, a degree or two, and the pause's mean is the bias to that turn over its length:
  // on the shared real recordings with their still windows cut out, 0.34-0.86 deg/s from
  // the still windows' mean on the 6 that have such pauses, where the zero-mean prior
  // missed by up to 1.2 there (README, "Real gait"). Defaults: 5 deg/s and 3 s.
  double quiet_axis_spread_max_deg_s = 5.0;
  double quiet_min_pause_s = 3.0;
  // A non-rest window informs the offset when the grid's single-axis score
  // 1 - STL_min / STL_mean reaches this, and its mean STL this many degrees. Defaults:
  // 0.3 and 20.
  double min_single_axis_score = 0.3;
  double min_motion_deg = 20.0;

  // Tukey's biweight threshold on the standardised window residual. Default: 4.685.
  double outlier_threshold = 4.685;

  // A stretch of +-consistency_half_span_s whose windows' median disagrees with the
  // spline by more than consistency_max_deg is rejected. Defaults: 10 s, 3 deg.
  double consistency_half_span_s = 10.0;
  double consistency_max_deg = 3.0;

  // Re-seat step detection, in the pauses between walking bouts (gaps of 5 s or more
  // between informative windows): the smallest step, deg (default 2.25: a 3 deg re-seat
  // sized within the 0.75 deg that issue 11 allows must stand, and 2.5 once dropped one
  // measured at 2.45; 1.5 found 3 false steps of 1.8-2.2 deg on 3 synthetic 2 h days
  // before only sustained swinging was evidence), judged on the
  // medians of up to step_window_count informative windows next to the pause on each side
  // (at least 10; default 60) against their noise, with a BIC-like penalty.
  bool detect_steps = true;
  double min_step_deg = 2.25;
  int step_window_count = 60;

  // Estimate one recording-wide tilt of the band about the sensor's x (leg_frame.h)
  // jointly with the offset, as a parameter of the Ceres problem; the leg frame (apply)
  // then uses the full axis u(theta, tilt). Off, the tilt is only reported, as a
  // diagnostic at the calibrated offset (CalibrationResult::tilt). Default: false.
  bool estimate_tilt = false;

  // The offset's random walk drifts: one rate for the whole recording, estimated with the
  // knots under a zero-mean prior of this 1-sigma, deg/h; 0 holds it at zero. A band creeps
  // steadily, and a walk without drift lags a steady creep by about a knot interval at each
  // piece's edge, which a re-seat step measured between two edges takes into its size
  // (+0.33 deg for a 2 deg ramp over 16 minutes of NCSU walking). The prior is ten times
  // the creep of a day (10 degrees over 14 hours), so that the recording decides wherever
  // it spans enough knots to measure a drift (a 14 h day to about 0.5 deg/h), and a
  // recording of a few minutes, which cannot, keeps little (a free drift moved the level of
  // 2-minute HuGaDB recordings by up to 0.5 deg; under the prior, 5-minute walks with a
  // constant offset came out 0.03 deg RMS worse than without a drift). Default: 10
  // (README, "How it works"; benchmarks/README.md, "A drifting random walk").
  double offset_drift_prior_deg_per_h = 10.0;

  // Fewest informative windows for the offset to count as observable. Default: 20.
  int min_informative_windows = 20;

  int max_reweightings = 30;  // outer (majorize-minimize) iterations. Default: 30.
  int threads = 2;            // result does not depend on it
  bool compute_covariance = true;
  bool verbose = false;       // print Ceres' per-iteration log

  void Validate() const;  // throws UsageError naming the option
};

}  // namespace shankcal
