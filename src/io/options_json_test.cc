// The options that CalibrationJson writes are the options ParseRecordedRunJson reads: a
// round trip of every field set off its default gives it back exactly, and a field the
// writer forgot to record would come back as its default and fail here.
#include "io/options_json.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "shankcal/errors.h"
#include "shankcal/result_io.h"

namespace shankcal {
namespace {

CalibrationOptions EveryOptionOffItsDefault() {
  CalibrationOptions o;
  o.windows.length_s = 0.75;
  o.windows.gap_factor = 4.5;
  o.windows.min_fraction = 0.3;
  o.knot_spacing_s = 300.0;
  o.offset_random_walk_deg_sqrt_h = 1.0 / 3.0;  // not a short decimal: the JSON must round-trip
  o.bias_model = BiasModel::kConstant;
  o.bias_knot_spacing_s = 1800.0;
  o.bias_random_walk_deg_s_sqrt_h = 0.07;
  o.bias_prior_deg_s = 0.1 + 0.2;
  o.smoothing_deg_s = 0.5;
  o.rest_spread_max_deg_s = 1.5;
  o.rest_axis_spread_max_deg_s = 1.25;
  o.rest_mean_max_deg_s = 4.0;
  o.quiet_axis_spread_max_deg_s = 4.5;
  o.quiet_min_pause_s = 5.0;
  o.min_single_axis_score = 0.25;
  o.min_motion_deg = 15.0;
  o.outlier_threshold = 4.0;
  o.consistency_half_span_s = 0.0;
  o.consistency_max_deg = 2.5;
  o.detect_steps = false;
  o.min_step_deg = 3.0;
  o.step_window_count = 60;
  o.min_informative_windows = 7;
  o.max_reweightings = 11;
  o.compute_covariance = false;
  o.estimate_tilt = true;
  o.offset_drift_prior_deg_per_h = 2.0 / 3.0;
  return o;
}

std::string JsonOf(const CalibrationOptions& options, const RunInfo& run = {}) {
  CalibrationResult result;
  result.offset_observable = false;
  result.unobservable_reason = "test";
  return CalibrationJson(result, options, run);
}

TEST(RecordedRunJson, EveryOptionThatCanChangeAResultRoundTripsExactly) {
  const CalibrationOptions written = EveryOptionOffItsDefault();
  const CalibrationOptions read = ParseRecordedRunJson(JsonOf(written), "cal.json").options;
  EXPECT_EQ(read.windows.length_s, written.windows.length_s);
  EXPECT_EQ(read.windows.gap_factor, written.windows.gap_factor);
  EXPECT_EQ(read.windows.min_fraction, written.windows.min_fraction);
  EXPECT_EQ(read.knot_spacing_s, written.knot_spacing_s);
  EXPECT_EQ(read.offset_random_walk_deg_sqrt_h, written.offset_random_walk_deg_sqrt_h);
  EXPECT_EQ(read.bias_model, written.bias_model);
  EXPECT_EQ(read.bias_knot_spacing_s, written.bias_knot_spacing_s);
  EXPECT_EQ(read.bias_random_walk_deg_s_sqrt_h, written.bias_random_walk_deg_s_sqrt_h);
  EXPECT_EQ(read.bias_prior_deg_s, written.bias_prior_deg_s);
  EXPECT_EQ(read.smoothing_deg_s, written.smoothing_deg_s);
  EXPECT_EQ(read.rest_spread_max_deg_s, written.rest_spread_max_deg_s);
  EXPECT_EQ(read.rest_axis_spread_max_deg_s, written.rest_axis_spread_max_deg_s);
  EXPECT_EQ(read.rest_mean_max_deg_s, written.rest_mean_max_deg_s);
  EXPECT_EQ(read.quiet_axis_spread_max_deg_s, written.quiet_axis_spread_max_deg_s);
  EXPECT_EQ(read.quiet_min_pause_s, written.quiet_min_pause_s);
  EXPECT_EQ(read.min_single_axis_score, written.min_single_axis_score);
  EXPECT_EQ(read.min_motion_deg, written.min_motion_deg);
  EXPECT_EQ(read.outlier_threshold, written.outlier_threshold);
  EXPECT_EQ(read.consistency_half_span_s, written.consistency_half_span_s);
  EXPECT_EQ(read.consistency_max_deg, written.consistency_max_deg);
  EXPECT_EQ(read.detect_steps, written.detect_steps);
  EXPECT_EQ(read.min_step_deg, written.min_step_deg);
  EXPECT_EQ(read.step_window_count, written.step_window_count);
  EXPECT_EQ(read.min_informative_windows, written.min_informative_windows);
  EXPECT_EQ(read.max_reweightings, written.max_reweightings);
  EXPECT_EQ(read.compute_covariance, written.compute_covariance);
  EXPECT_EQ(read.estimate_tilt, written.estimate_tilt);
  EXPECT_EQ(read.offset_drift_prior_deg_per_h, written.offset_drift_prior_deg_per_h);
}

TEST(RecordedRunJson, ThreadsAndVerboseAreNotRecorded) {
  CalibrationOptions options;
  options.threads = 7;
  options.verbose = true;
  const auto recorded = nlohmann::json::parse(JsonOf(options))["options"];
  EXPECT_FALSE(recorded.contains("threads"));
  EXPECT_FALSE(recorded.contains("verbose"));
  EXPECT_EQ(JsonOf(options), JsonOf(CalibrationOptions{}));
}

TEST(RecordedRunJson, EveryReaderOptionIsReadBack) {
  RunInfo run;
  run.read.gyro_unit = GyroUnit::kDegPerSecond;
  run.read.axes = AxisMapping::Parse("-z,y,x");
  run.read.time_unit = TimeUnit::kMilliseconds;
  run.read.rate_hz = 58.82;
  const RecordedRun read = ParseRecordedRunJson(JsonOf({}, run), "cal.json");
  EXPECT_EQ(read.read.gyro_unit, GyroUnit::kDegPerSecond);
  EXPECT_EQ(read.read.axes.ToString(), "-z,y,x");
  EXPECT_EQ(read.read.time_unit, TimeUnit::kMilliseconds);
  EXPECT_EQ(read.read.rate_hz, 58.82);
}

TEST(RecordedRunJson, MissingKeysKeepTheirDefaults) {
  const RecordedRun read = ParseRecordedRunJson(R"({"options": {"knot_spacing_s": 240}})", "f");
  EXPECT_EQ(read.options.knot_spacing_s, 240.0);
  EXPECT_EQ(read.options.smoothing_deg_s, CalibrationOptions{}.smoothing_deg_s);
  EXPECT_EQ(read.read.gyro_unit, GyroUnit::kRadPerSecond);
  EXPECT_EQ(read.read.axes.ToString(), "x,y,z");
  EXPECT_EQ(read.read.time_unit, TimeUnit::kSeconds);
  EXPECT_EQ(read.read.rate_hz, 0.0);
}

TEST(RecordedRunJson, ErrorsNameTheFileAndTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"options": {"knot_spacing_s": "abc"}})", "cal.json:1: field 'options.knot_spacing_s'"},
      {R"({"options": {"gap_factor": 1.0}})", "options.gap_factor"},
      {R"({"options": {"window_min_fraction": 0}})", "options.window_min_fraction"},
      {R"({"options": {"min_single_axis_score": 1}})", "options.min_single_axis_score"},
      {R"({"options": {"max_reweightings": 0}})", "options.max_reweightings"},
      {R"({"options": {"compute_covariance": "yes"}})", "options.compute_covariance"},
      {R"({"options": {"verbose": true}})", "options.verbose"},
      {R"({"options": {"max_reweightings": 1e12}})", "options.max_reweightings"},
  };
  for (const auto& [text, needle] : cases) {
    SCOPED_TRACE(text);
    try {
      ParseRecordedRunJson(text, "cal.json");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// A file laid out by hand, one option per line: the message's line is the bad value's,
// so `sed -n 4p cal.json` shows it; a required object left out names the object that
// lacks it.
TEST(RecordedRunJson, ErrorsNameTheLineOfTheField) {
  const char* text = "{\n  \"options\": {\n    \"knot_spacing_s\": 120,\n"
                     "    \"gap_factor\": 0.5\n  }\n}\n";
  try {
    ParseRecordedRunJson(text, "cal.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4u) << e.what();
    EXPECT_NE(std::string(e.what()).find("cal.json:4: field 'options.gap_factor'"),
              std::string::npos)
        << e.what();
  }
  try {
    ParseRecordedRunJson("{\n  \"input\": {}\n}\n", "cal.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cal.json:1: field 'options': is required"),
              std::string::npos)
        << e.what();
  }
}

// ---- options by name (the Python module's keywords) -------------------------------

TEST(OptionsFromKeywords, EveryRecordedKeyIsAKeywordAndReadsAsAFileWould) {
  const auto recorded = nlohmann::json::parse(JsonOf(EveryOptionOffItsDefault()))["options"];
  std::vector<std::string> keys;
  for (const auto& item : recorded.items()) keys.push_back(item.key());
  std::vector<std::string> keywords = OptionKeywords();
  ASSERT_EQ(keywords.size(), keys.size() + 2);
  EXPECT_EQ(keywords[keys.size()], "threads");
  EXPECT_EQ(keywords[keys.size() + 1], "verbose");
  keywords.resize(keys.size());
  std::sort(keys.begin(), keys.end());
  std::sort(keywords.begin(), keywords.end());
  EXPECT_EQ(keywords, keys);
  // The same values, by name, as the file's options give.
  const CalibrationOptions from_file =
      ParseRecordedRunJson(JsonOf(EveryOptionOffItsDefault()), "cal.json").options;
  EXPECT_EQ(JsonOf(OptionsFromKeywords(recorded)), JsonOf(from_file));
}

TEST(OptionsFromKeywords, ThreadsAndVerboseAreTakenThoughNotRecorded) {
  const CalibrationOptions options =
      OptionsFromKeywords({{"threads", 3}, {"verbose", true}, {"knot_spacing_s", 60}});
  EXPECT_EQ(options.threads, 3);
  EXPECT_TRUE(options.verbose);
  EXPECT_EQ(options.knot_spacing_s, 60.0);
}

TEST(OptionsFromKeywords, ErrorsAreUsageErrorsNamingTheKeyword) {
  const std::pair<nlohmann::json, const char*> cases[] = {
      {{{"knot_spacing_s", -5.0}}, "knot_spacing_s must be a positive number, got -5"},
      {{{"knot_spacing_s", "60"}}, "knot_spacing_s must be a number, not string"},
      {{{"window_s", 0.001}}, "window_s must be a number of seconds in [0.01, 86400]"},
      {{{"step_window_count", 60.5}}, "step_window_count must be an integer"},
      {{{"threads", 0}}, "threads must be at least 1, got 0"},
      {{{"verbose", 1}}, "verbose must be true or false"},
      {{{"knot_spacing", 60}}, "knot_spacing is not an option of this shankcal"},
  };
  for (const auto& [keywords, message] : cases) {
    SCOPED_TRACE(keywords.dump());
    try {
      OptionsFromKeywords(keywords);
      ADD_FAILURE() << "accepted";
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace shankcal
