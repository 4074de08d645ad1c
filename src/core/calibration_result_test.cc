// Where the bias came from, in words (include/shankcal/calibration_result.h).
#include "shankcal/calibration_result.h"

#include <gtest/gtest.h>

namespace shankcal {
namespace {

TEST(BiasSourceText, RestCountsItsWindows) {
  CalibrationResult result;
  result.bias_source = {"rest", "rest", "rest"};
  result.rest_windows = 12;
  EXPECT_EQ(BiasSourceText(result), "from 12 rest windows");
  result.rest_windows = 1;
  EXPECT_EQ(BiasSourceText(result), "from 1 rest window");
}

// Without rest the message says that nothing measured the bias, and that walking cannot
// (issue 11: "say so").
TEST(BiasSourceText, WithoutRestItSaysThatWalkingDoesNotShowTheBias) {
  CalibrationResult result;
  result.bias_source = {"prior", "prior", "prior"};
  result.rest_windows = 0;
  const std::string text = BiasSourceText(result);
  EXPECT_NE(text.find("zero-mean prior"), std::string::npos) << text;
  EXPECT_NE(text.find("no rest windows"), std::string::npos) << text;
  EXPECT_NE(text.find("walking does not show the bias"), std::string::npos) << text;
}

// Quiet pauses are weaker than rest: the message says what they are and why their mean
// is the bias.
TEST(BiasSourceText, QuietPausesCountTheirWindowsAndPauses) {
  CalibrationResult result;
  result.bias_source = {"quiet", "quiet", "quiet"};
  result.quiet_windows = 7;
  result.quiet_pauses = 2;
  const std::string text = BiasSourceText(result);
  EXPECT_EQ(text.rfind("from 7 windows of 2 quiet pauses (no rest windows", 0), 0u) << text;
  EXPECT_NE(text.find("net turn"), std::string::npos) << text;
  result.quiet_pauses = 1;
  EXPECT_NE(BiasSourceText(result).find("of 1 quiet pause ("), std::string::npos);
}

TEST(BiasSourceText, AxesOfDifferentSourcesAreNamed) {
  CalibrationResult result;
  result.bias_source = {"rest", "prior", "rest"};
  result.rest_windows = 3;
  EXPECT_EQ(BiasSourceText(result), "x, z from 3 rest windows; y from the zero-mean prior");
}

}  // namespace
}  // namespace shankcal
