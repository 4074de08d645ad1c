// OUT.json's "input" object, written and read in one place: how the recording was read
// (CsvReadOptions' recorded fields: gyro_unit, axes, time_unit, rate_hz, columns,
// header, nonfinite), what the read found (rows dropped) and which recording it was
// (RecordingIdentity). `calibrate --options-from` reads it to read its
// input the same way; `apply` to read its recording the same way and to recognise it.
#pragma once

#include <nlohmann/json.hpp>

#include "io/json_fields.h"
#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"

namespace shankcal {

nlohmann::json InputJson(const RunInfo& run);

struct RecordedInput {
  // The recorded reader options; a key the file leaves out (one written before that
  // option was recorded) keeps its default.
  CsvReadOptions read;
  RecordingIdentity recording;  // sha256 empty when not recorded
};

// Reads root["input"] (absent: every default). Throws InputError naming the field
// ("input.time_unit") for a value of the wrong type or one the reader would refuse.
RecordedInput ReadInputJson(const JsonFieldReader& reader, const nlohmann::json& root);

}  // namespace shankcal
