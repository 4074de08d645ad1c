// The `shankcal` tool on a device's file as it comes (issue 12): time units and epoch
// times, files without a time column, named or numbered columns, headerless files, NaN
// rows, warnings and --strict, and which recording a calibration belongs to. Every test
// runs the real binary; each new reader option is checked to give the same outputs as
// the plain file it stands for, to be recorded in OUT.json, and to be read back by
// --options-from and apply.
#include "cli/cli_test_support.h"

namespace shankcal::cli_test {
namespace {

// The walk's rows with t rewritten by `time_text(t_10us)`, t_10us being the row's time in
// units of 10 us (the simulator writes t with 5 decimals), or without t (`time_text`
// empty).
void WriteWithTime(const std::string& from, const std::string& to,
                   const std::function<std::string(long long)>& time_text,
                   const std::string& t_header = "t") {
  Table table = ReadTable(from);
  const std::size_t t_column = table.Column("t");
  for (auto& row : table.rows) {
    const long long t_10us = std::llround(std::stod(row[t_column]) * 1e5);
    if (time_text) {
      row[t_column] = time_text(t_10us);
    } else {
      row.erase(row.begin() + static_cast<std::ptrdiff_t>(t_column));
    }
  }
  if (time_text) {
    table.header[t_column] = t_header;
  } else {
    table.header.erase(table.header.begin() + static_cast<std::ptrdiff_t>(t_column));
  }
  WriteFile(to, WriteTable(table));
}

std::string Milliseconds(long long epoch_ms, long long t_10us) {
  char text[64];
  std::snprintf(text, sizeof text, "%lld.%02lld", epoch_ms + t_10us / 100, t_10us % 100);
  return text;
}

class CliInputTest : public CliTest {
 protected:
  // `grid IN --out OUT args...`, which must succeed; returns GRID.csv's text.
  std::string Grid(const std::string& input, const std::vector<std::string>& args = {}) {
    std::vector<std::string> all = {"grid", input, "--out", dir_ / "grid_out.csv"};
    all.insert(all.end(), args.begin(), args.end());
    const RunResult r = RunCli(all);
    EXPECT_EQ(r.exit_code, kOk) << Describe(r);
    return ReadFile(dir_ / "grid_out.csv");
  }
};

// ---- item 1: time ----------------------------------------------------------------------

TEST_F(CliInputTest, MillisecondsAndEpochMillisecondsGiveTheSecondsFilesGrid) {
  const std::string seconds = dir_ / "walk.csv";
  SimulateWalk(seconds);
  WriteWithTime(seconds, dir_ / "ms.csv", [](long long t) { return Milliseconds(0, t); });
  WriteWithTime(seconds, dir_ / "epoch_ms.csv",
                [](long long t) { return Milliseconds(1700000000000, t); });
  WriteWithTime(seconds, dir_ / "epoch_ns.csv", [](long long t) {
    return std::to_string(1700000000123456789LL + t * 10000);
  });
  const std::string expected = Grid(seconds);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(Grid(dir_ / "ms.csv", {"--time-unit", "ms"}), expected);
  EXPECT_EQ(Grid(dir_ / "epoch_ms.csv", {"--time-unit", "ms"}), expected);
  EXPECT_EQ(Grid(dir_ / "epoch_ns.csv", {"--time-unit", "ns"}), expected);

  // Without --time-unit: refused, naming it, with nothing written.
  ExpectRefused("grid", dir_ / "ms.csv", kBadInput,
                {"ms.csv: column 't'", "median sample interval is 10 s", "--time-unit ms"});
  ExpectRefused("grid", dir_ / "epoch_ms.csv", kBadInput,
                {"epoch_ms.csv:2: column 't'", "beyond", "--time-unit ms"});
}

TEST_F(CliInputTest, RateStandsForTheTimeColumn) {
  // A regular 100 Hz file, then the same without t: row k at k / 100 s either way.
  const std::string walk = dir_ / "walk.csv";
  SimulateWalk(walk);
  long long row = 0;
  WriteWithTime(walk, dir_ / "regular.csv", [&row](long long) {
    char text[32];
    std::snprintf(text, sizeof text, "%lld.%02lld", row / 100, row % 100);
    ++row;
    return std::string(text);
  });
  WriteWithTime(dir_ / "regular.csv", dir_ / "no_time.csv", nullptr);
  EXPECT_EQ(Grid(dir_ / "no_time.csv", {"--rate", "100"}), Grid(dir_ / "regular.csv"));

  ExpectRefused("grid", dir_ / "no_time.csv", kBadInput,
                {"no_time.csv:1: column 't'", "missing required column 't'", "--rate"});
  ExpectRefused("grid", dir_ / "regular.csv", kBadInput,
                {"regular.csv:1: column 't'", "--rate is for files without a time column"},
                {"--rate", "100"});
}

TEST_F(CliInputTest, TimeOptionsAreRecordedAndReadBackByOptionsFromAndApply) {
  SimulateWalk(dir_ / "walk.csv");
  WriteWithTime(dir_ / "walk.csv", dir_ / "ms.csv",
                [](long long t) { return Milliseconds(1700000000000, t); });
  const RunResult first = RunCli({"calibrate", dir_ / "ms.csv", "--time-unit", "ms", "--out",
                                  dir_ / "first.json", "--offset-csv", dir_ / "first.csv",
                                  "--quiet"});
  ASSERT_EQ(first.exit_code, kOk) << Describe(first);
  const json input = json::parse(ReadFile(dir_ / "first.json"))["input"];
  EXPECT_EQ(input["time_unit"], "ms");
  EXPECT_EQ(input["rate_hz"], 0.0);
  EXPECT_EQ(input["t_origin_ns"], 1700000000000000000LL);

  // --time-unit is not given again: it comes from first.json.
  const RunResult again =
      RunCli({"calibrate", dir_ / "ms.csv", "--options-from", dir_ / "first.json", "--out",
              dir_ / "again.json", "--offset-csv", dir_ / "again.csv", "--quiet"});
  ASSERT_EQ(again.exit_code, kOk) << Describe(again);
  EXPECT_TRUE(ReadFile(dir_ / "again.csv") == ReadFile(dir_ / "first.csv"));
  const RunResult applied = RunCli({"apply", dir_ / "ms.csv", "--calibration",
                                    dir_ / "first.json", "--out", dir_ / "leg.csv"});
  ASSERT_EQ(applied.exit_code, kOk) << Describe(applied);
  EXPECT_EQ(applied.err, "");
  // Given otherwise, apply says so (on the seconds file, another recording's bytes).
  const RunResult overridden =
      RunCli({"apply", dir_ / "walk.csv", "--calibration", dir_ / "first.json", "--out",
              dir_ / "leg_s.csv", "--time-unit", "s", "--force"});
  EXPECT_TRUE(Contains(overridden.err, "the calibration was made with --time-unit ms; applying "
                                       "with s"))
      << Describe(overridden);
}

TEST_F(CliInputTest, BadTimeOptionsAreUsageErrorsNamingTheOption) {
  const std::string input = dir_ / "in.csv";
  WriteFile(input, GoodCsv(300));
  for (const char* command : {"grid", "calibrate"}) {
    ExpectRefused(command, input, kUsage, {"--time-unit", "'h'"}, {"--time-unit", "h"});
    for (const char* rate : {"0", "0.5", "20000", "nan", "-100"}) {
      ExpectRefused(command, input, kUsage, {"--rate"}, {"--rate", rate});
    }
  }
}

// ---- item 2: columns -------------------------------------------------------------------

// The walk with its columns renamed and reordered as a device's export might have them.
void WriteRenamed(const std::string& from, const std::string& to, bool with_header) {
  const Table table = ReadTable(from);
  const std::vector<std::string> order = {"gz", "t", "gx", "gy"};  // and nothing else
  std::string text = with_header ? "gyro_z,time_s,gyro_x,gyro_y\n" : "";
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < order.size(); ++i) {
      text += (i ? "," : "") + row[table.Column(order[i])];
    }
    text += '\n';
  }
  WriteFile(to, text);
}

