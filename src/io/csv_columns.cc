// Header (or first line) to column layout (csv_columns.h), and --columns.
#include "io/csv_columns.h"

#include <algorithm>
#include <cstddef>

#include "io/csv_text.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

constexpr const char* kFieldList = "t, gx, gy, gz, ax, ay, az";

bool IsColumnNumber(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return c >= '0' && c <= '9';
  });
}

}  // namespace

CsvColumnChoice CsvColumnChoice::Parse(std::string_view spec) {
  using internal::csv::Printable;
  using internal::csv::TrimBlanks;
  CsvColumnChoice choice;
  const std::string quoted = "'" + Printable(spec) + "'";
  if (TrimBlanks(spec).empty()) return choice;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = spec.find(',', start);
    const std::string_view entry =
        TrimBlanks(spec.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                      : comma - start));
    const std::size_t equals = entry.find('=');
    if (equals == std::string_view::npos) {
      throw UsageError("--columns: '" + Printable(entry) + "' in " + quoted +
                       " is not FIELD=COLUMN, as in --columns t=time,gx=3,gy=4,gz=5");
    }
    const std::string_view field = TrimBlanks(entry.substr(0, equals));
    const std::string_view column = TrimBlanks(entry.substr(equals + 1));
    const auto known = std::find(kCsvFieldNames.begin(), kCsvFieldNames.end(), field);
    if (known == kCsvFieldNames.end()) {
      throw UsageError("--columns: '" + Printable(field) + "' in " + quoted +
                       " is not a field; the fields are " + kFieldList);
    }
    std::string& slot = choice.by_field[static_cast<std::size_t>(known - kCsvFieldNames.begin())];
    if (!slot.empty()) {
      throw UsageError("--columns: " + std::string(field) + " is given twice in " + quoted);
    }
    if (column.empty()) {
      throw UsageError("--columns: " + std::string(field) + " has no column in " + quoted);
    }
    if (IsColumnNumber(column) && column.find_first_not_of('0') == std::string_view::npos) {
      throw UsageError("--columns: " + std::string(field) + "=" + std::string(column) +
                       ": column numbers count from 1");
    }
    slot = std::string(column);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return choice;
}

std::string CsvColumnChoice::ToString() const {
  std::string text;
  for (std::size_t field = 0; field < by_field.size(); ++field) {
    if (by_field[field].empty()) continue;
    if (!text.empty()) text += ',';
    text += std::string(kCsvFieldNames[field]) + "=" + by_field[field];
  }
  return text;
}

