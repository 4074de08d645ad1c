#include "shankcal/windows.h"

#include <gtest/gtest.h>

#include "shankcal/errors.h"

namespace shankcal {
namespace {

std::vector<double> RegularTimes(double rate_hz, std::size_t count, double t0_s = 0.0) {
  std::vector<double> t_s;
  for (std::size_t k = 0; k < count; ++k) t_s.push_back(t0_s + static_cast<double>(k) / rate_hz);
  return t_s;
}

TEST(SegmentIntoWindows, RegularSamplesGiveOneWindowPerSecond) {
  const Segmentation segmentation = SegmentIntoWindows(RegularTimes(100.0, 1000), {});
  ASSERT_EQ(segmentation.windows.size(), 10u);
  EXPECT_EQ(segmentation.gap_count, 0u);
  EXPECT_NEAR(segmentation.median_dt_s, 0.01, 1e-12);
  for (std::size_t w = 0; w + 1 < segmentation.windows.size(); ++w) {
    const Window& window = segmentation.windows[w];
    EXPECT_EQ(window.first_step, 100 * w);
    EXPECT_EQ(window.step_count(), 100u);
    EXPECT_NEAR(window.t_center_s(), static_cast<double>(w) + 0.5, 1e-9);
  }
  // The last sample has no step after it.
  EXPECT_EQ(segmentation.windows.back().step_count(), 99u);
}

TEST(SegmentIntoWindows, NeverIntegratesAcrossADropout) {
  std::vector<double> t_s = RegularTimes(50.0, 200);         // 0 .. 3.98 s
  for (double t : RegularTimes(50.0, 200, 5.48)) t_s.push_back(t);  // a 1.5 s dropout
  const Segmentation segmentation = SegmentIntoWindows(t_s, {});
  EXPECT_EQ(segmentation.gap_count, 1u);
  for (const Window& window : segmentation.windows) {
    for (std::size_t k = window.first_step; k < window.end_step; ++k) {
      EXPECT_LE(t_s[k + 1] - t_s[k], 3.0 * segmentation.median_dt_s);
    }
  }
  // The dropout's grid cells lose their short pieces: cell [5,6) keeps 5.48..5.98.
  std::size_t covering_gap = 0;
  for (const Window& window : segmentation.windows) {
    if (window.t_start_s < 4.5 && window.t_end_s > 4.5) ++covering_gap;
  }
  EXPECT_EQ(covering_gap, 0u);
  EXPECT_GE(segmentation.windows.size(), 8u);
}

TEST(SegmentIntoWindows, HandlesBurstsAndIrregularSteps) {
  // Bursts of 12 ms steps and 30 ms pauses: irregular, but no step reaches three times the
  // median, so none is a dropout.
  std::vector<double> t_s;
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) {
    t_s.push_back(t);
    t += (k % 4 == 3) ? 0.030 : 0.012;
  }
  const Segmentation segmentation = SegmentIntoWindows(t_s, {});
  EXPECT_EQ(segmentation.gap_count, 0u);
  std::size_t covered_steps = 0;
  for (const Window& window : segmentation.windows) covered_steps += window.step_count();
  // Only the final, partial grid cell may be left out.
  EXPECT_LE(segmentation.dropped_windows, 1u);
  EXPECT_GE(covered_steps, t_s.size() - 1 - 40);
}

TEST(SegmentIntoWindows, RejectsBadOptions) {
  WindowOptions options;
  options.length_s = -1.0;
  EXPECT_THROW(SegmentIntoWindows(RegularTimes(100.0, 100), options), UsageError);
}

TEST(SegmentIntoWindows, TooFewSamplesGiveNoWindows) {
  EXPECT_TRUE(SegmentIntoWindows({0.0}, {}).windows.empty());
  EXPECT_TRUE(SegmentIntoWindows(RegularTimes(100.0, 20), {}).windows.empty());
}

}  // namespace
}  // namespace shankcal
