// Reading back what a calibration JSON (README, "OUT.json") records of the run that wrote
// it: its `options` object and the way its input was read (`input`: src/io/input_json.h),
// so that `shankcal calibrate IN --options-from OUT.json` repeats the run.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "shankcal/calibration_options.h"
#include "shankcal/csv_reader.h"

namespace shankcal {

struct RecordedRun {
  // The default options with every key of `options` applied. A key that the file leaves
  // out (one written before that option was recorded) keeps its default. threads and
  // verbose are not recorded, since they cannot change a result.
  CalibrationOptions options;
  // How the input was read (input.gyro_unit, input.axes, ...): the defaults where the
  // file does not say.
  CsvReadOptions read;
};

// Throws InputError naming `name` and the JSON field ("options.knot_spacing_s") for text
// that is not JSON, a value of the wrong type or out of range (CalibrationOptions::
// Validate's rules), and an unknown key under `options`.
RecordedRun ParseRecordedRunJson(std::string_view text, const std::string& name);
RecordedRun ReadRecordedRunJson(const std::string& path);

// The names OptionsFromKeywords takes: the keys of a calibration JSON's `options` (every
// option that can change a result), in the order it writes them, then threads and verbose.
std::vector<std::string> OptionKeywords();

// The default options with each name of the JSON object `keywords` applied, checked as a
// file's options are. Throws UsageError naming the name ("knot_spacing_s must be a positive
// number, got -5.000000") for an unknown name, a value of the wrong type or out of range.
// The Python module's calibrate() keywords come this way.
CalibrationOptions OptionsFromKeywords(const nlohmann::json& keywords);

}  // namespace shankcal
