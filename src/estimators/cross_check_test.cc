// The grid cross-check on windows whose disagreement is known
// (src/estimators/cross_check.h).
#include "estimators/cross_check.h"

#include <gtest/gtest.h>

namespace shankcal::internal {
namespace {

std::vector<WindowEstimate> Windows(std::size_t count, double spline_deg) {
  std::vector<WindowEstimate> windows(count);
  for (std::size_t i = 0; i < count; ++i) {
    windows[i].t_center_s = static_cast<double>(i) + 0.5;
    windows[i].offset_deg = spline_deg;
    windows[i].grid_deg = static_cast<int>(spline_deg);
    windows[i].role = WindowRole::kInformative;
  }
  return windows;
}

TEST(ComputeCrossCheck, AgreeingWindowsGiveNoSpansAndNoWarning) {
  const CrossCheck check = ComputeCrossCheck(Windows(100, 12.0));
  EXPECT_DOUBLE_EQ(check.within_5deg_fraction, 1.0);
  EXPECT_DOUBLE_EQ(check.median_difference_deg, 0.0);
  EXPECT_TRUE(check.disagreeing_spans.empty());
  EXPECT_FALSE(check.systematic_disagreement);
  EXPECT_TRUE(check.warning.empty());
}

TEST(ComputeCrossCheck, ARunOfThirtySecondsOrMoreIsASpan) {
  std::vector<WindowEstimate> windows = Windows(200, 0.0);
  for (std::size_t i = 50; i < 90; ++i) windows[i].grid_deg = 9;  // 40 s of stairs
  for (std::size_t i = 150; i < 160; ++i) windows[i].grid_deg = 9;  // 10 s: too short
  const CrossCheck check = ComputeCrossCheck(windows);
  ASSERT_EQ(check.disagreeing_spans.size(), 1u);
  EXPECT_DOUBLE_EQ(check.disagreeing_spans[0].t_begin_s, 50.5);
  EXPECT_DOUBLE_EQ(check.disagreeing_spans[0].t_end_s, 89.5);
  EXPECT_DOUBLE_EQ(check.disagreeing_spans[0].median_difference_deg, 9.0);
  EXPECT_DOUBLE_EQ(check.within_5deg_fraction, 150.0 / 200.0);
}

TEST(ComputeCrossCheck, DifferencesAreTakenModulo180Degrees) {
  std::vector<WindowEstimate> windows = Windows(10, 89.0);
  for (auto& w : windows) w.grid_deg = -89;  // 2 degrees away across the wrap
  EXPECT_DOUBLE_EQ(ComputeCrossCheck(windows).median_difference_deg, 2.0);
}

TEST(ComputeCrossCheck, WarnsWhenTheMedianDifferenceExceedsTwoDegrees) {
  std::vector<WindowEstimate> windows = Windows(100, 0.0);
  for (auto& w : windows) w.grid_deg = 3;
  const CrossCheck check = ComputeCrossCheck(windows);
  EXPECT_TRUE(check.systematic_disagreement);
  EXPECT_NE(check.warning.find("disagree systematically"), std::string::npos);
  // The figures as the summary line prints them, and the bounds they broke.
  EXPECT_NE(check.warning.find("median difference +3.00 deg, 100.0% of informative windows"),
            std::string::npos)
      << check.warning;
  EXPECT_NE(check.warning.find("at most 2 deg, at least 70%"), std::string::npos)
      << check.warning;
}

TEST(ComputeCrossCheck, LeavesOutWindowsThatAreNotInformativeOrHaveNoGrid) {
  std::vector<WindowEstimate> windows = Windows(10, 0.0);
  windows[0].role = WindowRole::kRest;
  windows[0].grid_deg = 45;
  windows[1].grid_deg.reset();
  EXPECT_DOUBLE_EQ(ComputeCrossCheck(windows).within_5deg_fraction, 1.0);
}

}  // namespace
}  // namespace shankcal::internal
