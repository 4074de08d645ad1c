// Checks on real recordings that nobody here made (../shared/realdata, see its
// SOURCES.md). They are not part of the repository: every test skips when absent.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/grid_search.h"
#include "shankcal/stl.h"
#include "testing/ncsu_labels.h"

namespace shankcal {
namespace {


std::string RealDataPath(const std::string& name) {
  return std::string(SHANKCAL_SHARED_DIR) + "/realdata/" + name;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

#define SKIP_IF_ABSENT(path) \
  if (!Exists(path)) GTEST_SKIP() << path << " is not here (../shared is not part of a clone)"

using testing::NcsuLabelAt;
using testing::ReadNcsuLabels;

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

bool IsSwinging(const GridWindowResult& w) {
  return w.single_axis_score() >= 0.3 && w.stl_mean_rad >= 20.0 * kDegToRad;
}

Recording ReadNcsu(const std::string& path) {
  CsvReadOptions options;
  options.axes = AxisMapping::Parse("-z,y,x");
  return ReadRecordingCsv(path, options);
}

TEST(RealData, NcsuLevelWalkingGivesATightPerWindowSpread) {
  const std::string path = RealDataPath("ncsu_terrain_s001_01_shin_40hz.csv");
  SKIP_IF_ABSENT(path);
  const Recording recording = ReadNcsu(path);
  const auto labels = ReadNcsuLabels(RealDataPath("ncsu_terrain_s001_01_shin_40hz.labels.csv"));
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
  const auto grid = RunGridSearch(recording, segmentation);
  std::vector<double> level;
  for (const auto& w : grid) {
    if (IsSwinging(w) && NcsuLabelAt(labels, w.t_center_s) == 0) level.push_back(w.grid_deg);
  }
  ASSERT_GT(level.size(), 300u);
  const double median = Median(level);
  std::vector<double> deviations;
  for (double g : level) deviations.push_back(std::abs(WrapHalfTurnDeg(g - median)));
  // SOURCES.md: level walking gives per-window spreads (MAD) of about 2 degrees.
  EXPECT_LE(Median(deviations), 3.0);
}

TEST(RealData, GridAgreesWithTheAttitudeTrackingSweepOnRealWindows) {
  for (const char* name : {"ncsu_terrain_s002_04_shin_40hz.csv", "realworld_s1_shin_walking_50hz.csv"}) {
    const std::string path = RealDataPath(name);
    SKIP_IF_ABSENT(path);
    const Recording recording =
        std::string(name).rfind("ncsu", 0) == 0 ? ReadNcsu(path) : ReadRecordingCsv(path);
    const Segmentation segmentation = SegmentIntoWindows(recording.t_s, {});
    const auto grid = RunGridSearch(recording, segmentation);
    std::size_t active = 0, agree = 0;
    for (std::size_t w = 0; w < grid.size() && active < 250; ++w) {
      if (!IsSwinging(grid[w])) continue;
      ++active;
      int best_deg = 0;
      double best = INFINITY;
      for (int a = -89; a <= 90; ++a) {
        const double stl =
            WindowStlByAttitudeTrackingRad(recording, segmentation.windows[w], a * kDegToRad);
        if (stl < best) {
          best = stl;
          best_deg = a;
        }
      }
      if (std::abs(WrapHalfTurnDeg(grid[w].grid_deg - best_deg)) <= 1.0) ++agree;
    }
    ASSERT_GT(active, 100u) << name;
    EXPECT_GE(static_cast<double>(agree), 0.97 * static_cast<double>(active)) << name;
  }
}

// A known rotation about y (a ramp plus a step) and a constant bias, injected into a real
// recording, come back out of the calibration as the difference against the clean run.
TEST(RealData, InjectedRampStepAndBiasAreRecoveredOnNcsu) {
  const std::string path = RealDataPath("ncsu_terrain_s002_04_shin_40hz.csv");
  SKIP_IF_ABSENT(path);
  const Recording clean = ReadNcsu(path);
  const double t_end = clean.t_s.back();
  const double step_t = 0.55 * t_end;
  // The step goes into a pause of the walk, as a re-seat would.
  const auto injected_deg = [&](double t) { return 4.0 * t / t_end + (t > step_t ? 5.0 : 0.0); };
  const Eigen::Vector3d added_bias(0.003, -0.002, 0.004);
  Recording injected = clean;
  for (std::size_t k = 0; k < injected.size(); ++k) {
    injected.gyro_rad_s[k] =
        SensorFromLeg(injected_deg(injected.t_s[k]) * kDegToRad) * clean.gyro_rad_s[k] + added_bias;
  }
  CalibrationOptions options;
  const CalibrationResult a = Calibrate(clean, options);
  const CalibrationResult b = Calibrate(injected, options);
  ASSERT_TRUE(a.offset_observable);
  ASSERT_TRUE(b.offset_observable);
  double error2 = 0.0;
  std::size_t count = 0;
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    const double t = a.windows[w].t_center_s;
    if (std::abs(t - step_t) < 60.0 || a.windows[w].role != WindowRole::kInformative) continue;
    const double recovered = WrapHalfTurnDeg(b.windows[w].offset_deg - a.windows[w].offset_deg);
    error2 += std::pow(recovered - injected_deg(t), 2);
    ++count;
  }
  ASSERT_GT(count, 500u);
  EXPECT_LT(std::sqrt(error2 / static_cast<double>(count)), 0.5);
  // The clean run's bias seen through the injected rotation, plus the added bias.
  Eigen::Vector3d expected_bias = added_bias;
  for (const WindowEstimate& e : a.windows) {
    expected_bias += SensorFromLeg(injected_deg(e.t_center_s) * kDegToRad) * e.bias_rad_s /
                     static_cast<double>(a.windows.size());
  }
  EXPECT_LT((b.bias_mean_rad_s - expected_bias).norm(), 0.001);
}

// A band that creeps steadily does not make a re-seat look larger: a +5 deg step put into
// NCSU s005_02's 8 s pause at 742-750 s, alone and with a ramp of 4 deg over the recording
// (0.04 deg of it across the pause). The drifting random walk follows the ramp to each
// piece's edge; held without drift, each edge lagged it and the step took the lags in.
// Measured: 5.08 -> 5.20 deg with the drift, 4.97 -> 5.48 without.
TEST(RealData, ASteadyCreepDoesNotEnlargeAReseatStep) {
  const std::string path = RealDataPath("ncsu_terrain_s005_02_shin_40hz.csv");
  SKIP_IF_ABSENT(path);
  const Recording clean = ReadNcsu(path);
  const double t0 = clean.t_s.front(), span = clean.t_s.back() - t0, step_t = 746.0;
  const auto step_size_deg = [&](double ramp_deg, const CalibrationOptions& options) {
    Recording injected = clean;
    for (std::size_t k = 0; k < injected.size(); ++k) {
      const double t = injected.t_s[k];
      const double d_deg = ramp_deg * (t - t0) / span + (t >= step_t ? 5.0 : 0.0);
      injected.gyro_rad_s[k] = SensorFromLeg(d_deg * kDegToRad) * clean.gyro_rad_s[k];
    }
    const CalibrationResult result = Calibrate(injected, options);
    for (const ReseatStep& step : result.steps) {
      if (std::abs(step.t_s - step_t) < 30.0) return step.size_deg;
    }
    ADD_FAILURE() << "no step found near " << step_t << " s with a ramp of " << ramp_deg;
    return 0.0;
  };
  const CalibrationOptions drifting;
  CalibrationOptions without_drift;
  without_drift.offset_drift_prior_deg_per_h = 0.0;
  const double ramp_across_pause_deg = 4.0 * 8.0 / span;
  const double with_drift =
      step_size_deg(4.0, drifting) - step_size_deg(0.0, drifting) - ramp_across_pause_deg;
  const double flat =
      step_size_deg(4.0, without_drift) - step_size_deg(0.0, without_drift) - ramp_across_pause_deg;
  EXPECT_LT(std::abs(with_drift), 0.25);
  EXPECT_GT(flat, with_drift + 0.25) << "the ramp's share without the drift " << flat;
}

TEST(RealData, NcsuStairsUpDoNotMoveTheSpline) {
  for (const char* stem : {"ncsu_terrain_s001_01_shin_40hz", "ncsu_terrain_s002_04_shin_40hz",
                           "ncsu_terrain_s003_02_shin_40hz"}) {
    const std::string path = RealDataPath(std::string(stem) + ".csv");
    SKIP_IF_ABSENT(path);
    const Recording recording = ReadNcsu(path);
    const auto labels = ReadNcsuLabels(RealDataPath(std::string(stem) + ".labels.csv"));
    const CalibrationResult result = Calibrate(recording, CalibrationOptions{});
    ASSERT_TRUE(result.offset_observable) << stem;
    std::vector<double> level, stairs_up;
    for (const auto& e : result.windows) {
      const int label = NcsuLabelAt(labels, e.t_center_s);
      if (label == 0 && e.role == WindowRole::kInformative) level.push_back(e.offset_deg);
      if (label == 2) stairs_up.push_back(e.offset_deg);
    }
    ASSERT_GE(stairs_up.size(), 10u) << stem;
    const double level_offset = Median(level);
    for (double s : stairs_up) EXPECT_LT(std::abs(s - level_offset), 3.0) << stem;
  }
}

struct StillCells {
  Eigen::Vector3d mean_rad_s = Eigen::Vector3d::Zero();
  std::vector<long> cells;
};

// The recording's still 1 s cells (from its first sample, as the windows): enough samples,
// every axis' standard deviation below 1.5 deg/s and the mean rate below 5 deg/s
// (benchmarks/realdata_benchmark.py's reference), and the mean rate over them, rad/s.
StillCells FindStillCells(const Recording& recording) {
  std::map<long, std::vector<std::size_t>> cells;
  for (std::size_t k = 0; k < recording.size(); ++k) {
    cells[static_cast<long>(std::floor(recording.t_s[k] - recording.t_s[0] + 1e-9))].push_back(k);
  }
  std::vector<double> dt;
  for (std::size_t k = 1; k < recording.size(); ++k) {
    dt.push_back(recording.t_s[k] - recording.t_s[k - 1]);
  }
  const double enough = std::max(5.0, 0.5 / Median(dt));
  StillCells still;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double count = 0.0;
  for (const auto& [cell, samples] : cells) {
    if (static_cast<double>(samples.size()) < enough) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), square = Eigen::Vector3d::Zero();
    for (std::size_t k : samples) {
      mean += recording.gyro_rad_s[k];
      square += recording.gyro_rad_s[k].cwiseAbs2();
    }
    mean /= static_cast<double>(samples.size());
    square /= static_cast<double>(samples.size());
    const Eigen::Vector3d std_rad_s = (square - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    if (std_rad_s.maxCoeff() >= 1.5 * kDegToRad || mean.norm() >= 5.0 * kDegToRad) continue;
    for (std::size_t k : samples) sum += recording.gyro_rad_s[k];
    count += static_cast<double>(samples.size());
    still.cells.push_back(cell);
  }
  still.mean_rad_s = sum / count;
  return still;
}

Eigen::Vector3d StillCellsMean(const Recording& recording) {
  return FindStillCells(recording).mean_rad_s;
}

// The recording without its still cells and a second either side (the real-data
// benchmark's part 2).
Recording WithoutStillCells(const Recording& recording) {
  const std::vector<long> still = FindStillCells(recording).cells;
  const auto near_still = [&](long cell) {
    return std::any_of(still.begin(), still.end(),
                       [cell](long s) { return std::abs(s - cell) <= 1; });
  };
  Recording cut;
  cut.source = recording.source;
  cut.t_origin_ns = recording.t_origin_ns;
  for (std::size_t k = 0; k < recording.size(); ++k) {
    if (near_still(static_cast<long>(std::floor(recording.t_s[k] - recording.t_s[0] + 1e-9)))) {
      continue;
    }
    cut.t_s.push_back(recording.t_s[k]);
    cut.gyro_rad_s.push_back(recording.gyro_rad_s[k]);
    if (recording.has_accel()) cut.accel_m_s2.push_back(recording.accel_m_s2[k]);
  }
  return cut;
}

// A shared shin recording and its mapping (README, "Bring your own device"), with the
// turn of the leg frame that mapping leaves (README's table: RealWorld's z points left).
struct ShinFile {
  const char* file;
  const char* axes;
  const char* turn = "none";
};

// check(recording, file) on each of `files`, read with its mapping under a trace of its
// name; the test is skipped at the first one absent.
template <typename Check>
void ForEachShinFile(const std::vector<ShinFile>& files, const Check& check) {
  for (const ShinFile& c : files) {
    SCOPED_TRACE(c.file);
    const std::string path = RealDataPath(c.file);
    SKIP_IF_ABSENT(path);
    CsvReadOptions read;
    read.axes = AxisMapping::Parse(c.axes);
    check(ReadRecordingCsv(path, read), c);
  }
}

// Issue 11: with rest, the bias within 0.05 deg/s of the still windows' mean, per axis.
// On NCSU s003_02 (3 still cells) a window swaying at 1.6 deg/s about y had passed as rest
// and put the bias 0.53 deg/s off; on HuGaDB various_01_10_LS (a single still second) that
// and the zero-mean prior put it 0.62 deg/s off; on RealWorld's phone, whose bursts were
// cut as dropouts until stop 31, 0.067 deg/s off.
TEST(RealData, TheBiasWithRestIsTheStillWindowsMean) {
  const std::vector<ShinFile> files = {{"ncsu_terrain_s001_01_shin_40hz.csv", "-z,y,x"},
                                       {"ncsu_terrain_s003_02_shin_40hz.csv", "-z,y,x"},
                                       {"ncsu_terrain_s005_03_shin_40hz.csv", "-z,y,x"},
                                       {"hugadb_session01_LS.csv", "z,-x,-y"},
                                       {"hugadb_various_01_10_LS.csv", "z,-x,-y"},
                                       {"realworld_s1_shin_walking_50hz.csv", "-z,y,x"}};
  ForEachShinFile(files, [](const Recording& recording, const ShinFile&) {
    const CalibrationResult result = Calibrate(recording, {});
    ASSERT_TRUE(result.offset_observable);
    ASSERT_GT(result.rest_windows, 0u);
    const Eigen::Vector3d still_mean = StillCellsMean(recording);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(result.bias_source[axis], "rest");
      EXPECT_NEAR(result.bias_mean_rad_s[axis], still_mean[axis], 0.05 * kDegToRad)
          << "axis " << axis;
    }
  });
}

// Issue 11: with the rest cut out, the bias within 1 deg/s (norm) and each axis within 3
// of its sigma. On HuGaDB's left shin (an MPU-9250 whose bias is 1.0-1.6 deg/s) the
// zero-mean prior missed by 1.19 and 1.04 deg/s; the quiet pauses that the cut leaves
// (standing with sway) give it. RealWorld's phone (bias 1.8 deg/s) has a quiet
// pause of 4 s that its bursts cut into pieces until stop 31 (the prior: 1.81 deg/s off).
TEST(RealData, WithTheRestCutOutQuietPausesGiveTheBias) {
  const std::vector<ShinFile> files = {{"hugadb_session01_LS.csv", "z,-x,-y"},
                                       {"hugadb_various_01_11_LS.csv", "z,-x,-y"},
                                       {"realworld_s1_shin_walking_50hz.csv", "-z,y,x"}};
  ForEachShinFile(files, [](const Recording& recording, const ShinFile&) {
    const Eigen::Vector3d still_mean = StillCellsMean(recording);
    const CalibrationResult result = Calibrate(WithoutStillCells(recording), {});
    ASSERT_TRUE(result.offset_observable);
    EXPECT_EQ(result.rest_windows, 0u);
    EXPECT_GT(result.quiet_windows, 0u);
    const Eigen::Vector3d error = result.bias_mean_rad_s - still_mean;
    EXPECT_LT(error.norm() * kRadToDeg, 1.0);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(result.bias_source[axis], "quiet");
      EXPECT_LT(std::abs(error[axis]), 3.0 * result.bias_sigma_rad_s[axis]) << "axis " << axis;
    }
  });
}

