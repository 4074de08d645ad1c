// Reading a calibration back from the JSON that `shankcal calibrate --out` wrote
// (README, "OUT.json"), so that it can be applied to recordings later.
#pragma once

#include <string>
#include <string_view>

#include "shankcal/calibration_model.h"
#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"

namespace shankcal {

// A calibration read back from its file, with how its recording was read, so that a
// later recording can be read the same way. Only knot_sigma_deg is filled in the offset
// segments: the file holds no knot covariance.
struct CalibrationFile : Calibration {
  std::string path;  // for messages
  // "input" in the JSON: how its recording was read (the defaults where the file does
  // not say), and which recording it was (sha256 empty when not recorded).
  CsvReadOptions read;
  RecordingIdentity recording;
  // Whether the file records a leg_frame; one from before it was written does not, and
  // is applied with no turn and no tilt (w_leg = R_y(theta)^T (g - b)), as it always was.
  bool leg_frame_recorded = false;
};

// Reads OUT.json. Throws InputError naming the file and the field (for example
// "offset.segments[1].knots_deg") for unreadable or inconsistent content. An unobservable
// calibration (offset_observable: false) is read without error: the result says so.
CalibrationFile LoadCalibrationJson(const std::string& path);

// The same on text in memory; `name` stands for the file name in messages.
CalibrationFile ParseCalibrationJson(std::string_view text, const std::string& name);

}  // namespace shankcal
