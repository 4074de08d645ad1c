// Data lines to samples (csv_rows.h): a fast path for plain decimals (plain_decimal.h),
// std::from_chars for other numbers.
#include "io/csv_rows.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "io/csv_text.h"
#include "io/csv_time.h"
#include "io/plain_decimal.h"
#include "shankcal/errors.h"

namespace shankcal::internal::csv {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// Parses one number that starts at `field`; returns the position just past it and its
// trailing blanks, which must be a field or line end. `end` bounds the text (a line end
// always comes first, but for the file's last line). Otherwise calls fail(what), which
// throws. A NaN or inf sets *nonfinite, or with `nonfinite` null fails. A template of this
// file alone, so that it is inlined into ParseLines' loop (as an out-of-line call it costs
// about 15% of the parse). With kKeepValue false (a column checked, not kept), a plain
// decimal is checked as one without its value: *value is then left as it was.
template <bool kKeepValue, typename FailField>
const char* ParseNumber(const char* field, const char* end, double* value,
                        const FailField& fail, bool* nonfinite) {
  const char* p = field;
  while (p != end && IsBlank(*p)) ++p;
  const char* number_start = p;
  // std::from_chars refuses a leading '+', which some loggers write.
  if (p != end && *p == '+' && p + 1 != end &&
      (std::isdigit(static_cast<unsigned char>(p[1])) || p[1] == '.')) {
    ++p;
  }
  std::from_chars_result parsed{};
  const char* const fast_end = kKeepValue ? internal::ParsePlainDecimal(p, end, value)
                                          : internal::SkipPlainDecimal(p, end);
  if (fast_end != nullptr) {
    parsed = {fast_end, std::errc()};
  } else {
    parsed = std::from_chars(p, end, *value);
  }
  const char* after = parsed.ptr;
  if (parsed.ec == std::errc()) {
    while (after != end && IsBlank(*after)) ++after;
  }
  const bool at_field_end =
      after == end || *after == ',' || *after == '\n' || *after == '\r';
  if (parsed.ec == std::errc() && at_field_end) {
    // A plain decimal (at most 15 digits) is always finite.
    if (fast_end == nullptr && !std::isfinite(*value)) {
      if (nonfinite != nullptr) {
        *nonfinite = true;
        return after;
      }
      fail("'" + Printable(std::string_view(number_start,
                                            static_cast<std::size_t>(after - number_start))) +
           "' is not a finite number (--nonfinite drop drops such rows)");
    }
    return after;
  }

  // Something is wrong with this field: say what, quoting it.
  const char* field_end = number_start;
  while (field_end != end && *field_end != ',' && *field_end != '\n' && *field_end != '\r') {
    ++field_end;
  }
  const std::string_view field_text = TrimBlanks(
      std::string_view(number_start, static_cast<std::size_t>(field_end - number_start)));
  if (field_text.empty()) fail("empty field");
  if (parsed.ec == std::errc::result_out_of_range) {
    fail("'" + Printable(field_text) + "' is out of range for a double");
  }
  fail("'" + Printable(field_text) + "' is not a number");
  return nullptr;  // not reached: fail throws
}

// Blanks, then whether `p` is at the end of a field.
inline const char* SkipBlanksToFieldEnd(const char* p, const char* end, bool* at_field_end) {
  while (p != end && IsBlank(*p)) ++p;
  *at_field_end = p == end || *p == ',' || *p == '\n' || *p == '\r';
  return p;
}

}  // namespace

RowParser::RowParser(std::string_view text, const std::string& name, const CsvColumns& columns,
                     const CsvReadOptions& options, std::int64_t origin_ns,
                     std::size_t first_data_line)
    : text_(text),
      name_(name),
      columns_(columns),
      sensor_from_file_(options.axes.sensor_from_file()),
      gyro_rad_s_from_file_(sensor_from_file_ *
                            (options.gyro_unit == GyroUnit::kDegPerSecond ? kRadPerDeg : 1.0)),
      time_unit_(options.time_unit),
      ns_digits_(NsDigits(options.time_unit)),
      origin_ns_(origin_ns),
      rate_hz_(options.rate_hz),
      first_data_line_(first_data_line),
      drop_nonfinite_(options.nonfinite == NonFinitePolicy::kDrop),
      times_only_(!options.check_rates),
      t_column_(static_cast<std::size_t>(
          std::find(columns.roles.begin(), columns.roles.end(), kT) - columns.roles.begin())) {}

