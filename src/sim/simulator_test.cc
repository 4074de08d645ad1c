#include "shankcal/angles.h"
#include "shankcal/simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "shankcal/errors.h"
#include "testing/test_files.h"
#include "testing/test_seed.h"

namespace shankcal {
namespace {


using testing::SeedFromTestName;

using testing::DatasetPath;

GaitScenario Dataset(const std::string& file) { return LoadScenario(DatasetPath(file)); }

ActivityBout Bout(Activity activity, double duration_s, double speed_m_s = 1.3,
                  double curve_radius_m = 65.0) {
  ActivityBout b;
  b.activity = activity;
  b.duration_s = duration_s;
  b.speed_m_s = speed_m_s;
  b.curve_radius_m = curve_radius_m;
  return b;
}

// The TRUTH row (every 0.1 s) at or before time t_s.
std::size_t TruthRow(const Simulation& sim, double t_s) {
  const auto row = static_cast<std::size_t>(std::floor(t_s * 10.0 + 1e-9));
  return std::min(row, sim.truth.t_s.size() - 1);
}

bool IsGait(Activity a) { return a != Activity::kRest && a != Activity::kFidget; }

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(),
                                          v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

double MedianAbsoluteDeviation(const std::vector<double>& v) {
  const double m = Median(v);
  std::vector<double> deviation;
  for (double x : v) deviation.push_back(std::abs(x - m));
  return Median(deviation);
}

double FractionWithin(const std::vector<double>& v, double bound) {
  std::size_t inside = 0;
  for (double x : v) inside += std::abs(x) <= bound ? 1 : 0;
  return v.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(v.size());
}

// ---- An independent STL sweep (kept apart from src/stl.cc on purpose) ---------------

// Angle between u and Exp(w dt) u: a rotation by a = |w| dt about n = w / |w| moves u
// along a chord of 2 sin(a/2) |n x u|, and the chord's angle is 2 asin(chord / 2).
double StepAngle(const Eigen::Vector3d& w, const Eigen::Vector3d& u, double dt) {
  const double rate = w.norm();
  if (rate == 0.0) return 0.0;
  const double half_chord = std::sin(0.5 * rate * dt) * (w / rate).cross(u).norm();
  return 2.0 * std::asin(std::min(1.0, half_chord));
}

struct WindowEstimate {
  double t_center_s;
  double grid_error_deg;     // 1-degree sweep minimiser minus truth, wrapped to +-90
  double refined_error_deg;  // the same with a parabola through the three best cells
};

// Sweeps theta over (-90, 90] in 1 degree steps for each 1 s window whose truth rows all
// carry `activity`, bias-corrected with the truth bias at the window's centre.
std::vector<WindowEstimate> SweepWindows(const Simulation& sim, Activity activity) {
  const Recording& rec = sim.recording;
  const SimulationTruth& truth = sim.truth;
  std::vector<Eigen::Vector3d> axes;
  for (int deg = -89; deg <= 90; ++deg) {
    axes.emplace_back(std::sin(deg * kDegToRad), 0.0, std::cos(deg * kDegToRad));
  }
  std::vector<WindowEstimate> estimates;
  std::vector<double> stl(axes.size());
  const double window_s = 1.0;
  std::size_t first = 0;
  for (double t0 = 0.0; t0 + window_s <= rec.t_s.back(); t0 += window_s) {
    while (first < rec.size() && rec.t_s[first] < t0) ++first;
    std::size_t end = first;
    while (end + 1 < rec.size() && rec.t_s[end] < t0 + window_s) ++end;
    const auto truth_begin = static_cast<std::size_t>(std::ceil(t0 * 10.0 - 1e-9));
    const auto truth_end =
        static_cast<std::size_t>(std::ceil((t0 + window_s) * 10.0 - 1e-9));
    bool wanted = truth_end <= truth.t_s.size();
    for (std::size_t j = truth_begin; wanted && j < truth_end; ++j) {
      wanted = truth.activity[j] == activity;
    }
    if (!wanted) continue;
    const std::size_t center = (truth_begin + truth_end) / 2;
    const Eigen::Vector3d& bias = truth.bias_rad_s[center];
    std::fill(stl.begin(), stl.end(), 0.0);
    for (std::size_t k = first; k < end; ++k) {
      const double dt = rec.t_s[k + 1] - rec.t_s[k];
      const Eigen::Vector3d w = rec.gyro_rad_s[k] - bias;
      for (std::size_t i = 0; i < axes.size(); ++i) stl[i] += StepAngle(w, axes[i], dt);
    }
    const std::size_t best =
        static_cast<std::size_t>(std::min_element(stl.begin(), stl.end()) - stl.begin());
    const std::size_t n = axes.size();
    const double left = stl[(best + n - 1) % n], mid = stl[best],
                 right = stl[(best + 1) % n];
    const double curvature = left - 2.0 * mid + right;
    const double shift = curvature > 0.0 ? 0.5 * (left - right) / curvature : 0.0;
    const double grid_deg = static_cast<double>(best) - 89.0;
    const double truth_deg = truth.offset_deg[center];
    estimates.push_back({t0 + 0.5 * window_s, WrapHalfTurnDeg(grid_deg - truth_deg),
                         WrapHalfTurnDeg(grid_deg + shift - truth_deg)});
  }
  return estimates;
}

struct SweepFigures {
  std::size_t windows = 0;
  double median_deg = 0, mad_deg = 0, within_1deg = 0, within_3deg = 0;
  double refined_median_deg = 0, refined_mad_deg = 0, refined_rms_deg = 0;
};

SweepFigures Summarize(const std::vector<WindowEstimate>& estimates) {
  std::vector<double> grid, refined;
  double sum_squares = 0.0;
  for (const WindowEstimate& e : estimates) {
    grid.push_back(e.grid_error_deg);
    refined.push_back(e.refined_error_deg);
    sum_squares += e.refined_error_deg * e.refined_error_deg;
  }
  SweepFigures f;
  f.windows = estimates.size();
  f.median_deg = Median(grid);
  f.mad_deg = MedianAbsoluteDeviation(grid);
  f.within_1deg = FractionWithin(grid, 1.0);
  f.within_3deg = FractionWithin(grid, 3.0);
  f.refined_median_deg = Median(refined);
  f.refined_mad_deg = MedianAbsoluteDeviation(refined);
  f.refined_rms_deg = std::sqrt(
      sum_squares / static_cast<double>(std::max<std::size_t>(1, refined.size())));
  return f;
}

void Report(const char* what, const SweepFigures& f) {
  std::printf(
      "[ measured ] %s: %zu windows, grid error median %.2f deg, MAD %.2f deg, "
      "within 1 deg %.1f%%, within 3 deg %.1f%%; refined median %.2f, MAD %.2f, "
      "RMS %.2f deg\n",
      what, f.windows, f.median_deg, f.mad_deg, 100.0 * f.within_1deg,
      100.0 * f.within_3deg, f.refined_median_deg, f.refined_mad_deg, f.refined_rms_deg);
}

// ---- Determinism and sampling -------------------------------------------------------

TEST(SimulateGait, SameSeedGivesIdenticalSamples) {
  const GaitScenario scenario = Dataset("fig2_straight.json");
  const Simulation a = SimulateGait(scenario, 7);
  const Simulation b = SimulateGait(scenario, 7);
  ASSERT_EQ(a.recording.size(), b.recording.size());
  ASSERT_EQ(a.recording.accel_m_s2.size(), a.recording.size());
  for (std::size_t k = 0; k < a.recording.size(); ++k) {
    ASSERT_EQ(a.recording.t_s[k], b.recording.t_s[k]);
    ASSERT_EQ(a.recording.gyro_rad_s[k], b.recording.gyro_rad_s[k]) << "sample " << k;
    ASSERT_EQ(a.recording.accel_m_s2[k], b.recording.accel_m_s2[k]) << "sample " << k;
  }
  EXPECT_EQ(a.truth.offset_deg, b.truth.offset_deg);
  EXPECT_EQ(a.truth.activity, b.truth.activity);
}

TEST(SimulateGait, DifferentSeedsGiveDifferentSamples) {
  const GaitScenario scenario = Dataset("fig2_straight.json");
  const Simulation a = SimulateGait(scenario, 7);
  const Simulation b = SimulateGait(scenario, 8);
  ASSERT_EQ(a.recording.size(), b.recording.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.recording.size(); ++k) {
    differing += (a.recording.gyro_rad_s[k] - b.recording.gyro_rad_s[k]).norm() > 1e-3;
  }
  EXPECT_GT(differing, a.recording.size() / 2);
}

TEST(SimulateGait, SampleTimesAreExactlyKOverRate) {
  GaitScenario scenario = Dataset("day_2h.json");
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const double rate_hz = scenario.sample_rate_hz;
  ASSERT_EQ(sim.recording.size(), static_cast<std::size_t>(2.0 * 3600.0 * rate_hz));
  for (std::size_t k = 0; k < sim.recording.size(); ++k) {
    ASSERT_EQ(sim.recording.t_s[k], static_cast<double>(k) / rate_hz) << "sample " << k;
  }
  // Truth rows every 0.1 s, also exact.
  for (std::size_t j = 0; j < sim.truth.t_s.size(); ++j) {
    ASSERT_EQ(sim.truth.t_s[j], static_cast<double>(j) / 10.0);
  }
  EXPECT_GE(sim.truth.t_s.back(), sim.recording.t_s.back() - 0.1);
}

TEST(SimulateGait, RefusesAnInvalidScenario) {
  GaitScenario scenario;
  EXPECT_THROW(SimulateGait(scenario, 1), std::invalid_argument);  // no bouts, no hours
  scenario.bouts = {Bout(Activity::kWalk, 10.0)};
  scenario.sample_rate_hz = 0.0;
  EXPECT_THROW(SimulateGait(scenario, 1), std::invalid_argument);
  scenario.sample_rate_hz = 100.0;
  scenario.reseat_steps = 1;  // a re-seat needs a rest bout
  EXPECT_THROW(SimulateGait(scenario, 1), std::invalid_argument);
}

TEST(ActivityLabel, SpellsTheTruthLabels) {
  EXPECT_STREQ(ActivityLabel(Activity::kWalk), "walk");
  EXPECT_STREQ(ActivityLabel(Activity::kCurve), "curve");
  EXPECT_STREQ(ActivityLabel(Activity::kTurn), "turn");
  EXPECT_STREQ(ActivityLabel(Activity::kStairsUp), "stairs_up");
  EXPECT_STREQ(ActivityLabel(Activity::kStairsDown), "stairs_down");
  EXPECT_STREQ(ActivityLabel(Activity::kRest), "rest");
  EXPECT_STREQ(ActivityLabel(Activity::kFidget), "fidget");
}

// ---- Kinematics ---------------------------------------------------------------------

// The gyro samples follow the design's integration model exactly: chaining
// Exp(w_k dt_k) from one rest to the next predicts where gravity ends up in the sensor,
// and the accelerometer (gravity only, at rest) agrees.
TEST(SimulateGait, IntegratedRatesCarryGravityFromRestToRest) {
  GaitScenario scenario;
  scenario.bouts = {
      Bout(Activity::kRest, 20.0),   Bout(Activity::kWalk, 20.0),
      Bout(Activity::kTurn, 1.5),    Bout(Activity::kCurve, 20.0, 1.5, 20.0),
      Bout(Activity::kFidget, 15.0), Bout(Activity::kRest, 20.0)};
  scenario.sitting_probability = 1.0;  // the least sway
  scenario.bias_initial_deg_s = scenario.bias_drift_deg_s = 0.0;
  scenario.noise_density_deg_s = scenario.accel_noise_m_s2 = 0.0;
  scenario.offset_drift_deg_per_h = 0.0;
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const Recording& rec = sim.recording;
  const std::size_t k0 = 1000, k1 = 9000;  // t = 10 s and 90 s, both at rest
  Eigen::Matrix3d start_from_now = Eigen::Matrix3d::Identity();
  for (std::size_t k = k0; k < k1; ++k) {
    const Eigen::Vector3d step = rec.gyro_rad_s[k] * (rec.t_s[k + 1] - rec.t_s[k]);
    const double angle = step.norm();
    if (angle > 0.0)
      start_from_now = start_from_now * Eigen::AngleAxisd(angle, step / angle);
  }
  const Eigen::Vector3d predicted = start_from_now.transpose() * rec.accel_m_s2[k0];
  const Eigen::Vector3d measured = rec.accel_m_s2[k1];
  const double angle_deg =
      std::atan2(predicted.cross(measured).norm(), predicted.dot(measured)) * kRadToDeg;
  EXPECT_LT(angle_deg, 0.05);
  EXPECT_NEAR(measured.norm(), 9.81, 0.02);
}

// Per-stride peaks of the sagittal rate (sensor rate, bias-corrected, projected on the
// true flexion axis u(theta)) in steady walking at 1.3 m/s.
TEST(SimulateGait, MidSwingPeakRateIsShankLike) {
  const GaitScenario scenario = Dataset("straight_walk.json");
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const Recording& rec = sim.recording;
  std::vector<double> peaks;
  double peak = 0.0, most_negative = 0.0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const std::size_t j = TruthRow(sim, rec.t_s[k]);
    const double theta = sim.truth.offset_deg[j] * kDegToRad;
    const Eigen::Vector3d u(std::sin(theta), 0.0, std::cos(theta));
    const double sagittal_deg_s =
        (rec.gyro_rad_s[k] - sim.truth.bias_rad_s[j]).dot(u) * kRadToDeg;
    if (rec.t_s[k] < 3.0) continue;
    most_negative = std::min(most_negative, sagittal_deg_s);
    if (sagittal_deg_s > 150.0) {
      peak = std::max(peak, sagittal_deg_s);
    } else if (peak > 0.0) {
      peaks.push_back(peak);
      peak = 0.0;
    }
  }
  ASSERT_GT(peaks.size(), 250u);  // about 0.95 strides/s over 5 min
  std::sort(peaks.begin(), peaks.end());
  const double p10 = peaks[peaks.size() / 10], p50 = peaks[peaks.size() / 2],
               p90 = peaks[peaks.size() * 9 / 10];
  std::printf(
      "[ measured ] stride peaks at 1.3 m/s: p10 %.0f, median %.0f, p90 %.0f deg/s; "
      "most negative %.0f deg/s\n",
      p10, p50, p90, most_negative);
  EXPECT_GE(p10, 300.0);
  EXPECT_LE(p90, 400.0);
  // Stance and pre-swing run backwards, well below the swing peak.
  EXPECT_LT(most_negative, -80.0);
  EXPECT_GT(most_negative, -0.8 * p50);
}

TEST(SimulateGait, CadenceAndSwingGrowWithSpeed) {
  auto strides_and_peak = [](double speed_m_s) {
    GaitScenario scenario;
    scenario.offset_initial_deg = 0.0;  // u = z
    scenario.bouts = {Bout(Activity::kWalk, 60.0, speed_m_s)};
    const Simulation sim = SimulateGait(scenario, 3);
    int strides = 0;
    double peak = 0.0;
    bool above = false;
    for (const Eigen::Vector3d& g : sim.recording.gyro_rad_s) {
      const double z_deg_s = g.z() * kRadToDeg;
      if (!above && z_deg_s > 150.0) ++strides;
      above = z_deg_s > 150.0;
      peak = std::max(peak, z_deg_s);
    }
    return std::make_pair(strides, peak);
  };
  const auto slow = strides_and_peak(0.8), fast = strides_and_peak(1.8);
  // Cadence 0.8 -> 1.1 strides/s over a minute.
  EXPECT_NEAR(slow.first, 48, 4);
  EXPECT_NEAR(fast.first, 66, 4);
  EXPECT_GT(fast.second, slow.second + 50.0);
}

// ---- Schedule, offset and bias ------------------------------------------------------

TEST(SimulateGait, DailyScheduleCoversTheHoursWithPlausibleBouts) {
  GaitScenario scenario = Dataset("day_14h.json");
  scenario.sample_rate_hz = 10.0;  // the schedule does not depend on the rate
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const SimulationTruth& truth = sim.truth;
  const double hours_s = scenario.hours * 3600.0;
  EXPECT_NEAR(sim.recording.t_s.back(), hours_s, 0.2);
  EXPECT_NEAR(truth.t_s.back(), hours_s, 0.2);

  std::size_t walking = 0;
  std::vector<int> seen(7, 0);
  for (Activity a : truth.activity) {
    walking += IsGait(a) ? 1 : 0;
    seen[static_cast<int>(a)] = 1;
  }
  const double walking_fraction =
      static_cast<double>(walking) / static_cast<double>(truth.activity.size());
  std::printf("[ measured ] 14 h day: walking-type fraction %.3f\n", walking_fraction);
  EXPECT_GE(walking_fraction, 0.25);
  EXPECT_LE(walking_fraction, 0.35);
  for (int a = 0; a < 7; ++a)
    EXPECT_EQ(seen[a], 1) << ActivityLabel(static_cast<Activity>(a));

  // Runs of one kind: walking episodes 30 s - 10 min (the last piece may overrun a
  // little), stairs 10-40 s, fidgeting 10-60 s, sharp turns 1-2 s. The day's last run
  // may be cut short.
  std::size_t run_start = 0;
  for (std::size_t j = 1; j <= truth.activity.size(); ++j) {
    const bool ends = j == truth.activity.size() ||
                      IsGait(truth.activity[j]) != IsGait(truth.activity[run_start]);
    if (!ends) continue;
    const double length_s = static_cast<double>(j - run_start) / 10.0;
    if (IsGait(truth.activity[run_start]) && j < truth.activity.size()) {
      EXPECT_GE(length_s, 29.0) << "walking episode at " << truth.t_s[run_start];
      EXPECT_LE(length_s, 660.0) << "walking episode at " << truth.t_s[run_start];
    }
    run_start = j;
  }
  std::size_t bout_start = 0;
  for (std::size_t j = 1; j < truth.activity.size(); ++j) {
    if (truth.activity[j] == truth.activity[bout_start]) continue;
    const double length_s = static_cast<double>(j - bout_start) / 10.0;
    const Activity a = truth.activity[bout_start];
    if (a == Activity::kStairsUp || a == Activity::kStairsDown) {
      EXPECT_GE(length_s, 9.9);
      EXPECT_LE(length_s, 40.1);
    } else if (a == Activity::kFidget) {
      EXPECT_GE(length_s, 9.9);
      EXPECT_LE(length_s, 60.1);
    } else if (a == Activity::kTurn) {
      EXPECT_GE(length_s, 0.9);
      EXPECT_LE(length_s, 2.1);
    }
    bout_start = j;
  }
}

TEST(SimulateGait, OffsetDriftsAndReseatsAsConfigured) {
  const GaitScenario scenario = Dataset("day_2h.json");
  ASSERT_EQ(scenario.reseat_steps, 1);
  GaitScenario fast = scenario;
  fast.sample_rate_hz = 10.0;
  const Simulation sim = SimulateGait(fast, SeedFromTestName());
  const SimulationTruth& truth = sim.truth;
  EXPECT_DOUBLE_EQ(truth.offset_deg.front(), scenario.offset_initial_deg);

  // Take out the linear drift; what is left are the re-seats, each a jump within 0.5 s.
  const double drift_per_row = scenario.offset_drift_deg_per_h / 36000.0;
  std::vector<double> step_sizes;
  double open_step = 0.0;
  for (std::size_t j = 0; j + 1 < truth.offset_deg.size(); ++j) {
    const double change = truth.offset_deg[j + 1] - truth.offset_deg[j] - drift_per_row;
    if (std::abs(change) > 1e-9) {
      EXPECT_EQ(truth.activity[j], Activity::kRest) << "re-seat at t = " << truth.t_s[j];
      open_step += change;
    } else if (open_step != 0.0) {
      step_sizes.push_back(open_step);
      open_step = 0.0;
    }
  }
  ASSERT_EQ(step_sizes.size(), 1u);
  EXPECT_GE(std::abs(step_sizes[0]), 0.75 * scenario.reseat_step_deg);
  EXPECT_LE(std::abs(step_sizes[0]), 1.25 * scenario.reseat_step_deg);
  const double hours = truth.t_s.back() / 3600.0;
  EXPECT_NEAR(truth.offset_deg.back() - truth.offset_deg.front() - step_sizes[0],
              scenario.offset_drift_deg_per_h * hours, 1e-6);
  EXPECT_NEAR(scenario.offset_drift_deg_per_h * scenario.hours, 10.0, 1e-9);
}

TEST(SimulateGait, BiasIsSmallSmoothAndInTheSamples) {
  GaitScenario scenario = Dataset("day_14h.json");
  scenario.sample_rate_hz = 10.0;
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const SimulationTruth& truth = sim.truth;
  double sum_magnitude = 0.0, max_magnitude = 0.0, max_minute_change = 0.0;
  Eigen::Vector3d lowest = truth.bias_rad_s[0], highest = truth.bias_rad_s[0];
  for (std::size_t j = 0; j < truth.bias_rad_s.size(); ++j) {
    const double magnitude = truth.bias_rad_s[j].norm() * kRadToDeg;
    sum_magnitude += magnitude;
    max_magnitude = std::max(max_magnitude, magnitude);
    lowest = lowest.cwiseMin(truth.bias_rad_s[j]);
    highest = highest.cwiseMax(truth.bias_rad_s[j]);
    if (j >= 600) {
      max_minute_change =
          std::max(max_minute_change,
                   (truth.bias_rad_s[j] - truth.bias_rad_s[j - 600]).norm() * kRadToDeg);
    }
  }
  EXPECT_NEAR(truth.bias_rad_s[0].norm() * kRadToDeg, scenario.bias_initial_deg_s, 1e-12);
  const double mean_magnitude =
      sum_magnitude / static_cast<double>(truth.bias_rad_s.size());
  std::printf(
      "[ measured ] bias over 14 h: mean |b| %.3f deg/s, max %.3f, largest change "
      "per minute %.4f deg/s, spread %.3f deg/s\n",
      mean_magnitude, max_magnitude, max_minute_change,
      (highest - lowest).maxCoeff() * kRadToDeg);
  EXPECT_GT(mean_magnitude, 0.05);
  EXPECT_LT(mean_magnitude, 0.2);
  EXPECT_LT(max_magnitude, 0.3);
  EXPECT_LT(max_minute_change, 0.005);                         // hours, not minutes
  EXPECT_GT((highest - lowest).maxCoeff() * kRadToDeg, 0.02);  // it does drift

  // In long rests the mean gyro is the truth bias (sway and noise average out).
  std::size_t checked = 0;
  std::size_t bout_start = 0;
  const Recording& rec = sim.recording;
  for (std::size_t j = 1; j < truth.activity.size(); ++j) {
    if (truth.activity[j] == truth.activity[bout_start]) continue;
    const bool long_rest =
        truth.activity[bout_start] == Activity::kRest && j - bout_start >= 3000;  // 5 min
    if (long_rest) {
      const std::size_t first = bout_start + 50, last = j - 50;  // clear of transitions
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t k = first; k < last; ++k) mean += rec.gyro_rad_s[k];
      mean /= static_cast<double>(last - first);
      const Eigen::Vector3d expected = truth.bias_rad_s[(first + last) / 2];
      EXPECT_LT((mean - expected).norm() * kRadToDeg, 0.005)
          << "rest at " << truth.t_s[first];
      ++checked;
    }
    bout_start = j;
  }
  EXPECT_GT(checked, 5u);
}