TEST_F(CliInputTest, ColumnsByNameOrNumberAndHeaderlessFilesGiveThePlainFilesGrid) {
  const std::string walk = dir_ / "walk.csv";
  SimulateWalk(walk);
  WriteRenamed(walk, dir_ / "renamed.csv", true);
  WriteRenamed(walk, dir_ / "headerless.csv", false);
  const std::string expected = Grid(walk);
  EXPECT_EQ(Grid(dir_ / "renamed.csv", {"--columns", "t=time_s,gx=gyro_x,gy=gyro_y,gz=gyro_z"}),
            expected);
  EXPECT_EQ(Grid(dir_ / "renamed.csv", {"--columns", "t=2,gx=3,gy=4,gz=1"}), expected);
  EXPECT_EQ(Grid(dir_ / "headerless.csv", {"--no-header", "--columns", "t=2,gx=3,gy=4,gz=1"}),
            expected);

  // Without --columns: the header is listed and --columns suggested.
  ExpectRefused("grid", dir_ / "renamed.csv", kBadInput,
                {"renamed.csv:1: column 't'", "the header has: gyro_z,time_s,gyro_x,gyro_y",
                 "--columns t=NAME,gx=NAME,gy=NAME,gz=NAME"});
  ExpectRefused("grid", dir_ / "headerless.csv", kBadInput,
                {"headerless.csv:1: column 't'", "--no-header: give t's column number"},
                {"--no-header"});
  // A bad row of a headerless file is named by its own line and by what it feeds.
  WriteFile(dir_ / "bad.csv", ReplaceLine(ReadFile(dir_ / "headerless.csv"), 40, "1,0.39,x,2"));
  ExpectRefused("grid", dir_ / "bad.csv", kBadInput, {"bad.csv:40: column 'gx'", "'x'"},
                {"--no-header", "--columns", "t=2,gx=3,gy=4,gz=1"});
}

