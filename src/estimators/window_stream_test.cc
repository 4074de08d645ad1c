// Classifying a recording's windows from its rates block by block, keeping only the samples
// that the calibration reads again (src/estimators/window_stream.h): the same grid, roles,
// features and saturation as the whole recording gives, and the kept windows' samples as
// they were.
#include "estimators/window_stream.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "testing/float32_rates.h"

#include "shankcal/angles.h"
#include "testing/synthetic_swing.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

Recording TimesOf(const Recording& recording) {
  Recording times;
  times.t_s = recording.t_s;
  times.t_origin_ns = recording.t_origin_ns;
  times.source = recording.source;
  return times;
}

// The same results, digit for digit, window by window.
void ExpectTheSameGrid(const std::vector<GridWindowResult>& streamed,
                       const std::vector<GridWindowResult>& whole) {
  ASSERT_EQ(streamed.size(), whole.size());
  for (std::size_t w = 0; w < whole.size(); ++w) {
    EXPECT_EQ(streamed[w].grid_deg, whole[w].grid_deg) << "window " << w;
    EXPECT_EQ(streamed[w].stl_min_rad, whole[w].stl_min_rad) << "window " << w;
    EXPECT_EQ(streamed[w].stl_mean_rad, whole[w].stl_mean_rad) << "window " << w;
  }
}

std::vector<bool> StreamedSaturation(const Recording& recording, const Segmentation& segmentation) {
  SaturationStream stream;
  for (const auto& rate : recording.gyro_f32_rad_s) stream.Add(rate);
  return stream.SaturatedWindows(segmentation);
}

TEST(SaturationStream, FlagsTheWindowsThatTheWholeRecordingsSearchFlags) {
  testing::SwingOptions swing;
  swing.duration_s = 12.0;
  Recording recording =
      testing::WithFloat32Rates(testing::MakeSwingRecording(swing, testing::SeedFromTestName()));
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  EXPECT_EQ(StreamedSaturation(recording, segmentation),
            FindSaturatedWindows(recording, segmentation));
  float rail = 0.0f;
  for (const auto& g : recording.gyro_f32_rad_s) rail = std::max(rail, std::abs(g.z()));
  ASSERT_GE(rail, 4.0f);
  // Runs at z's rail: 3 samples inside a window, 2 (too short), 4 across the seam of two
  // windows, and 3 ending the recording; 5 equal samples on x, far below any rail.
  for (int k = 250; k < 253; ++k) recording.gyro_f32_rad_s[k].z() = rail;
  for (int k = 420; k < 422; ++k) recording.gyro_f32_rad_s[k].z() = -rail;
  for (int k = 698; k < 702; ++k) recording.gyro_f32_rad_s[k].z() = -rail;
  const int n = static_cast<int>(recording.size());
  for (int k = n - 3; k < n; ++k) recording.gyro_f32_rad_s[k].z() = rail;
  for (int k = 900; k < 905; ++k) recording.gyro_f32_rad_s[k].x() = 0.5f;
  const std::vector<bool> whole = FindSaturatedWindows(recording, segmentation);
  EXPECT_EQ(std::count(whole.begin(), whole.end(), true), 4);  // 2, 6 and 7, the last
  EXPECT_EQ(StreamedSaturation(recording, segmentation), whole);
}

// Five bouts of 30 s of swinging, each followed by 60 s of standing with a bias and gyro
// noise, a 3 s dropout after the third bout, and fidgeting (neither rest nor swing) in
// the fourth pause: all the roles, and a gap.
Recording BoutsAndPauses(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.2 * kDegToRad);
  const Eigen::Vector3d bias(0.5 * kDegToRad, -0.3 * kDegToRad, 0.1 * kDegToRad);
  Recording recording;
  double t0_s = 0.0;
  for (int bout = 0; bout < 5; ++bout) {
    testing::SwingOptions swing;
    swing.duration_s = 30.0;
    swing.offset_deg = 10.0 + 2.0 * bout;
    swing.bias_rad_s = bias;
    const Recording walk = testing::MakeSwingRecording(swing, seed + 1 + bout);
    for (std::size_t k = 0; k < walk.size(); ++k) {
      recording.t_s.push_back(t0_s + walk.t_s[k]);
      recording.gyro_rad_s.push_back(walk.gyro_rad_s[k]);
    }
    t0_s += 30.0 + (bout == 2 ? 3.0 : 0.0);
    for (int k = 0; k < 6000; ++k) {
      const double t_s = t0_s + 0.01 * k;
      Eigen::Vector3d rate = bias + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      if (bout == 3 && k < 1500) rate += Eigen::Vector3d(0.4, 0.3, 0.2) * std::sin(3.0 * t_s);
      recording.t_s.push_back(t_s);
      recording.gyro_rad_s.push_back(rate);
    }
    t0_s += 60.0;
  }
  return testing::WithFloat32Rates(recording);
}

