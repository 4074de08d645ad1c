// The plain-decimal fast path reads the same double as std::from_chars
// (src/io/plain_decimal.h).
#include "io/plain_decimal.h"
#include "shankcal/csv_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace shankcal {
namespace {

// ---- the plain-decimal fast path -------------------------------------------------------

TEST(PlainDecimalTest, ReadsTheSameDoubleAsFromChars) {
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> digit(0, 9), length(0, 9), coin(0, 1);
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    std::string text = coin(rng) ? "-" : "";
    const int integer_digits = length(rng), fraction_digits = length(rng) % 7;
    for (int d = 0; d < integer_digits; ++d) text += static_cast<char>('0' + digit(rng));
    if (coin(rng) || fraction_digits > 0) text += '.';
    for (int d = 0; d < fraction_digits; ++d) text += static_cast<char>('0' + digit(rng));
    text += ",";  // what follows a field
    double fast = 0.0, reference = 0.0;
    const char* end = text.data() + text.size();
    const char* fast_end = internal::ParsePlainDecimal(text.data(), end, &fast);
    const std::from_chars_result parsed = std::from_chars(text.data(), end, reference);
    if (integer_digits + fraction_digits == 0) {
      EXPECT_EQ(fast_end, nullptr) << text;
      continue;
    }
    ASSERT_NE(fast_end, nullptr) << text;
    ASSERT_EQ(parsed.ec, std::errc()) << text;
    EXPECT_EQ(fast_end, parsed.ptr) << text;
    EXPECT_EQ(std::memcmp(&fast, &reference, sizeof fast), 0) << text;  // bit for bit, -0 too
    ++accepted;
  }
  EXPECT_GT(accepted, 150000);
}

TEST(PlainDecimalTest, DeclinesWhatItCannotReadExactly) {
  double value = 42.0;
  for (const std::string text : {"1234567890.123456", "0.0000000000000001", "1e5", "2.5E-3",
                                 ".", "-", "", "nan", "inf", "+1"}) {
    EXPECT_EQ(internal::ParsePlainDecimal(text.data(), text.data() + text.size(), &value),
              nullptr)
        << text;
  }
  EXPECT_EQ(value, 42.0);
  // 15 digits is the most it takes; beyond, from_chars reads the file's number.
  const std::string fifteen = "123456789.012345";
  ASSERT_NE(internal::ParsePlainDecimal(fifteen.data(), fifteen.data() + fifteen.size(), &value),
            nullptr);
  EXPECT_EQ(value, 123456789.012345);
  const Recording recording =
      ParseRecordingCsv("t,gx,gy,gz\n0,0.1234567890123456,2.5E1,-0\n", "long.csv");
  EXPECT_EQ(recording.gyro_rad_s[0], Eigen::Vector3d(0.1234567890123456, 25.0, 0.0));
}

}  // namespace
}  // namespace shankcal
