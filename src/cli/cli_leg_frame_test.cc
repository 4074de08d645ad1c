// The leg frame through the `shankcal` tool (issue 12, item 5): calibrate decides the half
// turn that the offset cannot tell from the forward swing and, with an accelerometer, the
// sign of y from gravity, records it in OUT.json's leg_frame, and apply writes that leg
// frame, for the right and the left leg, a sensor upside down, on the lateral side or the
// front. Each case is the simulator's walk (a right-leg sensor on the lateral side) with
// its sensor frame turned, or mirrored into a left leg's.
#include "cli/cli_test_support.h"

#include <array>

namespace shankcal::cli_test {
namespace {

using Matrix = std::array<std::array<double, 3>, 3>;

constexpr Matrix kIdentity = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
// Half turns about the sensor's z (its face normal) and x: upside down.
constexpr Matrix kHalfTurnZ = {{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
constexpr Matrix kHalfTurnX = {{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
// The sensor turned by 90 degrees about the shank, from the lateral side to the front:
// its readings are R_y(90)^T w (z, which pointed to the right, now points forward).
constexpr Matrix kToFront = {{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};

// The simulator's file rewritten as a sensor turned by `turn` (file = turn S) would record
// it; `left`: first mirrored into the left leg's sensor on the lateral side (face to the
// left, y up, x backward: gyro (gx, -gy, -gz), accelerometer (-ax, ay, az)).
// `keep_accel` false drops ax,ay,az.
void WriteCase(const std::string& from, const std::string& to, const Matrix& turn, bool left,
               bool keep_accel = true) {
  Table table = ReadTable(from);
  for (const std::string prefix : {"g", "a"}) {
    const std::size_t first = table.Column(prefix + "x");
    // Mirroring a right leg's recording: the rate is a pseudovector, the force a vector.
    const std::array<double, 3> mirror =
        prefix == "g" ? std::array<double, 3>{1, -1, -1} : std::array<double, 3>{-1, 1, 1};
    for (auto& row : table.rows) {
      std::array<double, 3> v{};
      for (int i = 0; i < 3; ++i) {
        v[i] = std::stod(row[first + static_cast<std::size_t>(i)]) * (left ? mirror[i] : 1.0);
      }
      for (int i = 0; i < 3; ++i) {
        double turned = 0.0;
        for (int j = 0; j < 3; ++j) turned += turn[i][j] * v[j];
        char text[32];
        std::snprintf(text, sizeof text, "%.9g", turned);
        row[first + static_cast<std::size_t>(i)] = text;
      }
    }
  }
  if (!keep_accel) {
    const std::size_t ax = table.Column("ax");
    table.header.resize(ax);
    for (auto& row : table.rows) row.resize(ax);
  }
  WriteFile(to, WriteTable(table));
}

// The leg-frame gyro of LEG.csv, one row per sample.
std::vector<std::array<double, 3>> LegGyro(const std::string& path) {
  const Table table = ReadTable(path);
  std::vector<std::array<double, 3>> rates;
  for (const auto& row : table.rows) {
    rates.push_back({std::stod(row[table.Column("gx")]), std::stod(row[table.Column("gy")]),
                     std::stod(row[table.Column("gz")])});
  }
  return rates;
}

// RMS of (a - signs * b) over RMS of b.
double RelativeDifference(const std::vector<std::array<double, 3>>& a,
                          const std::vector<std::array<double, 3>>& b,
                          const std::array<double, 3>& signs) {
  double difference2 = 0.0, reference2 = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    for (int i = 0; i < 3; ++i) {
      difference2 += std::pow(a[k][i] - signs[i] * b[k][i], 2);
      reference2 += b[k][i] * b[k][i];
    }
  }
  return std::sqrt(difference2 / reference2);
}

struct Case {
  const char* name;
  Matrix turn;
  bool left;
  const char* turn_name;  // with an accelerometer
  const char* turn_name_without_accel;
};

// Calibrates and applies `csv`; returns OUT.json.
json CalibrateAndApply(const TempDir& dir, const std::string& csv, const std::string& leg_csv) {
  const RunResult cal = RunCli({"calibrate", csv, "--out", csv + ".json", "--strict"});
  EXPECT_EQ(cal.exit_code, kOk) << Describe(cal);
  EXPECT_TRUE(Contains(cal.out, "leg frame: ")) << cal.out;
  const RunResult apply =
      RunCli({"apply", csv, "--calibration", csv + ".json", "--out", leg_csv, "--strict"});
  EXPECT_EQ(apply.exit_code, kOk) << Describe(apply);
  (void)dir;
  return json::parse(ReadFile(csv + ".json"));
}

TEST(CliLegFrame, EveryMountingGivesTheSameLegFrameWithAnAccelerometer) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  const std::vector<Case> cases = {
      {"right_lateral", kIdentity, false, "none", "none"},
      {"right_upside_down_z", kHalfTurnZ, false, "half turn about z (the flexion axis)", "none"},
      {"right_upside_down_x", kHalfTurnX, false, "half turn about x", "half turn about y"},
      {"right_front", kToFront, false, "none", "none"},
      {"left_lateral", kIdentity, true, "half turn about y", "half turn about y"},
      {"left_front", kToFront, true, "none", "none"},
      {"left_upside_down", kHalfTurnZ, true, "half turn about x", "half turn about y"},
  };
  std::vector<std::array<double, 3>> reference;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string csv = dir / (std::string(c.name) + ".csv");
    WriteCase(dir / "walk.csv", csv, c.turn, c.left);
    const json out = CalibrateAndApply(dir, csv, csv + ".leg.csv");
    const json& frame = out["leg_frame"];
    EXPECT_EQ(frame["turn_name"], c.turn_name);
    EXPECT_TRUE(frame["forward"]["resolved"].get<bool>());
    EXPECT_GT(std::abs(frame["forward"]["swing_skewness"].get<double>()), 0.9);
    EXPECT_TRUE(frame["up"]["resolved"].get<bool>());
    EXPECT_GT(std::abs(frame["up"]["gravity_alignment"].get<double>()), 0.95);
    EXPECT_EQ(frame["tilt_deg"].get<double>(), 0.0);
    const auto leg = LegGyro(csv + ".leg.csv");
    if (reference.empty()) reference = leg;
    // The left leg's leg frame is the right one's mirror image about the sagittal plane:
    // the flexion rate the same, axial rotation and ab/adduction reversed.
    const std::array<double, 3> signs =
        c.left ? std::array<double, 3>{-1, -1, 1} : std::array<double, 3>{1, 1, 1};
    EXPECT_LT(RelativeDifference(leg, reference, signs), 0.01);
    // The forward swing is a large positive rate about the leg's z.
    double peak = 0.0, trough = 0.0;
    for (const auto& w : leg) {
      peak = std::max(peak, w[2]);
      trough = std::min(trough, w[2]);
    }
    EXPECT_GT(peak, -trough);
  }
}

TEST(CliLegFrame, WithoutAnAccelerometerTheSwingStillDecidesForwardAndYIsAssumed) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  for (const Case& c : {Case{"left_lateral", kIdentity, true, "", "half turn about y"},
                        Case{"right_front", kToFront, false, "", "none"},
                        Case{"upside_down_z", kHalfTurnZ, false, "", "none"}}) {
    SCOPED_TRACE(c.name);
    const std::string csv = dir / (std::string(c.name) + ".csv");
    WriteCase(dir / "walk.csv", csv, c.turn, c.left, false);
    const json out = CalibrateAndApply(dir, csv, csv + ".leg.csv");
    const json& frame = out["leg_frame"];
    EXPECT_EQ(frame["turn_name"], c.turn_name_without_accel);
    EXPECT_TRUE(frame["forward"]["resolved"].get<bool>());
    EXPECT_FALSE(frame["up"]["resolved"].get<bool>());
    EXPECT_EQ(frame["up"]["from"], "none");
  }
}

TEST(CliLegFrame, ACalibrationWithoutALegFrameAppliesAsBefore) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  WriteCase(dir / "walk.csv", dir / "left.csv", kIdentity, true);
  CalibrateAndApply(dir, dir / "left.csv", dir / "leg.csv");
  json old = json::parse(ReadFile(dir / "left.csv.json"));
  ASSERT_EQ(old["leg_frame"]["turn_name"], "half turn about y");
  old.erase("leg_frame");
  WriteFile(dir / "old.json", old.dump(2));
  const RunResult apply = RunCli({"apply", dir / "left.csv", "--calibration", dir / "old.json",
                                  "--out", dir / "old_leg.csv", "--strict"});
  ASSERT_EQ(apply.exit_code, kOk) << Describe(apply);
  EXPECT_TRUE(Contains(apply.out, "the calibration records none")) << apply.out;
  // w_leg = R_y(theta)^T (g - b), as before: the half turn about y (x and z negated) short
  // of the leg frame, to the last digit.
  EXPECT_EQ(RelativeDifference(LegGyro(dir / "old_leg.csv"), LegGyro(dir / "leg.csv"), {-1, 1, -1}),
            0.0);
  // A turn that is not a half turn is refused, naming the field.
  json bad = json::parse(ReadFile(dir / "left.csv.json"));
  bad["leg_frame"]["turn"] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
  WriteFile(dir / "bad.json", bad.dump(2));
  const RunResult refused = RunCli({"apply", dir / "left.csv", "--calibration", dir / "bad.json",
                                    "--out", dir / "bad_leg.csv"});
  EXPECT_EQ(refused.exit_code, kBadInput) << Describe(refused);
  EXPECT_TRUE(Contains(refused.err, "leg_frame.turn")) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "bad_leg.csv"));
}