// The leg frame (issue 12, item 5) on every shared shin recording with walking, with the
// mappings of README's "Bring your own device": forward from the swing, up from gravity
// while still, both resolved; RealWorld's mapping has z to the left (a half turn about y),
// the others none, HuGaDB's left shins included (its boards sit on the front of each shin
// with the same axes). The tilt comes out within 20 degrees.
TEST(RealData, TheLegFrameOfEveryShinRecording) {
  const std::vector<ShinFile> files = {
      {"ncsu_terrain_s001_01_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s002_04_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s003_02_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s004_01_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s004_02_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s005_02_shin_40hz.csv", "-z,y,x"},
      {"ncsu_terrain_s005_03_shin_40hz.csv", "-z,y,x"},
      {"hugadb_session01_LS.csv", "z,-x,-y"},
      {"hugadb_session01_RS.csv", "z,-x,-y"},
      {"hugadb_various_01_10_LS.csv", "z,-x,-y"},
      {"hugadb_various_01_10_RS.csv", "z,-x,-y"},
      {"hugadb_various_01_11_LS.csv", "z,-x,-y"},
      {"hugadb_various_01_11_RS.csv", "z,-x,-y"},
      {"hugadb_various_02_00_LS.csv", "z,-x,-y"},
      {"hugadb_various_02_00_RS.csv", "z,-x,-y"},
      {"realworld_s1_shin_walking_50hz.csv", "-z,y,x", "half turn about y"},
  };
  ForEachShinFile(files, [](const Recording& recording, const ShinFile& c) {
    const CalibrationResult result = Calibrate(recording, {});
    ASSERT_TRUE(result.offset_observable);
    EXPECT_EQ(result.leg_frame.TurnName(), c.turn);
    EXPECT_TRUE(result.leg_frame.forward_resolved);
    EXPECT_GT(std::abs(result.leg_frame.swing_skewness), 0.7);
    EXPECT_TRUE(result.leg_frame.up_resolved);
    EXPECT_EQ(result.leg_frame.gravity_from, "still");
    EXPECT_LT(std::abs(result.tilt.tilt_deg), 20.0);
  });
}

