// The exact time parser (csv_time.h): decimals to int64 nanoseconds, rounding, exponents
// and the int64 bound.
#include "io/csv_time.h"

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

namespace shankcal::internal::csv {
namespace {

struct Parsed {
  TimeParse status;
  std::int64_t t_ns;
  std::size_t length;  // characters read
};

Parsed Parse(const std::string& text, TimeUnit unit = TimeUnit::kSeconds) {
  std::int64_t t_ns = -1;
  const char* end = nullptr;
  const TimeParse status =
      ParseTimeNs(text.data(), text.data() + text.size(), NsDigits(unit), &t_ns, &end);
  return {status, t_ns,
          status == TimeParse::kOk ? static_cast<std::size_t>(end - text.data()) : 0};
}

std::int64_t Ns(const std::string& text, TimeUnit unit = TimeUnit::kSeconds) {
  const Parsed parsed = Parse(text, unit);
  EXPECT_EQ(parsed.status, TimeParse::kOk) << text;
  EXPECT_EQ(parsed.length, text.size()) << text;
  return parsed.t_ns;
}

TEST(ParseTimeNs, DecimalsInEachUnit) {
  EXPECT_EQ(Ns("0"), 0);
  EXPECT_EQ(Ns("12.5"), 12500000000);
  EXPECT_EQ(Ns("-0.000000001"), -1);
  EXPECT_EQ(Ns("+3."), 3000000000);
  EXPECT_EQ(Ns(".25"), 250000000);
  EXPECT_EQ(Ns("1700000000.123456789"), 1700000000123456789);
  EXPECT_EQ(Ns("1700000000123.456", TimeUnit::kMilliseconds), 1700000000123456000);
  EXPECT_EQ(Ns("1700000000123456.7", TimeUnit::kMicroseconds), 1700000000123456700);
  EXPECT_EQ(Ns("1700000000123456789", TimeUnit::kNanoseconds), 1700000000123456789);
  EXPECT_EQ(Ns("000000000000000000000012", TimeUnit::kNanoseconds), 12);  // zeros don't count
}

TEST(ParseTimeNs, ExponentsShiftTheDecimalPointExactly) {
  EXPECT_EQ(Ns("1.7e9"), 1700000000000000000);
  EXPECT_EQ(Ns("1.700000000123456789E+09"), 1700000000123456789);
  EXPECT_EQ(Ns("25e-3"), 25000000);
  EXPECT_EQ(Ns("1.7e12", TimeUnit::kMilliseconds), 1700000000000000000);
  EXPECT_EQ(Ns("0e999999999"), 0);
}

TEST(ParseTimeNs, BelowANanosecondRoundsToTheNearestHalvesAway) {
  EXPECT_EQ(Ns("0.0000000004"), 0);
  EXPECT_EQ(Ns("0.0000000005"), 1);
  EXPECT_EQ(Ns("-0.0000000005"), -1);
  EXPECT_EQ(Ns("0.0000000014999"), 1);
  EXPECT_EQ(Ns("1.5", TimeUnit::kNanoseconds), 2);
  EXPECT_EQ(Ns("1e-30"), 0);
  // More than 19 significant digits: the digits far below a nanosecond are dropped.
  EXPECT_EQ(Ns("1700000000.1234567891234"), 1700000000123456789);
}

TEST(ParseTimeNs, BeyondInt64NanosecondsIsOutOfRange) {
  EXPECT_EQ(Ns("9223372036854775807", TimeUnit::kNanoseconds), INT64_MAX);
  EXPECT_EQ(Parse("9223372036854775808", TimeUnit::kNanoseconds).status, TimeParse::kOutOfRange);
  EXPECT_EQ(Parse("1700000000000").status, TimeParse::kOutOfRange);  // epoch ms read as s
  EXPECT_EQ(Parse("1e19", TimeUnit::kNanoseconds).status, TimeParse::kOutOfRange);
  EXPECT_EQ(Parse("123456789012345678901234567890").status, TimeParse::kOutOfRange);
}

TEST(ParseTimeNs, WhatIsNotAPlainNumberIsDeclined) {
  for (const char* text : {"", "nan", "inf", "-", ".", "e5", "1e", "1e+", "abc"}) {
    EXPECT_EQ(Parse(text).status, TimeParse::kNotPlain) << text;
  }
  // It stops at the first character that is not part of the number.
  EXPECT_EQ(Parse("0.5,1").length, 3u);
  EXPECT_EQ(Parse("0x10").length, 1u);
}

TEST(SecondsFromOrigin, IsTheCorrectlyRoundedQuotient) {
  double t_s = -1.0;
  ASSERT_TRUE(SecondsFromOrigin(1700000000133456789, 1700000000123456789, &t_s));
  EXPECT_EQ(t_s, 0.01);
  ASSERT_TRUE(SecondsFromOrigin(300000000, 0, &t_s));
  EXPECT_EQ(t_s, 0.3);
  EXPECT_FALSE(SecondsFromOrigin(INT64_MAX, -1, &t_s));
}

}  // namespace
}  // namespace shankcal::internal::csv
