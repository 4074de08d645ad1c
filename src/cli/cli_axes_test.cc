// `--axes auto` through the `shankcal` tool (issue 12, items 4 and 5): a file whose axes
// are turned as a real board's are is read as the file with the right --axes, the mapping
// found is printed and recorded, and what the data cannot tell is a warning.
#include "cli/cli_test_support.h"

namespace shankcal::cli_test {
namespace {

// The simulator's file (sensor frame S) rewritten with the axes a board mounted as `spec`
// describes would give: S.x = -file.z, ... for "-z,y,x", so file = R^T S, gyro and
// accelerometer alike. `keep_accel` false drops the accelerometer columns.
void WriteTurned(const std::string& from, const std::string& to, const std::string& spec,
                 bool keep_accel = true) {
  Table table = ReadTable(from);
  // Sensor axis i is (sign, file axis) of the spec's i-th entry.
  std::vector<std::pair<int, int>> sensor_axis;
  int sign = 1;
  for (const char c : spec) {
    if (c == '-') sign = -1;
    if (c >= 'x' && c <= 'z') {
      sensor_axis.emplace_back(sign, c - 'x');
      sign = 1;
    }
  }
  for (const std::string prefix : {"g", "a"}) {
    const std::size_t first = table.Column(prefix + "x");
    for (auto& row : table.rows) {
      std::vector<std::string> file(3);
      for (int i = 0; i < 3; ++i) {
        const std::string& value = row[first + static_cast<std::size_t>(i)];
        const bool negative = sensor_axis[i].first < 0;
        file[sensor_axis[i].second] =
            negative ? (value[0] == '-' ? value.substr(1) : "-" + value) : value;
      }
      for (int i = 0; i < 3; ++i) row[first + static_cast<std::size_t>(i)] = file[i];
    }
  }
  if (!keep_accel) {
    const std::size_t ax = table.Column("ax");
    table.header.resize(ax);
    for (auto& row : table.rows) row.resize(ax);
  }
  WriteFile(to, WriteTable(table));
}

TEST(CliAxes, AutoFindsTheBoardsAxesAndCalibratesAsTheRightAxesDo) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  for (const std::string spec : {"-z,y,x", "z,-x,-y", "-x,-y,z"}) {
    WriteTurned(dir / "walk.csv", dir / "board.csv", spec);
    const RunResult given = RunCli({"calibrate", dir / "board.csv", "--axes", spec, "--out",
                                    dir / "given.json", "--offset-csv", dir / "given.csv"});
    ASSERT_EQ(given.exit_code, kOk) << Describe(given);
    const RunResult found = RunCli({"calibrate", dir / "board.csv", "--axes", "auto", "--out",
                                    dir / "auto.json", "--offset-csv", dir / "auto.csv"});
    ASSERT_EQ(found.exit_code, kOk) << Describe(found);
    EXPECT_TRUE(Contains(found.out, "axes auto: --axes=" + spec)) << spec << ": " << found.out;
    EXPECT_EQ(ReadFile(dir / "auto.csv"), ReadFile(dir / "given.csv")) << spec;
    const auto json = nlohmann::json::parse(ReadFile(dir / "auto.json"));
    EXPECT_EQ(json["input"]["axes"], spec);
    EXPECT_GT(json["input"]["axes_auto"]["leg_alignment"].get<double>(), 0.9) << spec;
    EXPECT_GT(json["input"]["axes_auto"]["swing_skewness"].get<double>(), 0.3) << spec;
    // --options-from re-reads the file with the mapping found, not with auto.
    const RunResult again = RunCli({"calibrate", dir / "board.csv", "--options-from",
                                    dir / "auto.json", "--out", dir / "again.json",
                                    "--offset-csv", dir / "again.csv", "--quiet"});
    ASSERT_EQ(again.exit_code, kOk) << Describe(again);
    EXPECT_EQ(ReadFile(dir / "again.csv"), ReadFile(dir / "given.csv")) << spec;
  }
}

TEST(CliAxes, AGivenMappingWhoseZPointsLeftIsWarnedOf) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  WriteTurned(dir / "walk.csv", dir / "board.csv", "-z,y,x");
  // The right mapping: no warning. Turned by 180 degrees about y: the same offset, but the
  // leg frame backwards, which the swing shows.
  const RunResult right = RunCli({"grid", dir / "board.csv", "--axes", "-z,y,x", "--out",
                                  dir / "grid.csv", "--strict"});
  EXPECT_EQ(right.exit_code, kOk) << Describe(right);
  const RunResult turned = RunCli({"grid", dir / "board.csv", "--axes", "z,y,-x", "--out",
                                   dir / "grid.csv", "--strict"});
  EXPECT_EQ(turned.exit_code, kWarnings) << Describe(turned);
  EXPECT_TRUE(Contains(turned.err, "points to the subject's left")) << turned.err;
}