// The rates fed in blocks of 1 to 3000 samples.
ReducedRecording StreamInRandomBlocks(const Recording& recording, const Segmentation& segmentation,
                                      const CalibrationOptions& options, std::uint64_t seed) {
  GridOptions grid_options;
  grid_options.threads = options.threads;
  WindowStream stream(TimesOf(recording), segmentation, grid_options, options);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> block_size(1, 3000);
  std::size_t k = 0;
  while (k < recording.size()) {
    const std::size_t end = std::min(recording.size(), k + block_size(rng));
    stream.Add({recording.gyro_f32_rad_s.begin() + static_cast<std::ptrdiff_t>(k),
                recording.gyro_f32_rad_s.begin() + static_cast<std::ptrdiff_t>(end)});
    k = end;
  }
  return *stream.Finish();
}

TEST(WindowStream, ClassifiesAsTheWholeRecordingAndKeepsOnlyTheSamplesReadAgain) {
  const std::uint64_t seed = testing::SeedFromTestName();
  const Recording whole = BoutsAndPauses(seed);
  const Segmentation segmentation = SegmentIntoWindows(whole.t_s, {});
  CalibrationOptions options;
  options.threads = 2;
  const std::vector<GridWindowResult> grid = RunGridSearch(whole, segmentation, {});
  const WindowClasses classes = ClassifyWindows(whole, segmentation, grid, options);
  const ReducedRecording reduced = StreamInRandomBlocks(whole, segmentation, options, seed);

  ExpectTheSameGrid(reduced.grid, grid);
  ASSERT_EQ(reduced.segmentation.windows.size(), segmentation.windows.size());
  EXPECT_EQ(classes.roles, reduced.classes.roles);
  EXPECT_EQ(classes.informative, reduced.classes.informative);
  EXPECT_EQ(classes.rest, reduced.classes.rest);
  EXPECT_EQ(classes.saturated_count, reduced.classes.saturated_count);
  EXPECT_EQ(classes.rest_noise_rad_s, reduced.classes.rest_noise_rad_s);
  std::size_t kept_windows = 0;
  for (std::size_t w = 0; w < grid.size(); ++w) {
    EXPECT_EQ(reduced.classes.features[w].mean_rate_rad_s, classes.features[w].mean_rate_rad_s);
    EXPECT_EQ(reduced.classes.features[w].axis_spread_rad_s, classes.features[w].axis_spread_rad_s);
    EXPECT_EQ(reduced.classes.features[w].steps, classes.features[w].steps);
    const Window& before = segmentation.windows[w];
    const Window& after = reduced.segmentation.windows[w];
    EXPECT_EQ(after.t_start_s, before.t_start_s);
    EXPECT_EQ(after.t_end_s, before.t_end_s);
    if (!MayInform(classes.features[w], grid[w], options)) {
      EXPECT_EQ(after.step_count(), 0u) << "window " << w;  // its samples are gone
      continue;
    }
    ++kept_windows;
    ASSERT_EQ(after.step_count(), before.step_count()) << "window " << w;
    for (std::size_t i = 0; i <= before.step_count(); ++i) {
      ASSERT_EQ(reduced.recording.t_s[after.first_step + i], whole.t_s[before.first_step + i]);
      ASSERT_EQ(reduced.recording.gyro_f32_rad_s[after.first_step + i],
                whole.gyro_f32_rad_s[before.first_step + i]);
    }
  }
  EXPECT_EQ(kept_windows, classes.informative.size() + classes.saturated_count);
  // Two thirds of the recording is pauses: less than half its samples are kept.
  EXPECT_GE(kept_windows, 140u);
  EXPECT_GE(classes.rest.size(), 200u);
  EXPECT_EQ(segmentation.gap_count, 1u);
  EXPECT_GE(std::count(classes.roles.begin(), classes.roles.end(), WindowRole::kUninformative), 10);
  EXPECT_LT(reduced.recording.size(), whole.size() / 2);
  EXPECT_EQ(reduced.recording.size(), reduced.recording.gyro_f32_rad_s.size());

  // The swing's walking blocks, with their samples.
  std::vector<SampleRange> walking;
  for (const SampleRange& block : SwingBlocks(whole.t_s)) {
    if (IsSwingBlock(whole, block)) walking.push_back(block);
  }
  ASSERT_EQ(reduced.swing_blocks.size(), walking.size());
  ASSERT_FALSE(walking.empty());
  for (std::size_t b = 0; b < walking.size(); ++b) {
    const SampleRange& block = reduced.swing_blocks[b];
    ASSERT_EQ(block.end - block.begin, walking[b].end - walking[b].begin);
    for (std::size_t i = 0; i < block.end - block.begin; ++i) {
      ASSERT_EQ(reduced.recording.gyro_f32_rad_s[block.begin + i],
                whole.gyro_f32_rad_s[walking[b].begin + i]);
    }
  }
}