// ---- The truth is what STL finds ----------------------------------------------------

// The 1-degree sweep per 1 s window is centred on the truth in level walking. The
// scatter is real (one stride per window, random-phase off-axis motion, wobble): the
// design's goal of 95% within 1 degree is out of reach for that reason, so the bounds
// below are the measured figures with a margin.
TEST(TruthMatchesStl, StraightWalkingSweepIsCentredOnTheTruth) {
  const GaitScenario scenario = Dataset("straight_walk.json");
  ASSERT_EQ(scenario.offset_drift_deg_per_h, 0.0);
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const SweepFigures f = Summarize(SweepWindows(sim, Activity::kWalk));
  Report("straight walking, 5 min", f);
  ASSERT_GE(f.windows, 295u);
  EXPECT_LE(std::abs(f.median_deg), 1.0);
  EXPECT_LE(std::abs(f.refined_median_deg), 0.3);
  EXPECT_LE(f.mad_deg, 2.0);  // real level walking: about 2 degrees
  EXPECT_LE(f.refined_rms_deg, 2.8);
  EXPECT_GE(f.within_1deg, 0.40);
  EXPECT_GE(f.within_3deg, 0.80);
}

// Several seeds pooled: no bias hides below one recording's scatter.
TEST(TruthMatchesStl, PooledWalksShowNoBias) {
  GaitScenario scenario = Dataset("straight_walk.json");
  std::vector<WindowEstimate> pooled;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    scenario.offset_initial_deg = -30.0 + 25.0 * static_cast<double>(seed);  // any mount
    const Simulation sim = SimulateGait(scenario, SeedFromTestName() + seed);
    const std::vector<WindowEstimate> e = SweepWindows(sim, Activity::kWalk);
    pooled.insert(pooled.end(), e.begin(), e.end());
  }
  const SweepFigures f = Summarize(pooled);
  Report("straight walking, 4 x 5 min pooled", f);
  double mean = 0.0;
  for (const WindowEstimate& e : pooled) mean += e.refined_error_deg;
  mean /= static_cast<double>(pooled.size());
  EXPECT_LE(std::abs(f.median_deg), 1.0);
  EXPECT_LE(std::abs(f.refined_median_deg), 0.2);
  EXPECT_LE(std::abs(mean), 0.2);
}