TEST_F(CliInputTest, ColumnOptionsAreRecordedAndReadBackByOptionsFromAndApply) {
  SimulateWalk(dir_ / "walk.csv");
  WriteRenamed(dir_ / "walk.csv", dir_ / "headerless.csv", false);
  const RunResult first =
      RunCli({"calibrate", dir_ / "headerless.csv", "--no-header", "--columns",
              "t=2,gx=3,gy=4,gz=1", "--out", dir_ / "first.json", "--offset-csv",
              dir_ / "first.csv", "--quiet"});
  ASSERT_EQ(first.exit_code, kOk) << Describe(first);
  const json input = json::parse(ReadFile(dir_ / "first.json"))["input"];
  EXPECT_EQ(input["columns"], "t=2,gx=3,gy=4,gz=1");
  EXPECT_EQ(input["header"], false);
  const RunResult again =
      RunCli({"calibrate", dir_ / "headerless.csv", "--options-from", dir_ / "first.json",
              "--out", dir_ / "again.json", "--offset-csv", dir_ / "again.csv", "--quiet"});
  ASSERT_EQ(again.exit_code, kOk) << Describe(again);
  EXPECT_TRUE(ReadFile(dir_ / "again.csv") == ReadFile(dir_ / "first.csv"));
  const RunResult applied = RunCli({"apply", dir_ / "headerless.csv", "--calibration",
                                    dir_ / "first.json", "--out", dir_ / "leg.csv"});
  EXPECT_EQ(applied.exit_code, kOk) << Describe(applied);
}

TEST_F(CliInputTest, MalformedColumnsAreUsageErrorsNamingTheOption) {
  const std::string input = dir_ / "in.csv";
  WriteFile(input, GoodCsv(300));
  for (const char* columns : {"q=1", "gx=1,gx=2", "gx=", "gx=0", "gx"}) {
    ExpectRefused("grid", input, kUsage, {"--columns"}, {"--columns", columns});
  }
}

// ---- item 3: NaN and inf rows ---------------------------------------------------------

TEST_F(CliInputTest, NonFiniteRowsAreRefusedOrDroppedCountedAndRecorded) {
  const std::string walk = dir_ / "walk.csv";
  SimulateWalk(walk);
  // PAMAP2 marks lost packets with NaN: three of them, one a run of 40 rows (a dropout).
  std::string text = ReadFile(walk);
  const Table table = ReadTable(walk);
  const auto nan_row = [&](int line) {
    std::string row = table.rows[static_cast<std::size_t>(line - 2)][0] + ",NaN,NaN,NaN";
    for (std::size_t i = 4; i < table.header.size(); ++i) row += ",NaN";
    return row;
  };
  int dropped = 0;
  for (int line : {500, 9001}) text = ReplaceLine(text, line, nan_row(line)), ++dropped;
  for (int line = 20000; line < 20040; ++line) text = ReplaceLine(text, line, nan_row(line)), ++dropped;
  WriteFile(dir_ / "nan.csv", text);

  ExpectRefused("grid", dir_ / "nan.csv", kBadInput,
                {"nan.csv:500: column 'gx'", "not a finite number", "--nonfinite drop"});
  const RunResult grid = RunCli({"grid", dir_ / "nan.csv", "--nonfinite", "drop", "--out",
                                 dir_ / "grid.csv"});
  ASSERT_EQ(grid.exit_code, kOk) << Describe(grid);
  EXPECT_TRUE(Contains(grid.out, "dropped " + std::to_string(dropped) +
                                     " rows with NaN or inf (--nonfinite drop), the first on "
                                     "line 500"))
      << grid.out;
  const RunResult plain = RunCli({"grid", walk, "--out", dir_ / "plain.csv"});
  // The 40 rows are a dropout: one more than the plain file has.
  const auto dropouts = [](const std::string& out) {
    const std::size_t at = out.find(" dropouts)");
    const std::size_t open = out.rfind('(', at);
    return std::stoi(out.substr(open + 1, at - open - 1));
  };
  EXPECT_EQ(dropouts(grid.out), dropouts(plain.out) + 1) << grid.out << plain.out;

  const RunResult calibrated =
      RunCli({"calibrate", dir_ / "nan.csv", "--nonfinite", "drop", "--out", dir_ / "cal.json",
              "--quiet"});
  ASSERT_EQ(calibrated.exit_code, kOk) << Describe(calibrated);
  const json input = json::parse(ReadFile(dir_ / "cal.json"))["input"];
  EXPECT_EQ(input["nonfinite"], "drop");
  EXPECT_EQ(input["nonfinite_rows_dropped"], dropped);
  EXPECT_EQ(input["first_dropped_line"], 500);
  EXPECT_EQ(input["samples"], table.rows.size() - static_cast<std::size_t>(dropped));
  // apply reads the file the way the calibration did: the NaN rows are dropped again.
  const RunResult applied = RunCli({"apply", dir_ / "nan.csv", "--calibration",
                                    dir_ / "cal.json", "--out", dir_ / "leg.csv"});
  ASSERT_EQ(applied.exit_code, kOk) << Describe(applied);
  EXPECT_EQ(ReadTable(dir_ / "leg.csv").rows.size(),
            table.rows.size() - static_cast<std::size_t>(dropped));
  ExpectRefused("grid", walk, kUsage, {"--nonfinite", "'keep'"}, {"--nonfinite", "keep"});
}