TEST(WindowStream, ForTheGridKeepsNoSampleAndSumsTheSwingAboutZAsTheWholeRecording) {
  const std::uint64_t seed = testing::SeedFromTestName();
  Recording whole = BoutsAndPauses(seed);
  // z turned to the subject's left, as a wrong --axes would (grid's half-turn warning).
  for (auto& rate : whole.gyro_f32_rad_s) rate = Eigen::Vector3f(-rate.x(), rate.y(), -rate.z());
  const Segmentation segmentation = SegmentIntoWindows(whole.t_s, {});
  WindowStreamOptions for_grid;
  for_grid.keep_samples = false;
  for_grid.swing_about_z = true;
  WindowStream stream(TimesOf(whole), segmentation, {}, {}, for_grid);
  for (std::size_t k = 0; k < whole.size(); k += 777) {
    const auto begin = whole.gyro_f32_rad_s.begin() + static_cast<std::ptrdiff_t>(k);
    const std::size_t count = std::min<std::size_t>(777, whole.size() - k);
    stream.Add({begin, begin + static_cast<std::ptrdiff_t>(count)});
  }
  const ReducedRecording reduced = *stream.Finish();
  EXPECT_EQ(reduced.recording.size(), 0u);
  EXPECT_TRUE(reduced.swing_blocks.empty());
  const double skewness = SwingSkewnessAboutZ(whole);
  EXPECT_LT(skewness, -0.3);
  EXPECT_EQ(reduced.swing_skewness_about_z, skewness);
  ExpectTheSameGrid(reduced.grid, RunGridSearch(whole, segmentation, {}));
}

TEST(WindowStream, RefusesMoreOrFewerRatesThanTimes) {
  testing::SwingOptions swing;
  swing.duration_s = 5.0;
  const Recording whole =
      testing::WithFloat32Rates(testing::MakeSwingRecording(swing, testing::SeedFromTestName()));
  const Segmentation segmentation = SegmentIntoWindows(whole.t_s, {});
  WindowStream short_of_rates(TimesOf(whole), segmentation, {}, {});
  short_of_rates.Add({whole.gyro_f32_rad_s.begin(), whole.gyro_f32_rad_s.end() - 1});
  EXPECT_THROW(short_of_rates.Finish(), std::logic_error);
  WindowStream too_many(TimesOf(whole), segmentation, {}, {});
  too_many.Add(whole.gyro_f32_rad_s);
  EXPECT_THROW(too_many.Add({Eigen::Vector3f::Zero()}), std::logic_error);
}

// The samples, times and rates together, fed in blocks of 1 to 3000 (the first
// `first_block` long, whose median step cuts the windows as they arrive).
std::optional<ReducedRecording> StreamTimesAndRates(const Recording& recording,
                                                    const CalibrationOptions& options,
                                                    std::size_t first_block, std::uint64_t seed) {
  GridOptions grid_options;
  grid_options.threads = options.threads;
  WindowStream stream(recording.size() / 2, grid_options, options);  // short: it grows
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> block_size(1, 3000);
  std::size_t k = 0;
  while (k < recording.size()) {
    const std::size_t end =
        std::min(recording.size(), k + (k == 0 ? first_block : block_size(rng)));
    Recording block;
    block.t_origin_ns = recording.t_origin_ns;
    block.source = recording.source;
    const auto from = static_cast<std::ptrdiff_t>(k), to = static_cast<std::ptrdiff_t>(end);
    block.t_s.assign(recording.t_s.begin() + from, recording.t_s.begin() + to);
    block.gyro_f32_rad_s.assign(recording.gyro_f32_rad_s.begin() + from,
                                recording.gyro_f32_rad_s.begin() + to);
    stream.AddBlock(block);
    k = end;
  }
  EXPECT_EQ(stream.times(), recording.t_s);
  return stream.Finish();
}