// The paper's Fig. 2: the whole walk's STL against theta in 5 degree steps bottoms out
// at the true 5 degrees.
TEST(TruthMatchesStl, Fig2SummedStlIsLowestAtTheTrueOffset) {
  const GaitScenario scenario = Dataset("fig2_straight.json");
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const Recording& rec = sim.recording;
  double best_stl = std::numeric_limits<double>::infinity(), best_deg = 0.0;
  double worst_stl = 0.0;
  for (int deg = -85; deg <= 90; deg += 5) {
    const Eigen::Vector3d u(std::sin(deg * kDegToRad), 0.0, std::cos(deg * kDegToRad));
    double stl = 0.0;
    for (std::size_t k = 0; k + 1 < rec.size(); ++k) {
      const std::size_t j = TruthRow(sim, rec.t_s[k]);
      if (sim.truth.activity[j] != Activity::kWalk) continue;
      stl += StepAngle(rec.gyro_rad_s[k] - sim.truth.bias_rad_s[j], u,
                       rec.t_s[k + 1] - rec.t_s[k]);
    }
    if (stl < best_stl) {
      best_stl = stl;
      best_deg = deg;
    }
    worst_stl = std::max(worst_stl, stl);
  }
  std::printf(
      "[ measured ] fig2: summed STL lowest at %.0f deg (%.1f rad; worst %.1f rad)\n",
      best_deg, best_stl, worst_stl);
  EXPECT_EQ(best_deg, scenario.offset_initial_deg);
  EXPECT_GT(worst_stl, 5.0 * best_stl);  // a sharp, well-defined minimum
}

