// Header to column layout (csv_columns.h).
#include "io/csv_columns.h"

#include <algorithm>
#include <cstddef>

#include "io/csv_text.h"
#include "shankcal/errors.h"

namespace shankcal::internal::csv {

CsvColumns ParseColumns(std::string_view header, const std::string& name, bool without_time) {
  const auto fail = [&name](const std::string& column, const std::string& what) {
    throw InputError(name, 1, column, what);
  };
  CsvColumns columns;
  std::vector<std::string>& names = columns.names;
  std::size_t name_start = 0;
  while (true) {
    const std::size_t comma = header.find(',', name_start);
    const std::size_t name_end = comma == std::string_view::npos ? header.size() : comma;
    names.emplace_back(TrimBlanks(header.substr(name_start, name_end - name_start)));
    if (comma == std::string_view::npos) break;
    name_start = comma + 1;
  }

  std::array<bool, kRoleCount> role_seen{};
  columns.roles.assign(names.size(), kIgnored);
  for (std::size_t column = 0; column < names.size(); ++column) {
    const std::string& column_name = names[column];
    if (column_name.empty()) continue;
    for (std::size_t earlier = 0; earlier < column; ++earlier) {
      if (names[earlier] == column_name) {
        fail(column_name, "appears twice in the header (columns " +
                              std::to_string(earlier + 1) + " and " +
                              std::to_string(column + 1) + ")");
      }
    }
    for (std::size_t role = 0; role < kRoleCount; ++role) {
      if (column_name == kRoleNames[role]) {
        columns.roles[column] = static_cast<Role>(role);
        role_seen[role] = true;
      }
    }
  }

  if (without_time && role_seen[kT]) {
    fail(kRoleNames[kT], "--rate is for files without a time column, and this one has 't' (column " +
                             std::to_string(std::find(columns.roles.begin(), columns.roles.end(), kT) -
                                            columns.roles.begin() + 1) +
                             "); leave out --rate to use it");
  }
  for (const Role required : {kT, kGx, kGy, kGz}) {
    if (role_seen[required] || (required == kT && without_time)) continue;
    std::string what = std::string("missing required column '") + kRoleNames[required] +
                       "' (the header must name t, gx, gy, gz";
    if (names.size() == 1 && header.find_first_of(";\t") != std::string_view::npos) {
      what += "; the columns seem separated by ';' or tabs, but shankcal needs commas";
    } else {
      what += "; it has: " + Printable(header);
    }
    fail(kRoleNames[required],
         what + (required == kT ? "; a file without a time column takes --rate HZ)" : ")"));
  }
  columns.has_accel = role_seen[kAx] || role_seen[kAy] || role_seen[kAz];
  if (columns.has_accel) {
    for (const Role accel : {kAx, kAy, kAz}) {
      if (!role_seen[accel]) {
        fail(kRoleNames[accel], std::string("missing column '") + kRoleNames[accel] +
                                    "': accelerometer columns ax, ay, az come as all three "
                                    "or none");
      }
    }
  }
  return columns;
}

}  // namespace shankcal::internal::csv
