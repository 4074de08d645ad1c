#include "shankcal/angles.h"
#include "shankcal/stl.h"
#include "core/half_chord_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/arc_sum_kernels.h"
#include "testing/synthetic_swing.h"

namespace shankcal {
namespace {


Window WholeRecording(const Recording &recording) {
  Window window;
  window.first_step = 0;
  window.end_step = recording.size() - 1;
  window.t_start_s = recording.t_s.front();
  window.t_end_s = recording.t_s.back();
  return window;
}

Recording RandomRates(std::uint64_t seed, std::size_t count, double max_rate_rad_s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rate(-max_rate_rad_s, max_rate_rad_s);
  std::uniform_real_distribution<double> jitter(0.002, 0.03);
  Recording recording;
  double t = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    recording.t_s.push_back(t);
    recording.gyro_rad_s.emplace_back(rate(rng), rate(rng), rate(rng));
    t += jitter(rng);  // irregular steps, as in the RealWorld recording
  }
  return recording;
}

TEST(FlexionAxis, MatchesTheDesignConvention) {
  const Eigen::Vector3d u = FlexionAxis(30 * kDegToRad);
  EXPECT_NEAR(u.x(), 0.5, 1e-15);
  EXPECT_EQ(u.y(), 0.0);
  EXPECT_NEAR(u.z(), std::sqrt(3.0) / 2.0, 1e-15);
  // The leg's flexion axis e_z maps onto u.
  EXPECT_LT((SensorFromLeg(30 * kDegToRad) * Eigen::Vector3d::UnitZ() - u).norm(), 1e-15);
}

TEST(StepArc, RotationAboutTheAxisItselfDrawsNothing) {
  const Eigen::Vector3d u = FlexionAxis(0.3);
  EXPECT_NEAR(StepArcRad(u, 5.0 * u, 0.01), 0.0, 1e-12);
}

TEST(StepArc, PerpendicularRotationDrawsTheFullAngle) {
  const Eigen::Vector3d u = FlexionAxis(0.3);
  const Eigen::Vector3d perpendicular = Eigen::Vector3d::UnitY();
  EXPECT_NEAR(StepArcRad(u, 4.0 * perpendicular, 0.01), 0.04, 1e-14);
}

TEST(StepArc, SmallStepsApproachTheCrossProduct) {
  const Eigen::Vector3d u = FlexionAxis(0.7);
  const Eigen::Vector3d w(1.0, -2.0, 3.0);
  const double dt_s = 1e-4;
  // The difference is third order in the step angle.
  const double step_angle = w.norm() * dt_s;
  EXPECT_NEAR(StepArcRad(u, w, dt_s), w.cross(u).norm() * dt_s,
              step_angle * step_angle * step_angle);
}

TEST(StepArc, HalfChordFormEqualsVectorForm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> value(-8.0, 8.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d w(value(rng), value(rng), value(rng));
    const double theta = value(rng) / 4.0;
    const double dt_s = 0.025;
    const double vector_form = StepArcRad(FlexionAxis(theta), w, dt_s);
    const double sweep_form =
        StepArcRad(MakeStepHalfChord(w, dt_s), std::sin(theta), std::cos(theta));
    EXPECT_NEAR(vector_form, sweep_form, 1e-7 * std::max(vector_form, 1e-9) + 1e-12);
  }
}

TEST(HalfChordSweep, EqualsTheSumOfStepArcsWithAndWithoutLargeSteps) {
  // 7 rad/s at up to 30 ms: every half chord within the series' range. 60
  // rad/s: some beyond it, so the window takes the arcsine path. 1001 steps: a
  // partial last lane.
  for (const double max_rate_rad_s : {7.0, 60.0}) {
    const Recording recording = RandomRates(21, 1002, max_rate_rad_s);
    const Window window = WholeRecording(recording);
    const Eigen::Vector3d bias(0.01, -0.02, 0.005);
    HalfChordSweep sweep;
    sweep.Assign(recording, window, bias);
    ASSERT_EQ(sweep.step_count(), 1001u);
    for (double theta_deg : {-89.0, -30.0, 0.0, 12.0, 90.0}) {
      const double s = std::sin(theta_deg * kDegToRad), c = std::cos(theta_deg * kDegToRad);
      double expected_rad = 0.0;
      for (std::size_t k = window.first_step; k < window.end_step; ++k) {
        expected_rad += StepArcRad(MakeStepHalfChord(recording.gyro_rad_s[k] - bias,
                                                     recording.t_s[k + 1] - recording.t_s[k]),
                                   s, c);
      }
      EXPECT_NEAR(sweep.StlRad(s, c), expected_rad, 1e-13 * expected_rad)
          << "max rate " << max_rate_rad_s << ", theta " << theta_deg;
      EXPECT_NEAR(sweep.StlRad(s, c), WindowStlRad(recording, window, theta_deg * kDegToRad, bias),
                  1e-9 * expected_rad);
      // Paired with another angle, bit for bit the single evaluation.
      const double sines[2] = {std::sin(0.3), s}, cosines[2] = {std::cos(0.3), c};
      double pair_rad[2] = {NAN, NAN};
      sweep.StlRadPair(sines, cosines, pair_rad);
      EXPECT_EQ(pair_rad[1], sweep.StlRad(s, c));
      EXPECT_EQ(pair_rad[0], sweep.StlRad(sines[0], cosines[0]));
    }
  }
}

TEST(HalfChordSweep, SimdPathsAgreeWithTheScalarReferenceBitForBit) {
  std::mt19937_64 rng(5);
  // |v|^2 up to the series' limit 0.01, and components that cancel against u.
  std::uniform_real_distribution<double> component(-0.07, 0.07);
  std::vector<double> vx, vz, v_norm2;
  for (int k = 0; k < 4000; ++k) {
    const double x = component(rng), y = component(rng), z = component(rng);
    vx.push_back(x);
    vz.push_back(z);
    v_norm2.push_back(x * x + y * y + z * z);
  }
  int paths_checked = 0;
  for (const auto path : {internal::ArcSumPath::kScalar, internal::ArcSumPath::kSse2,
                          internal::ArcSumPath::kAvx, internal::ArcSumPath::kAvx512}) {
    if (!internal::ArcSumPathAvailable(path)) continue;
    ++paths_checked;
    for (double theta_deg = -89.0; theta_deg <= 90.0; theta_deg += 7.0) {
      const double s = std::sin(theta_deg * kDegToRad), c = std::cos(theta_deg * kDegToRad);
      const double reference = internal::SumStepArcsRad(internal::ArcSumPath::kScalar, vx.data(),
                                                        vz.data(), v_norm2.data(), vx.size(), s, c);
      EXPECT_EQ(
          internal::SumStepArcsRad(path, vx.data(), vz.data(), v_norm2.data(), vx.size(), s, c),
          reference)
          << "path " << static_cast<int>(path) << ", theta " << theta_deg;
      // Two angles at once, this one in either half, the other 40 degrees on.
      const double s2 = std::sin((theta_deg + 40.0) * kDegToRad);
      const double c2 = std::cos((theta_deg + 40.0) * kDegToRad);
      const double reference2 = internal::SumStepArcsRad(internal::ArcSumPath::kScalar, vx.data(),
                                                         vz.data(), v_norm2.data(), vx.size(), s2, c2);
      const double sines[2][2] = {{s, s2}, {s2, s}}, cosines[2][2] = {{c, c2}, {c2, c}};
      for (int order = 0; order < 2; ++order) {
        double pair_rad[2] = {NAN, NAN};
        internal::SumStepArcsPairRad(path, vx.data(), vz.data(), v_norm2.data(), vx.size(),
                                     sines[order], cosines[order], pair_rad);
        EXPECT_EQ(pair_rad[order], reference) << "pair, path " << static_cast<int>(path);
        EXPECT_EQ(pair_rad[1 - order], reference2) << "pair, path " << static_cast<int>(path);
      }
    }
  }
#if defined(__x86_64__)
  EXPECT_GE(paths_checked, 2);  // SSE2 is part of x86-64
#endif
}

TEST(WindowStl, AttitudeTrackingAndBodyFrameAgreeToRounding) {
  const Recording recording = RandomRates(3, 2000, 7.0);
  const Window window = WholeRecording(recording);
  const Eigen::Vector3d bias(0.01, -0.02, 0.005);
  for (double theta_deg : {-89.0, -45.0, -12.0, 0.0, 5.0, 33.0, 90.0}) {
    const double body = WindowStlRad(recording, window, theta_deg * kDegToRad, bias);
    const double tracked =
        WindowStlByAttitudeTrackingRad(recording, window, theta_deg * kDegToRad, bias);
    EXPECT_GT(body, 1.0);
    EXPECT_NEAR(body, tracked, 1e-9 * body) << "theta " << theta_deg;
  }
}

TEST(WindowStl, UnchangedByAConstantRotationOfTheWorld) {
  const Recording recording = RandomRates(5, 1500, 5.0);
  const Window window = WholeRecording(recording);
  const double reference = WindowStlByAttitudeTrackingRad(recording, window, 0.2);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d world_rotation =
        ExpSO3(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    const double rotated = WindowStlByAttitudeTrackingRad(recording, window, 0.2,
                                                          Eigen::Vector3d::Zero(), world_rotation);
    EXPECT_NEAR(rotated, reference, 1e-9 * reference);
  }
}

TEST(WindowStl, MinimalAtTheMountingOffsetForACleanSwing) {
  testing::SwingOptions options;
  options.offset_deg = 17.0;
  options.off_axis_rad_s = 0.0;
  options.noise_rad_s = 0.0;
  const Recording recording = testing::MakeSwingRecording(options, 1);
  const Window window = WholeRecording(recording);
  EXPECT_NEAR(WindowStlRad(recording, window, 17.0 * kDegToRad), 0.0, 1e-9);
  EXPECT_GT(WindowStlRad(recording, window, 16.0 * kDegToRad), 1.0);
  // theta and theta + 180 deg trace the same path.
  EXPECT_NEAR(WindowStlRad(recording, window, (17.0 - 180.0) * kDegToRad), 0.0, 1e-9);
}

TEST(WindowStl, BiasIsRemovedBeforeTheArc) {
  testing::SwingOptions options;
  options.off_axis_rad_s = 0.0;
  options.noise_rad_s = 0.0;
  options.bias_rad_s = Eigen::Vector3d(0.02, -0.01, 0.03);
  const Recording recording = testing::MakeSwingRecording(options, 2);
  const Window window = WholeRecording(recording);
  const double theta = options.offset_deg * kDegToRad;
  EXPECT_GT(WindowStlRad(recording, window, theta), 0.1);
  EXPECT_NEAR(WindowStlRad(recording, window, theta, options.bias_rad_s), 0.0, 1e-9);
}

}  // namespace
}  // namespace shankcal
