// Time for the CSV reader: the t column read exactly, in integer nanoseconds, in the unit
// --time-unit names, and the check that the sample interval is one an IMU could have.
//
// A double holds epoch times only to about 0.2 us (seconds, 1.7e9) or not at all to the
// sample (epoch nanoseconds, 1.7e18). So t is never a double on its way in: its digits
// become int64 nanoseconds (+-292 years, epoch nanoseconds included), the first row's
// time is subtracted as an integer, and only the difference, which a double holds to far
// below a nanosecond over any recording, becomes seconds. For a file whose t starts at 0
// the seconds are the very doubles that reading t as a double gave: both are the
// correctly rounded value of the same decimal.
#pragma once

#include <cstdint>
#include <climits>
#include <string>
#include <vector>

#include "io/plain_decimal.h"
#include "shankcal/csv_reader.h"

namespace shankcal::internal::csv {

// How many decimal digits a nanosecond is below the unit: 9 for s, 0 for ns.
int NsDigits(TimeUnit unit);

enum class TimeParse : std::uint8_t { kOk, kNotPlain, kOutOfRange };

// ParseTimeNs for any number of digits and an exponent: significant digits beyond 19
// are dropped (far below a nanosecond) or scaled (integer digits). Out of line: rare.
[[gnu::noinline]] inline TimeParse ParseTimeNsGeneral(const char* p, const char* end,
                                                      int ns_digits, std::int64_t* t_ns,
                                                      const char** end_out) {
  static constexpr std::uint64_t kPowersOfTen[] = {1ULL,
                                                   10ULL,
                                                   100ULL,
                                                   1000ULL,
                                                   10000ULL,
                                                   100000ULL,
                                                   1000000ULL,
                                                   10000000ULL,
                                                   100000000ULL,
                                                   1000000000ULL,
                                                   10000000000ULL,
                                                   100000000000ULL,
                                                   1000000000000ULL,
                                                   10000000000000ULL,
                                                   100000000000000ULL,
                                                   1000000000000000ULL,
                                                   10000000000000000ULL,
                                                   100000000000000000ULL,
                                                   1000000000000000000ULL,
                                                   10000000000000000000ULL};
  constexpr int kMaxDigits = 19;  // 10^19 - 1 < 2^64
  const bool negative = p != end && *p == '-';
  if (p != end && (*p == '-' || *p == '+')) ++p;
  std::uint64_t mantissa = 0;
  int kept = 0, any = 0, exponent = 0;  // value = mantissa * 10^exponent units
  for (; p != end && static_cast<unsigned>(*p - '0') <= 9; ++p, ++any) {
    if (kept < kMaxDigits) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      kept += mantissa != 0;  // leading zeros are not significant
    } else {
      ++exponent;  // an integer digit beyond 19 significant ones: dropped, scaled
    }
  }
  if (p != end && *p == '.') {
    for (++p; p != end && static_cast<unsigned>(*p - '0') <= 9; ++p, ++any) {
      if (kept < kMaxDigits) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        kept += mantissa != 0;
        --exponent;
      }  // else: a fraction digit beyond 19 significant ones, far below a nanosecond
    }
  }
  if (any == 0) return TimeParse::kNotPlain;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    const bool exponent_negative = p != end && *p == '-';
    if (p != end && (*p == '-' || *p == '+')) ++p;
    if (p == end || static_cast<unsigned>(*p - '0') > 9) return TimeParse::kNotPlain;
    int written = 0;
    for (; p != end && static_cast<unsigned>(*p - '0') <= 9; ++p) {
      if (written < 100000) written = written * 10 + (*p - '0');
    }
    exponent += exponent_negative ? -written : written;
  }
  *end_out = p;
  exponent += ns_digits;
  std::uint64_t magnitude = 0;
  if (mantissa == 0) {
    magnitude = 0;
  } else if (exponent >= 0) {
    if (exponent > kMaxDigits) return TimeParse::kOutOfRange;
    const std::uint64_t scale = kPowersOfTen[exponent];
    if (mantissa > std::uint64_t{INT64_MAX} / scale) return TimeParse::kOutOfRange;
    magnitude = mantissa * scale;
  } else if (-exponent > kMaxDigits) {
    magnitude = 0;  // below half a nanosecond: mantissa < 10^19 <= 10^-exponent / 2
  } else {
    const std::uint64_t scale = kPowersOfTen[-exponent];
    magnitude = mantissa / scale;
    if (mantissa % scale >= scale - scale / 2) ++magnitude;  // remainder >= scale / 2
  }
  if (magnitude > std::uint64_t{INT64_MAX}) return TimeParse::kOutOfRange;
  *t_ns = negative ? -static_cast<std::int64_t>(magnitude) : static_cast<std::int64_t>(magnitude);
  return TimeParse::kOk;
}

