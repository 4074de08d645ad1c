// The CSV reader's fast path for the numbers loggers write: [-]digits[.digits], at most 15
// significant digits, no exponent. Such a number is m / 10^k with m < 2^53 and k <= 22, so
// m and 10^k are exact doubles and one IEEE division rounds their quotient correctly:
// the same double std::from_chars returns (Clinger's fast path), in a fraction of its time.
// Anything else is declined, for std::from_chars to read or refuse.
#pragma once

#include <cstdint>

namespace shankcal::internal {

// The digits of [-]digits[.digits] at [p, end), as both fast paths read them: every
// digit goes into `mantissa` (which wraps beyond 19 digits: the callers bound `digits`
// before they use it), leading zeros included.
struct PlainDigits {
  bool negative = false;
  std::uint64_t mantissa = 0;
  int digits = 0, fraction_digits = 0;
};

// Reads the digits at `p` into *out; returns the position just past them.
inline const char* ReadPlainDigits(const char* p, const char* end, PlainDigits* out) {
  PlainDigits read;
  read.negative = p != end && *p == '-';
  if (read.negative) ++p;
  for (; p != end && static_cast<unsigned>(*p - '0') <= 9; ++p, ++read.digits) {
    read.mantissa = read.mantissa * 10 + static_cast<unsigned>(*p - '0');
  }
  if (p != end && *p == '.') {
    for (++p; p != end && static_cast<unsigned>(*p - '0') <= 9;
         ++p, ++read.digits, ++read.fraction_digits) {
      read.mantissa = read.mantissa * 10 + static_cast<unsigned>(*p - '0');
    }
  }
  *out = read;
  return p;
}

// Whether the digits read, followed by `next` (equal to `end` at the text's end), are a
// number the fast path reads: at most 15 digits (10^15 - 1 < 2^53; leading zeros count too: the bound
// only has to hold, not to be tight), no exponent.
inline bool IsPlainDecimal(const PlainDigits& read, const char* next, const char* end) {
  constexpr int kMaxDigits = 15;
  if (read.digits == 0 || read.digits > kMaxDigits) return false;
  return next == end || (*next != 'e' && *next != 'E');
}

// Reads the number at [p, end) into *value and returns the position just past it, or
// returns nullptr, *value untouched, when the fast path does not apply.
inline const char* ParsePlainDecimal(const char* p, const char* end, double* value) {
  static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  PlainDigits read;
  p = ReadPlainDigits(p, end, &read);
  if (!IsPlainDecimal(read, p, end)) return nullptr;
  const double magnitude =
      static_cast<double>(read.mantissa) / kPowersOfTen[read.fraction_digits];
  *value = read.negative ? -magnitude : magnitude;
  return p;
}

// The same test without the value, for a column that is checked but not kept (the
// accelerometer in `grid` and `calibrate`), with no division: skipping it for the three
// accelerometer columns made the 14 h day's parse 13-20 % faster on one thread.
// Returns the position just past the number, or nullptr when the fast path does not apply.
inline const char* SkipPlainDecimal(const char* p, const char* end) {
  PlainDigits read;
  p = ReadPlainDigits(p, end, &read);
  return IsPlainDecimal(read, p, end) ? p : nullptr;
}

}  // namespace shankcal::internal
