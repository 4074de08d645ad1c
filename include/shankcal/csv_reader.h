// Reading recordings from CSV files (DESIGN.md, "File contract").
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "shankcal/axis_mapping.h"
#include "shankcal/recording.h"

namespace shankcal {

enum class GyroUnit { kRadPerSecond, kDegPerSecond };

// Parses "rad/s" or "deg/s"; throws UsageError naming --gyro-unit otherwise.
GyroUnit ParseGyroUnit(std::string_view text);

struct CsvReadOptions {
  // Unit of the gx,gy,gz columns. Default: rad/s (DESIGN.md).
  GyroUnit gyro_unit = GyroUnit::kRadPerSecond;
  // File axes onto sensor axes. Default: identity.
  AxisMapping axes;
  // Threads that parse a large file in chunks of whole lines (one per thread, at least
  // 4 MB each). The recording, and the first error reported, are the same for any count.
  int threads = 1;
  // Whether the recording keeps the accelerometer columns. They are parsed and checked
  // either way; `grid` and `calibrate` use the gyro only and drop them (about 120 MB of
  // memory on a 14 h day).
  bool keep_accel = true;
};

// Reads a recording. Required columns: t (s, strictly increasing), gx, gy, gz. Optional:
// ax, ay, az (m/s^2). Other columns are ignored; columns may come in any order. A UTF-8
// BOM, CRLF line ends and a missing final newline are accepted. Throws InputError naming
// the file, the line and the column of the first problem.
Recording ReadRecordingCsv(const std::string& path, const CsvReadOptions& options = {});

// The same on text in memory; `name` stands for the file name in messages.
Recording ParseRecordingCsv(std::string_view text, const std::string& name,
                            const CsvReadOptions& options = {});

}  // namespace shankcal
