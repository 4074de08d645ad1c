#include "shankcal/windows.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

// The rule as DESIGN.md states it, one division per sample: a step's cell is
// floor((t - t0) / length + 1e-9); a cell change, a dropout or the end closes a window.
std::vector<Window> WindowsByTheRule(const std::vector<double>& t_s, const WindowOptions& options,
                                     double gap_threshold_s) {
  std::vector<Window> windows;
  const auto cell_of = [&](double t) {
    return static_cast<long long>(std::floor((t - t_s.front()) / options.length_s + 1e-9));
  };
  Window open;
  bool is_open = false;
  long long open_cell = 0;
  const auto close = [&] {
    if (!is_open) return;
    open.t_end_s = t_s[open.end_step];
    if (open.t_end_s - open.t_start_s >= options.min_fraction * options.length_s - 1e-12) {
      windows.push_back(open);
    }
    is_open = false;
  };
  for (std::size_t k = 0; k + 1 < t_s.size(); ++k) {
    if (t_s[k + 1] - t_s[k] > gap_threshold_s) {
      close();
      continue;
    }
    const long long cell = cell_of(t_s[k]);
    if (is_open && cell != open_cell) close();
    if (!is_open) {
      open = Window{};
      open.first_step = k;
      open.t_start_s = t_s[k];
      open_cell = cell;
      is_open = true;
    }
    open.end_step = k + 1;
  }
  close();
  return windows;
}

TEST(SegmentIntoWindows, CutsWhereTheRuleCutsEvenAtTheCellEdges) {
  // Samples on and a hair either side of the cell edges t0 + j * length, jittered timing,
  // a week's magnitudes, windows of 0.01-7 s, and times that step back: every window as
  // the rule with one division per sample gives it.
  std::mt19937_64 random(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double length_s : {0.01, 0.25, 1.0, 7.0}) {
    for (const double t0_s : {0.0, 123.456, 604000.0}) {
      std::vector<double> t_s = {t0_s};
      while (t_s.size() < 20000) {
        const double u = unit(random);
        double next = t_s.back() + length_s * (0.05 + 0.1 * unit(random));
        if (u < 0.2) {  // onto an edge, or the closest doubles around it
          const double edge = t0_s + std::ceil((next - t0_s) / length_s) * length_s;
          next = u < 0.07 ? edge : u < 0.14 ? std::nextafter(edge, 0.0) : std::nextafter(edge, 1e9);
        } else if (u < 0.21) {
          next = t_s.back() + 40.0 * length_s;  // a dropout
        } else if (u < 0.215) {
          next = t_s.back() - length_s;  // back in time: never from a reader, but a caller's
        }
        t_s.push_back(next);
      }
      WindowOptions options;
      options.length_s = length_s;
      const Segmentation segmentation = SegmentIntoWindows(t_s, options);
      const std::vector<Window> expected =
          WindowsByTheRule(t_s, options, options.gap_factor * segmentation.median_dt_s);
      ASSERT_EQ(segmentation.windows.size(), expected.size()) << length_s << " s, t0 " << t0_s;
      for (std::size_t w = 0; w < expected.size(); ++w) {
        ASSERT_EQ(segmentation.windows[w].first_step, expected[w].first_step) << w;
        ASSERT_EQ(segmentation.windows[w].end_step, expected[w].end_step) << w;
      }
    }
  }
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