TEST(CliLegFrame, GridStillWarnsOfZPointingLeftAndCalibrateResolvesIt) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  WriteCase(dir / "walk.csv", dir / "left.csv", kIdentity, true);
  const RunResult grid = RunCli({"grid", dir / "left.csv", "--out", dir / "grid.csv", "--strict"});
  EXPECT_EQ(grid.exit_code, kWarnings) << Describe(grid);
  EXPECT_TRUE(Contains(grid.err, "points to the subject's left")) << grid.err;
  const RunResult cal =
      RunCli({"calibrate", dir / "left.csv", "--out", dir / "cal.json", "--strict"});
  EXPECT_EQ(cal.exit_code, kOk) << Describe(cal);
  EXPECT_TRUE(Contains(cal.out, "leg frame: half turn about y")) << cal.out;
}

TEST(CliLegFrame, GravityOffTheGivenYIsWarnedOf) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  // The sensor turned by 90 degrees about its face normal: --axes x,y,z puts gravity on x.
  WriteCase(dir / "walk.csv", dir / "lying.csv", {{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}}, false);
  for (const std::string command : {"grid", "calibrate"}) {
    const RunResult r = RunCli({command, dir / "lying.csv", "--out",
                                dir / (command == "grid" ? "grid.csv" : "cal.json"), "--strict"});
    EXPECT_EQ(r.exit_code, kWarnings) << Describe(r);
    EXPECT_TRUE(Contains(r.err, "off the sensor's y")) << command << ": " << r.err;
  }
}

