// Checking the calibration's options (include/shankcal/calibration_options.h).
#include "shankcal/calibration_options.h"

#include <cmath>
#include <string>
#include <utility>

#include "shankcal/errors.h"

namespace shankcal {

void CalibrationOptions::Validate() const {
  windows.Validate();
  auto require_positive = [](double value, const char* option) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw UsageError(std::string(option) + " must be a positive number, got " +
                       std::to_string(value));
    }
  };
  require_positive(knot_spacing_s, "--knot-spacing");
  // The splines count time in int64 nanoseconds: about 115 days of knot spacing would
  // already overflow a knot's time, so spacings are held to 1e7 s (116 days).
  for (const auto& [value, option] : {std::pair{knot_spacing_s, "--knot-spacing"},
                                      std::pair{bias_knot_spacing_s, "--bias-knot-spacing"}}) {
    if (value > 1e7) {
      throw UsageError(std::string(option) + " must be at most 1e7 s, got " +
                       std::to_string(value));
    }
  }
  require_positive(offset_random_walk_deg_sqrt_h, "--offset-random-walk");
  require_positive(bias_knot_spacing_s, "--bias-knot-spacing");
  require_positive(bias_random_walk_deg_s_sqrt_h, "--bias-random-walk");
  require_positive(bias_prior_deg_s, "--bias-prior");
  require_positive(smoothing_deg_s, "--smoothing");
  require_positive(rest_spread_max_deg_s, "--rest-spread-max");
  require_positive(rest_mean_max_deg_s, "--rest-mean-max");
  require_positive(outlier_threshold, "--outlier-threshold");
  require_positive(min_step_deg, "--min-step");
  if (knot_spacing_s < 2.0 * windows.length_s) {
    throw UsageError("--knot-spacing must be at least two windows long");
  }
  if (min_single_axis_score < 0.0 || min_single_axis_score >= 1.0) {
    throw UsageError("--min-single-axis-score must be in [0, 1)");
  }
  if (step_window_count < 5) throw UsageError("--step-windows must be at least 5");
  if (max_reweightings < 1) throw UsageError("--max-reweightings must be at least 1");
  if (threads < 1) throw UsageError("--threads must be at least 1");
}

}  // namespace shankcal
