// End-to-end tests of the whole-recording calibration on synthetic gait with known truth.
#include "calibration/offset_objective.h"
#include "shankcal/angles.h"
#include "shankcal/calibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "shankcal/errors.h"
#include "shankcal/grid_search.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "testing/simulated_days.h"

namespace shankcal {
namespace {


ActivityBout Bout(Activity activity, double duration_s, double speed_m_s = 1.3) {
  ActivityBout bout;
  bout.activity = activity;
  bout.duration_s = duration_s;
  bout.speed_m_s = speed_m_s;
  return bout;
}

// The truth row nearest to t (truth is sampled every 0.1 s).
std::size_t TruthIndex(const SimulationTruth& truth, double t_s) {
  const double step_s = truth.t_s[1] - truth.t_s[0];
  const auto index = static_cast<std::size_t>(std::llround((t_s - truth.t_s[0]) / step_s));
  return std::min(index, truth.t_s.size() - 1);
}

bool IsLevelWalking(Activity activity) {
  return activity == Activity::kWalk || activity == Activity::kCurve;
}

struct Errors {
  double spline_rms_deg = 0.0;
  double grid_rms_deg = 0.0;
  std::size_t windows = 0;
};

Errors WalkingErrors(const CalibrationResult& result, const SimulationTruth& truth) {
  Errors errors;
  double spline2 = 0.0, grid2 = 0.0;
  std::size_t grid_count = 0;
  for (const WindowEstimate& e : result.windows) {
    const std::size_t i = TruthIndex(truth, e.t_center_s);
    if (!IsLevelWalking(truth.activity[i])) continue;
    spline2 += std::pow(WrapHalfTurnDeg(e.offset_deg - truth.offset_deg[i]), 2);
    ++errors.windows;
    if (e.grid_deg) {
      grid2 += std::pow(WrapHalfTurnDeg(*e.grid_deg - truth.offset_deg[i]), 2);
      ++grid_count;
    }
  }
  errors.spline_rms_deg = std::sqrt(spline2 / static_cast<double>(errors.windows));
  errors.grid_rms_deg = std::sqrt(grid2 / static_cast<double>(grid_count));
  return errors;
}

Eigen::Vector3d MeanTruthBias(const SimulationTruth& truth) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& b : truth.bias_rad_s) sum += b;
  return sum / static_cast<double>(truth.bias_rad_s.size());
}

// Half an hour of daily life with a 5-degree drift, simulated once for several tests.
const Simulation& HalfHourDay() {
  static const Simulation simulation = shankcal::testing::SimulateHalfHourDay(20261213);
  return simulation;
}

CalibrationOptions FastOptions() {
  CalibrationOptions options;
  options.threads = 2;
  return options;
}

TEST(Calibrate, RecoversDriftAndBiasBetterThanTheGrid) {
  const Simulation& simulation = HalfHourDay();
  const CalibrationResult result = Calibrate(simulation.recording, FastOptions());
  ASSERT_TRUE(result.offset_observable);
  const Errors errors = WalkingErrors(result, simulation.truth);
  ASSERT_GT(errors.windows, 200u);
  EXPECT_LE(errors.spline_rms_deg, 0.5);
  EXPECT_LE(errors.spline_rms_deg, 0.5 * errors.grid_rms_deg);
  const Eigen::Vector3d bias_error = result.bias_mean_rad_s - MeanTruthBias(simulation.truth);
  EXPECT_LE(bias_error.norm() * kRadToDeg, 0.01) << bias_error.transpose() * kRadToDeg;
  EXPECT_TRUE(result.solver.converged);
}