template <typename FailField>
const char* RowParser::ParseTime(const char* field, const char* end, std::size_t line,
                                 double* t_s, const FailField& fail, bool* nonfinite) const {
  const char* p = field;
  while (p != end && IsBlank(*p)) ++p;
  std::int64_t t_ns = 0;
  const char* after = nullptr;
  const TimeParse parsed = ParseTimeNs(p, end, ns_digits_, &t_ns, &after);
  if (parsed == TimeParse::kOk) {
    bool at_field_end = false;
    after = SkipBlanksToFieldEnd(after, end, &at_field_end);
    if (at_field_end) {
      if (!SecondsFromOrigin(t_ns, origin_ns_, t_s)) FailTimeBeyondInt64(line, p, end);
      return after;
    }
  } else if (parsed == TimeParse::kOutOfRange) {
    FailTimeBeyondInt64(line, p, end);
  }
  // Not a plain number: what std::from_chars makes of it, or its refusal.
  double value = 0.0;
  after = ParseNumber<true>(field, end, &value, fail, nonfinite);
  if (!std::isfinite(value)) return after;  // a row to drop: *nonfinite is set
  if (!TimeValueToNs(value, ns_digits_, &t_ns)) FailTimeBeyondInt64(line, p, end);
  if (!SecondsFromOrigin(t_ns, origin_ns_, t_s)) FailTimeBeyondInt64(line, p, end);
  return after;
}

void RowParser::Fail(std::size_t line, const std::string& column,
                     const std::string& what) const {
  throw InputError(name_, line, column, what);
}

std::size_t RowParser::CountFields(const char* line_start, const char* end) const {
  const char* line_end = std::find(line_start, end, '\n');
  return 1 + static_cast<std::size_t>(std::count(line_start, line_end, ','));
}

void RowParser::FailRowLength(std::size_t line, std::size_t found_fields) const {
  const std::vector<std::string>& names = columns_.names;
  const std::string expected = (columns_.from_header ? "the header has " : "the first line has ") +
                               std::to_string(names.size()) + " columns, this row has " +
                               std::to_string(found_fields);
  if (found_fields > names.size()) Fail(line, "", "too many fields: " + expected);
  Fail(line, names[found_fields], "too few fields: " + expected);
}

void RowParser::FailTimeBeyondClock(std::size_t line, double t_s) const {
  Fail(line, kRoleNames[kT],
       "t = " + FormatNumber(t_s) +
           " s after the first row is beyond the +-4e9 s that shankcal's nanosecond clock "
           "holds (read with --time-unit " + TimeUnitName(time_unit_) +
           "; if t counts finer units, pass --time-unit ms, us or ns)");
}

void RowParser::FailTimeBeyondInt64(std::size_t line, const char* field, const char* end) const {
  const char* field_end = field;
  while (field_end != end && *field_end != ',' && *field_end != '\n' && *field_end != '\r') {
    ++field_end;
  }
  const std::string_view text =
      TrimBlanks(std::string_view(field, static_cast<std::size_t>(field_end - field)));
  Fail(line, kRoleNames[kT],
       "t = " + Printable(text) + " " + TimeUnitName(time_unit_) +
           " is beyond the +-292 years that shankcal's nanosecond clock holds (read with "
           "--time-unit " + TimeUnitName(time_unit_) +
           "; if t counts finer units, pass --time-unit ms, us or ns)");
}