// ---- item 6: warnings and --strict -------------------------------------------------------

TEST_F(CliInputTest, WarningsGoToStderrWhateverQuietSaysAndStrictExitsWithSix) {
  const std::string walk = dir_ / "walk.csv";
  SimulateWalk(walk);
  const RunResult calibrated =
      RunCli({"calibrate", walk, "--out", dir_ / "cal.json", "--quiet", "--strict"});
  ASSERT_EQ(calibrated.exit_code, kOk) << Describe(calibrated);  // nothing to warn of
  EXPECT_EQ(calibrated.err, "");
  EXPECT_FALSE(Contains(json::parse(ReadFile(dir_ / "cal.json"))["input"]["command_line"]
                            .get<std::string>(),
                        "--strict"));  // it cannot change a result

  const std::vector<std::string> apply = {"apply",  walk, "--calibration", dir_ / "cal.json",
                                          "--gyro-unit", "deg/s", "--out", dir_ / "leg.csv",
                                          "--quiet"};
  const RunResult warned = RunCli(apply);
  EXPECT_EQ(warned.exit_code, kOk) << Describe(warned);
  EXPECT_EQ(warned.out, "");
  EXPECT_EQ(warned.err,
            "shankcal: warning: the calibration was made with --gyro-unit rad/s; applying with "
            "deg/s\n");
  fs::remove(dir_ / "leg.csv");
  std::vector<std::string> strict = apply;
  strict.push_back("--strict");
  const RunResult failed = RunCli(strict);
  EXPECT_EQ(failed.exit_code, kWarnings) << Describe(failed);
  EXPECT_EQ(failed.err, warned.err);
  EXPECT_FALSE(ReadFile(dir_ / "leg.csv").empty()) << "--strict must still write the output";

  // grid warns when no window swings: wrong axes or units, or no walking.
  std::string still = "t,gx,gy,gz\n";
  for (int i = 0; i < 500; ++i) still += std::to_string(0.01 * i) + ",0.001,0.002,0.001\n";
  WriteFile(dir_ / "still.csv", still);
  for (const bool strict_grid : {false, true}) {
    std::vector<std::string> args = {"grid", dir_ / "still.csv", "--out", dir_ / "grid.csv"};
    if (strict_grid) args.push_back("--strict");
    const RunResult grid = RunCli(args);
    EXPECT_EQ(grid.exit_code, strict_grid ? kWarnings : kOk) << Describe(grid);
    EXPECT_TRUE(Contains(grid.err, "shankcal: warning: no window shows the shank's swing"))
        << Describe(grid);
    EXPECT_TRUE(Contains(grid.err, "check --axes and --gyro-unit")) << Describe(grid);
    EXPECT_TRUE(fs::exists(dir_ / "grid.csv"));
  }
}