// A phone's timestamps (as RealWorld's shin phone stamps them): every 40th sample 25 ms
// late and the next two 1 ms after it, the samples themselves on the 100 Hz clock. A burst
// is no dropout, so the day keeps every window and comes out as on the regular clock; cut
// there (as until stop 31), every window fell into pieces under half a second, none left.
TEST(Calibrate, APhonesBurstyTimestampsKeepTheWindowsAndTheResult) {
  const Simulation& simulation = HalfHourDay();
  Recording bursty = simulation.recording;
  ASSERT_NEAR(bursty.t_s[1] - bursty.t_s[0], 0.01, 1e-9);
  std::size_t bursts = 0;
  for (std::size_t k = 40; k + 2 < bursty.size(); k += 40, ++bursts) {
    bursty.t_s[k] = bursty.t_s[k - 1] + 0.035;
    bursty.t_s[k + 1] = bursty.t_s[k] + 0.001;
    bursty.t_s[k + 2] = bursty.t_s[k + 1] + 0.001;
  }
  const CalibrationResult regular = Calibrate(simulation.recording, FastOptions());
  const CalibrationResult phone = Calibrate(bursty, FastOptions());
  ASSERT_TRUE(phone.offset_observable);
  EXPECT_GT(bursts, 4000u);
  EXPECT_EQ(phone.gap_count, regular.gap_count);
  EXPECT_EQ(phone.windows.size(), regular.windows.size());
  EXPECT_EQ(phone.rest_windows, regular.rest_windows);
  const Errors phone_errors = WalkingErrors(phone, simulation.truth);
  const Errors regular_errors = WalkingErrors(regular, simulation.truth);
  EXPECT_LE(phone_errors.spline_rms_deg, regular_errors.spline_rms_deg + 0.05);
  EXPECT_LE(phone_errors.spline_rms_deg, 0.5);
  const Eigen::Vector3d bias_error = phone.bias_mean_rad_s - MeanTruthBias(simulation.truth);
  EXPECT_LE(bias_error.norm() * kRadToDeg, 0.02) << bias_error.transpose() * kRadToDeg;
}

TEST(Calibrate, FinalCostIsNoHigherThanAtTheGridInitialisation) {
  const CalibrationResult result = Calibrate(HalfHourDay().recording, FastOptions());
  EXPECT_LE(result.solver.final_cost, result.solver.initial_cost);
  EXPECT_GT(result.solver.initial_cost, 0.0);
}

TEST(Calibrate, GradientOfTheSmoothObjectiveIsSmallAtTheSolution) {
  const Simulation& simulation = HalfHourDay();
  const CalibrationOptions options = FastOptions();
  const CalibrationResult result = Calibrate(simulation.recording, options);
  const Segmentation segmentation = SegmentIntoWindows(simulation.recording.t_s, options.windows);
  ASSERT_EQ(segmentation.windows.size(), result.windows.size());

  // Central differences of the offset objective over every knot, at the solution and at
  // the solution moved by one degree.
  auto gradient_norm = [&](double shift_deg) {
    CalibrationResult probe = result;
    for (auto& segment : probe.offset) {
      for (auto& knot : segment.spline_rad.mutable_knots()) knot[0] += shift_deg * kDegToRad;
    }
    const double h = 1e-4 * kDegToRad;
    double norm2 = 0.0;
    for (auto& segment : probe.offset) {
      for (auto& knot : segment.spline_rad.mutable_knots()) {
        knot[0] += h;
        const double plus = internal::OffsetObjective(simulation.recording, segmentation, probe, options);
        knot[0] -= 2 * h;
        const double minus = internal::OffsetObjective(simulation.recording, segmentation, probe, options);
        knot[0] += h;
        norm2 += std::pow((plus - minus) / (2 * h), 2);
      }
    }
    return std::sqrt(norm2);
  };
  const double at_solution = gradient_norm(0.0);
  const double one_degree_away = gradient_norm(1.0);
  EXPECT_LT(at_solution, 0.02 * one_degree_away)
      << "at solution " << at_solution << ", 1 deg away " << one_degree_away;
}

