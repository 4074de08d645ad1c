// Which file axis is which, on synthetic shank recordings with known mappings
// (src/estimators/axis_detection.h).
#include "estimators/axis_detection.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "testing/synthetic_swing.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

constexpr double kG = 9.81;

// A shank recording in the sensor frame S: 20 s standing, `walk_s` of walking (the swing
// generator: a sharp forward swing about S.z, axial rotation about S.y twice the
// ab/adduction about S.x), 20 s standing. The specific force is g up S.y, with 1 m/s^2 of
// gait accelerations while walking. Without `accel`, no accelerometer.
Recording ShankInSensorFrame(double walk_s, bool accel, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  testing::SwingOptions swing;
  swing.duration_s = walk_s;
  swing.offset_deg = 0.0;
  const Recording walking = testing::MakeSwingRecording(swing, seed);
  Recording r;
  const double dt = 1.0 / swing.rate_hz;
  const auto add = [&](const Eigen::Vector3d& rate, double accel_noise) {
    r.t_s.push_back(static_cast<double>(r.t_s.size()) * dt);
    r.gyro_rad_s.push_back(rate);
    if (accel) {
      r.accel_m_s2.push_back(Eigen::Vector3d(accel_noise * normal(rng), kG + accel_noise * normal(rng),
                                             accel_noise * normal(rng)));
    }
  };
  const Eigen::Vector3d still_noise(0.002, 0.002, 0.002);
  for (int k = 0; k < 2000; ++k) add(still_noise.cwiseProduct(Eigen::Vector3d(normal(rng), normal(rng), normal(rng))), 0.02);
  for (const Eigen::Vector3d& w : walking.gyro_rad_s) add(Eigen::Vector3d(0.5 * w.x(), w.y(), w.z()), 1.0);
  for (int k = 0; k < 2000; ++k) add(still_noise.cwiseProduct(Eigen::Vector3d(normal(rng), normal(rng), normal(rng))), 0.02);
  return r;
}

// "-z,y,x" as a rotation: row i is sensor axis i in file coordinates (S.x = -file.z, ...).
Eigen::Matrix3d SensorFromFile(const std::string& spec) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int row = 0;
  double sign = 1.0;
  for (const char c : spec) {
    if (c == '-') sign = -1.0;
    if (c >= 'x' && c <= 'z') {
      m(row++, c - 'x') = sign;
      sign = 1.0;
    }
  }
  return m;
}

// The same recording as a file with the axes `spec` would map onto S: file = R^T S.
Recording AsFile(const Recording& sensor_frame, const std::string& spec) {
  const Eigen::Matrix3d file_from_sensor = SensorFromFile(spec).transpose();
  Recording file = sensor_frame;
  for (auto& w : file.gyro_rad_s) w = file_from_sensor * w;
  for (auto& a : file.accel_m_s2) a = file_from_sensor * a;
  return file;
}

TEST(DetectAxes, FindsTheMappingOfEachMountingFromGravityAndTheSwing) {
  const Recording shank = ShankInSensorFrame(60.0, true, testing::SeedFromTestName());
  // The shared recordings' mappings (NCSU, HuGaDB's front-of-shin board, gaitmap's axes),
  // a sensor upside down, one on the left leg's lateral side, and the identity.
  for (const std::string spec : {"-z,y,x", "z,-x,-y", "x,z,-y", "-x,-y,z", "z,y,-x", "x,y,z"}) {
    const AxisDetection found = DetectAxes(AsFile(shank, spec));
    EXPECT_EQ(found.spec, spec);
    EXPECT_TRUE(found.sensor_from_file.isApprox(SensorFromFile(spec))) << spec;
    EXPECT_EQ(found.leg_from, "still");
    EXPECT_GT(found.leg_alignment, 0.99) << spec;
    EXPECT_GT(found.flexion_alignment, 0.95) << spec;
    EXPECT_GT(found.swing_skewness, 0.5) << spec;
    EXPECT_TRUE(found.unresolved.empty());
  }
}

TEST(DetectAxes, TakesTheLegAxisFromTheWalkingWhenNeverStill) {
  Recording shank = ShankInSensorFrame(60.0, true, testing::SeedFromTestName());
  // Only the walking: drop the 20 s of standing at each end.
  const auto first = shank.t_s.begin() + 2000, last = shank.t_s.end() - 2000;
  Recording walking;
  walking.t_s.assign(first, last);
  walking.gyro_rad_s.assign(shank.gyro_rad_s.begin() + 2000, shank.gyro_rad_s.end() - 2000);
  walking.accel_m_s2.assign(shank.accel_m_s2.begin() + 2000, shank.accel_m_s2.end() - 2000);
  const AxisDetection found = DetectAxes(AsFile(walking, "z,-x,-y"));
  EXPECT_EQ(found.spec, "z,-x,-y");
  EXPECT_EQ(found.leg_from, "walking");
}

TEST(DetectAxes, WithoutAnAccelerometerSaysWhichSignItCannotTell) {
  const Recording shank = ShankInSensorFrame(60.0, false, testing::SeedFromTestName());
  const AxisDetection found = DetectAxes(AsFile(shank, "-z,y,x"));
  // The leg axis is file y, the flexion axis file x; y is taken to point up.
  EXPECT_EQ(found.spec, "-z,y,x");
  EXPECT_EQ(found.leg_from, "gyro");
  EXPECT_NE(found.unresolved.find("sign of y"), std::string::npos);
  // Upside down, the flexion axis and its sign are still found; y is not.
  const AxisDetection upside_down = DetectAxes(AsFile(shank, "z,-y,x"));
  EXPECT_EQ(upside_down.spec, "-z,y,x");
}

