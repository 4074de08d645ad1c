// Row parsing for the CSV reader: turns a block of whole data lines into samples, and
// checks each field and each row on the way (numbers, field counts, line ends, t finite,
// within the nanosecond clock's range and strictly increasing). t is read exactly, as
// integer nanoseconds from the first row's time (csv_time.h), or made from the line's
// index with --rate. It is the hot loop of the
// reader (about 1 GB/s on 2 threads): no stream per field, no allocation and no copy per
// row. Every problem is an InputError with the file's 1-based line and the column.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "io/csv_columns.h"
#include "shankcal/csv_reader.h"

namespace shankcal::internal::csv {

// The largest |t - t of the first row| the reader accepts, in seconds. The splines and windows count time in
// int64 nanoseconds (SecondsToNs in shankcal/uniform_bspline.h), which hold only
// +-9.2e9 s; this bound leaves room for the sums and differences of times made from a
// recording's t: 126 years. A larger one almost always means a wrong --time-unit.
// The refusal spells the bound out as "+-4e9 s": change both together.
inline constexpr double kMaxAbsTimeS = 4e9;

// Where a chunk of rows goes: row r is t_s[r], gyro_rad_s[r] (or, for a float32 gyro,
// gyro_f32_rad_s[r]) and, with accelerometer columns, accel_m_s2[r].
struct RowDestination {
  double* t_s;
  Eigen::Vector3d* gyro_rad_s;      // null for a float32 gyro, or none kept
  Eigen::Vector3f* gyro_f32_rad_s;  // null for a double gyro, or none kept
  Eigen::Vector3d* accel_m_s2;  // null without accelerometer columns
};

// What one chunk of rows found, merged in file order afterwards.
struct ChunkResult {
  std::size_t rows = 0;
  std::size_t first_row_line = 0;  // the file line of the first row kept
  std::size_t dropped_rows = 0;    // --nonfinite drop
  std::size_t first_dropped_line = 0;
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
  // `origin_ns`: the time t_s counts from (FindTimeOrigin); `first_data_line`: the
  // file line of the first data row, for --rate.
  RowParser(std::string_view text, const std::string& name, const CsvColumns& columns,
            const CsvReadOptions& options, std::int64_t origin_ns, std::size_t first_data_line);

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
  [[noreturn]] void FailTimeBeyondInt64(std::size_t line, const char* field,
                                        const char* end) const;
  // Reads the t field at `field` into *t_s, seconds from the origin; the position past
  // it, as ParseNumber (csv_rows.cc), which also says how a non-finite t is handled.
  template <typename FailField>
  const char* ParseTime(const char* field, const char* end, std::size_t line, double* t_s,
                        const FailField& fail, bool* nonfinite) const;

  std::string_view text_;
  const std::string& name_;
  const CsvColumns& columns_;
  // The file's axes and unit onto the sensor frame, rad/s for the gyro.
  const Eigen::Matrix3d sensor_from_file_;
  const Eigen::Matrix3d gyro_rad_s_from_file_;
  const TimeUnit time_unit_;
  const int ns_digits_;  // of time_unit_
  const std::int64_t origin_ns_;
  const double rate_hz_;  // 0: t comes from the t column
  const std::size_t first_data_line_;
  const bool drop_nonfinite_;
  // CsvReadOptions::check_rates false: t alone, the rest of each line skipped.
  const bool times_only_;
  const std::size_t t_column_;  // the t column's index; the column count with --rate
};

// No body-worn gyro measures more than this (about 2900 deg/s); a larger value almost
// always means the file is in deg/s and was read as rad/s. Arrays are held to it too
// (recording_arrays.cc).
inline constexpr double kMaxPlausibleGyroRadS = 50.0;

// The time the recording counts from: the t of the first data line from `data_begin` on
// whose t field reads as a time, in ns; 0 when none does (the row parse then reports the
// problem) or with --rate.
std::int64_t FindTimeOrigin(std::string_view text, std::size_t data_begin,
                            const CsvColumns& columns, const CsvReadOptions& options);

// Throws the InputError for t = `t_s` on file line `line` not above the previous row's
// `previous_t_s`: within a chunk, or across the seam between two.
[[noreturn]] void FailTimeNotIncreasing(const std::string& name, std::size_t line, double t_s,
                                        double previous_t_s);

// Refuses a recording whose largest |gyro| reading (merged over the chunks) no body-worn
// gyro measures, with a hint at the unit.
void CheckGyroPlausible(const std::string& name, GyroUnit unit, const ChunkResult& largest);

}  // namespace shankcal::internal::csv