TEST(Calibrate, RotatingTheInputAboutYShiftsTheOffsetByTheRotation) {
  const Simulation& simulation = HalfHourDay();
  const double delta_deg = 7.0;
  Recording rotated = simulation.recording;
  const Eigen::Matrix3d rotation = SensorFromLeg(delta_deg * kDegToRad);
  for (auto& g : rotated.gyro_rad_s) g = rotation * g;
  const CalibrationResult a = Calibrate(simulation.recording, FastOptions());
  const CalibrationResult b = Calibrate(rotated, FastOptions());
  ASSERT_EQ(a.windows.size(), b.windows.size());
  double worst_deg = 0.0;
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    worst_deg = std::max(worst_deg, std::abs(WrapHalfTurnDeg(
        b.windows[w].offset_deg - a.windows[w].offset_deg - delta_deg)));
  }
  EXPECT_LT(worst_deg, 0.01);
  EXPECT_LT((b.bias_mean_rad_s - rotation * a.bias_mean_rad_s).norm(), 1e-6);
}

TEST(Calibrate, AddingAConstantBiasShiftsTheEstimatedBiasByIt) {
  const Simulation& simulation = HalfHourDay();
  const Eigen::Vector3d added_rad_s(0.004, -0.006, 0.003);  // about 0.2-0.35 deg/s
  Recording shifted = simulation.recording;
  for (auto& g : shifted.gyro_rad_s) g += added_rad_s;
  const CalibrationResult a = Calibrate(simulation.recording, FastOptions());
  const CalibrationResult b = Calibrate(shifted, FastOptions());
  EXPECT_LT((b.bias_mean_rad_s - a.bias_mean_rad_s - added_rad_s).norm(), 1e-5);
  double worst_deg = 0.0;
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    worst_deg = std::max(worst_deg,
                         std::abs(WrapHalfTurnDeg(b.windows[w].offset_deg - a.windows[w].offset_deg)));
  }
  EXPECT_LT(worst_deg, 0.05);
}

// Without rest, standing that sways (3 deg/s on every axis, above rest's 1.5, turning
// back within each pause) still gives the bias: the quiet pauses decide it, within their
// sigma, where the zero-mean prior would miss it by the whole bias.
TEST(Calibrate, WithoutRestSwayingPausesGiveTheBias) {
  const Simulation& simulation = HalfHourDay();
  Recording swaying = simulation.recording;
  const Eigen::Vector3d added_rad_s = Eigen::Vector3d(1.2, -0.8, 0.9) * kDegToRad;
  std::size_t swaying_samples = 0;
  for (std::size_t k = 0; k < swaying.size(); ++k) {
    const double t_s = swaying.t_s[k];
    swaying.gyro_rad_s[k] += added_rad_s;
    if (simulation.truth.activity[TruthIndex(simulation.truth, t_s)] != Activity::kRest) continue;
    // Sway about every axis, 3 deg/s at 0.6-0.9 Hz: a net turn below a degree.
    swaying.gyro_rad_s[k] += 3.0 * kDegToRad *
                             Eigen::Vector3d(std::sin(2.0 * kPi * 0.6 * t_s),
                                             std::sin(2.0 * kPi * 0.75 * t_s + 1.0),
                                             std::sin(2.0 * kPi * 0.9 * t_s + 2.0));
    ++swaying_samples;
  }
  ASSERT_GT(swaying_samples, 100u * 60u);  // a minute or more of standing
  const CalibrationResult result = Calibrate(swaying, FastOptions());
  ASSERT_TRUE(result.offset_observable);
  EXPECT_EQ(result.rest_windows, 0u);
  EXPECT_GT(result.quiet_pauses, 0u);
  const Eigen::Vector3d truth = MeanTruthBias(simulation.truth) + added_rad_s;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(result.bias_source[axis], "quiet");
    const double error = result.bias_mean_rad_s[axis] - truth[axis];
    EXPECT_LT(std::abs(error), 3.0 * result.bias_sigma_rad_s[axis]) << axis;
    EXPECT_LT(std::abs(error) * kRadToDeg, 0.3) << axis;
  }
}