// The same recording at half its rate (every other sample, as a logger set to 20 Hz
// instead of 40 would write it) is another recording of the same kind: its offset moves by
// well under its sigma, and its bias by under its sigma on each axis. Measured over the 18
// shared recordings (benchmarks/realdata_perturbations.py): offsets by at most 0.33 of
// their sigma, the bias by at most 0.8 of it (NCSU s003_02, where a fourth rest window
// joins its three; not among these, which keep their rest).
TEST(RealData, HalfTheSampleRateMovesTheOffsetByLessThanItsSigma) {
  const std::vector<ShinFile> files = {{"ncsu_terrain_s001_01_shin_40hz.csv", "-z,y,x"},
                                       {"ncsu_terrain_s005_03_shin_40hz.csv", "-z,y,x"},
                                       {"hugadb_session01_RS.csv", "z,-x,-y"},
                                       {"realworld_s1_shin_walking_50hz.csv", "-z,y,x"}};
  ForEachShinFile(files, [](const Recording& recording, const ShinFile&) {
    Recording half;
    half.t_origin_ns = recording.t_origin_ns;
    half.source = recording.source;
    for (std::size_t k = 0; k < recording.size(); k += 2) {
      half.t_s.push_back(recording.t_s[k]);
      half.gyro_rad_s.push_back(recording.Gyro(k));
      if (recording.has_accel()) half.accel_m_s2.push_back(recording.accel_m_s2[k]);
    }
    const CalibrationResult full_rate = Calibrate(recording, {});
    const CalibrationResult half_rate = Calibrate(half, {});
    ASSERT_TRUE(full_rate.offset_observable);
    ASSERT_TRUE(half_rate.offset_observable);
    // The windows lie on the same grid (from the same first sample): the ones both used.
    std::map<long long, const WindowEstimate*> full_by_ms;
    for (const WindowEstimate& w : full_rate.windows) {
      if (w.used()) full_by_ms[std::llround(w.t_center_s * 1e3)] = &w;
    }
    double shift_sum_deg = 0.0, sigma_sum_deg = 0.0;
    int both = 0;
    for (const WindowEstimate& w : half_rate.windows) {
      const auto it = full_by_ms.find(std::llround(w.t_center_s * 1e3));
      if (!w.used() || it == full_by_ms.end()) continue;
      shift_sum_deg += w.offset_deg - it->second->offset_deg;
      sigma_sum_deg += it->second->sigma_deg;
      ++both;
    }
    ASSERT_GT(both, 30);
    const double shift_deg = shift_sum_deg / both, sigma_deg = sigma_sum_deg / both;
    EXPECT_LT(std::abs(shift_deg), 0.5 * sigma_deg) << "shift " << shift_deg << " deg";
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LT(std::abs(half_rate.bias_mean_rad_s[axis] - full_rate.bias_mean_rad_s[axis]),
                full_rate.bias_sigma_rad_s[axis])
          << "axis " << axis;
    }
  });
}

}  // namespace
}  // namespace shankcal
