// The calibration of a recording reduced to the samples it reads again
// (calibration/classified_calibration.h, estimators/window_stream.h), as `calibrate
// --low-memory` runs it: every number is the one that the whole recording gives.
#include "calibration/classified_calibration.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "testing/float32_rates.h"

#include "estimators/window_stream.h"
#include "shankcal/grid_search.h"
#include "shankcal/simulator.h"
#include "testing/simulated_days.h"

namespace shankcal {
namespace {

// Calibrate(whole) and the reduced recording's calibration, side by side.
struct BothWays {
  CalibrationResult whole, reduced;
  std::size_t whole_samples = 0, reduced_samples = 0;
};

BothWays CalibrateBothWays(const Recording& recording, const CalibrationOptions& options) {
  const Recording whole = testing::WithFloat32Rates(recording);
  const Segmentation segmentation = SegmentIntoWindows(whole.t_s, options.windows);
  GridOptions grid_options;
  grid_options.threads = options.threads;
  BothWays out;
  out.whole = Calibrate(whole, segmentation, RunGridSearch(whole, segmentation, grid_options),
                        options);
  Recording times;
  times.t_s = whole.t_s;
  internal::WindowStream stream(std::move(times), segmentation, grid_options, options);
  // In blocks of 7000 samples, as a file's blocks would come.
  for (std::size_t k = 0; k < whole.size(); k += 7000) {
    const auto begin = whole.gyro_f32_rad_s.begin() + static_cast<std::ptrdiff_t>(k);
    const std::size_t count = std::min<std::size_t>(7000, whole.size() - k);
    stream.Add({begin, begin + static_cast<std::ptrdiff_t>(count)});
  }
  const internal::ReducedRecording reduced = *stream.Finish();
  out.reduced = internal::CalibrateClassified(reduced.recording, reduced.segmentation,
                                              reduced.grid, reduced.classes,
                                              &reduced.swing_blocks, options);
  out.whole_samples = whole.size();
  out.reduced_samples = reduced.recording.size();
  return out;
}

void ExpectTheSame(const CalibrationResult& a, const CalibrationResult& b) {
  ASSERT_EQ(a.offset_observable, b.offset_observable);
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    ASSERT_EQ(a.windows[w].offset_deg, b.windows[w].offset_deg) << "window " << w;
    ASSERT_EQ(a.windows[w].sigma_deg, b.windows[w].sigma_deg) << "window " << w;
    ASSERT_EQ(a.windows[w].weight, b.windows[w].weight) << "window " << w;
    ASSERT_EQ(a.windows[w].role, b.windows[w].role) << "window " << w;
    ASSERT_EQ(a.windows[w].bias_rad_s, b.windows[w].bias_rad_s) << "window " << w;
  }
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t s = 0; s < a.steps.size(); ++s) {
    EXPECT_EQ(a.steps[s].size_deg, b.steps[s].size_deg);
    EXPECT_EQ(a.steps[s].sigma_deg, b.steps[s].sigma_deg);
    EXPECT_EQ(a.steps[s].t_s, b.steps[s].t_s);
  }
  EXPECT_EQ(a.bias_mean_rad_s, b.bias_mean_rad_s);
  EXPECT_EQ(a.bias_sigma_rad_s, b.bias_sigma_rad_s);
  EXPECT_EQ(a.bias_source, b.bias_source);
  EXPECT_EQ(a.rest_windows, b.rest_windows);
  EXPECT_EQ(a.informative_windows, b.informative_windows);
  EXPECT_EQ(a.used_windows, b.used_windows);
  EXPECT_EQ(a.solver.ceres_iterations, b.solver.ceres_iterations);
  EXPECT_EQ(a.tilt.tilt_deg, b.tilt.tilt_deg);
  EXPECT_EQ(a.leg_frame.swing_skewness, b.leg_frame.swing_skewness);
  EXPECT_EQ(a.leg_frame.walking_blocks, b.leg_frame.walking_blocks);
  EXPECT_EQ(a.leg_frame.z_sign, b.leg_frame.z_sign);
}

TEST(CalibrateClassified, OnlyTheSamplesReadAgainGiveTheWholeRecordingsCalibration) {
  CalibrationOptions options;
  options.threads = 2;
  const BothWays both =
      CalibrateBothWays(testing::SimulateHalfHourDay(20261217).recording, options);
  ExpectTheSame(both.whole, both.reduced);
  EXPECT_GT(both.whole.leg_frame.walking_blocks, 10);
  EXPECT_LT(both.reduced_samples, both.whole_samples);
}

TEST(CalibrateClassified, FindsTheSameReseatStepWithTheTiltEstimated) {
  GaitScenario scenario;
  scenario.offset_initial_deg = 5.0;
  scenario.reseat_steps = 1;
  scenario.reseat_step_deg = 6.0;
  ActivityBout walk, rest;
  walk.activity = Activity::kWalk;
  walk.duration_s = 300.0;
  rest.activity = Activity::kRest;
  rest.duration_s = 60.0;
  scenario.bouts = {rest, walk, rest, walk};
  CalibrationOptions options;
  options.threads = 2;
  options.estimate_tilt = true;
  const BothWays both = CalibrateBothWays(SimulateGait(scenario, 17).recording, options);
  ASSERT_EQ(both.whole.steps.size(), 1u);
  ExpectTheSame(both.whole, both.reduced);
}

}  // namespace
}  // namespace shankcal
