// OUT.json's "input" (src/io/input_json.h). nonfinite_rows_dropped and
// first_dropped_line are what the read found: written, not read back.
#include "io/input_json.h"

#include <string>

#include "shankcal/axis_mapping.h"
#include "shankcal/errors.h"

namespace shankcal {

nlohmann::json InputJson(const RunInfo& run) {
  const CsvReadOptions& read = run.read;
  const RecordingIdentity& recording = run.recording;
  nlohmann::json input = {{"path", run.input_path},
          {"gyro_unit", GyroUnitName(read.gyro_unit)},
          {"axes", read.axes.ToString()},
          {"time_unit", TimeUnitName(read.time_unit)},
          {"rate_hz", read.rate_hz},
          {"columns", read.columns.ToString()},
          {"header", read.header},
          {"nonfinite", NonFinitePolicyName(read.nonfinite)},
          {"nonfinite_rows_dropped", run.read_report.nonfinite_rows_dropped},
          {"first_dropped_line", run.read_report.first_dropped_line},
          {"command_line", run.command_line},
          {"sha256", recording.sha256},
          {"samples", recording.samples},
          {"t_first_s", recording.t_first_s},
          {"t_last_s", recording.t_last_s},
          {"t_origin_ns", recording.t_origin_ns}};
  if (run.axes_found.found) {
    const AxesFound& found = run.axes_found;
    input["axes_auto"] = {{"leg_axis_from", found.leg_from},
                          {"leg_alignment", found.leg_alignment},
                          {"flexion_alignment", found.flexion_alignment},
                          {"swing_skewness", found.swing_skewness},
                          {"unresolved", found.unresolved}};
  }
  return input;
}

namespace {

// A text option: read, then checked by the reader's own parser, whose message (naming
// the flag) is reported against the JSON field.
template <typename Parse>
auto ReadText(const JsonFieldReader& reader, const nlohmann::json& value, const std::string& field,
              const Parse& parse) {
  const std::string text = reader.String(value, field);
  try {
    return parse(text);
  } catch (const UsageError& e) {
    reader.Fail(field, e.what());
  }
}

}  // namespace

RecordedInput ReadInputJson(const JsonFieldReader& reader, const nlohmann::json& root) {
  RecordedInput recorded;
  const auto input = root.find("input");
  if (input == root.end()) return recorded;
  if (!input->is_object()) reader.Fail("input", "must be an object");
  const auto member = [&](const char* key) {
    const auto it = input->find(key);
    return it == input->end() ? nullptr : &*it;
  };
  CsvReadOptions& read = recorded.read;
  if (const auto* v = member("gyro_unit")) {
    read.gyro_unit = ReadText(reader, *v, "input.gyro_unit", ParseGyroUnit);
  }
  if (const auto* v = member("axes")) {
    read.axes = ReadText(reader, *v, "input.axes", AxisMapping::Parse);
  }
  if (const auto* v = member("time_unit")) {
    read.time_unit = ReadText(reader, *v, "input.time_unit", ParseTimeUnit);
  }
  if (const auto* v = member("rate_hz")) {
    read.rate_hz = reader.Number(*v, "input.rate_hz");
  }
  if (const auto* v = member("columns")) {
    read.columns = ReadText(reader, *v, "input.columns", CsvColumnChoice::Parse);
  }
  if (const auto* v = member("header")) read.header = reader.Bool(*v, "input.header");
  if (const auto* v = member("nonfinite")) {
    read.nonfinite = ReadText(reader, *v, "input.nonfinite", ParseNonFinitePolicy);
  }
  try {
    read.Validate();
  } catch (const UsageError& e) {
    reader.Fail("input", e.what());
  }

  RecordingIdentity& recording = recorded.recording;
  if (const auto* v = member("sha256")) recording.sha256 = reader.String(*v, "input.sha256");
  if (const auto* v = member("samples")) {
    if (!v->is_number_unsigned()) reader.Fail("input.samples", "must be a count");
    recording.samples = v->get<std::size_t>();
  }
  if (const auto* v = member("t_first_s")) recording.t_first_s = reader.Number(*v, "input.t_first_s");
  if (const auto* v = member("t_last_s")) recording.t_last_s = reader.Number(*v, "input.t_last_s");
  if (const auto* v = member("t_origin_ns")) {
    if (!v->is_number_integer()) reader.Fail("input.t_origin_ns", "must be an integer");
    recording.t_origin_ns = v->get<std::int64_t>();
  }
  return recorded;
}

}  // namespace shankcal