TEST(TruthMatchesStl, CurveReadsCloseToTheTruth) {
  const GaitScenario scenario = Dataset("fig3_curve.json");
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  const SweepFigures f = Summarize(SweepWindows(sim, Activity::kCurve));
  Report("fig3 curve (65 m radius)", f);
  ASSERT_GE(f.windows, 150u);
  EXPECT_LE(std::abs(f.median_deg), 1.0);
  EXPECT_LE(f.mad_deg, 2.0);
}

TEST(TruthMatchesStl, StairsDeviateMoreThanLevelWalking) {
  GaitScenario scenario;
  scenario.offset_initial_deg = 12.0;
  scenario.bouts = {Bout(Activity::kWalk, 60.0), Bout(Activity::kStairsUp, 40.0, 1.0),
                    Bout(Activity::kWalk, 30.0), Bout(Activity::kStairsDown, 40.0, 1.0),
                    Bout(Activity::kWalk, 60.0)};
  const Simulation sim = SimulateGait(scenario, SeedFromTestName());
  auto median_abs = [](const std::vector<WindowEstimate>& e) {
    std::vector<double> a;
    for (const WindowEstimate& w : e) a.push_back(std::abs(w.grid_error_deg));
    return Median(a);
  };
  const std::vector<WindowEstimate> walk = SweepWindows(sim, Activity::kWalk);
  std::vector<WindowEstimate> stairs = SweepWindows(sim, Activity::kStairsUp);
  const std::vector<WindowEstimate> down = SweepWindows(sim, Activity::kStairsDown);
  Report("stairs up", Summarize(stairs));
  Report("stairs down", Summarize(down));
  stairs.insert(stairs.end(), down.begin(), down.end());
  ASSERT_GE(stairs.size(), 70u);
  EXPECT_GT(median_abs(stairs), median_abs(walk) + 5.0);
  // The stair axis leaves the level one by about stairs_axis_tilt_deg.
  EXPECT_NEAR(Median([&] {
                std::vector<double> v;
                for (const WindowEstimate& w : stairs) v.push_back(w.grid_error_deg);
                return v;
              }()),
              scenario.stairs_axis_tilt_deg, 0.25 * scenario.stairs_axis_tilt_deg);
}