// calibrate's cross-check warning, which --quiet used to hide on stdout, on a shared
// recording where the grid and the calibration disagree (HuGaDB subject 2, with running).
TEST_F(CliInputTest, CalibratesDisagreementWarningIsOnStderrUnderQuiet) {
  const std::string input =
      std::string(SHANKCAL_SHARED_DIR) + "/realdata/hugadb_various_02_00_RS.csv";
  if (!fs::exists(input)) GTEST_SKIP() << input << " is not here (../shared is not part of a clone)";
  for (const bool strict : {false, true}) {
    std::vector<std::string> args = {"calibrate", input, "--axes=z,-x,-y", "--out",
                                     dir_ / "cal.json", "--quiet"};
    if (strict) args.push_back("--strict");
    const RunResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, strict ? kWarnings : kOk) << Describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("shankcal: warning: the grid and the calibration disagree "
                          "systematically", 0),
              0u)
        << r.err;
    EXPECT_TRUE(fs::exists(dir_ / "cal.json"));
  }
  const RunResult loud = RunCli({"calibrate", input, "--axes=z,-x,-y", "--out", dir_ / "cal.json"});
  EXPECT_FALSE(Contains(loud.out, "warning")) << loud.out;
  EXPECT_TRUE(Contains(loud.err, "disagree systematically")) << loud.err;
}

// ---- item 7: which recording a calibration belongs to ---------------------------------------

std::string Sha256Sum(const std::string& path) {
  const std::string command = "sha256sum '" + path + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  char digest[65] = {};
  const bool read = pipe != nullptr && std::fscanf(pipe, "%64s", digest) == 1;
  if (pipe != nullptr) ::pclose(pipe);
  return read ? digest : "";
}

TEST_F(CliInputTest, OutJsonRecordsTheRecordingAndApplyRefusesAnotherUnlessForced) {
  const std::string walk = dir_ / "walk.csv";
  SimulateWalk(walk);
  const std::string calibration = dir_ / "cal.json";
  const RunResult calibrated = RunCli({"calibrate", walk, "--out", calibration, "--quiet"});
  ASSERT_EQ(calibrated.exit_code, kOk) << Describe(calibrated);
  const json input = json::parse(ReadFile(calibration))["input"];
  const Table table = ReadTable(walk);
  EXPECT_EQ(input["sha256"], Sha256Sum(walk));
  EXPECT_EQ(input["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(input["samples"], table.rows.size());
  EXPECT_EQ(input["t_first_s"], 0.0);
  EXPECT_EQ(input["t_last_s"], std::stod(table.rows.back()[0]));

  // Its own recording: applied without a word.
  const RunResult own = RunCli({"apply", walk, "--calibration", calibration, "--out",
                                dir_ / "leg.csv", "--quiet", "--strict"});
  EXPECT_EQ(own.exit_code, kOk) << Describe(own);
  EXPECT_EQ(own.err, "");
  fs::remove(dir_ / "leg.csv");

  // Another recording (one sample differs): refused before it is read, nothing written.
  std::vector<std::string> row = table.rows[98];
  row[1] = "0.1234567";
  std::string line = row[0];
  for (std::size_t i = 1; i < row.size(); ++i) line += "," + row[i];
  const std::string other = dir_ / "other.csv";
  WriteFile(other, ReplaceLine(ReadFile(walk), 100, line));
  ExpectRefused("apply", other, kBadInput,
                {other + ": not the recording that " + calibration + " was made from",
                 std::to_string(table.rows.size()) + " samples", "pass --force"},
                {"--calibration", calibration});
  for (const bool strict : {false, true}) {
    std::vector<std::string> args = {"apply", other, "--calibration", calibration, "--force",
                                     "--out", dir_ / "forced.csv", "--quiet"};
    if (strict) args.push_back("--strict");
    const RunResult forced = RunCli(args);
    EXPECT_EQ(forced.exit_code, strict ? kWarnings : kOk) << Describe(forced);
    EXPECT_TRUE(Contains(forced.err, "shankcal: warning: " + other + ": not the recording"))
        << forced.err;
    EXPECT_TRUE(Contains(forced.err, "applying it anyway (--force)")) << forced.err;
    EXPECT_TRUE(fs::exists(dir_ / "forced.csv"));
  }

  // A calibration written before input.sha256 was: applied, with a warning.
  json old = json::parse(ReadFile(calibration));
  old["input"].erase("sha256");
  WriteFile(dir_ / "old.json", old.dump());
  const RunResult unchecked = RunCli({"apply", other, "--calibration", dir_ / "old.json",
                                      "--out", dir_ / "leg.csv", "--quiet"});
  EXPECT_EQ(unchecked.exit_code, kOk) << Describe(unchecked);
  EXPECT_TRUE(Contains(unchecked.err, "does not record its recording's sha256")) << unchecked.err;
}

}  // namespace
}  // namespace shankcal::cli_test
