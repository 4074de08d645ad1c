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

namespace shankcal::internal::csv {

// What a header column feeds. The numeric roles double as indices into a row's values.
enum Role : std::uint8_t { kT, kGx, kGy, kGz, kAx, kAy, kAz, kRoleCount, kIgnored };

inline constexpr std::array<const char*, kRoleCount> kRoleNames = {"t",  "gx", "gy", "gz",
                                                                   "ax", "ay", "az"};

struct CsvColumns {
  std::vector<Role> roles;         // one per header column
  std::vector<std::string> names;  // the trimmed header names
  bool has_accel = false;          // whether ax, ay, az are there (all three)
};

// The layout that `header` (line 1 without its line end) names. `without_time`: --rate
// stands for the t column, which must then not be there. Throws InputError naming the
// file `name`, line 1 and the column at fault.
CsvColumns ParseColumns(std::string_view header, const std::string& name, bool without_time);

}  // namespace shankcal::internal::csv
