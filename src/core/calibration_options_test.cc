// CalibrationOptions::Validate as a specification: one test per rule, each setting one bad
// value on the default options and expecting a UsageError whose message names the
// command-line flag (where `shankcal calibrate` has one) or else the C++ field.
#include "shankcal/calibration_options.h"

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/errors.h"

namespace shankcal {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Default options with `change` applied must fail validation, naming `name`.
void ExpectRefused(const std::function<void(CalibrationOptions&)>& change,
                   const std::string& name) {
  CalibrationOptions options;
  change(options);
  try {
    options.Validate();
    ADD_FAILURE() << "accepted; expected a UsageError naming " << name;
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos)
        << "'" << e.what() << "' does not name " << name;
  }
}

// Each of `bad` set into a double field must be refused naming `name`.
void ExpectEachRefused(double CalibrationOptions::*field, const std::vector<double>& bad,
                       const std::string& name) {
  for (double value : bad) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.*field = value; }, name);
  }
}

const std::vector<double> kNotPositive = {0.0, -1.0, kNan, kInf, -kInf};
const std::vector<double> kNegativeOrNotFinite = {-1e-9, -1.0, kNan, kInf, -kInf};

TEST(CalibrationOptions, TheDefaultsValidate) { EXPECT_NO_THROW(CalibrationOptions{}.Validate()); }

TEST(CalibrationOptions, BoundaryValuesThatAreAllowedValidate) {
  CalibrationOptions options;
  options.consistency_half_span_s = 0.0;
  options.min_motion_deg = 0.0;
  options.offset_drift_prior_deg_per_h = 0.0;
  options.min_single_axis_score = 0.0;
  options.min_informative_windows = 1;
  options.step_window_count = 5;
  options.max_reweightings = 1;
  options.threads = 1;
  options.windows.min_fraction = 1.0;
  options.knot_spacing_s = 2.0 * options.windows.length_s;
  EXPECT_NO_THROW(options.Validate());
}

// ---- windows ---------------------------------------------------------------------------

TEST(CalibrationOptions, WindowLengthIsWithinADay) {
  for (double value : {0.0, 0.001, -1.0, 86401.0, kNan, kInf}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.windows.length_s = value; }, "--window");
  }
}

TEST(CalibrationOptions, GapFactorIsFiniteAndAboveOne) {
  for (double value : {1.0, 0.5, -3.0, kNan, kInf}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.windows.gap_factor = value; },
                  "WindowOptions::gap_factor");
  }
}

TEST(CalibrationOptions, MinFractionIsInZeroToOne) {
  for (double value : {0.0, -0.5, 1.0001, kNan, kInf}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.windows.min_fraction = value; },
                  "WindowOptions::min_fraction");
  }
}

// ---- offset and bias splines -----------------------------------------------------------

TEST(CalibrationOptions, KnotSpacingIsPositive) {
  ExpectEachRefused(&CalibrationOptions::knot_spacing_s, kNotPositive, "--knot-spacing");
}

TEST(CalibrationOptions, KnotSpacingIsAtMost1e7Seconds) {
  ExpectEachRefused(&CalibrationOptions::knot_spacing_s, {1.1e7, 1e300}, "--knot-spacing");
}

TEST(CalibrationOptions, KnotSpacingIsAtLeastTwoWindows) {
  ExpectEachRefused(&CalibrationOptions::knot_spacing_s, {1.5, 1.99}, "--knot-spacing");
}

TEST(CalibrationOptions, OffsetRandomWalkIsPositive) {
  ExpectEachRefused(&CalibrationOptions::offset_random_walk_deg_sqrt_h, kNotPositive,
                    "--offset-random-walk");
}

// 0 holds the drift at zero.
TEST(CalibrationOptions, OffsetDriftPriorIsFiniteAndNotNegative) {
  ExpectEachRefused(&CalibrationOptions::offset_drift_prior_deg_per_h, kNegativeOrNotFinite,
                    "--offset-drift-prior");
}

TEST(CalibrationOptions, BiasModelIsConstantOrSpline) {
  ExpectRefused([](CalibrationOptions& o) { o.bias_model = static_cast<BiasModel>(7); },
                "--bias-model");
}

TEST(CalibrationOptions, BiasKnotSpacingIsPositiveAndAtMost1e7Seconds) {
  std::vector<double> bad = kNotPositive;
  bad.push_back(1.1e7);
  ExpectEachRefused(&CalibrationOptions::bias_knot_spacing_s, bad, "--bias-knot-spacing");
}