bool RowParser::ParseLines(const char* block, const char* block_end, std::size_t block_offset,
                           ChunkCursor& cursor, const RowDestination& out,
                           ChunkResult& result) const {
  const std::size_t column_count = columns_.roles.size();
  const Role* roles = columns_.roles.data();
  std::array<double, kRoleCount> row{};
  // Local copies, so the loop does not reload them through the options reference.
  const char* const end = block_end;
  // The accelerometer's columns are checked either way, but read only when kept.
  const bool keep_accel = out.accel_m_s2 != nullptr;

  // With --nonfinite drop, set by a NaN or inf in the row.
  bool nonfinite = false;
  bool* const nonfinite_out = drop_nonfinite_ ? &nonfinite : nullptr;

  const char* next = block;
  while (next != end) {
    const char* line_start = next;
    const std::size_t line = cursor.line;
    // A blank line ends the data if nothing but blank lines follows; inside the data it
    // is a broken row. (The rest of the file is looked at through text_, rarely.)
    const char* first_visible = line_start;
    while (first_visible != end && (IsBlank(*first_visible) || *first_visible == '\r')) {
      ++first_visible;
    }
    if (first_visible == end || *first_visible == '\n') {
      if (OnlyBlankLinesFrom(text_, block_offset + static_cast<std::size_t>(line_start - block))) {
        return false;
      }
      Fail(line, "", "empty line inside the data");
    }

    const char* p = line_start;
    if (times_only_) {
      // The fields before t, t, and the rest of the line unread (memchr, not a loop).
      // Any problem here throws; the caller then reads the file checked (csv_reader.cc).
      if (t_column_ < column_count) {  // else --rate: no field is read
        for (std::size_t column = 0; column < t_column_; ++column) {
          while (p != end && *p != ',' && *p != '\n') ++p;
          if (p == end || *p != ',') FailRowLength(line, column + 1);
          ++p;
        }
        p = ParseTime(
            p, end, line, &row[kT],
            [&](const std::string& what) { Fail(line, columns_.names[t_column_], what); },
            nullptr);
      }
      const void* line_end = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
      p = line_end != nullptr ? static_cast<const char*>(line_end) + 1 : end;
    } else {
      for (std::size_t column = 0; column < column_count; ++column) {
        if (column > 0) {
          if (p == end || *p != ',') FailRowLength(line, column);
          ++p;
        }
        const Role role = roles[column];
        if (role == kIgnored) {
          while (p != end && *p != ',' && *p != '\n' && *p != '\r') ++p;
        } else if (role == kT) {
          p = ParseTime(
              p, end, line, &row[kT],
              [&](const std::string& what) { Fail(line, columns_.names[column], what); },
              nonfinite_out);
        } else if (!keep_accel && (role == kAx || role == kAy || role == kAz)) {
          p = ParseNumber<false>(
              p, end, &row[role],
              [&](const std::string& what) { Fail(line, columns_.names[column], what); },
              nonfinite_out);
        } else {
          p = ParseNumber<true>(
              p, end, &row[role],
              [&](const std::string& what) { Fail(line, columns_.names[column], what); },
              nonfinite_out);
        }
      }
      if (p != end && *p == ',') FailRowLength(line, CountFields(line_start, end));
      if (p != end && *p == '\r') ++p;
      if (p != end) {
        if (*p != '\n') {
          Fail(line, "", "stray carriage return inside the row (old Mac line ends?)");
        }
        ++p;
      }
    }

    if (nonfinite) {  // dropped: counted, and a gap in t
      if (result.dropped_rows++ == 0) result.first_dropped_line = line;
      nonfinite = false;
      ++cursor.line;
      next = p;
      continue;
    }
    if (rate_hz_ > 0.0) row[kT] = static_cast<double>(line - first_data_line_) / rate_hz_;
    // Finite, from ParseTime; one comparison keeps it within the nanosecond clock.
    if (std::abs(row[kT]) > kMaxAbsTimeS) FailTimeBeyondClock(line, row[kT]);
    if (!(row[kT] > cursor.previous_t_s)) {
      FailTimeNotIncreasing(name_, line, row[kT], cursor.previous_t_s);
    }
    cursor.previous_t_s = row[kT];

    for (const Role gyro : {kGx, kGy, kGz}) {
      if (std::abs(row[gyro]) > result.largest_gyro_abs) {
        result.largest_gyro_abs = std::abs(row[gyro]);
        result.largest_gyro_line = line;
        result.largest_gyro_role = gyro;
      }
    }

    const std::size_t r = cursor.row;
    if (result.rows == 0) result.first_row_line = line;
    out.t_s[r] = row[kT];
    if (out.gyro_rad_s != nullptr || out.gyro_f32_rad_s != nullptr) {
      const Eigen::Vector3d gyro_rad_s =
          gyro_rad_s_from_file_ * Eigen::Vector3d(row[kGx], row[kGy], row[kGz]);
      if (out.gyro_rad_s != nullptr) {
        out.gyro_rad_s[r] = gyro_rad_s;
      } else {
        out.gyro_f32_rad_s[r] = gyro_rad_s.cast<float>();
      }
    }
    if (out.accel_m_s2 != nullptr) {
      out.accel_m_s2[r] = sensor_from_file_ * Eigen::Vector3d(row[kAx], row[kAy], row[kAz]);
    }
    ++cursor.row;
    ++result.rows;
    ++cursor.line;
    next = p;
  }
  return true;
}