TEST(CliAxes, WithoutAnAccelerometerAutoWarnsOfTheSignItCannotTell) {
  TempDir dir;
  SimulateWalk(dir / "walk.csv");
  // Without gravity the leg axis is the off-axis one that turns more: rotation about the
  // shank exceeds ab/adduction on all 16 shared shin recordings with walking (1.9-8.3
  // times), but not in the simulator's gait, whose two are alike (refused below), so its
  // ab/adduction is halved here.
  Table table = ReadTable(dir / "walk.csv");
  for (auto& row : table.rows) {
    row[table.Column("gx")] = std::to_string(0.5 * std::stod(row[table.Column("gx")]));
  }
  WriteFile(dir / "shin.csv", WriteTable(table));
  WriteTurned(dir / "shin.csv", dir / "gyro_only.csv", "-z,y,x", false);
  const RunResult r = RunCli({"grid", dir / "gyro_only.csv", "--axes", "auto", "--out",
                              dir / "grid.csv", "--strict"});
  EXPECT_EQ(r.exit_code, kWarnings) << Describe(r);
  EXPECT_TRUE(Contains(r.err, "sign of y")) << r.err;
  EXPECT_TRUE(Contains(r.out, "axes auto: --axes=-z,y,x")) << r.out;
  // The simulator's own gait, where the two turn alike: refused, not guessed.
  WriteTurned(dir / "walk.csv", dir / "alike.csv", "-z,y,x", false);
  const RunResult alike = RunCli({"grid", dir / "alike.csv", "--axes", "auto", "--out",
                                  dir / "alike_grid.csv"});
  EXPECT_EQ(alike.exit_code, kUsage) << Describe(alike);
  EXPECT_TRUE(Contains(alike.err, "turn alike")) << alike.err;
}

TEST(CliAxes, AutoRefusesARecordingWithoutWalkingAndApplyRefusesAuto) {
  TempDir dir;
  WriteFile(dir / "still.csv", GoodCsv(3000));  // 30 s of a slow, even rate: no gait
  const RunResult grid = RunCli({"grid", dir / "still.csv", "--axes", "auto", "--out",
                                 dir / "grid.csv"});
  EXPECT_EQ(grid.exit_code, kUsage) << Describe(grid);
  EXPECT_TRUE(Contains(grid.err, "--axes auto")) << grid.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "grid.csv"));

  SimulateWalk(dir / "walk.csv");
  const RunResult cal = RunCli({"calibrate", dir / "walk.csv", "--out", dir / "cal.json",
                                "--quiet"});
  ASSERT_EQ(cal.exit_code, kOk) << Describe(cal);
  const RunResult apply = RunCli({"apply", dir / "walk.csv", "--calibration", dir / "cal.json",
                                  "--axes", "auto", "--out", dir / "leg.csv"});
  EXPECT_EQ(apply.exit_code, kUsage) << Describe(apply);
  EXPECT_TRUE(Contains(apply.err, "--axes auto")) << apply.err;
}

}  // namespace
}  // namespace shankcal::cli_test
