// Gait model B (gait_model_b.h): what makes it unlike model A, stated as properties.
#include "sim/gait_model_b.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "shankcal/angles.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "shankcal/windows.h"
#include "testing/test_files.h"
#include "testing/test_seed.h"

namespace shankcal {
namespace {

using testing::SeedFromTestName;

using testing::DatasetPath;

// A level walk of model B between two short rests, noise-free and bias-free unless the
// test says otherwise.
GaitScenario LevelWalkB(double walk_s, double speed_m_s = 1.3) {
  GaitScenario s;
  s.name = "level_walk_b";
  s.gait_model = "b";
  ActivityBout rest, walk;
  rest.activity = Activity::kRest;
  rest.duration_s = 10.0;
  walk.activity = Activity::kWalk;
  walk.duration_s = walk_s;
  walk.speed_m_s = speed_m_s;
  s.bouts = {rest, walk, rest};
  s.offset_initial_deg = 0.0;
  s.offset_drift_deg_per_h = 0.0;
  s.bias_initial_deg_s = 0.0;
  s.bias_drift_deg_s = 0.0;
  s.noise_density_deg_s = 0.0;
  return s;
}

// FNV-1a over the bits of the recording's samples.
std::uint64_t RecordingHash(const Recording& r) {
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](double x) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      hash = (hash ^ ((bits >> (8 * i)) & 0xffu)) * 1099511628211ULL;
    }
  };
  for (std::size_t k = 0; k < r.size(); ++k) {
    mix(r.t_s[k]);
    for (int i = 0; i < 3; ++i) mix(r.gyro_rad_s[k][i]);
    for (int i = 0; i < 3; ++i) mix(r.accel_m_s2[k][i]);
  }
  return hash;
}

// Per stride: the mean body rate and the closure rate |Log(R_stride)| / T, both rad/s,
// with R_stride the product of Exp(w dt) over the stride, partial first and last
// samples included (the gyro's rate is constant over each sample step).
struct StrideRates {
  Eigen::Vector3d mean_rate_rad_s;
  Eigen::Vector3d closure_rad_s;
};

std::vector<StrideRates> Strides(const Simulation& sim, double from_s, double to_s) {
  const Recording& r = sim.recording;
  const auto& starts = sim.truth.stride_start_s;
  std::vector<StrideRates> out;
  for (std::size_t i = 0; i + 1 < starts.size(); ++i) {
    const double a = starts[i], b = starts[i + 1];
    if (a < from_s || b > to_s) continue;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d integral = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k + 1 < r.size(); ++k) {
      const double lo = std::max(a, r.t_s[k]), hi = std::min(b, r.t_s[k + 1]);
      if (hi <= lo) continue;
      rotation = rotation * ExpSO3(r.gyro_rad_s[k] * (hi - lo));
      integral += r.gyro_rad_s[k] * (hi - lo);
    }
    const Eigen::AngleAxisd closure(rotation);
    out.push_back({integral / (b - a), closure.angle() * closure.axis() / (b - a)});
  }
  return out;
}

double SummedStlMinimiserDeg(const Simulation& sim, double from_s, double to_s) {
  const Recording& r = sim.recording;
  std::vector<Window> windows;
  for (const Window& w : SegmentIntoWindows(r.t_s, WindowOptions{}).windows) {
    if (w.t_start_s >= from_s && w.t_end_s <= to_s) windows.push_back(w);
  }
  auto summed = [&](double theta_deg) {
    double sum = 0.0;
    for (const Window& w : windows) sum += WindowStlRad(r, w, theta_deg * kDegToRad);
    return sum;
  };
  double best_deg = 0.0, best = std::numeric_limits<double>::infinity();
  for (double theta_deg = -30.0; theta_deg <= 30.0; theta_deg += 0.1) {
    const double stl = summed(theta_deg);
    if (stl < best) best = stl, best_deg = theta_deg;
  }
  const double centre_deg = best_deg;
  for (double theta_deg = centre_deg - 0.1; theta_deg <= centre_deg + 0.1;
       theta_deg += 0.002) {
    const double stl = summed(theta_deg);
    if (stl < best) best = stl, best_deg = theta_deg;
  }
  return best_deg;
}