// ---- Scenario files -----------------------------------------------------------------

TEST(LoadScenario, ReadsEveryDatasetFile) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::string(SHANKCAL_SOURCE_DIR) + "/datasets")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    GaitScenario scenario;
    ASSERT_NO_THROW(scenario = LoadScenario(entry.path().string()));
    EXPECT_EQ(scenario.name, entry.path().stem().string());
    EXPECT_FALSE(scenario.description.empty());
    EXPECT_TRUE(scenario.hours > 0.0 || !scenario.bouts.empty());
    ++count;
  }
  EXPECT_GE(count, 5u);
}

TEST(LoadScenario, DatasetsSayWhatTheyReproduce) {
  const GaitScenario fig2 = Dataset("fig2_straight.json");
  EXPECT_EQ(fig2.offset_initial_deg, 5.0);
  double walking_s = 0.0;
  for (const ActivityBout& b : fig2.bouts) {
    if (b.activity == Activity::kWalk) walking_s += b.duration_s;
  }
  EXPECT_NEAR(walking_s, 60.0, 1e-9);

  const GaitScenario fig3 = Dataset("fig3_curve.json");
  EXPECT_EQ(fig3.offset_initial_deg, 12.0);
  std::vector<double> speeds;
  for (const ActivityBout& b : fig3.bouts) {
    if (b.activity != Activity::kCurve) continue;
    EXPECT_EQ(b.curve_radius_m, 65.0);
    EXPECT_NEAR(b.speed_m_s * b.duration_s, 90.0, 5.0);  // about 90 m each way
    speeds.push_back(b.speed_m_s);
  }
  ASSERT_EQ(speeds.size(), 3u);
  EXPECT_TRUE(speeds[0] < speeds[1] && speeds[1] < speeds[2]);  // slow, mid, fast

  const GaitScenario day2 = Dataset("day_2h.json");
  EXPECT_EQ(day2.hours, 2.0);
  EXPECT_EQ(day2.reseat_steps, 1);
  const GaitScenario day14 = Dataset("day_14h.json");
  EXPECT_EQ(day14.hours, 14.0);
  EXPECT_NEAR(day14.offset_drift_deg_per_h * day14.hours, 10.0, 0.5);
  const GaitScenario straight = Dataset("straight_walk.json");
  ASSERT_EQ(straight.bouts.size(), 1u);
  EXPECT_EQ(straight.bouts[0].duration_s, 300.0);
  EXPECT_EQ(straight.offset_drift_deg_per_h, 0.0);
}