// Reads the number at [p, end): [+-]digits[.digits][(e|E)[+-]digits], in units of
// 10^ns_digits ns, into *t_ns, rounded to the nearest nanosecond (halves away from
// zero). kOk: *end_out is just past it. kNotPlain: not such a number (nan, inf, text, an
// empty field), for the caller to read or refuse otherwise. kOutOfRange: beyond int64
// nanoseconds. Inline, and for what loggers write (at most 19 digits, no exponent, no
// more fraction digits than the unit has below a nanosecond) one integer product: it
// runs once per row in the reader's hot loop, as cheap as the plain-decimal parse of the
// other fields (plain_decimal.h).
inline TimeParse ParseTimeNs(const char* p, const char* end, int ns_digits, std::int64_t* t_ns,
                             const char** end_out) {
  static constexpr std::int64_t kScale[] = {1,         10,         100,        1000,
                                            10000,     100000,     1000000,    10000000,
                                            100000000, 1000000000};
  const char* const start = p;
  PlainDigits read;
  p = ReadPlainDigits(p, end, &read);
  // 19 digits fit a uint64; '+', exponents, long fractions and what overflows go to the
  // general parser.
  std::int64_t magnitude = 0;
  if (read.digits == 0 || read.digits > 19 || read.fraction_digits > ns_digits ||
      (p != end && (*p == 'e' || *p == 'E')) || read.mantissa > std::uint64_t{INT64_MAX} ||
      __builtin_mul_overflow(static_cast<std::int64_t>(read.mantissa),
                             kScale[ns_digits - read.fraction_digits], &magnitude)) {
    return ParseTimeNsGeneral(start, end, ns_digits, t_ns, end_out);
  }
  *t_ns = read.negative ? -magnitude : magnitude;
  *end_out = p;
  return TimeParse::kOk;
}

// The t of a time that std::from_chars read as `value` in the file's unit (a form that
// ParseTimeNs declines), in ns; false when it is not finite or beyond int64 ns.
bool TimeValueToNs(double value, int ns_digits, std::int64_t* t_ns);

// Seconds from `origin_ns` to `t_ns`, both on the file's clock; false when the
// difference overflows int64 nanoseconds.
inline bool SecondsFromOrigin(std::int64_t t_ns, std::int64_t origin_ns, double* t_s) {
  std::int64_t difference_ns = 0;
  if (__builtin_sub_overflow(t_ns, origin_ns, &difference_ns)) return false;
  // A division, not a product with 1e-9: the correctly rounded quotient.
  *t_s = static_cast<double>(difference_ns) / 1e9;
  return true;
}

// Refuses (InputError naming the file `name`, column t and --time-unit) a recording
// whose median sample interval lies outside [kMinSampleIntervalS, kMaxSampleIntervalS]:
// a file in ms read as s runs as a 0.1 Hz recording of 1000 times its length. The median
// is taken over at most 4097 evenly spaced intervals, enough for a plausibility check and
// a few microseconds on a day of samples.
void CheckSampleIntervalPlausible(const std::string& name, TimeUnit unit,
                                  const std::vector<double>& t_s);

}  // namespace shankcal::internal::csv