TEST(GaitModelB, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const GaitScenario s = LevelWalkB(40.0);
  const std::uint64_t seed = SeedFromTestName();
  const Simulation first = SimulateGait(s, seed);
  const Simulation again = SimulateGait(s, seed);
  const Simulation other = SimulateGait(s, seed + 1);
  EXPECT_EQ(RecordingHash(first.recording), RecordingHash(again.recording));
  EXPECT_EQ(first.truth.offset_deg, again.truth.offset_deg);
  EXPECT_EQ(first.truth.functional_axis_tilt_deg, again.truth.functional_axis_tilt_deg);
  EXPECT_NE(RecordingHash(first.recording), RecordingHash(other.recording));
  // c comes from its own fixed-seed walk: the same for every recording seed.
  EXPECT_EQ(first.truth.functional_axis_tilt_deg, other.truth.functional_axis_tilt_deg);
}

// Model A is the estimator's tuning model and the datasets' checksums depend on it: the
// fig. 2 recording's bits are pinned (taken when the CLI's day_2h.csv still matched
// /work/reg_before), and "a" is the default.
TEST(GaitModelA, RecordingIsUnchangedAndIsTheDefault) {
  const GaitScenario fig2 = LoadScenario(DatasetPath("fig2_straight.json"));
  EXPECT_EQ(fig2.gait_model, "a");
  const Simulation sim = SimulateGait(fig2, 1);
  EXPECT_EQ(RecordingHash(sim.recording), 0xbf0ed133864b63fbULL) << std::hex
                                                  << RecordingHash(sim.recording);
  EXPECT_TRUE(sim.truth.stride_start_s.empty());
  EXPECT_EQ(sim.truth.functional_axis_tilt_deg, 0.0);
  GaitScenario explicit_a = fig2;
  explicit_a.gait_model = "a";
  EXPECT_EQ(RecordingHash(SimulateGait(explicit_a, 1).recording),
            RecordingHash(sim.recording));
}

