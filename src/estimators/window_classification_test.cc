// Window roles on synthetic recordings whose roles are known
// (src/estimators/window_classification.h).
#include "estimators/window_classification.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "shankcal/grid_search.h"
#include "testing/synthetic_swing.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// 20 s of swinging, then 20 s of standing still with a 0.5 deg/s bias and gyro noise.
Recording SwingThenRest(std::uint64_t seed) {
  testing::SwingOptions swing;
  swing.duration_s = 20.0;
  Recording recording = testing::MakeSwingRecording(swing, seed);
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> noise(0.0, 0.2 * kDegToRad);
  const Eigen::Vector3d bias(0.5 * kDegToRad, -0.3 * kDegToRad, 0.1 * kDegToRad);
  for (int k = 0; k < 2000; ++k) {
    recording.t_s.push_back(20.0 + 0.01 * k);
    recording.gyro_rad_s.push_back(bias + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return recording;
}

TEST(ClassifyWindows, SwingingIsInformativeAndStandingStillIsRest) {
  const Recording recording = SwingThenRest(testing::SeedFromTestName());
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  const auto grid = RunGridSearch(recording, segmentation);
  const WindowClasses classes = ClassifyWindows(recording, segmentation, grid, {});
  ASSERT_EQ(classes.roles.size(), segmentation.windows.size());
  for (std::size_t w = 0; w < segmentation.windows.size(); ++w) {
    const double t = segmentation.windows[w].t_center_s();
    if (t < 19.0) EXPECT_EQ(classes.roles[w], WindowRole::kInformative) << "t = " << t;
    if (t > 21.0) EXPECT_EQ(classes.roles[w], WindowRole::kRest) << "t = " << t;
  }
  EXPECT_GE(classes.rest.size(), 18u);
  EXPECT_GE(classes.informative.size(), 18u);
  // The rest noise is the per-axis white noise of the still stretch.
  EXPECT_NEAR(classes.rest_noise_rad_s, 0.2 * kDegToRad, 0.03 * kDegToRad);
  // A rest window's mean rate is the bias.
  const WindowFeature& still = classes.features[classes.rest.back()];
  EXPECT_NEAR(still.mean_rate_rad_s.x(), 0.5 * kDegToRad, 0.05 * kDegToRad);
}

// Standing sway turns the shank about one axis: 1.7 deg/s rms about y, 0.3 on x and z, is
// 1.77 deg/s over the three axes (inside the 3-axis bound of 2) but not rest, since its
// mean is the bias only when the shank does not turn. The same spread shared by all three
// axes (1.0 each, 1.73 over three) is rest.
TEST(IsRestFeature, SwayAboutOneAxisIsNotRestWhereTheSameSpreadOverThreeIs) {
  const CalibrationOptions options;
  WindowFeature sway;
  sway.axis_spread_rad_s = Eigen::Vector3d(0.3, 1.7, 0.3) * kDegToRad;
  ASSERT_LT(sway.spread_rad_s(), options.rest_spread_max_deg_s * kDegToRad);
  EXPECT_FALSE(IsRestFeature(sway, options));

  WindowFeature noise;
  noise.axis_spread_rad_s = Eigen::Vector3d(1.0, 1.0, 1.0) * kDegToRad;
  EXPECT_TRUE(IsRestFeature(noise, options));

  // Each bound holds alone: 1.4 on every axis is 2.42 over three.
  WindowFeature broad;
  broad.axis_spread_rad_s = Eigen::Vector3d(1.4, 1.4, 1.4) * kDegToRad;
  EXPECT_FALSE(IsRestFeature(broad, options));
}

// The feature's per-axis spreads are those of the samples.
TEST(ComputeWindowFeature, PerAxisSpreadsAreEachAxisRmsDeviation) {
  Recording recording;
  for (int k = 0; k <= 100; ++k) {
    recording.t_s.push_back(0.01 * k);
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    recording.gyro_rad_s.emplace_back(0.1 + 0.02 * sign, -0.2, 0.3 + 0.05 * sign);
  }
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  ASSERT_GE(segmentation.windows.size(), 1u);
  const WindowFeature f = ComputeWindowFeature(recording, segmentation.windows[0]);
  EXPECT_NEAR(f.axis_spread_rad_s.x(), 0.02, 1e-9);
  EXPECT_NEAR(f.axis_spread_rad_s.y(), 0.0, 1e-9);
  EXPECT_NEAR(f.axis_spread_rad_s.z(), 0.05, 1e-9);
}

TEST(FindSaturatedWindows, FlagsAWindowWhoseAxisHoldsItsRail) {
  testing::SwingOptions swing;
  swing.duration_s = 10.0;
  Recording recording = testing::MakeSwingRecording(swing, testing::SeedFromTestName());
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  const std::vector<bool> clean = FindSaturatedWindows(recording, segmentation);
  EXPECT_EQ(std::count(clean.begin(), clean.end(), true), 0);
  // Clip the z axis at its largest magnitude for three samples in the sixth second.
  double rail = 0.0;
  for (const auto& g : recording.gyro_rad_s) rail = std::max(rail, std::abs(g.z()));
  ASSERT_GE(rail, 4.0);
  for (int k = 550; k < 553; ++k) recording.gyro_rad_s[k].z() = rail;
  const std::vector<bool> saturated = FindSaturatedWindows(recording, segmentation);
  for (std::size_t w = 0; w < segmentation.windows.size(); ++w) {
    const bool holds = segmentation.windows[w].first_step <= 550 &&
                       550 < segmentation.windows[w].end_step;
    EXPECT_EQ(saturated[w], holds) << "window " << w;
  }
  // The same rates stored as float32 (as `calibrate` reads them) give the same windows.
  Recording float32 = recording;
  for (const auto& g : recording.gyro_rad_s) float32.gyro_f32_rad_s.push_back(g.cast<float>());
  float32.gyro_rad_s.clear();
  EXPECT_EQ(FindSaturatedWindows(float32, segmentation), saturated);
  // And on the threads.
  for (int threads : {2, 3}) {
    EXPECT_EQ(FindSaturatedWindows(recording, segmentation, threads), saturated);
    EXPECT_EQ(FindSaturatedWindows(float32, segmentation, threads), saturated);
  }
}

}  // namespace
}  // namespace shankcal::internal
