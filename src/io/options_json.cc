// Reading a calibration JSON's options back (src/io/options_json.h). The keys are those
// that CalibrationJson (src/io/result_io.cc) writes; each is checked for its type here
// and for its range by CalibrationOptions::Validate, whose message is reported against
// the JSON field instead of the command-line flag it names.
#include "io/options_json.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/input_json.h"
#include "io/json_fields.h"
#include "shankcal/axis_mapping.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

using Json = nlohmann::json;

using OptionsReader = JsonFieldReader;

// One recorded option: its key under `options`, the name CalibrationOptions::Validate
// gives it in messages (its flag, else its field), and how it is read.
struct RecordedOption {
  const char* key;
  const char* validate_name;
  std::function<void(const OptionsReader&, const Json&, const std::string&, CalibrationOptions&)>
      read;
};

template <typename Field>
RecordedOption NumberOption(const char* key, const char* validate_name, Field field) {
  return {key, validate_name,
          [field](const OptionsReader& r, const Json& v, const std::string& f,
                  CalibrationOptions& o) { field(o) = r.Number(v, f); }};
}
template <typename Field>
RecordedOption IntegerOption(const char* key, const char* validate_name, Field field) {
  return {key, validate_name,
          [field](const OptionsReader& r, const Json& v, const std::string& f,
                  CalibrationOptions& o) { field(o) = r.Integer(v, f); }};
}
template <typename Field>
RecordedOption BoolOption(const char* key, const char* validate_name, Field field) {
  return {key, validate_name,
          [field](const OptionsReader& r, const Json& v, const std::string& f,
                  CalibrationOptions& o) { field(o) = r.Bool(v, f); }};
}

#define SHANKCAL_FIELD(member) [](CalibrationOptions& o) -> auto& { return o.member; }

const std::vector<RecordedOption>& RecordedOptions() {
  static const std::vector<RecordedOption> options = {
      NumberOption("window_s", "--window", SHANKCAL_FIELD(windows.length_s)),
      NumberOption("gap_factor", "WindowOptions::gap_factor", SHANKCAL_FIELD(windows.gap_factor)),
      NumberOption("window_min_fraction", "WindowOptions::min_fraction",
                   SHANKCAL_FIELD(windows.min_fraction)),
      NumberOption("knot_spacing_s", "--knot-spacing", SHANKCAL_FIELD(knot_spacing_s)),
      NumberOption("offset_random_walk_deg_sqrt_h", "--offset-random-walk",
                   SHANKCAL_FIELD(offset_random_walk_deg_sqrt_h)),
      {"bias_model", "--bias-model",
       [](const OptionsReader& r, const Json& v, const std::string& f, CalibrationOptions& o) {
         const std::string model = r.String(v, f);
         if (model == "constant") {
           o.bias_model = BiasModel::kConstant;
         } else if (model == "spline") {
           o.bias_model = BiasModel::kSpline;
         } else {
           r.Fail(f, "must be 'constant' or 'spline', got '" + model + "'");
         }
       }},
      NumberOption("bias_knot_spacing_s", "--bias-knot-spacing",
                   SHANKCAL_FIELD(bias_knot_spacing_s)),
      NumberOption("bias_random_walk_deg_s_sqrt_h", "--bias-random-walk",
                   SHANKCAL_FIELD(bias_random_walk_deg_s_sqrt_h)),
      NumberOption("bias_prior_deg_s", "--bias-prior", SHANKCAL_FIELD(bias_prior_deg_s)),
      NumberOption("smoothing_deg_s", "--smoothing", SHANKCAL_FIELD(smoothing_deg_s)),
      NumberOption("rest_spread_max_deg_s", "CalibrationOptions::rest_spread_max_deg_s",
                   SHANKCAL_FIELD(rest_spread_max_deg_s)),
      NumberOption("rest_axis_spread_max_deg_s", "CalibrationOptions::rest_axis_spread_max_deg_s",
                   SHANKCAL_FIELD(rest_axis_spread_max_deg_s)),
      NumberOption("rest_mean_max_deg_s", "CalibrationOptions::rest_mean_max_deg_s",
                   SHANKCAL_FIELD(rest_mean_max_deg_s)),
      NumberOption("quiet_axis_spread_max_deg_s",
                   "CalibrationOptions::quiet_axis_spread_max_deg_s",
                   SHANKCAL_FIELD(quiet_axis_spread_max_deg_s)),
      NumberOption("quiet_min_pause_s", "CalibrationOptions::quiet_min_pause_s",
                   SHANKCAL_FIELD(quiet_min_pause_s)),
      NumberOption("min_single_axis_score", "CalibrationOptions::min_single_axis_score",
                   SHANKCAL_FIELD(min_single_axis_score)),
      NumberOption("min_motion_deg", "CalibrationOptions::min_motion_deg",
                   SHANKCAL_FIELD(min_motion_deg)),
      NumberOption("outlier_threshold", "--outlier-threshold", SHANKCAL_FIELD(outlier_threshold)),
      NumberOption("consistency_half_span_s", "CalibrationOptions::consistency_half_span_s",
                   SHANKCAL_FIELD(consistency_half_span_s)),
      NumberOption("consistency_max_deg", "CalibrationOptions::consistency_max_deg",
                   SHANKCAL_FIELD(consistency_max_deg)),
      BoolOption("detect_steps", "--no-steps", SHANKCAL_FIELD(detect_steps)),
      NumberOption("min_step_deg", "--min-step", SHANKCAL_FIELD(min_step_deg)),
      IntegerOption("step_window_count", "CalibrationOptions::step_window_count",
                    SHANKCAL_FIELD(step_window_count)),
      IntegerOption("min_informative_windows", "CalibrationOptions::min_informative_windows",
                    SHANKCAL_FIELD(min_informative_windows)),
      IntegerOption("max_reweightings", "CalibrationOptions::max_reweightings",
                    SHANKCAL_FIELD(max_reweightings)),
      BoolOption("compute_covariance", "CalibrationOptions::compute_covariance",
                 SHANKCAL_FIELD(compute_covariance)),
      BoolOption("estimate_tilt", "--estimate-tilt", SHANKCAL_FIELD(estimate_tilt)),
      NumberOption("offset_drift_prior_deg_per_h", "--offset-drift-prior",
                   SHANKCAL_FIELD(offset_drift_prior_deg_per_h)),
  };
  return options;
}