namespace internal::csv {

CsvColumns ParseColumns(std::string_view first_line, const std::string& name,
                        const CsvReadOptions& options) {
  const auto fail = [&name](const std::string& column, const std::string& what) {
    throw InputError(name, 1, column, what);
  };
  CsvColumns columns;
  columns.from_header = options.header;
  std::vector<std::string>& names = columns.names;
  std::size_t name_start = 0;
  while (true) {
    const std::size_t comma = first_line.find(',', name_start);
    const std::size_t name_end = comma == std::string_view::npos ? first_line.size() : comma;
    names.emplace_back(TrimBlanks(first_line.substr(name_start, name_end - name_start)));
    if (comma == std::string_view::npos) break;
    name_start = comma + 1;
  }
  const std::size_t count = names.size();
  if (options.header) {
    for (std::size_t column = 0; column < count; ++column) {
      if (names[column].empty()) continue;
      for (std::size_t earlier = 0; earlier < column; ++earlier) {
        if (names[earlier] == names[column]) {
          fail(names[column], "appears twice in the header (columns " +
                                  std::to_string(earlier + 1) + " and " +
                                  std::to_string(column + 1) + ")");
        }
      }
    }
  } else {
    for (std::size_t column = 0; column < count; ++column) names[column] = std::to_string(column + 1);
  }
  const std::string layout = options.header ? "the header has: " + Printable(first_line)
                                            : "the first line has " + std::to_string(count) +
                                                  " fields";

  // Each field's column: chosen with --columns, else the header column of its name.
  const bool without_time = options.rate_hz > 0.0;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::array<std::size_t, kRoleCount> column_of;
  std::array<bool, kRoleCount> chosen{};
  column_of.fill(kNone);
  for (std::size_t role = 0; role < kRoleCount; ++role) {
    const std::string& choice = options.columns.by_field[role];
    if (choice.empty()) continue;
    chosen[role] = true;
    const std::string flag = std::string("--columns ") + kRoleNames[role] + "=" + choice;
    if (role == kT && without_time) {
      fail(kRoleNames[kT], flag + " and --rate: a file has a time column or a rate, not both");
    }
    if (IsColumnNumber(choice)) {
      const std::size_t number = choice.size() > 9 ? kNone : std::stoul(choice);
      if (number > count) {
        fail(kRoleNames[role], flag + ": there is no column " + choice + " (" + layout + ")");
      }
      column_of[role] = number - 1;
    } else if (!options.header) {
      fail(kRoleNames[role], flag + ": a file read with --no-header has no column names; give "
                                    "column numbers (1 to " + std::to_string(count) + ")");
    } else {
      const auto found = std::find(names.begin(), names.end(), choice);
      if (found == names.end()) fail(choice, flag + ": no such column (" + layout + ")");
      column_of[role] = static_cast<std::size_t>(found - names.begin());
    }
  }
  if (options.header) {
    for (std::size_t role = 0; role < kRoleCount; ++role) {
      if (chosen[role]) continue;
      const auto found = std::find(names.begin(), names.end(), kRoleNames[role]);
      if (found == names.end()) continue;
      const auto column = static_cast<std::size_t>(found - names.begin());
      if (role == kT && without_time) {
        fail(kRoleNames[kT], "--rate is for files without a time column, and this one has 't' "
                             "(column " + std::to_string(column + 1) +
                                 "); leave out --rate to use it");
      }
      column_of[role] = column;
    }
  }
  for (std::size_t role = 0; role < kRoleCount; ++role) {
    if (column_of[role] == kNone) continue;
    for (std::size_t other = role + 1; other < kRoleCount; ++other) {
      if (column_of[other] != column_of[role]) continue;
      fail(names[column_of[role]],
           std::string("column ") + std::to_string(column_of[role] + 1) + " would feed both " +
               kRoleNames[role] + " and " + kRoleNames[other] +
               (chosen[role] != chosen[other] ? " (one chosen with --columns, one by its name); "
                                                "give both in --columns"
                                              : ""));
    }
  }

  columns.roles.assign(count, kIgnored);
  for (std::size_t role = 0; role < kRoleCount; ++role) {
    if (column_of[role] == kNone) continue;
    columns.roles[column_of[role]] = static_cast<Role>(role);
    if (!options.header) names[column_of[role]] = kRoleNames[role];
  }

  for (const Role required : {kT, kGx, kGy, kGz}) {
    if (column_of[required] != kNone || (required == kT && without_time)) continue;
    std::string what;
    if (!options.header) {
      what = std::string("--no-header: give ") + kRoleNames[required] +
             "'s column number with --columns (as in --columns t=1,gx=2,gy=3,gz=4; " + layout +
             ")";
    } else if (count == 1 && first_line.find_first_of(";\t") != std::string_view::npos) {
      what = std::string("missing required column '") + kRoleNames[required] +
             "' (the header must name t, gx, gy, gz; the columns seem separated by ';' or "
             "tabs, but shankcal needs commas)";
    } else {
      what = std::string("missing required column '") + kRoleNames[required] +
             "' (the header must name t, gx, gy, gz; " + layout +
             "); name the file's own columns with --columns t=NAME,gx=NAME,gy=NAME,gz=NAME "
             "(header names or 1-based column numbers)" +
             (required == kT ? ", or give --rate HZ for a file without a time column" : "");
    }
    fail(kRoleNames[required], what);
  }
  const bool any_accel = column_of[kAx] != kNone || column_of[kAy] != kNone ||
                         column_of[kAz] != kNone;
  if (any_accel) {
    for (const Role accel : {kAx, kAy, kAz}) {
      if (column_of[accel] == kNone) {
        fail(kRoleNames[accel], std::string("missing column '") + kRoleNames[accel] +
                                    "': accelerometer columns ax, ay, az come as all three "
                                    "or none");
      }
    }
  }
  columns.has_accel = any_accel;
  return columns;
}

}  // namespace internal::csv
}  // namespace shankcal
