// Row parsing for the CSV reader: turns a block of whole data lines into samples, and
// checks each field and each row on the way (numbers, field counts, line ends, t finite,
// within the nanosecond clock's range and strictly increasing). It is the hot loop of the
// reader (about 1 GB/s on 2 threads): no stream per field, no allocation and no copy per
// row. Every problem is an InputError with the file's 1-based line and the column.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "io/csv_columns.h"
#include "shankcal/csv_reader.h"

namespace shankcal::internal::csv {

// The largest |t| the reader accepts, in seconds. The splines and windows count time in
// int64 nanoseconds (SecondsToNs in shankcal/uniform_bspline.h), which hold only
// +-9.2e9 s; this bound leaves room for the sums and differences of times made from a
// recording's t, and still admits Unix epoch seconds (about 1.7e9 s, until 2096). A larger
// t almost always means the file counts milliseconds (epoch milliseconds are about 1.7e12).
// The refusal spells the bound out as "+-4e9 s": change both together.
inline constexpr double kMaxAbsTimeS = 4e9;

// Where a chunk of rows goes: row r is t_s[r], gyro_rad_s[r] and, with accelerometer
// columns, accel_m_s2[r].
struct RowDestination {
  double* t_s;
  Eigen::Vector3d* gyro_rad_s;
  Eigen::Vector3d* accel_m_s2;  // null without accelerometer columns
};

// What one chunk of rows found, merged in file order afterwards.
struct ChunkResult {
  std::size_t rows = 0;
  // The largest |gyro| reading in the file's unit and axes, so that the message can name
  // the file's column; the first one in file order on ties.
  double largest_gyro_abs = 0.0;
  std::size_t largest_gyro_line = 0;
  Role largest_gyro_role = kGx;
};

// Where one chunk's parse stands, carried from block to block.
struct ChunkCursor {
  std::size_t line;  // the file line of the next line
  std::size_t row;   // the index of the next row
  double previous_t_s;
};

class RowParser {
 public:
  // `text`: the whole file, whose rest is looked at (rarely) after a blank line; `name`
  // the file's name in messages. All must outlive the parser.
  RowParser(std::string_view text, const std::string& name, const CsvColumns& columns,
            const CsvReadOptions& options);

  // Parses the whole lines in [block, block_end), which hold the bytes at `block_offset` of
  // the text (a copy read with pread, or the text itself), into rows cursor.row, ... of
  // `out`, the first being file line cursor.line. Returns false at the blank lines that end
  // the data; throws InputError at the first problem.
  bool ParseLines(const char* block, const char* block_end, std::size_t block_offset,
                  ChunkCursor& cursor, const RowDestination& out, ChunkResult& result) const;

 private:
  [[noreturn]] void Fail(std::size_t line, const std::string& column,
                         const std::string& what) const;
  // Counts the fields of the line that starts at `line_start`, for the too-many message.
  std::size_t CountFields(const char* line_start, const char* end) const;
  [[noreturn]] void FailRowLength(std::size_t line, std::size_t found_fields) const;
  [[noreturn]] void FailTimeBeyondClock(std::size_t line, double t_s) const;

  std::string_view text_;
  const std::string& name_;
  const CsvColumns& columns_;
  // The file's axes and unit onto the sensor frame, rad/s for the gyro.
  const Eigen::Matrix3d sensor_from_file_;
  const Eigen::Matrix3d gyro_rad_s_from_file_;
};

// No body-worn gyro measures more than this (about 2900 deg/s); a larger value almost
// always means the file is in deg/s and was read as rad/s. Arrays are held to it too
// (recording_arrays.cc).
inline constexpr double kMaxPlausibleGyroRadS = 50.0;

// Throws the InputError for t = `t_s` on file line `line` not above the previous row's
// `previous_t_s`: within a chunk, or across the seam between two.
[[noreturn]] void FailTimeNotIncreasing(const std::string& name, std::size_t line, double t_s,
                                        double previous_t_s);

// Refuses a recording whose largest |gyro| reading (merged over the chunks) no body-worn
// gyro measures, with a hint at the unit.
void CheckGyroPlausible(const std::string& name, GyroUnit unit, const ChunkResult& largest);

}  // namespace shankcal::internal::csv