TEST(Calibrate, StairsInLevelWalkingDoNotDragTheSpline) {
  GaitScenario scenario;
  scenario.offset_initial_deg = 15.0;
  scenario.offset_drift_deg_per_h = 0.0;
  scenario.bouts = {Bout(Activity::kWalk, 240), Bout(Activity::kStairsUp, 40),
                    Bout(Activity::kWalk, 60), Bout(Activity::kStairsDown, 40),
                    Bout(Activity::kWalk, 240)};
  const Simulation simulation = SimulateGait(scenario, 77);
  const CalibrationResult result = Calibrate(simulation.recording, FastOptions());
  ASSERT_TRUE(result.offset_observable);
  double worst_stairs_deg = 0.0, stairs_grid_sum = 0.0;
  std::size_t stairs_windows = 0;
  for (const WindowEstimate& e : result.windows) {
    const std::size_t i = TruthIndex(simulation.truth, e.t_center_s);
    const Activity activity = simulation.truth.activity[i];
    if (activity != Activity::kStairsUp && activity != Activity::kStairsDown) continue;
    worst_stairs_deg = std::max(worst_stairs_deg,
                                std::abs(WrapHalfTurnDeg(e.offset_deg - simulation.truth.offset_deg[i])));
    if (e.grid_deg) stairs_grid_sum += std::abs(WrapHalfTurnDeg(*e.grid_deg - 15.0));
    ++stairs_windows;
  }
  ASSERT_GT(stairs_windows, 60u);
  // The stairs do move the raw grid (that is the paper's failure mode) ...
  EXPECT_GT(stairs_grid_sum / static_cast<double>(stairs_windows), 4.0);
  // ... but not the spline.
  EXPECT_LT(worst_stairs_deg, 1.0);
  EXPECT_TRUE(result.steps.empty());
}

// Ten minutes of walking, a minute's rest with one re-seat in it, ten more minutes: each
// side's mean offset is then known to about 0.15 degrees.
GaitScenario ReseatBetweenTwoWalks(double reseat_step_deg, double drift_deg_per_h) {
  GaitScenario scenario;
  scenario.offset_initial_deg = 5.0;
  scenario.offset_drift_deg_per_h = drift_deg_per_h;
  scenario.reseat_steps = 1;
  scenario.reseat_step_deg = reseat_step_deg;
  scenario.bouts = {Bout(Activity::kWalk, 600), Bout(Activity::kRest, 60),
                    Bout(Activity::kWalk, 600)};
  return scenario;
}

TEST(Calibrate, LocatesAReseatStepInsteadOfSmearingIt) {
  const Simulation simulation = SimulateGait(ReseatBetweenTwoWalks(6.0, 0.0), 5);
  const auto& truth = simulation.truth;
  const double true_step_deg = truth.offset_deg.back() - truth.offset_deg.front();
  ASSERT_GT(std::abs(true_step_deg), 2.0);
  const CalibrationResult result = Calibrate(simulation.recording, FastOptions());
  ASSERT_EQ(result.steps.size(), 1u);
  EXPECT_NEAR(result.steps[0].size_deg, true_step_deg, 0.5);
  // A reported step is at least three of its own sigmas from zero (StepStands).
  EXPECT_GE(std::abs(result.steps[0].size_deg), 3.0 * result.steps[0].sigma_deg);
  EXPECT_GT(result.steps[0].t_s, 595.0);
  EXPECT_LT(result.steps[0].t_s, 665.0);
  // Right after the step the spline already has the new offset.
  const Errors errors = WalkingErrors(result, truth);
  EXPECT_LT(errors.spline_rms_deg, 0.5);
}