TEST(CalibrationOptions, BiasRandomWalkIsPositive) {
  ExpectEachRefused(&CalibrationOptions::bias_random_walk_deg_s_sqrt_h, kNotPositive,
                    "--bias-random-walk");
}

TEST(CalibrationOptions, BiasPriorIsPositive) {
  ExpectEachRefused(&CalibrationOptions::bias_prior_deg_s, kNotPositive, "--bias-prior");
}

TEST(CalibrationOptions, SmoothingIsPositive) {
  ExpectEachRefused(&CalibrationOptions::smoothing_deg_s, kNotPositive, "--smoothing");
}

// ---- window roles ----------------------------------------------------------------------

TEST(CalibrationOptions, RestSpreadMaxIsPositive) {
  ExpectEachRefused(&CalibrationOptions::rest_spread_max_deg_s, kNotPositive,
                    "CalibrationOptions::rest_spread_max_deg_s");
}

TEST(CalibrationOptions, RestAxisSpreadMaxIsPositive) {
  ExpectEachRefused(&CalibrationOptions::rest_axis_spread_max_deg_s, kNotPositive,
                    "CalibrationOptions::rest_axis_spread_max_deg_s");
}

TEST(CalibrationOptions, QuietPauseBoundsArePositive) {
  ExpectEachRefused(&CalibrationOptions::quiet_axis_spread_max_deg_s, kNotPositive,
                    "CalibrationOptions::quiet_axis_spread_max_deg_s");
  ExpectEachRefused(&CalibrationOptions::quiet_min_pause_s, kNotPositive,
                    "CalibrationOptions::quiet_min_pause_s");
}

TEST(CalibrationOptions, RestMeanMaxIsPositive) {
  ExpectEachRefused(&CalibrationOptions::rest_mean_max_deg_s, kNotPositive,
                    "CalibrationOptions::rest_mean_max_deg_s");
}

TEST(CalibrationOptions, MinSingleAxisScoreIsInZeroToOne) {
  ExpectEachRefused(&CalibrationOptions::min_single_axis_score, {-0.01, 1.0, 2.0, kNan, kInf},
                    "CalibrationOptions::min_single_axis_score");
}

TEST(CalibrationOptions, MinMotionIsNotNegative) {
  ExpectEachRefused(&CalibrationOptions::min_motion_deg, kNegativeOrNotFinite,
                    "CalibrationOptions::min_motion_deg");
}

// ---- robustness ------------------------------------------------------------------------

TEST(CalibrationOptions, OutlierThresholdIsPositive) {
  ExpectEachRefused(&CalibrationOptions::outlier_threshold, kNotPositive, "--outlier-threshold");
}

// A negative half-span read past the end of the rolling median's array.
TEST(CalibrationOptions, ConsistencyHalfSpanIsNotNegative) {
  ExpectEachRefused(&CalibrationOptions::consistency_half_span_s, kNegativeOrNotFinite,
                    "CalibrationOptions::consistency_half_span_s");
}

TEST(CalibrationOptions, ConsistencyMaxIsPositive) {
  ExpectEachRefused(&CalibrationOptions::consistency_max_deg, kNotPositive,
                    "CalibrationOptions::consistency_max_deg");
}

// ---- re-seat steps ---------------------------------------------------------------------

TEST(CalibrationOptions, MinStepIsPositive) {
  ExpectEachRefused(&CalibrationOptions::min_step_deg, kNotPositive, "--min-step");
}

TEST(CalibrationOptions, StepWindowCountIsAtLeastFive) {
  for (int value : {4, 0, -1}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.step_window_count = value; },
                  "CalibrationOptions::step_window_count");
  }
}

// ---- observability and the solver ------------------------------------------------------

// Zero let a recording with no walking reach front() on an empty vector.
TEST(CalibrationOptions, MinInformativeWindowsIsAtLeastOne) {
  for (int value : {0, -1}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.min_informative_windows = value; },
                  "CalibrationOptions::min_informative_windows");
  }
}

TEST(CalibrationOptions, MaxReweightingsIsAtLeastOne) {
  for (int value : {0, -1}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.max_reweightings = value; },
                  "CalibrationOptions::max_reweightings");
  }
}

TEST(CalibrationOptions, ThreadsIsAtLeastOne) {
  for (int value : {0, -4}) {
    SCOPED_TRACE(value);
    ExpectRefused([&](CalibrationOptions& o) { o.threads = value; }, "--threads");
  }
}

}  // namespace
}  // namespace shankcal
