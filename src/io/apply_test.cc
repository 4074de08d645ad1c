// Applying a calibration: OUT.json read back exactly, a known rotation undone to rounding,
// and the whole chain (simulate, calibrate, apply, grid) leaving no offset behind.
#include "shankcal/angles.h"
#include "shankcal/apply.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shankcal/calibration.h"
#include "shankcal/calibration_file.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "testing/test_files.h"
#include "testing/test_seed.h"

namespace shankcal {
namespace {

namespace fs = std::filesystem;

using testing::SeedFromTestName;

using testing::ReadFile;
using testing::TestDirectory;

void WriteFile(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Cli() { return SHANKCAL_CLI_PATH; }

ActivityBout Bout(Activity activity, double duration_s) {
  ActivityBout bout;
  bout.activity = activity;
  bout.duration_s = duration_s;
  return bout;
}

// A calibration with a constant offset and a constant bias, as a hand would write it.
std::string ConstantCalibrationJson(double offset_deg, const Eigen::Vector3d& bias_rad_s,
                                    double t_end_s) {
  std::ostringstream json;
  json.precision(17);
  const int knots = static_cast<int>(t_end_s / 120.0) + 4;
  json << "{\"offset_observable\": true, \"bias_model\": \"constant\", \"bias_rad_s\": ["
       << bias_rad_s.x() << ", " << bias_rad_s.y() << ", " << bias_rad_s.z() << "],"
       << "\"offset\": {\"knot_spacing_s\": 120, \"segments\": [{\"t_begin_s\": 0, \"t_end_s\": "
       << t_end_s << ", \"start_s\": 0, \"knots_deg\": [";
  for (int j = 0; j < knots; ++j) json << (j ? ", " : "") << offset_deg;
  json << "]}]}, \"steps\": []}";
  return json.str();
}

// Random leg-frame rates and specific forces: what the calibration must give back.
Recording RandomLegRecording(std::uint64_t seed, std::size_t samples) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rate(-5.0, 5.0), force(-12.0, 12.0);
  Recording leg;
  for (std::size_t k = 0; k < samples; ++k) {
    leg.t_s.push_back(0.01 * static_cast<double>(k));
    leg.gyro_rad_s.emplace_back(rate(rng), rate(rng), rate(rng));
    leg.accel_m_s2.emplace_back(force(rng), force(rng), force(rng));
  }
  return leg;
}

TEST(ApplyTest, AKnownConstantRotationAndBiasAreUndoneExactly) {
  const double offset_deg = 23.0;
  const Eigen::Vector3d bias_rad_s(0.011, -0.023, 0.0047);
  const Recording leg = RandomLegRecording(SeedFromTestName(), 2000);
  Recording sensor = leg;
  const Eigen::Matrix3d sensor_from_leg = SensorFromLeg(offset_deg * kDegToRad);
  for (std::size_t k = 0; k < leg.size(); ++k) {
    sensor.gyro_rad_s[k] = sensor_from_leg * leg.gyro_rad_s[k] + bias_rad_s;
    sensor.accel_m_s2[k] = sensor_from_leg * leg.accel_m_s2[k];
  }
  const CalibrationFile calibration = ParseCalibrationJson(
      ConstantCalibrationJson(offset_deg, bias_rad_s, leg.t_s.back()), "constant.json");
  const Recording back = ApplyCalibration(sensor, calibration);
  ASSERT_EQ(back.size(), leg.size());
  ASSERT_TRUE(back.has_accel());
  for (std::size_t k = 0; k < leg.size(); ++k) {
    EXPECT_NEAR((back.gyro_rad_s[k] - leg.gyro_rad_s[k]).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR((back.accel_m_s2[k] - leg.accel_m_s2[k]).norm(), 0.0, 1e-12) << k;
    EXPECT_EQ(back.t_s[k], leg.t_s[k]);
  }
}

// The same through files and the CLI: the leg-frame rates of what the file holds.
TEST(ApplyTest, TheCliUndoesAKnownRotationToRounding) {
  const TestDirectory dir;
  const double offset_deg = 23.0;
  const Eigen::Vector3d bias_rad_s(0.011, -0.023, 0.0047);
  Recording sensor = RandomLegRecording(SeedFromTestName(), 1500);
  WriteRecordingCsv((dir / "in.csv").string(), sensor);
  WriteFile(dir / "cal.json", ConstantCalibrationJson(offset_deg, bias_rad_s, 20.0));
  ASSERT_EQ(RunShell(Cli() + " apply " + (dir / "in.csv").string() + " --calibration " +
                     (dir / "cal.json").string() + " --out " + (dir / "leg.csv").string() +
                     " >/dev/null 2>" + (dir / "err").string()),
            0)
      << ReadFile(dir / "err");
  const Recording in = ReadRecordingCsv((dir / "in.csv").string());
  const Recording out = ReadRecordingCsv((dir / "leg.csv").string());
  ASSERT_EQ(out.size(), in.size());
  ASSERT_TRUE(out.has_accel());
  const Eigen::Matrix3d leg_from_sensor = SensorFromLeg(offset_deg * kDegToRad).transpose();
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Eigen::Vector3d expected_gyro = leg_from_sensor * (in.gyro_rad_s[k] - bias_rad_s);
    EXPECT_NEAR((out.gyro_rad_s[k] - expected_gyro).cwiseAbs().maxCoeff(), 0.0, 1e-9) << k;
    EXPECT_NEAR((out.accel_m_s2[k] - leg_from_sensor * in.accel_m_s2[k]).cwiseAbs().maxCoeff(), 0.0,
                1e-7);
    EXPECT_EQ(out.t_s[k], in.t_s[k]);  // times keep every digit
  }
}

// Twelve minutes of walking (with rests and stairs) at 15 degrees and a visible bias.
Simulation WalkingAt15Degrees(std::uint64_t seed) {
  GaitScenario scenario;
  scenario.name = "apply round trip";
  scenario.offset_initial_deg = 15.0;
  scenario.offset_drift_deg_per_h = 0.0;
  scenario.bias_initial_deg_s = 0.5;
  scenario.bouts = {Bout(Activity::kWalk, 200), Bout(Activity::kRest, 60),
                    Bout(Activity::kWalk, 150), Bout(Activity::kStairsUp, 30),
                    Bout(Activity::kWalk, 150), Bout(Activity::kRest, 60),
                    Bout(Activity::kWalk, 120)};
  return SimulateGait(scenario, seed);
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

bool IsLevelWalking(Activity activity) {
  return activity == Activity::kWalk || activity == Activity::kCurve;
}

TEST(ApplyTest, SimulateCalibrateApplyLeavesNoOffset) {
  const TestDirectory dir;
  const Simulation simulation = WalkingAt15Degrees(SeedFromTestName());
  WriteRecordingCsv((dir / "rec.csv").string(), simulation.recording);
  const std::string quiet = " >/dev/null 2>" + (dir / "err").string();
  ASSERT_EQ(RunShell(Cli() + " calibrate " + (dir / "rec.csv").string() + " --out " +
                     (dir / "cal.json").string() + quiet),
            0)
      << ReadFile(dir / "err");
  ASSERT_EQ(RunShell(Cli() + " apply " + (dir / "rec.csv").string() + " --calibration " +
                     (dir / "cal.json").string() + " --out " + (dir / "leg.csv").string() + quiet),
            0)
      << ReadFile(dir / "err");

  const Recording leg = ReadRecordingCsv((dir / "leg.csv").string());
  const auto& truth = simulation.truth;
  auto truth_index = [&](double t_s) {
    const auto i = static_cast<std::size_t>(std::llround((t_s - truth.t_s[0]) / 0.1));
    return std::min(i, truth.t_s.size() - 1);
  };
  // Each walking window's own grid minimiser, on the applied file (about 0) and on the
  // original against the truth (its scatter, which no calibration can remove).
  auto walking_grid = [&](const Recording& recording) {
    std::vector<GridWindowResult> walking;
    for (const GridWindowResult& window :
         RunGridSearch(recording, SegmentIntoWindows(recording.t_s, WindowOptions{}))) {
      if (IsLevelWalking(truth.activity[truth_index(window.t_center_s)]) &&
          window.single_axis_score() >= 0.3) {
        walking.push_back(window);
      }
    }
    return walking;
  };
  std::vector<double> applied_deg, applied_abs_deg, original_error_abs_deg;
  for (const GridWindowResult& window : walking_grid(leg)) {
    applied_deg.push_back(window.grid_deg);
    applied_abs_deg.push_back(std::abs(window.grid_deg));
  }
  for (const GridWindowResult& window : walking_grid(simulation.recording)) {
    original_error_abs_deg.push_back(std::abs(
        WrapHalfTurnDeg(window.grid_deg - truth.offset_deg[truth_index(window.t_center_s)])));
  }
  ASSERT_GT(applied_deg.size(), 400u);
  EXPECT_LE(std::abs(Median(applied_deg)), 1.0);
  // Per-window scatter (about 2 degrees) sets the floor of median |grid|: applying must
  // not add to it (beyond the half degree that whole-degree minimisers round by).
  EXPECT_LE(Median(applied_abs_deg), Median(original_error_abs_deg) + 0.5);

  // The bias is gone: at rest the leg-frame rates average to what the truth's bias-free
  // rates do (the simulated sitting still sways a little).
  Eigen::Vector3d applied_sum = Eigen::Vector3d::Zero(), truth_sum = Eigen::Vector3d::Zero();
  std::size_t rest_count = 0;
  for (std::size_t k = 0; k < leg.size(); ++k) {
    const std::size_t i = truth_index(leg.t_s[k]);
    if (truth.activity[i] != Activity::kRest) continue;
    applied_sum += leg.gyro_rad_s[k];
    truth_sum += SensorFromLeg(truth.offset_deg[i] * kDegToRad).transpose() *
                 (simulation.recording.gyro_rad_s[k] - truth.bias_rad_s[i]);
    ++rest_count;
  }
  ASSERT_GT(rest_count, 1000u);
  EXPECT_LT((applied_sum - truth_sum).norm() / static_cast<double>(rest_count) / kDegToRad, 0.01);
}

TEST(CalibrationFileTest, ReadsBackWhatCalibrateWrote) {
  const Simulation simulation = WalkingAt15Degrees(SeedFromTestName());
  for (BiasModel model : {BiasModel::kSpline, BiasModel::kConstant}) {
    CalibrationOptions options;
    options.bias_model = model;
    const CalibrationResult result = Calibrate(simulation.recording, options);
    ASSERT_TRUE(result.offset_observable);
    RunInfo run{"rec.csv", {}, "test", {}};
    run.read.gyro_unit = GyroUnit::kDegPerSecond;
    run.read.axes = AxisMapping::Parse("-z,y,x");
    const CalibrationFile file =
        ParseCalibrationJson(CalibrationJson(result, options, run), "cal.json");
    ASSERT_TRUE(file.offset_observable);
    EXPECT_EQ(file.bias_model, model);
    EXPECT_EQ(file.read.gyro_unit, GyroUnit::kDegPerSecond);
    EXPECT_EQ(file.read.axes.ToString(), "-z,y,x");
    ASSERT_EQ(file.offset.size(), result.offset.size());
    EXPECT_EQ(file.steps.size(), result.steps.size());
    const double t_end = simulation.recording.t_s.back();
    for (double t = -30.0; t < t_end + 30.0; t += 0.37) {
      EXPECT_NEAR(file.OffsetDeg(t), result.OffsetDeg(t), 1e-9) << t;
      EXPECT_NEAR((file.BiasRadS(t) - result.BiasRadS(t)).norm(), 0.0, 1e-12) << t;
    }
  }
}

// The InputError a calibration text must raise.
std::string ParseError(const std::string& text) {
  try {
    ParseCalibrationJson(text, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << text;
  return "";
}

TEST(CalibrationFileTest, BadContentNamesTheFileAndTheField) {
  const std::string good = ConstantCalibrationJson(10.0, Eigen::Vector3d::Zero(), 100.0);
  EXPECT_NO_THROW(ParseCalibrationJson(good, "good.json"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"{not json", "not valid JSON"},
      {"[1, 2]", "JSON object"},
      {"{}", "'offset_observable'"},
      {replaced("\"knots_deg\"", "\"knots\""), "'offset.segments[0].knots_deg': is required"},
      {replaced("\"start_s\": 0", "\"start_s\": \"zero\""),
       "'offset.segments[0].start_s': must be a number"},
      {replaced("\"knot_spacing_s\": 120", "\"knot_spacing_s\": -1"),
       "'offset.knot_spacing_s': must be positive"},
      {replaced("\"bias_rad_s\": [", "\"bias_rad_s\": [1, "), "'bias_rad_s': must hold 3 numbers"},
      {replaced("\"constant\"", "\"linear\""), "'bias_model'"},
      {replaced("\"segments\": [", "\"segments\": [[], "),
       "'offset.segments[0]': must be an object"},
  };
  for (const Case& c : cases) {
    const std::string message = ParseError(c.text);
    EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << message << "\nexpected: " << c.expected;
  }
  try {
    LoadCalibrationJson("/nonexistent/cal.json");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cal.json"), std::string::npos);
  }
}

// A calibration pretty-printed and edited by hand (`python3 -m json.tool`): the message
// names the bad value's line, counted here from the text itself.
TEST(CalibrationFileTest, BadContentInALaidOutFileNamesItsLine) {
  nlohmann::json calibration = nlohmann::json::parse(
      ConstantCalibrationJson(10.0, Eigen::Vector3d::Zero(), 100.0));
  calibration["offset"]["segments"][0]["knots_deg"][1] = "ten";
  const std::string text = calibration.dump(2);
  const std::size_t at = text.find("\"ten\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line = 1 + static_cast<std::size_t>(
                                   std::count(text.begin(), text.begin() + at, '\n'));
  ASSERT_GT(line, 1u);
  const std::string message = ParseError(text);
  EXPECT_NE(message.find("bad.json:" + std::to_string(line) +
                         ": field 'offset.segments[0].knots_deg[1]': must be a number"),
            std::string::npos)
      << message;
}

TEST(ApplyTest, AnUnobservableCalibrationIsRefused) {
  const CalibrationFile file = ParseCalibrationJson(
      "{\"offset_observable\": false, \"unobservable_reason\": \"no walking\"}", "rest.json");
  EXPECT_FALSE(file.offset_observable);
  EXPECT_THROW(ApplyCalibration(RandomLegRecording(1, 10), file), UnobservableError);

  const TestDirectory dir;
  WriteRecordingCsv((dir / "in.csv").string(), RandomLegRecording(2, 200));
  WriteFile(dir / "rest.json",
            "{\"offset_observable\": false, \"unobservable_reason\": \"no walking\"}");
  EXPECT_EQ(RunShell(Cli() + " apply " + (dir / "in.csv").string() + " --calibration " +
                     (dir / "rest.json").string() + " --out " + (dir / "leg.csv").string() +
                     " >/dev/null 2>" + (dir / "err").string()),
            3);
  const std::string err = ReadFile(dir / "err");
  EXPECT_NE(err.find("offset_observable"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "leg.csv"));
}

TEST(ApplyTest, RefusesToWriteOverItsInputsAndLeavesNoPartialFile) {
  const TestDirectory dir;
  const std::string in = (dir / "in.csv").string(), cal = (dir / "cal.json").string();
  WriteRecordingCsv(in, RandomLegRecording(3, 200));
  WriteFile(cal, ConstantCalibrationJson(5.0, Eigen::Vector3d::Zero(), 2.0));
  const std::string before = ReadFile(in);
  const std::string quiet = " >/dev/null 2>/dev/null";
  EXPECT_EQ(RunShell(Cli() + " apply " + in + " --calibration " + cal + " --out " + in + quiet), 5);
  EXPECT_EQ(RunShell(Cli() + " apply " + in + " --calibration " + cal + " --out " + cal + quiet),
            5);
  EXPECT_EQ(ReadFile(in), before);
  // A bad calibration is an input error (exit 2), and nothing is written.
  WriteFile(dir / "bad.json", "{\"offset_observable\": true}");
  EXPECT_EQ(RunShell(Cli() + " apply " + in + " --calibration " + (dir / "bad.json").string() +
                     " --out " + (dir / "leg.csv").string() + quiet),
            2);
  EXPECT_FALSE(fs::exists(dir / "leg.csv"));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace shankcal
