// Checking the calibration's options (include/shankcal/calibration_options.h). Every field
// is checked here, so that no value reaches the calibration that it would read past an
// array with or divide by: a message names the command-line flag where `shankcal
// calibrate` has one (src/cli/command_calibrate.cc), else the C++ field.
#include "shankcal/calibration_options.h"

#include <cmath>
#include <string>
#include <utility>

#include "shankcal/errors.h"

namespace shankcal {
namespace {

void RequirePositive(double value, const char* option) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw UsageError(std::string(option) + " must be a positive number, got " +
                     std::to_string(value));
  }
}

void RequireNonNegative(double value, const char* option) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw UsageError(std::string(option) + " must be a finite number >= 0, got " +
                     std::to_string(value));
  }
}

void RequireAtLeast(int value, int min, const char* option) {
  if (value < min) {
    throw UsageError(std::string(option) + " must be at least " + std::to_string(min) +
                     ", got " + std::to_string(value));
  }
}

}  // namespace

void CalibrationOptions::Validate() const {
  windows.Validate();
  RequirePositive(knot_spacing_s, "--knot-spacing");
  // The splines count time in int64 nanoseconds: about 115 days of knot spacing would
  // already overflow a knot's time, so spacings are held to 1e7 s (116 days).
  for (const auto& [value, option] : {std::pair{knot_spacing_s, "--knot-spacing"},
                                      std::pair{bias_knot_spacing_s, "--bias-knot-spacing"}}) {
    if (value > 1e7) {
      throw UsageError(std::string(option) + " must be at most 1e7 s, got " +
                       std::to_string(value));
    }
  }
  RequirePositive(offset_random_walk_deg_sqrt_h, "--offset-random-walk");
  RequireNonNegative(offset_drift_prior_deg_per_h, "--offset-drift-prior");
  if (bias_model != BiasModel::kConstant && bias_model != BiasModel::kSpline) {
    throw UsageError("--bias-model must be 'constant' or 'spline'");
  }
  RequirePositive(bias_knot_spacing_s, "--bias-knot-spacing");
  RequirePositive(bias_random_walk_deg_s_sqrt_h, "--bias-random-walk");
  RequirePositive(bias_prior_deg_s, "--bias-prior");
  RequirePositive(smoothing_deg_s, "--smoothing");
  RequirePositive(rest_spread_max_deg_s, "CalibrationOptions::rest_spread_max_deg_s");
  RequirePositive(rest_axis_spread_max_deg_s, "CalibrationOptions::rest_axis_spread_max_deg_s");
  RequirePositive(rest_mean_max_deg_s, "CalibrationOptions::rest_mean_max_deg_s");
  RequirePositive(quiet_axis_spread_max_deg_s, "CalibrationOptions::quiet_axis_spread_max_deg_s");
  RequirePositive(quiet_min_pause_s, "CalibrationOptions::quiet_min_pause_s");
  if (!(min_single_axis_score >= 0.0 && min_single_axis_score < 1.0)) {
    throw UsageError("CalibrationOptions::min_single_axis_score must be in [0, 1), got " +
                     std::to_string(min_single_axis_score));
  }
  RequireNonNegative(min_motion_deg, "CalibrationOptions::min_motion_deg");
  RequirePositive(outlier_threshold, "--outlier-threshold");
  // A negative half-span would make the rolling median read past its window array.
  RequireNonNegative(consistency_half_span_s, "CalibrationOptions::consistency_half_span_s");
  RequirePositive(consistency_max_deg, "CalibrationOptions::consistency_max_deg");
  RequirePositive(min_step_deg, "--min-step");
  RequireAtLeast(step_window_count, 5, "CalibrationOptions::step_window_count");
  // Zero would let a recording without walking reach the solver with no window at all.
  RequireAtLeast(min_informative_windows, 1, "CalibrationOptions::min_informative_windows");
  RequireAtLeast(max_reweightings, 1, "CalibrationOptions::max_reweightings");
  if (threads < 1) throw UsageError("--threads must be at least 1");
  // detect_steps, compute_covariance and verbose are bools: every value is valid.
  if (knot_spacing_s < 2.0 * windows.length_s) {
    throw UsageError("--knot-spacing must be at least two windows long");
  }
}

}  // namespace shankcal