// --estimate-tilt: the walk with its sensor tilted by 8 degrees about x (file = R_x(-8 deg) S)
// gives the tilt, records the option, repeats with --options-from, and apply writes the
// untilted walk's leg frame; without it the tilt is reported and not applied.
TEST(CliLegFrame, EstimateTiltFindsTheTiltAndApplyUsesIt) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  const double c = std::cos(8.0 * M_PI / 180.0), s = std::sin(8.0 * M_PI / 180.0);
  WriteCase(dir / "walk.csv", dir / "tilted.csv", {{{1, 0, 0}, {0, c, s}, {0, -s, c}}}, false);
  CalibrateAndApply(dir, dir / "walk.csv", dir / "reference_leg.csv");

  const RunResult plain = RunCli({"calibrate", dir / "tilted.csv", "--out", dir / "plain.json"});
  ASSERT_EQ(plain.exit_code, kOk) << Describe(plain);
  EXPECT_TRUE(Contains(plain.out, "not applied: --estimate-tilt")) << plain.out;
  const json reported = json::parse(ReadFile(dir / "plain.json"));
  EXPECT_FALSE(reported["tilt"]["estimated"].get<bool>());
  EXPECT_NEAR(reported["tilt"]["tilt_deg"].get<double>(), 8.0, 1.0);
  EXPECT_EQ(reported["leg_frame"]["tilt_deg"].get<double>(), 0.0);
  EXPECT_FALSE(reported["options"]["estimate_tilt"].get<bool>());

  const RunResult joint = RunCli({"calibrate", dir / "tilted.csv", "--estimate-tilt", "--out",
                                  dir / "joint.json", "--offset-csv", dir / "joint.csv",
                                  "--strict"});
  ASSERT_EQ(joint.exit_code, kOk) << Describe(joint);
  const json estimated = json::parse(ReadFile(dir / "joint.json"));
  EXPECT_TRUE(estimated["options"]["estimate_tilt"].get<bool>());
  EXPECT_TRUE(estimated["tilt"]["estimated"].get<bool>());
  EXPECT_NEAR(estimated["tilt"]["tilt_deg"].get<double>(), 8.0, 0.5);
  EXPECT_EQ(estimated["leg_frame"]["tilt_deg"], estimated["tilt"]["tilt_deg"]);
  const RunResult again = RunCli({"calibrate", dir / "tilted.csv", "--options-from",
                                  dir / "joint.json", "--out", dir / "again.json",
                                  "--offset-csv", dir / "again.csv", "--quiet"});
  ASSERT_EQ(again.exit_code, kOk) << Describe(again);
  EXPECT_EQ(ReadFile(dir / "again.csv"), ReadFile(dir / "joint.csv"));

  // The leg frame with the tilt taken out is the untilted walk's; without it, it is not.
  const auto apply = [&](const std::string& calibration, const std::string& out) {
    const RunResult r = RunCli({"apply", dir / "tilted.csv", "--calibration", calibration,
                                "--out", out, "--quiet"});
    EXPECT_EQ(r.exit_code, kOk) << Describe(r);
    return RelativeDifference(LegGyro(out), LegGyro(dir / "reference_leg.csv"), {1, 1, 1});
  };
  const double with_tilt = apply(dir / "joint.json", dir / "joint_leg.csv");
  const double without = apply(dir / "plain.json", dir / "plain_leg.csv");
  EXPECT_LT(with_tilt, 0.02);
  EXPECT_GT(without, 2.0 * with_tilt);

  const RunResult bad = RunCli({"calibrate", dir / "tilted.csv", "--estimate-tilt=maybe",
                                "--out", dir / "bad.json"});
  EXPECT_EQ(bad.exit_code, kUsage) << Describe(bad);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

}  // namespace
}  // namespace shankcal::cli_test
