#include "shankcal/angles.h"
#include "shankcal/grid_search.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "shankcal/stl.h"
#include "testing/synthetic_swing.h"

namespace shankcal {
namespace {


// The paper's sweep written the slow, obvious way, with the attitude-tracking STL.
int ReferenceSweepDeg(const Recording& recording, const Window& window) {
  int best_deg = 0;
  double best_stl = INFINITY;
  for (int a = -89; a <= 90; ++a) {
    const double stl = WindowStlByAttitudeTrackingRad(recording, window, a * kPi / 180.0);
    if (stl < best_stl) {
      best_stl = stl;
      best_deg = a;
    }
  }
  return best_deg;
}

double WrappedDifferenceDeg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 180.0);
  if (d > 90.0) d -= 180.0;
  if (d <= -90.0) d += 180.0;
  return d;
}

TEST(SweepAngles, AreTheExactOneDegreeStepsOverTheHalfOpenRange) {
  const std::vector<int> angles = SweepAnglesDeg(1);
  ASSERT_EQ(angles.size(), 180u);
  EXPECT_EQ(angles.front(), -89);
  EXPECT_EQ(angles.back(), 90);
  for (std::size_t i = 1; i < angles.size(); ++i) EXPECT_EQ(angles[i] - angles[i - 1], 1);
  EXPECT_EQ(SweepAnglesDeg(5).size(), 36u);
  EXPECT_THROW(GridOptions{7}.Validate(), UsageError);
}

TEST(GridSearch, FindsTheExactIntegerOffsetOfACleanSwing) {
  for (int offset_deg : {-89, -40, 0, 12, 57, 90}) {
    testing::SwingOptions options;
    options.duration_s = 3.0;
    options.offset_deg = offset_deg;
    options.off_axis_rad_s = 0.0;
    options.noise_rad_s = 0.0;
    const Recording recording = testing::MakeSwingRecording(options, 4);
    const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
    const std::vector<GridWindowResult> results = RunGridSearch(recording, segmentation);
    ASSERT_EQ(results.size(), segmentation.windows.size());
    for (const GridWindowResult& result : results) {
      EXPECT_EQ(result.grid_deg, offset_deg);
      EXPECT_NEAR(result.stl_min_rad, 0.0, 1e-7);
      EXPECT_GT(result.stl_mean_rad, 0.5);
    }
  }
  // -90 and 90 are the same axis; the sweep reports 90.
  testing::SwingOptions options;
  options.duration_s = 2.0;
  options.offset_deg = -90.0;
  options.off_axis_rad_s = 0.0;
  options.noise_rad_s = 0.0;
  const Recording recording = testing::MakeSwingRecording(options, 4);
  for (const auto& result : RunGridSearch(recording, SegmentIntoWindows(recording.t_s, {}))) {
    EXPECT_EQ(result.grid_deg, 90);
  }
}

TEST(GridSearch, RecoversAConstantOffsetOnSteadyWalkingIn95PercentOfWindows) {
  // Steady straight walking: small off-axis motion (3 deg/s) and sensor noise.
  testing::SwingOptions options;
  options.duration_s = 300.0;
  options.offset_deg = 12.3;
  options.off_axis_rad_s = 0.05;
  const Recording recording = testing::MakeSwingRecording(options, 5);
  const std::vector<GridWindowResult> results =
      RunGridSearch(recording, SegmentIntoWindows(recording.t_s, {}));
  std::size_t within_one_deg = 0;
  for (const auto& result : results) {
    if (std::abs(WrappedDifferenceDeg(result.grid_deg, options.offset_deg)) <= 1.0) {
      ++within_one_deg;
    }
  }
  EXPECT_GE(static_cast<double>(within_one_deg), 0.95 * static_cast<double>(results.size()));
}

TEST(GridSearch, IsUnbiasedUnderStrongOffAxisMotion) {
  // 23 deg/s of random-phase ab/adduction and axial rotation scatter the windows by
  // degrees, but do not move their median.
  testing::SwingOptions options;
  options.duration_s = 300.0;
  options.offset_deg = -7.6;
  options.off_axis_rad_s = 0.4;
  const Recording recording = testing::MakeSwingRecording(options, 12);
  std::vector<double> errors_deg;
  for (const auto& result : RunGridSearch(recording, SegmentIntoWindows(recording.t_s, {}))) {
    errors_deg.push_back(WrappedDifferenceDeg(result.grid_deg, options.offset_deg));
  }
  std::nth_element(errors_deg.begin(), errors_deg.begin() + errors_deg.size() / 2,
                   errors_deg.end());
  EXPECT_LT(std::abs(errors_deg[errors_deg.size() / 2]), 0.75);
}