std::int64_t FindTimeOrigin(std::string_view text, std::size_t data_begin,
                            const CsvColumns& columns, const CsvReadOptions& options) {
  if (options.rate_hz > 0.0) return 0;
  const auto t_column = static_cast<std::size_t>(
      std::find(columns.roles.begin(), columns.roles.end(), kT) - columns.roles.begin());
  const int ns_digits = NsDigits(options.time_unit);
  for (std::size_t line_begin = data_begin; line_begin < text.size();) {
    std::size_t line_end = text.find('\n', line_begin);
    if (line_end == std::string_view::npos) line_end = text.size();
    std::size_t field = line_begin;
    for (std::size_t column = 0; column < t_column && field != std::string_view::npos; ++column) {
      const std::size_t comma = text.find(',', field);
      field = comma < line_end ? comma + 1 : std::string_view::npos;
    }
    if (field != std::string_view::npos) {
      const char* p = text.data() + field;
      const char* end = text.data() + line_end;
      while (p != end && IsBlank(*p)) ++p;
      std::int64_t t_ns = 0;
      const char* after = nullptr;
      if (ParseTimeNs(p, end, ns_digits, &t_ns, &after) == TimeParse::kOk) {
        bool at_field_end = false;
        SkipBlanksToFieldEnd(after, end, &at_field_end);
        if (at_field_end) return t_ns;
      }
    }
    line_begin = line_end + 1;
  }
  return 0;
}

void FailTimeNotIncreasing(const std::string& name, std::size_t line, double t_s,
                           double previous_t_s) {
  throw InputError(name, line, kRoleNames[kT],
                   "t = " + FormatNumber(t_s) +
                       (t_s == previous_t_s ? " repeats" : " goes back from") +
                       " the previous row's t = " + FormatNumber(previous_t_s) +
                       "; timestamps must be strictly increasing");
}

void CheckGyroPlausible(const std::string& name, GyroUnit unit, const ChunkResult& largest) {
  const bool in_deg_s = unit == GyroUnit::kDegPerSecond;
  const double largest_gyro_rad_s = largest.largest_gyro_abs * (in_deg_s ? kRadPerDeg : 1.0);
  if (largest_gyro_rad_s <= kMaxPlausibleGyroRadS) return;
  const std::string column = kRoleNames[largest.largest_gyro_role];
  const std::string reading =
      "|" + column + "| = " + FormatNumber(largest.largest_gyro_abs) + (in_deg_s ? " deg/s" : "");
  if (in_deg_s) {
    throw InputError(name, largest.largest_gyro_line, column,
                     reading + " is " + FormatNumber(largest_gyro_rad_s) +
                         " rad/s, more than any body-worn gyro measures (" +
                         FormatNumber(kMaxPlausibleGyroRadS) +
                         " rad/s); check the gyro unit and the columns");
  }
  throw InputError(name, largest.largest_gyro_line, column,
                   reading + " exceeds " + FormatNumber(kMaxPlausibleGyroRadS) +
                       " rad/s, more than any body-worn gyro measures: the values look like "
                       "deg/s; if so, pass --gyro-unit deg/s");
}

}  // namespace shankcal::internal::csv
