// The column layout of a recording: which header column feeds t, the gyro and the
// accelerometer, and which are ignored. It exists so that the row parser works from a
// plain per-column table, and so that every header problem (a missing or duplicated
// column, partial accelerometer columns, the wrong separator) is found, and named, on
// line 1 before any row is read.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "shankcal/csv_reader.h"

namespace shankcal::internal::csv {

// What a header column feeds. The numeric roles double as indices into a row's values.
enum Role : std::uint8_t { kT, kGx, kGy, kGz, kAx, kAy, kAz, kRoleCount, kIgnored };

inline constexpr const std::array<const char*, kRoleCount>& kRoleNames = kCsvFieldNames;

struct CsvColumns {
  std::vector<Role> roles;  // one per column
  // The trimmed header names; without a header, the field a column feeds ("gx") or its
  // number ("5"): what messages call the column.
  std::vector<std::string> names;
  bool has_accel = false;    // whether ax, ay, az are there (all three)
  bool from_header = true;   // whether a header named the columns
};

// The layout of a file whose line 1 (without its line end) is `first_line`: its header,
// or, with options.header false, its first data row, which gives the column count. Each
// field's column is the one options.columns chooses, else the header column of its name;
// --rate stands for t. Throws InputError naming the file `name`, line 1 and the column at
// fault: a missing column (listing the header and suggesting --columns), a duplicated
// header name, a choice the file cannot meet, one column for two fields.
CsvColumns ParseColumns(std::string_view first_line, const std::string& name,
                        const CsvReadOptions& options);

}  // namespace shankcal::internal::csv