class LoadScenarioErrors : public ::testing::Test {
 protected:
  // Writes `json` to a scratch file and returns the InputError that loading it raises.
  InputError LoadError(const std::string& json) {
    const std::string path =
        ::testing::TempDir() + "shankcal_scenario_" +
        ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json";
    {
      std::ofstream out(path);
      out << json;
    }
    try {
      LoadScenario(path);
    } catch (const InputError& e) {
      std::filesystem::remove(path);
      return e;
    }
    std::filesystem::remove(path);
    ADD_FAILURE() << "no InputError for " << json;
    return InputError(path, 0, "", "none");
  }
};

TEST_F(LoadScenarioErrors, UnknownKeyIsNamed) {
  const InputError e = LoadError(R"({"name": "x", "hours": 1, "offset_inital_deg": 3})");
  EXPECT_EQ(e.column(), "offset_inital_deg");
  EXPECT_NE(std::string(e.what()).find("offset_inital_deg"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST_F(LoadScenarioErrors, UnknownBoutKeyIsNamedWithItsBout) {
  const InputError e = LoadError(
      R"({"bouts": [{"activity": "walk", "duration_s": 5},
                    {"activity": "rest", "duration_s": 5, "sped_m_s": 1}]})");
  EXPECT_EQ(e.column(), "bouts[1].sped_m_s");
  EXPECT_EQ(e.line(), 2u);  // the second bout's line, where the typo is
  EXPECT_NE(std::string(e.what()).find(":2: field 'bouts[1].sped_m_s'"), std::string::npos)
      << e.what();
}

TEST_F(LoadScenarioErrors, WrongTypeNamesTheField) {
  const InputError e = LoadError(R"({"hours": "fourteen"})");
  EXPECT_EQ(e.column(), "hours");
  EXPECT_NE(std::string(e.what()).find("number"), std::string::npos);
  EXPECT_EQ(LoadError(R"({"hours": 1, "reseat_steps": 1.5})").column(), "reseat_steps");
  EXPECT_EQ(LoadError(R"({"bouts": [{"activity": 3, "duration_s": 5}]})").column(),
            "bouts[0].activity");
}

TEST_F(LoadScenarioErrors, BadValuesAreRefused) {
  EXPECT_EQ(LoadError(R"({"bouts": [{"activity": "jog", "duration_s": 5}]})").column(),
            "bouts[0].activity");
  EXPECT_EQ(LoadError(R"({"bouts": [{"activity": "walk", "duration_s": -5}]})").column(),
            "bouts[0].duration_s");
  EXPECT_EQ(LoadError(R"({"bouts": [{"activity": "walk"}]})").column(),
            "bouts[0].duration_s");
  EXPECT_EQ(LoadError(R"({"hours": 1, "sample_rate_hz": 0})").column(), "sample_rate_hz");
  EXPECT_EQ(LoadError(R"({"name": "no schedule"})").column(), "bouts");
  EXPECT_EQ(LoadError(R"([1, 2])").column(), "");
  const InputError syntax = LoadError(R"({"hours": 1,})");
  EXPECT_NE(std::string(syntax.what()).find("JSON"), std::string::npos);
}

TEST(LoadScenario, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenario(DatasetPath("no_such_scenario.json")), InputError);
}

}  // namespace
}  // namespace shankcal