TEST(DetectAxes, RefusesARecordingWithoutWalkingNamingTheOption) {
  const Recording standing = ShankInSensorFrame(5.0, true, testing::SeedFromTestName());
  try {
    DetectAxes(standing);
    FAIL() << "a recording with 5 s of walking was given axes";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--axes"), std::string::npos) << e.what();
  }
}

TEST(DetectAxes, RefusesWhenGravityLiesBetweenTheFileAxes) {
  // The board turned 45 degrees about the flexion axis: y and x share gravity.
  const Recording shank = ShankInSensorFrame(60.0, true, testing::SeedFromTestName());
  Recording tilted = shank;
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.25 * 3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& w : tilted.gyro_rad_s) w = turn * w;
  for (auto& a : tilted.accel_m_s2) a = turn * a;
  EXPECT_THROW(DetectAxes(tilted), UsageError);
}

// The leg frame's signs on synthetic truth: the shank recording's sensor turned by each
// half turn (file = R S) is calibrated at offset 0 and no bias; the decision must undo it.
TEST(DecideLegFrame, UndoesEachHalfTurnFromTheSwingAndGravity) {
  const Recording sensor = ShankInSensorFrame(60.0, true, testing::SeedFromTestName());
  Calibration calibration;  // no segments: theta 0, bias 0
  calibration.offset_observable = true;
  struct Case {
    Eigen::Vector3d turn;
    const char* name;
  };
  for (const Case& c : {Case{{1, 1, 1}, "none"}, Case{{-1, 1, -1}, "half turn about y"},
                        Case{{-1, -1, 1}, "half turn about z (the flexion axis)"},
                        Case{{1, -1, -1}, "half turn about x"}}) {
    SCOPED_TRACE(c.name);
    Recording turned = sensor;
    for (auto& w : turned.gyro_rad_s) w = c.turn.asDiagonal() * w;
    for (auto& a : turned.accel_m_s2) a = c.turn.asDiagonal() * a;
    const LegFrame frame = DecideLegFrame(SwingAboutFlexionAxis(turned, calibration, 0.0),
                                          SumGravity(turned), 0.0);
    EXPECT_TRUE(frame.forward_resolved);
    EXPECT_TRUE(frame.up_resolved);
    EXPECT_EQ(frame.gravity_from, "still");
    EXPECT_EQ(frame.TurnName(), c.name);
    // The turn undoes the one applied (each is its own inverse).
    EXPECT_EQ(frame.Turn(), Eigen::Matrix3d(c.turn.asDiagonal()));
    EXPECT_GT(std::abs(frame.swing_skewness), 0.3);
  }
}

TEST(DecideLegFrame, KeepsTheAxesWordForWhatTheDataCannotTell) {
  // No accelerometer: y as given. Too little walking: z as given.
  const Recording gyro_only = ShankInSensorFrame(60.0, false, testing::SeedFromTestName());
  Calibration calibration;
  Recording flipped = gyro_only;
  for (auto& w : flipped.gyro_rad_s) w = Eigen::Vector3d(-w.x(), -w.y(), w.z());
  const LegFrame no_gravity =
      DecideLegFrame(SwingAboutFlexionAxis(flipped, calibration, 0.0), SumGravity(flipped), 0.0);
  EXPECT_FALSE(no_gravity.up_resolved);
  EXPECT_EQ(no_gravity.gravity_from, "none");
  EXPECT_EQ(no_gravity.y_sign, 1);
  const LegFrame short_walk = DecideLegFrame({-1.0, 5}, GravitySums{}, 0.0);
  EXPECT_FALSE(short_walk.forward_resolved);
  EXPECT_EQ(short_walk.z_sign, 1);
  const LegFrame flat_swing = DecideLegFrame({-0.2, 500}, GravitySums{}, 0.0);
  EXPECT_FALSE(flat_swing.forward_resolved);
  EXPECT_EQ(flat_swing.TurnName(), "none");
}

// Gravity sums of slices add up to the whole's.
TEST(SumGravity, SlicesAddUpToTheWhole) {
  const Recording whole = ShankInSensorFrame(30.0, true, testing::SeedFromTestName());
  GravitySums parts;
  for (std::size_t begin = 0; begin < whole.size(); begin += 1000) {
    Recording slice;
    for (std::size_t k = begin; k < std::min(whole.size(), begin + 1000); ++k) {
      slice.t_s.push_back(whole.t_s[k]);
      slice.gyro_rad_s.push_back(whole.gyro_rad_s[k]);
      slice.accel_m_s2.push_back(whole.accel_m_s2[k]);
    }
    parts.Add(SumGravity(slice));
  }
  const GravitySums all = SumGravity(whole);
  std::string from_parts, from_all;
  EXPECT_LT((parts.Direction(&from_parts) - all.Direction(&from_all)).norm(), 1e-3);
  EXPECT_EQ(from_parts, from_all);
  EXPECT_NEAR(all.Direction(nullptr).y(), 1.0, 1e-3);
}

}  // namespace
}  // namespace shankcal::internal