// A band that creeps fast (8 deg/h, a 2.7 deg ramp over the 20 minutes) and is re-seated
// in the middle, on six simulated days: the step's size, between the pieces' data edges, is
// the truth across the pause on average. Without a drift the random walk is flat where
// each piece's data end, lags the creep there by about a knot interval, and adds that lag
// to every step (+0.27 deg on average on these days, the same sign on 5 of 6).
TEST(Calibrate, AStepInACreepingBandIsMeasuredWithoutTheCreepsLag) {
  const GaitScenario scenario = ReseatBetweenTwoWalks(4.0, 8.0);
  CalibrationOptions without_drift = FastOptions();
  without_drift.offset_drift_prior_deg_per_h = 0.0;

  constexpr int kDays = 6;
  double drifting_error_sum_deg = 0.0, flat_error_sum_deg = 0.0, drift_sum_deg_per_h = 0.0;
  for (std::uint64_t seed = 1; seed <= kDays; ++seed) {
    const Simulation simulation = SimulateGait(scenario, seed);
    const auto& truth = simulation.truth;
    const CalibrationResult drifting = Calibrate(simulation.recording, FastOptions());
    const CalibrationResult flat = Calibrate(simulation.recording, without_drift);
    ASSERT_EQ(drifting.steps.size(), 1u) << "seed " << seed;
    ASSERT_EQ(flat.steps.size(), 1u) << "seed " << seed;
    const ReseatStep& step = drifting.steps[0];
    const double truth_across_deg = truth.offset_deg[TruthIndex(truth, step.pause_end_s)] -
                                    truth.offset_deg[TruthIndex(truth, step.pause_begin_s)];
    drifting_error_sum_deg += step.size_deg - truth_across_deg;
    flat_error_sum_deg += flat.steps[0].size_deg - truth_across_deg;
    drift_sum_deg_per_h += drifting.offset_drift_deg_per_h;
    EXPECT_EQ(flat.offset_drift_deg_per_h, 0.0);
  }
  const double drifting_bias_deg = drifting_error_sum_deg / kDays;
  const double flat_bias_deg = flat_error_sum_deg / kDays;
  EXPECT_LE(std::abs(drifting_bias_deg), 0.15);
  EXPECT_GE(flat_bias_deg - drifting_bias_deg, 0.15)
      << "mean size error without drift " << flat_bias_deg << ", with " << drifting_bias_deg;
  // The prior (10 deg/h) shrinks a drift that 20 minutes measure to about 4 deg/h.
  EXPECT_NEAR(drift_sum_deg_per_h / kDays, 8.0, 2.0);
}

TEST(Calibrate, ARecordingWithoutWalkingIsUnobservable) {
  GaitScenario scenario;
  scenario.bouts = {Bout(Activity::kRest, 300), Bout(Activity::kFidget, 30),
                    Bout(Activity::kRest, 300)};
  const Simulation simulation = SimulateGait(scenario, 3);
  const CalibrationResult result = Calibrate(simulation.recording, FastOptions());
  EXPECT_FALSE(result.offset_observable);
  EXPECT_TRUE(result.offset.empty());
  EXPECT_FALSE(result.unobservable_reason.empty());
}

// Dropouts every 0.4 s (3 samples lost each time) leave no piece of half a window: no
// window at all, which the result calls unobservable rather than the solve meeting it.
TEST(Calibrate, ARecordingWithoutAWholeWindowIsUnobservable) {
  const Simulation& simulation = HalfHourDay();
  Recording broken;
  for (std::size_t k = 0; k < simulation.recording.size(); ++k) {
    if (k % 40 == 1 || k % 40 == 2 || k % 40 == 3) continue;
    broken.t_s.push_back(simulation.recording.t_s[k]);
    broken.gyro_rad_s.push_back(simulation.recording.gyro_rad_s[k]);
  }
  ASSERT_TRUE(SegmentIntoWindows(broken.t_s, {}).windows.empty());
  const CalibrationResult result = Calibrate(broken, FastOptions());
  EXPECT_FALSE(result.offset_observable);
  EXPECT_FALSE(result.unobservable_reason.empty());
}

TEST(Calibrate, ResultDoesNotDependOnTheThreadCount) {
  const Simulation& simulation = HalfHourDay();
  CalibrationOptions one = FastOptions(), two = FastOptions();
  one.threads = 1;
  two.threads = 2;
  const CalibrationResult a = Calibrate(simulation.recording, one);
  const CalibrationResult b = Calibrate(simulation.recording, two);
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    ASSERT_EQ(a.windows[w].offset_deg, b.windows[w].offset_deg) << "window " << w;
    ASSERT_EQ(a.windows[w].sigma_deg, b.windows[w].sigma_deg) << "window " << w;
    ASSERT_EQ(a.windows[w].weight, b.windows[w].weight) << "window " << w;
  }
  EXPECT_EQ(a.bias_mean_rad_s, b.bias_mean_rad_s);
  EXPECT_EQ(a.solver.final_cost, b.solver.final_cost);
}

