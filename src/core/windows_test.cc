#include "shankcal/windows.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/window_cutter.h"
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

TEST(SegmentIntoWindows, APhonesBurstIsNotADropout) {
  // 50 Hz, and every 40th sample 65 ms late with the two after it 1 ms apart (RealWorld's
  // shin phone): the samples are back on the clock two steps later, nothing lost.
  std::vector<double> t_s = RegularTimes(50.0, 2000);
  for (std::size_t k = 40; k + 2 < t_s.size(); k += 40) {
    t_s[k] = t_s[k - 1] + 0.065;
    t_s[k + 1] = t_s[k] + 0.001;
    t_s[k + 2] = t_s[k + 1] + 0.001;
  }
  const Segmentation segmentation = SegmentIntoWindows(t_s, {});
  EXPECT_EQ(segmentation.gap_count, 0u);
  EXPECT_EQ(segmentation.dropped_windows, 0u);
  ASSERT_EQ(segmentation.windows.size(), 40u);
  for (std::size_t w = 0; w + 1 < segmentation.windows.size(); ++w) {
    EXPECT_EQ(segmentation.windows[w + 1].first_step, segmentation.windows[w].end_step) << w;
  }
}

TEST(SegmentIntoWindows, AStepThatLosesSamplesIsADropout) {
  // The same 65 ms step with the clock regular after it loses two samples: a dropout,
  // however short. And a burst that catches up only after 8 steps is one too.
  std::vector<double> t_s = RegularTimes(50.0, 100);
  for (std::size_t k = 50; k < t_s.size(); ++k) t_s[k] += 0.045;
  EXPECT_EQ(SegmentIntoWindows(t_s, {}).gap_count, 1u);

  std::vector<double> slow_catch_up = RegularTimes(50.0, 100);
  slow_catch_up[50] = slow_catch_up[49] + 0.065;  // 45 ms late, caught up by 5 ms a step
  for (std::size_t k = 51; k < slow_catch_up.size(); ++k) {
    const double late_s = std::max(0.0, 0.045 - 0.005 * static_cast<double>(k - 50));
    slow_catch_up[k] += late_s;
  }
  // Over the 8 steps from it: 45 - 5 * 8 = 5 ms late, under an interval: a burst.
  EXPECT_EQ(SegmentIntoWindows(slow_catch_up, {}).gap_count, 0u);
  for (std::size_t k = 51; k < slow_catch_up.size(); ++k) {
    slow_catch_up[k] = RegularTimes(50.0, 100)[k] +
                       std::max(0.0, 0.045 - 0.002 * static_cast<double>(k - 50));
  }
  // 2 ms a step: still 29 ms (1.45 intervals) late after 8 steps: a dropout.
  EXPECT_EQ(SegmentIntoWindows(slow_catch_up, {}).gap_count, 1u);
}

TEST(SegmentIntoWindows, ALongStepAtTheEndIsADropout) {
  // No samples after it to catch up with.
  std::vector<double> t_s = RegularTimes(50.0, 100);
  t_s.push_back(t_s.back() + 0.065);
  EXPECT_EQ(SegmentIntoWindows(t_s, {}).gap_count, 1u);
}