TEST(WindowStream, WithTheTimesInItsBlocksGivesWhatTheTimesFirstGive) {
  const std::uint64_t seed = testing::SeedFromTestName();
  for (const bool ending_in_a_bout : {false, true}) {
    SCOPED_TRACE(ending_in_a_bout ? "ending in a bout" : "ending in a pause");
    Recording whole = BoutsAndPauses(seed);
    if (ending_in_a_bout) {  // its last window kept, to its last sample
      whole.t_s.resize(whole.size() - 6000);
      whole.gyro_f32_rad_s.resize(whole.size());
    }
    const Segmentation segmentation = SegmentIntoWindows(whole.t_s, {});
    CalibrationOptions options;
    options.threads = 2;
    const ReducedRecording first = StreamInRandomBlocks(whole, segmentation, options, seed);
    const std::optional<ReducedRecording> together =
        StreamTimesAndRates(whole, options, 2000, seed + 1);
    ASSERT_TRUE(together.has_value());
    ExpectTheSameGrid(together->grid, first.grid);
    EXPECT_EQ(together->segmentation.median_dt_s, segmentation.median_dt_s);
    EXPECT_EQ(together->segmentation.gap_count, 1u);
    EXPECT_EQ(together->segmentation.dropped_windows, first.segmentation.dropped_windows);
    ASSERT_EQ(together->segmentation.windows.size(), first.segmentation.windows.size());
    for (std::size_t w = 0; w < first.segmentation.windows.size(); ++w) {
      EXPECT_EQ(together->segmentation.windows[w].first_step,
                first.segmentation.windows[w].first_step);
      EXPECT_EQ(together->segmentation.windows[w].end_step, first.segmentation.windows[w].end_step);
      EXPECT_EQ(together->segmentation.windows[w].t_end_s, first.segmentation.windows[w].t_end_s);
    }
    EXPECT_EQ(together->classes.roles, first.classes.roles);
    EXPECT_EQ(together->classes.rest, first.classes.rest);
    EXPECT_EQ(together->classes.rest_noise_rad_s, first.classes.rest_noise_rad_s);
    EXPECT_EQ(together->recording.t_s, first.recording.t_s);
    EXPECT_EQ(together->recording.gyro_f32_rad_s, first.recording.gyro_f32_rad_s);
    ASSERT_EQ(together->swing_blocks.size(), first.swing_blocks.size());
    for (std::size_t b = 0; b < first.swing_blocks.size(); ++b) {
      EXPECT_EQ(together->swing_blocks[b].begin, first.swing_blocks[b].begin);
      EXPECT_EQ(together->swing_blocks[b].end, first.swing_blocks[b].end);
    }
    EXPECT_EQ(together->identity.samples, whole.size());
    EXPECT_EQ(together->identity.t_first_s, whole.t_s.front());
    EXPECT_EQ(together->identity.t_last_s, whole.t_s.back());
    EXPECT_EQ(first.identity.samples, whole.size());
    if (ending_in_a_bout) {
      const Window& last = first.segmentation.windows.back();
      EXPECT_EQ(last.end_step + 1, first.recording.size());  // kept to the last sample
    }
  }
}

TEST(WindowStream, WithTheTimesInItsBlocksSaysWhenTheFirstBlocksMedianCutOtherwise) {
  // 100 Hz for the first block, then 50 Hz with steps of 50 ms now and then: long steps
  // (and dropouts) under the first block's 10 ms median, not under the whole's 20 ms.
  testing::SwingOptions swing;
  swing.duration_s = 20.0;
  Recording whole =
      testing::WithFloat32Rates(testing::MakeSwingRecording(swing, testing::SeedFromTestName()));
  std::vector<double> t_s;
  double t = 0.0;
  for (std::size_t k = 0; k < whole.size(); ++k) {
    t_s.push_back(t);
    t += k < 300 ? 0.01 : (k % 50 == 0 ? 0.05 : 0.02);
  }
  whole.t_s = t_s;
  CalibrationOptions options;
  EXPECT_FALSE(StreamTimesAndRates(whole, options, 300, 1).has_value());
  // Cut from a first block that holds the 50 Hz part too, it agrees.
  EXPECT_TRUE(StreamTimesAndRates(whole, options, whole.size(), 1).has_value());
  // The other way: 50 Hz first, then 100 Hz with steps of 35 ms, dropouts only under the
  // whole's smaller median.
  t = 0.0;
  for (std::size_t k = 0; k < whole.size(); ++k) {
    whole.t_s[k] = t;
    t += k < 300 ? 0.02 : (k % 50 == 0 ? 0.035 : 0.01);
  }
  EXPECT_FALSE(StreamTimesAndRates(whole, options, 300, 1).has_value());
  EXPECT_TRUE(StreamTimesAndRates(whole, options, whole.size(), 1).has_value());
}

TEST(WindowStream, WithTheTimesInItsBlocksRefusesTimesThatGoBack) {
  WindowStream stream(10, {}, {});
  Recording block;
  block.t_s = {0.0, 0.01};
  block.gyro_f32_rad_s = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  stream.AddBlock(block);
  EXPECT_THROW(stream.AddBlock(block), std::logic_error);
  block.gyro_f32_rad_s.pop_back();
  EXPECT_THROW(stream.AddBlock(block), std::logic_error);
}

}  // namespace
}  // namespace shankcal::internal
