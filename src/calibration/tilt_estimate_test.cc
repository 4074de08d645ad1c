// The band's tilt on synthetic truth (issue 12, item 8): a simulated recording whose
// sensor sits tilted by 8 degrees about its x (its samples turned by R_x(-8 deg), so that
// the flexion axis is u(theta, 8 deg), shankcal/leg_frame.h).
#include <cmath>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "shankcal/angles.h"
#include "shankcal/calibration.h"
#include "shankcal/simulator.h"
#include "testing/simulated_days.h"

namespace shankcal {
namespace {

constexpr double kTiltDeg = 8.0;

// Half an hour of daily life with a 5-degree drift (as calibration_test.cc's, another seed;
// not also named HalfHourDay: scripts/sanitize.sh's unity build compiles both files as one).
const Simulation& TiltTestDay() {
  static const Simulation simulation = shankcal::testing::SimulateHalfHourDay(20261216);
  return simulation;
}

Recording Tilted(const Recording& recording, double tilt_deg) {
  const Eigen::Matrix3d t =
      Eigen::AngleAxisd(-tilt_deg * kDegToRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Recording tilted = recording;
  for (auto& w : tilted.gyro_rad_s) w = t * w;
  for (auto& a : tilted.accel_m_s2) a = t * a;
  return tilted;
}

// RMS of the offset's error over the level-walking windows, deg.
double WalkingRmsDeg(const CalibrationResult& result, const SimulationTruth& truth) {
  const double step_s = truth.t_s[1] - truth.t_s[0];
  double sum2 = 0.0;
  std::size_t n = 0;
  for (const WindowEstimate& e : result.windows) {
    const auto i = std::min(truth.t_s.size() - 1,
                            static_cast<std::size_t>(std::llround((e.t_center_s - truth.t_s[0]) / step_s)));
    if (truth.activity[i] != Activity::kWalk && truth.activity[i] != Activity::kCurve) continue;
    sum2 += std::pow(WrapHalfTurnDeg(e.offset_deg - truth.offset_deg[i]), 2);
    ++n;
  }
  return std::sqrt(sum2 / static_cast<double>(n));
}

CalibrationOptions Options(bool estimate_tilt) {
  CalibrationOptions options;
  options.threads = 2;
  options.estimate_tilt = estimate_tilt;
  return options;
}

TEST(Tilt, AnEightDegreeTiltIsFoundWithinHalfADegreeAndCostsTheOffsetAtMostATenth) {
  const Simulation& simulation = TiltTestDay();
  const CalibrationResult plain = Calibrate(simulation.recording, Options(false));
  const CalibrationResult joint = Calibrate(Tilted(simulation.recording, kTiltDeg), Options(true));
  ASSERT_TRUE(plain.offset_observable);
  ASSERT_TRUE(joint.offset_observable);
  EXPECT_TRUE(joint.tilt.estimated);
  EXPECT_NEAR(joint.tilt.tilt_deg, kTiltDeg, 0.5);
  EXPECT_NEAR(joint.leg_frame.tilt_rad * kRadToDeg, joint.tilt.tilt_deg, 1e-12);
  const double plain_rms = WalkingRmsDeg(plain, simulation.truth);
  const double joint_rms = WalkingRmsDeg(joint, simulation.truth);
  EXPECT_LE(joint_rms, plain_rms + 0.1) << plain_rms << " -> " << joint_rms;
  // The untilted recording: no tilt found, and the plain run reports about none.
  EXPECT_NEAR(plain.tilt.tilt_deg, 0.0, 0.5);
  EXPECT_FALSE(plain.tilt.estimated);
  EXPECT_EQ(plain.leg_frame.tilt_rad, 0.0);
}

TEST(Tilt, WithoutEstimatingItTheDiagnosticStillShowsIt) {
  const Simulation& simulation = TiltTestDay();
  const CalibrationResult result = Calibrate(Tilted(simulation.recording, kTiltDeg), Options(false));
  ASSERT_TRUE(result.offset_observable);
  EXPECT_FALSE(result.tilt.estimated);
  EXPECT_EQ(result.leg_frame.tilt_rad, 0.0);  // reported, not applied
  EXPECT_NEAR(result.tilt.tilt_deg, kTiltDeg, 1.0);
  EXPECT_NEAR(result.tilt.window_median_deg, kTiltDeg, 2.0);
  EXPECT_GT(result.tilt.windows, 100u);
}

}  // namespace
}  // namespace shankcal