#undef SHANKCAL_FIELD

// Validate's message names the option first ("--knot-spacing must be ..."): report it
// against that option's JSON field, without the flag the file does not use.
// `parent` is the fields' parent ("options" in a file, "" for keywords).
[[noreturn]] void FailValidation(const OptionsReader& reader, const std::string& parent,
                                 const std::string& message) {
  for (const RecordedOption& option : RecordedOptions()) {
    const std::string prefix = std::string(option.validate_name) + " ";
    if (message.rfind(prefix, 0) == 0) {
      reader.Fail(OptionsReader::Join(parent, option.key), message.substr(prefix.size()));
    }
  }
  reader.Fail(parent, message);
}

// `read` with every key of the object `options` applied, then validated; the fields are
// named under `parent`.
CalibrationOptions ReadOptionsObject(const OptionsReader& reader, const Json& options,
                                     const std::string& parent, CalibrationOptions read = {}) {
  for (const auto& [key, value] : options.items()) {
    const std::string field = OptionsReader::Join(parent, key);
    const RecordedOption* known = nullptr;
    for (const RecordedOption& option : RecordedOptions()) {
      if (key == option.key) known = &option;
    }
    if (known == nullptr) reader.Fail(field, "is not an option of this shankcal");
    known->read(reader, value, field, read);
  }
  try {
    read.Validate();
  } catch (const UsageError& e) {
    FailValidation(reader, parent, e.what());
  }
  return read;
}

}  // namespace

// Not recorded, since they cannot change a result, but given by name all the same.
constexpr const char* kThreads = "threads";
constexpr const char* kVerbose = "verbose";

std::vector<std::string> OptionKeywords() {
  std::vector<std::string> keys;
  for (const RecordedOption& option : RecordedOptions()) keys.push_back(option.key);
  keys.insert(keys.end(), {kThreads, kVerbose});
  return keys;
}

CalibrationOptions OptionsFromKeywords(const Json& keywords) {
  const OptionsReader reader("keywords", OptionsReader::Errors::kUsage);
  if (!keywords.is_object()) reader.Fail("options", "must be given by name");
  CalibrationOptions options;
  Json recorded = keywords;
  if (const auto threads = recorded.find(kThreads); threads != recorded.end()) {
    options.threads = reader.Integer(*threads, kThreads);
    if (options.threads < 1) reader.Fail(kThreads, "must be at least 1, got " + threads->dump());
    recorded.erase(threads);
  }
  if (const auto verbose = recorded.find(kVerbose); verbose != recorded.end()) {
    options.verbose = reader.Bool(*verbose, kVerbose);
    recorded.erase(verbose);
  }
  return ReadOptionsObject(reader, recorded, "", options);
}

RecordedRun ParseRecordedRunJson(std::string_view text, const std::string& name) {
  const OptionsReader reader(name, OptionsReader::Errors::kInput, text);
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    reader.Fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) reader.Fail("", "a calibration must be a JSON object");
  const auto options = root.find("options");
  if (options == root.end()) reader.Fail("options", "is required");
  if (!options->is_object()) reader.Fail("options", "must be an object");

  RecordedRun run;
  run.options = ReadOptionsObject(reader, *options, "options");

  run.read = ReadInputJson(reader, root).read;
  return run;
}

RecordedRun ReadRecordedRunJson(const std::string& path) {
  return ParseRecordedRunJson(ReadJsonFileText(path, "options file"), path);
}

}  // namespace shankcal