// The rule as the README states it, one division per sample: a step's cell is
// floor((t - t0) / length + 1e-9); a cell change, a dropout or the end closes a window. A
// dropout: a step above the threshold after which the samples do not catch up, the 8
// steps from it losing more than one median interval.
std::vector<Window> WindowsByTheRule(const std::vector<double>& t_s, const WindowOptions& options,
                                     double median_dt_s) {
  const double gap_threshold_s = options.gap_factor * median_dt_s;
  const auto dropout = [&](std::size_t k) {
    if (!(t_s[k + 1] - t_s[k] > gap_threshold_s)) return false;
    const std::size_t last = std::min(k + 8, t_s.size() - 1);
    const double samples_lost = (t_s[last] - t_s[k]) / median_dt_s - static_cast<double>(last - k);
    return samples_lost > 1.0;
  };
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
    if (dropout(k)) {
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
        } else if (u < 0.205) {
          next = t_s.back() + 40.0 * length_s;  // a dropout
        } else if (u < 0.21) {
          // A late sample and two right after it: a burst, or a short dropout when the
          // steps after them are long ones.
          t_s.push_back(t_s.back() + 0.35 * length_s);
          t_s.push_back(t_s.back() + 0.001 * length_s);
          next = t_s.back() + 0.001 * length_s;
        } else if (u < 0.215) {
          next = t_s.back() - length_s;  // back in time: never from a reader, but a caller's
        }
        t_s.push_back(next);
      }
      WindowOptions options;
      options.length_s = length_s;
      const Segmentation segmentation = SegmentIntoWindows(t_s, options);
      const std::vector<Window> expected =
          WindowsByTheRule(t_s, options, segmentation.median_dt_s);
      ASSERT_EQ(segmentation.windows.size(), expected.size()) << length_s << " s, t0 " << t0_s;
      for (std::size_t w = 0; w < expected.size(); ++w) {
        ASSERT_EQ(segmentation.windows[w].first_step, expected[w].first_step) << w;
        ASSERT_EQ(segmentation.windows[w].end_step, expected[w].end_step) << w;
      }
    }
  }
}

TEST(WindowCutter, CutsPieceByPieceAsTheWholeIsCut) {
  // Times arriving in pieces of 1 to 60 samples (a burst's catch-up straddling a piece's
  // end, dropouts, cells split) give the windows of the whole.
  std::mt19937_64 random(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> t_s = {5.0};
  while (t_s.size() < 30000) {
    const double u = unit(random);
    if (u < 0.01) {
      t_s.push_back(t_s.back() + 0.065);  // late, then caught up
      t_s.push_back(t_s.back() + 0.001);
      t_s.push_back(t_s.back() + 0.001);
    } else if (u < 0.012) {
      t_s.push_back(t_s.back() + 0.07);  // a short dropout
    } else if (u < 0.013) {
      t_s.push_back(t_s.back() + 3.7);  // a long one
    } else {
      t_s.push_back(t_s.back() + 0.02 * (0.9 + 0.2 * unit(random)));
    }
  }
  const WindowOptions options;
  const Segmentation whole = SegmentIntoWindows(t_s, options);
  ASSERT_GT(whole.gap_count, 30u);
  Segmentation pieces;
  internal::WindowCutter cutter(options, whole.median_dt_s, t_s.front());
  std::vector<double> so_far;
  std::uniform_int_distribution<std::size_t> piece(1, 60);
  while (so_far.size() < t_s.size()) {
    const std::size_t take = std::min(piece(random), t_s.size() - so_far.size());
    so_far.insert(so_far.end(), t_s.begin() + static_cast<std::ptrdiff_t>(so_far.size()),
                  t_s.begin() + static_cast<std::ptrdiff_t>(so_far.size() + take));
    cutter.Cut(so_far, false, pieces);
    // Every window closed so far ends before the first step not yet decided.
    if (!pieces.windows.empty()) EXPECT_LE(pieces.windows.back().end_step, cutter.next_step());
  }
  cutter.Cut(so_far, true, pieces);
  EXPECT_EQ(pieces.gap_count, whole.gap_count);
  EXPECT_EQ(pieces.dropped_windows, whole.dropped_windows);
  ASSERT_EQ(pieces.windows.size(), whole.windows.size());
  for (std::size_t w = 0; w < whole.windows.size(); ++w) {
    ASSERT_EQ(pieces.windows[w].first_step, whole.windows[w].first_step) << w;
    ASSERT_EQ(pieces.windows[w].end_step, whole.windows[w].end_step) << w;
    ASSERT_EQ(pieces.windows[w].t_end_s, whole.windows[w].t_end_s) << w;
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