// Coning: the off-axis motion is phase-locked to the swing, so every stride has the
// same non-zero mean body rate (6-11 deg/s, as real shanks show), while the attitude
// returns at the end of each stride (no heading drift here).
TEST(GaitModelB, LevelStridesConeWithANonZeroMeanRateAndStillClose) {
  GaitScenario s = LevelWalkB(120.0);
  s.gait_b_heading_drift_deg_s = 0.0;
  const Simulation sim = SimulateGait(s, SeedFromTestName());
  const std::vector<StrideRates> strides = Strides(sim, 20.0, 125.0);
  ASSERT_GT(strides.size(), 80u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double closure = 0.0;
  int same_sign = 0;
  for (const StrideRates& r : strides) {
    mean += r.mean_rate_rad_s;
    closure += r.closure_rad_s.norm();
  }
  mean /= static_cast<double>(strides.size());
  closure /= static_cast<double>(strides.size());
  for (const StrideRates& r : strides) same_sign += r.mean_rate_rad_s.dot(mean) > 0.0;
  const Eigen::Vector3d mean_deg_s = mean / kDegToRad;
  std::printf("model B level strides: mean body rate (%.2f, %.2f, %.2f) deg/s, |.| %.2f; "
              "mean closure %.4f deg/s over %zu strides\n",
              mean_deg_s.x(), mean_deg_s.y(), mean_deg_s.z(), mean_deg_s.norm(),
              closure / kDegToRad, strides.size());
  EXPECT_GE(mean_deg_s.norm(), 6.0);
  EXPECT_LE(mean_deg_s.norm(), 11.0);
  EXPECT_LT(closure / kDegToRad, 0.1);
  // Phase-locked, not random phase: the strides agree on the direction.
  EXPECT_EQ(same_sign, static_cast<int>(strides.size()));
}

// Turning while walking: with the default heading drift the strides no longer close,
// and what is left over is a heading change of a few deg/s at most (gentle curves).
TEST(GaitModelB, HeadingDriftTurnsGentlyWhileWalking) {
  const GaitScenario s = LevelWalkB(240.0);
  const Simulation sim = SimulateGait(s, SeedFromTestName());
  const std::vector<StrideRates> strides = Strides(sim, 20.0, 245.0);
  ASSERT_GT(strides.size(), 150u);
  double closure = 0.0, worst = 0.0;
  for (const StrideRates& r : strides) {
    closure += r.closure_rad_s.norm();
    worst = std::max(worst, r.closure_rad_s.norm());
  }
  closure /= static_cast<double>(strides.size());
  std::printf("model B with heading drift: mean stride closure %.3f deg/s, worst %.3f\n",
              closure / kDegToRad, worst / kDegToRad);
  EXPECT_GT(closure / kDegToRad, 0.3);
  EXPECT_LT(worst / kDegToRad, 1.05 * s.gait_b_heading_drift_deg_s);
}

// The truth offset is where the summed STL of level walking is lowest: the mount angle
// plus B's functional-axis tilt c, for a mount angle and a seed other than the ones c
// was computed with, with noise and a heading drift.
TEST(GaitModelB, TruthOffsetIsTheSummedStlMinimiserOfLevelWalking) {
  GaitScenario s = LevelWalkB(300.0);
  s.offset_initial_deg = 17.0;
  s.noise_density_deg_s = 0.05;
  const Simulation sim = SimulateGait(s, SeedFromTestName());
  const double c_deg = sim.truth.functional_axis_tilt_deg;
  const double truth_deg = sim.truth.offset_deg[1000];  // 100 s, walking
  EXPECT_DOUBLE_EQ(truth_deg, 17.0 + c_deg);
  const double minimiser_deg = SummedStlMinimiserDeg(sim, 15.0, 305.0);
  std::printf("model B: c = %.3f deg; summed-STL minimiser %.3f deg, truth %.3f deg\n",
              c_deg, minimiser_deg, truth_deg);
  EXPECT_NEAR(minimiser_deg, truth_deg, 0.3);
  // The coupling does tilt the axis (so the mount angle is not the answer), but only a
  // little.
  EXPECT_GT(std::abs(c_deg), 0.1);
  EXPECT_LT(std::abs(c_deg), 4.0);
}

// How much c moves with walking speed (c is computed at 1.3 m/s).
TEST(GaitModelB, TiltDependsLittleOnSpeed) {
  const std::uint64_t seed = SeedFromTestName();
  for (double speed : {0.9, 1.7}) {
    const Simulation sim = SimulateGait(LevelWalkB(300.0, speed), seed);
    const double minimiser_deg = SummedStlMinimiserDeg(sim, 15.0, 305.0);
    std::printf("model B at %.1f m/s: summed-STL minimiser %.3f deg, c %.3f deg\n", speed,
                minimiser_deg, sim.truth.functional_axis_tilt_deg);
    EXPECT_NEAR(minimiser_deg, sim.truth.offset_deg[1000], 0.5) << speed << " m/s";
  }
}

TEST(GaitModelB, TwoHourDayHasWalkingRestAndTurning) {
  const GaitScenario day = LoadScenario(DatasetPath("day_2h_gait_b.json"));
  ASSERT_EQ(day.gait_model, "b");
  const Simulation sim = SimulateGait(day, SeedFromTestName());
  const auto& activity = sim.truth.activity;
  auto fraction = [&](Activity a) {
    return static_cast<double>(std::count(activity.begin(), activity.end(), a)) /
           static_cast<double>(activity.size());
  };
  EXPECT_NEAR(sim.recording.t_s.back(), 7200.0, 1.0);
  EXPECT_GT(fraction(Activity::kWalk) + fraction(Activity::kCurve), 0.1);
  EXPECT_GT(fraction(Activity::kRest), 0.3);
  EXPECT_GT(fraction(Activity::kTurn), 0.0);
  EXPECT_GT(fraction(Activity::kCurve), 0.0);
  EXPECT_GT(sim.truth.stride_start_s.size(), 1000u);
}

}  // namespace
}  // namespace shankcal