TEST(GridSearch, AgreesWithTheAttitudeTrackingSweepWindowByWindow) {
  testing::SwingOptions options;
  options.duration_s = 40.0;
  options.offset_deg = -33.0;
  options.off_axis_rad_s = 1.0;  // hard: lots of off-axis motion
  const Recording recording = testing::MakeSwingRecording(options, 6);
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  const std::vector<GridWindowResult> results = RunGridSearch(recording, segmentation);
  for (std::size_t w = 0; w < results.size(); ++w) {
    EXPECT_EQ(results[w].grid_deg, ReferenceSweepDeg(recording, segmentation.windows[w]))
        << "window " << w;
  }
}

TEST(GridSearch, RemovesTheGivenBias) {
  testing::SwingOptions options;
  options.duration_s = 5.0;
  options.off_axis_rad_s = 0.0;
  options.noise_rad_s = 0.0;
  options.offset_deg = 20.0;
  options.bias_rad_s = Eigen::Vector3d(0.05, 0.0, -0.04);
  const Recording recording = testing::MakeSwingRecording(options, 8);
  GridOptions grid_options;
  grid_options.bias_rad_s = options.bias_rad_s;
  for (const auto& result :
       RunGridSearch(recording, SegmentIntoWindows(recording.t_s, {}), grid_options)) {
    EXPECT_EQ(result.grid_deg, 20);
    EXPECT_NEAR(result.stl_min_rad, 0.0, 1e-7);
  }
}

TEST(GridSearch, ResultDoesNotDependOnTheThreadCount) {
  testing::SwingOptions options;
  options.duration_s = 30.0;
  const Recording recording = testing::MakeSwingRecording(options, 9);
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  GridOptions one_thread, two_threads;
  two_threads.threads = 2;
  const auto a = RunGridSearch(recording, segmentation, one_thread);
  const auto b = RunGridSearch(recording, segmentation, two_threads);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t w = 0; w < a.size(); ++w) {
    EXPECT_EQ(a[w].grid_deg, b[w].grid_deg);
    EXPECT_EQ(a[w].stl_min_rad, b[w].stl_min_rad);
    EXPECT_EQ(a[w].stl_mean_rad, b[w].stl_mean_rad);
  }
}

TEST(GridRecording, IsTheGridOverTheRecordingsWindows) {
  testing::SwingOptions options;
  options.duration_s = 20.0;
  const Recording recording = testing::MakeSwingRecording(options, 10);
  WindowOptions windows;
  windows.length_s = 2.0;
  GridOptions grid;
  grid.step_deg = 2;
  const RecordingGrid gridded = GridRecording("rec.csv", recording, windows, grid);
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, windows);
  ASSERT_EQ(gridded.segmentation.windows.size(), segmentation.windows.size());
  const auto expected = RunGridSearch(recording, segmentation, grid);
  ASSERT_EQ(gridded.grid.size(), expected.size());
  for (std::size_t w = 0; w < expected.size(); ++w) {
    EXPECT_EQ(gridded.grid[w].grid_deg, expected[w].grid_deg);
    EXPECT_EQ(gridded.grid[w].stl_min_rad, expected[w].stl_min_rad);
  }
}

TEST(GridRecording, ARecordingShorterThanAWindowIsBadInputNamingItsSource) {
  testing::SwingOptions options;
  options.duration_s = 0.5;
  const Recording recording = testing::MakeSwingRecording(options, 11);
  try {
    GridRecording("rec.csv", recording, {});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rec.csv: too short: ", 0), 0u) << e.what();
  }
  GridOptions bad;
  bad.step_deg = 7;  // does not divide 180
  EXPECT_THROW(GridRecording("rec.csv", recording, {}, bad), UsageError);
}

TEST(WindowStlCurve, HasItsMinimumAtTheGridAngle) {
  testing::SwingOptions options;
  options.duration_s = 2.0;
  const Recording recording = testing::MakeSwingRecording(options, 10);
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  const std::vector<double> curve = WindowStlCurveRad(recording, segmentation.windows[0]);
  const auto result = RunGridSearch(recording, segmentation)[0];
  const std::vector<int> angles = SweepAnglesDeg(1);
  const auto best = std::min_element(curve.begin(), curve.end()) - curve.begin();
  EXPECT_EQ(angles[static_cast<std::size_t>(best)], result.grid_deg);
}

}  // namespace
}  // namespace shankcal