TEST(Calibrate, SigmaIsNeitherTinyNorHuge) {
  const Simulation& simulation = HalfHourDay();
  const CalibrationResult result = Calibrate(simulation.recording, FastOptions());
  double ratio2 = 0.0;
  std::size_t count = 0;
  for (const WindowEstimate& e : result.windows) {
    const std::size_t i = TruthIndex(simulation.truth, e.t_center_s);
    if (!IsLevelWalking(simulation.truth.activity[i])) continue;
    ASSERT_GT(e.sigma_deg, 0.0);
    ratio2 += std::pow(WrapHalfTurnDeg(e.offset_deg - simulation.truth.offset_deg[i]) / e.sigma_deg, 2);
    ++count;
  }
  // One recording's errors are correlated along the spline, so this is a loose check; the
  // benchmark checks calibration over many seeds.
  const double rms_ratio = std::sqrt(ratio2 / static_cast<double>(count));
  EXPECT_GT(rms_ratio, 0.2);
  EXPECT_LT(rms_ratio, 3.0);
}

TEST(Calibrate, ClippedWindowsAreFlaggedAndLeftOut) {
  const Simulation& simulation = HalfHourDay();
  const CalibrationResult clean = Calibrate(simulation.recording, FastOptions());
  EXPECT_EQ(clean.saturated_windows, 0u);
  // A gyro with a +-344 deg/s range clips the fastest swings.
  const double rail_rad_s = 6.0;
  Recording clipped = simulation.recording;
  for (auto& g : clipped.gyro_rad_s) g = g.cwiseMax(-rail_rad_s).cwiseMin(rail_rad_s);
  const CalibrationResult result = Calibrate(clipped, FastOptions());
  ASSERT_TRUE(result.offset_observable);
  EXPECT_GT(result.saturated_windows, 20u);
  std::size_t flagged = 0;
  for (const WindowEstimate& e : result.windows) {
    if (e.role != WindowRole::kSaturated) continue;
    ++flagged;
    EXPECT_EQ(e.weight, 0.0);
  }
  EXPECT_EQ(flagged, result.saturated_windows);
  EXPECT_LE(WalkingErrors(result, simulation.truth).spline_rms_deg, 0.5);
}

TEST(CalibrationOptions, RefusesBadValuesNamingTheOption) {
  CalibrationOptions options;
  options.knot_spacing_s = -5.0;
  try {
    options.Validate();
    FAIL() << "a negative knot spacing was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--knot-spacing"), std::string::npos);
  }
  // Bounds that keep the int64-nanosecond splines and the windows in range hold for
  // library callers too, not only on the command line.
  const auto refused = [](CalibrationOptions bad, const std::string& option) {
    try {
      bad.Validate();
    } catch (const UsageError& e) {
      return std::string(e.what()).find(option) != std::string::npos;
    }
    return false;
  };
  CalibrationOptions huge_knots;
  huge_knots.knot_spacing_s = 1e300;
  EXPECT_TRUE(refused(huge_knots, "--knot-spacing"));
  CalibrationOptions huge_bias_knots;
  huge_bias_knots.bias_knot_spacing_s = 1e12;
  EXPECT_TRUE(refused(huge_bias_knots, "--bias-knot-spacing"));
  CalibrationOptions tiny_window;
  tiny_window.windows.length_s = 1e-300;
  EXPECT_TRUE(refused(tiny_window, "--window"));
  CalibrationOptions long_window;
  long_window.windows.length_s = 2 * 86400.0;
  EXPECT_TRUE(refused(long_window, "--window"));
  EXPECT_NO_THROW(CalibrationOptions{}.Validate());
}

}  // namespace
}  // namespace shankcal
