// The `shankcal` tool end to end on bad input (README, "Bad input and faults"): every
// test runs the real binary in a child process and checks its exit code, that its
// one-line message names the file, line, column or option, and that no output (nor any
// temporary file) is left behind. The CSV reader's details are unit-tested in
// src/io/csv_reader_test.cc; here the whole command-line path is.
#include "cli/cli_test_support.h"

namespace shankcal::cli_test {
namespace {

// ---- empty, header only, too short -----------------------------------------------------

TEST_F(CliTest, EmptyFileIsRefused) {
  ExpectBadInput("empty.csv", "", {"empty file"});
  ExpectBadInput("blank.csv", "\n\n  \r\n", {"empty file"});
}

TEST_F(CliTest, HeaderOnlyIsRefused) {
  ExpectBadInput("header.csv", "t,gx,gy,gz\n", {"no data rows"});
  ExpectBadInput("header_no_newline.csv", "t,gx,gy,gz", {"no data rows"});
}

TEST_F(CliTest, FewerSamplesThanOneWindowIsRefused) {
  ExpectBadInput("one_row.csv", GoodCsv(1), {"too short", "1 samples"});
  // 0.79 s: the windowing would keep it as a shortened window, but a recording shorter
  // than one window holds no window to estimate from.
  ExpectBadInput("short.csv", GoodCsv(80), {"too short", "80 samples"});
  ExpectBadInput("short2.csv", GoodCsv(150), {"too short", "less than one window of 2 s"},
                 {"--window", "2"});
}

// ---- header --------------------------------------------------------------------------

TEST_F(CliTest, MissingRequiredColumnIsNamed) {
  for (const std::string column : {"t", "gx", "gy", "gz"}) {
    std::string header = "t,gx,gy,gz";
    header.replace(header.find(column), column.size(), "x" + column);
    ExpectBadInput("missing_" + column + ".csv", header + "\n" + Rows(0, 300),
                   {":1: column '" + column + "'", "missing required column '" + column + "'"});
  }
}

TEST_F(CliTest, DuplicatedColumnIsNamed) {
  ExpectBadInput("dup.csv", "t,gx,gy,gz,gy\n0,1,2,3,4\n", {":1: column 'gy'", "appears twice"});
  ExpectBadInput("dup_ignored.csv", "t,temp,gx,gy,gz,temp\n0,1,2,3,4,5\n",
                 {":1: column 'temp'", "appears twice"});
}

// ---- rows -----------------------------------------------------------------------------

TEST_F(CliTest, NonNumericFieldNamesLineAndColumn) {
  const std::string csv = ReplaceLine(GoodCsv(300), 57, "0.55,abc,0.1,0.2");
  ExpectBadInput("abc.csv", csv, {"abc.csv:57: column 'gx'", "'abc' is not a number"});
  ExpectBadInput("empty_field.csv", ReplaceLine(GoodCsv(300), 57, "0.55,0.1,,0.2"),
                 {":57: column 'gy'", "empty field"});
}

TEST_F(CliTest, ShortRowNamesTheLine) {
  ExpectBadInput("short_row.csv", ReplaceLine(GoodCsv(300), 200, "1.99,0.1,0.2"),
                 {"short_row.csv:200: column 'gz'", "too few fields"});
  ExpectBadInput("long_row.csv", ReplaceLine(GoodCsv(300), 200, "1.99,0.1,0.2,0.3,7"),
                 {"long_row.csv:200:", "too many fields"});
}

TEST_F(CliTest, NanAndInfNameTheLine) {
  ExpectBadInput("nan.csv", ReplaceLine(GoodCsv(300), 80, "0.79,0.1,nan,0.2"),
                 {"nan.csv:80: column 'gy'", "not a finite number"});
  ExpectBadInput("inf.csv", ReplaceLine(GoodCsv(300), 90, "0.89,0.1,0.2,-inf"),
                 {"inf.csv:90: column 'gz'", "not a finite number"});
  ExpectBadInput("nan_t.csv", ReplaceLine(GoodCsv(300), 91, "NaN,0.1,0.2,0.3"),
                 {"nan_t.csv:91: column 't'", "not a finite number"});
}

TEST_F(CliTest, TimestampsBackwardsOrRepeatedNameTheLine) {
  // Line 101 holds row 100 (t = 0.99); line 100 holds t = 0.98.
  ExpectBadInput("repeated.csv", ReplaceLine(GoodCsv(300), 101, "0.98,0.1,0.2,0.3"),
                 {"repeated.csv:101: column 't'", "repeats"});
  ExpectBadInput("backwards.csv", ReplaceLine(GoodCsv(300), 101, "0.5,0.1,0.2,0.3"),
                 {"backwards.csv:101: column 't'", "goes back"});
}

// ---- encodings and line ends -----------------------------------------------------------

TEST_F(CliTest, BinaryGarbageIsRefused) {
  std::mt19937 rng(20240501);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  ExpectBadInput("garbage.bin", garbage, {"binary"});
  std::string high_bytes(4096, '\0');  // no NUL at all, and not UTF-8
  for (char& c : high_bytes) c = static_cast<char>(0x80 | (rng() & 0x7f));
  ExpectBadInput("high.bin", high_bytes, {":1:", "not UTF-8"});
  ExpectBadInput("gzip.csv.gz", std::string("\x1f\x8b\x08\x00", 4) + garbage, {"gzip"});
}

TEST_F(CliTest, Utf16IsRefused) {
  const std::string text = GoodCsv(300);
  std::string utf16_le = "\xFF\xFE", utf16_no_bom;
  for (const char c : text) {
    utf16_le += c;
    utf16_le += '\0';
    utf16_no_bom += c;
    utf16_no_bom += '\0';
  }
  ExpectBadInput("utf16.csv", utf16_le, {"UTF-16", "save it as UTF-8"});
  ExpectBadInput("utf16_nobom.csv", utf16_no_bom, {"UTF-16"});
}

TEST_F(CliTest, BomCrlfAndMissingFinalNewlineAreAccepted) {
  const std::string plain_path = dir_ / "walk.csv";
  SimulateWalk(plain_path);
  const std::string plain = ReadFile(plain_path);
  std::string windows_style = "\xEF\xBB\xBF";
  for (const char c : plain) {
    if (c == '\n') windows_style += '\r';
    windows_style += c;
  }
  windows_style.resize(windows_style.size() - 2);  // no final line end
  const std::string odd_path = dir_ / "walk_bom_crlf.csv";
  WriteFile(odd_path, windows_style);

  const RunResult a = RunCli({"grid", plain_path, "--out", dir_ / "a.csv"});
  const RunResult b = RunCli({"grid", odd_path, "--out", dir_ / "b.csv"});
  ASSERT_EQ(a.exit_code, kOk) << Describe(a);
  ASSERT_EQ(b.exit_code, kOk) << Describe(b);
  EXPECT_EQ(ReadFile(dir_ / "a.csv"), ReadFile(dir_ / "b.csv"));
}

// ---- units and saturation --------------------------------------------------------------

// The walk with every gyro value scaled to deg/s.
std::string WalkInDegPerSecond(const std::string& walk_path) {
  Table table = ReadTable(walk_path);
  for (auto& row : table.rows) {
    for (const char* name : {"gx", "gy", "gz"}) {
      std::string& field = row[table.Column(name)];
      char text[32];
      std::snprintf(text, sizeof text, "%.5f", std::stod(field) * 180.0 / 3.14159265358979323846);
      field = text;
    }
  }
  return WriteTable(table);
}

TEST_F(CliTest, DegreesPerSecondReadAsRadiansIsRefusedNamingGyroUnit) {
  SimulateWalk(dir_ / "walk.csv");
  const std::string deg_path = dir_ / "walk_deg.csv";
  WriteFile(deg_path, WalkInDegPerSecond(dir_ / "walk.csv"));
  fs::remove(dir_ / "walk.csv");
  for (const char* command : {"grid", "calibrate"}) {
    ExpectRefused(command, deg_path, kBadInput, {deg_path + ":", "--gyro-unit deg/s"});
  }
  // With the unit given, the same file calibrates to the simulated 12 degrees.
  const RunResult r = RunCli({"calibrate", deg_path, "--gyro-unit", "deg/s", "--out",
                           dir_ / "cal.json", "--offset-csv", dir_ / "off.csv", "--quiet"});
  ASSERT_EQ(r.exit_code, kOk) << Describe(r);
  const Table off = ReadTable(dir_ / "off.csv");
  std::vector<double> offsets;
  for (const auto& row : off.rows) offsets.push_back(std::stod(row[off.Column("offset_deg")]));
  EXPECT_NEAR(Median(offsets), 12.0, 1.5);
}

// A clipping gyro: the flexion-axis rate held at the rail wherever the swing goes beyond
// `fraction` of its peak. Returns the times of the samples in runs of 3 or more at the rail.
std::vector<double> ClipGz(const std::string& in_path, double fraction,
                           const std::string& out_path) {
  Table table = ReadTable(in_path);
  const std::size_t gz = table.Column("gz");
  double peak = 0.0;
  for (const auto& row : table.rows) peak = std::max(peak, std::abs(std::stod(row[gz])));
  char rail[32];
  std::snprintf(rail, sizeof rail, "%.7f", fraction * peak);
  std::vector<double> run, clipped_times;
  auto end_run = [&]() {
    if (run.size() >= 3) clipped_times.insert(clipped_times.end(), run.begin(), run.end());
    run.clear();
  };
  int previous_sign = 0;
  for (auto& row : table.rows) {
    const double value = std::stod(row[gz]);
    const int sign = std::abs(value) > fraction * peak ? (value > 0 ? 1 : -1) : 0;
    if (sign != previous_sign) end_run();
    if (sign != 0) {
      row[gz] = (sign > 0 ? "" : "-") + std::string(rail);
      run.push_back(std::stod(row[0]));
    }
    previous_sign = sign;
  }
  end_run();
  WriteFile(out_path, WriteTable(table));
  return clipped_times;
}

TEST_F(CliTest, SaturatedWindowsAreExcludedAndCounted) {
  SimulateWalk(dir_ / "walk.csv");
  // The strongest strides clip: about a third of the windows.
  const std::vector<double> clipped = ClipGz(dir_ / "walk.csv", 0.85, dir_ / "clipped.csv");
  ASSERT_GT(clipped.size(), 100u);
  const RunResult r = RunCli({"calibrate", dir_ / "clipped.csv", "--out", dir_ / "cal.json",
                              "--offset-csv", dir_ / "off.csv"});
  ASSERT_EQ(r.exit_code, kOk) << Describe(r);
  const json cal = json::parse(ReadFile(dir_ / "cal.json"));
  ASSERT_TRUE(cal["windows"].contains("saturated")) << cal["windows"].dump();
  const int saturated = cal["windows"]["saturated"].get<int>();
  EXPECT_GT(saturated, 30);
  EXPECT_LT(saturated, 200);
  EXPECT_TRUE(Contains(r.out, std::to_string(saturated) + " saturated")) << r.out;
  const Table off = ReadTable(dir_ / "off.csv");
  int saturated_rows = 0;
  for (const auto& row : off.rows) {
    const bool is_saturated = row[off.Column("role")] == "saturated";
    saturated_rows += is_saturated;
    if (is_saturated) {
      EXPECT_EQ(row[off.Column("used")], "0");
    }
    const double t = std::stod(row[off.Column("t")]);
    const bool holds_clipped_run = std::any_of(
        clipped.begin(), clipped.end(), [&](double c) { return std::abs(c - t) < 0.49; });
    if (holds_clipped_run) {
      EXPECT_TRUE(is_saturated) << "window at " << t << " holds clipped samples";
    }
  }
  EXPECT_EQ(saturated_rows, saturated);
  std::vector<double> offsets;
  for (const auto& row : off.rows) offsets.push_back(std::stod(row[off.Column("offset_deg")]));
  EXPECT_NEAR(Median(offsets), 12.0, 1.5);

  // Clipped everywhere: no window is left to fit, so no offset at all.
  ClipGz(dir_ / "walk.csv", 0.6, dir_ / "clipped_all.csv");
  const RunResult all = RunCli({"calibrate", dir_ / "clipped_all.csv", "--out",
                                dir_ / "cal_all.json"});
  EXPECT_EQ(all.exit_code, kUnobservable) << Describe(all);
  EXPECT_EQ(json::parse(ReadFile(dir_ / "cal_all.json"))["offset_observable"], false);
}

// ---- dropouts and bursts ---------------------------------------------------------------

TEST_F(CliTest, DropoutsSplitWindowsAndAreCounted) {
  SimulateWalk(dir_ / "walk.csv");
  Table table = ReadTable(dir_ / "walk.csv");
  // Two dropouts (5 s and 0.7 s), and a burst stretch where samples come in pairs 1 ms
  // apart (19 ms between pairs: irregular, but no gap).
  const std::vector<std::pair<double, double>> gaps = {{60.0, 65.0}, {150.3, 151.0}};
  Table cut;
  cut.header = table.header;
  for (auto row : table.rows) {
    const double t = std::stod(row[0]);
    bool in_gap = false;
    for (const auto& [begin, end] : gaps) in_gap |= t >= begin - 1e-9 && t < end - 1e-9;
    if (in_gap) continue;
    const long k = std::lround(t * 100.0);
    if (t >= 200.0 && t < 210.0 && k % 2 == 1) {
      char text[32];
      std::snprintf(text, sizeof text, "%.5f", static_cast<double>(k - 1) * 0.01 + 0.001);
      row[0] = text;
    }
    cut.rows.push_back(row);
  }
  WriteFile(dir_ / "gappy.csv", WriteTable(cut));

  const RunResult grid = RunCli({"grid", dir_ / "gappy.csv", "--out", dir_ / "grid.csv"});
  ASSERT_EQ(grid.exit_code, kOk) << Describe(grid);
  EXPECT_TRUE(Contains(grid.out, "(2 dropouts)")) << grid.out;
  const RunResult cal = RunCli({"calibrate", dir_ / "gappy.csv", "--out", dir_ / "cal.json",
                             "--offset-csv", dir_ / "off.csv"});
  ASSERT_EQ(cal.exit_code, kOk) << Describe(cal);
  EXPECT_TRUE(Contains(cal.out, "2 dropouts")) << cal.out;
  EXPECT_EQ(json::parse(ReadFile(dir_ / "cal.json"))["windows"]["gaps"], 2);

  // No window integrates across a dropout: none is centred inside one (a window that
  // spanned the 5 s gap would be centred in it), and every window is at most 1 s long,
  // so each centre lies within 0.5 s of samples on both sides.
  for (const std::string file : {"grid.csv", "off.csv"}) {
    const Table windows = ReadTable(dir_ / file);
    ASSERT_GT(windows.rows.size(), 250u);
    for (const auto& row : windows.rows) {
      const double t = std::stod(row[0]);
      for (const auto& [begin, end] : gaps) {
        EXPECT_FALSE(t > begin - 0.25 && t < end + 0.25) << file << ": window at " << t;
      }
    }
  }
  const Table off = ReadTable(dir_ / "off.csv");
  std::vector<double> offsets;
  for (const auto& row : off.rows) offsets.push_back(std::stod(row[off.Column("offset_deg")]));
  EXPECT_NEAR(Median(offsets), 12.0, 1.5);
}

// ---- no walking ------------------------------------------------------------------------

TEST_F(CliTest, NoWalkingIsUnobservableWithNoMadeUpOffset) {
  WriteFile(dir_ / "rest.json", R"({
    "name": "no_walking", "sample_rate_hz": 100, "offset_initial_deg": 12,
    "bouts": [{"activity": "rest", "duration_s": 240}, {"activity": "fidget", "duration_s": 60},
              {"activity": "rest", "duration_s": 120}]
  })");
  Simulate({"--scenario", dir_ / "rest.json"}, dir_ / "rest.csv");
  const RunResult r = RunCli({"calibrate", dir_ / "rest.csv", "--out", dir_ / "cal.json",
                           "--offset-csv", dir_ / "off.csv"});
  EXPECT_EQ(r.exit_code, kUnobservable) << Describe(r);
  ExpectOneLineError(r);
  EXPECT_TRUE(Contains(r.err, "unobservable")) << r.err;
  EXPECT_TRUE(Contains(r.err, dir_ / "rest.csv")) << r.err;
  const json cal = json::parse(ReadFile(dir_ / "cal.json"));
  EXPECT_EQ(cal["offset_observable"], false);
  EXPECT_FALSE(cal.contains("offset")) << cal.dump();
  EXPECT_FALSE(cal.contains("steps")) << cal.dump();
  EXPECT_FALSE(cal.contains("bias_rad_s")) << cal.dump();
  const Table off = ReadTable(dir_ / "off.csv");
  ASSERT_GT(off.rows.size(), 400u);
  for (const auto& row : off.rows) {
    EXPECT_EQ(row[off.Column("offset_deg")], "");
    EXPECT_EQ(row[off.Column("sigma_deg")], "");
    EXPECT_EQ(row[off.Column("used")], "0");
  }
}

// ---- solver failure --------------------------------------------------------------------

TEST_F(CliTest, ANonFiniteSolutionIsASolverFailureWithNothingWritten) {
  SimulateWalk(dir_ / "walk.csv");
  // A random walk of 1e-300 deg/sqrt(h) squares to infinity in the prior.
  const RunResult r = RunCli({"calibrate", dir_ / "walk.csv", "--out", dir_ / "cal.json",
                              "--offset-csv", dir_ / "off.csv", "--offset-random-walk", "1e-300"});
  EXPECT_EQ(r.exit_code, kSolverFailure) << Describe(r);
  ExpectOneLineError(r);
  EXPECT_TRUE(Contains(r.err, "not finite")) << r.err;
  EXPECT_TRUE(Contains(r.err, "--offset-random-walk")) << r.err;
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"walk.csv"});
}

// ---- bad options -----------------------------------------------------------------------

TEST_F(CliTest, BadOptionsAreUsageErrorsNamingTheOption) {
  const std::string input = dir_ / "in.csv";
  WriteFile(input, GoodCsv(500));
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--frobnicate"}, "--frobnicate"},
      {{"--knot-spacing", "-5"}, "--knot-spacing"},
      {{"--knot-spacing=-5"}, "--knot-spacing"},
      {{"--knot-spacing", "0"}, "--knot-spacing"},
      {{"--knot-spacing", "abc"}, "--knot-spacing"},
      {{"--axes=x,x,z"}, "--axes"},
      {{"--axes", "-x,y,z"}, "--axes"},  // mirrored
      {{"--axes=y,x,z"}, "--axes"},      // mirrored too
      {{"--axes=x,y"}, "--axes"},
      {{"--gyro-unit", "rpm"}, "--gyro-unit"},
      {{"--threads", "0"}, "--threads"},
      {{"--bias-model", "quadratic"}, "--bias-model"},
      {{"--window", "-1"}, "--window"},
      {{"--min-step", "nan"}, "--min-step"},
      // Values that would overflow the splines' int64-nanosecond time or the window grid.
      {{"--knot-spacing", "1e300"}, "--knot-spacing"},
      {{"--bias-knot-spacing", "1e12"}, "--bias-knot-spacing"},
      {{"--window", "1e-300"}, "--window"},
      {{"--window", "inf"}, "--window"},
  };
  for (const auto& [args, option] : cases) {
    SCOPED_TRACE(args.front());
    const RunResult r = ExpectRefused("calibrate", input, kUsage, {option}, args);
  }
  ExpectRefused("grid", input, kUsage, {"--step"}, {"--step", "7"});
  ExpectRefused("grid", input, kUsage, {"--axes"}, {"--axes=z,y,x"});
  ExpectRefused("grid", input, kUsage, {"--window"}, {"--window", "1e-300"});
  for (const auto& [args, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--reseat-steps", "1000000000"}, "--reseat-steps"},  // would never finish
           {{"--offset-deg", "nan"}, "--offset-deg"},
           {{"--drift-deg-per-h", "inf"}, "--drift-deg-per-h"},
           {{"--hours", "-1"}, "--hours"}}) {
    std::vector<std::string> all = {"simulate", "--hours", "0.01", "--out", dir_ / "sim.csv"};
    all.insert(all.end(), args.begin(), args.end());
    const RunResult r = RunCli(all);
    EXPECT_EQ(r.exit_code, kUsage) << Describe(r);
    ExpectOneLineError(r);
    EXPECT_TRUE(Contains(r.err, option)) << r.err;
  }

  // Usage errors from CLI11 itself.
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"calibrate", input}, {"frobnicate"}, {}}) {
    const RunResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, kUsage) << Describe(r);
    ExpectOneLineError(r);
  }
  // A flag given a number too large for CLI11 2.1's std::stoll: it aborted the tool (found
  // by fuzz/cli_options_fuzzer.cc).
  ExpectRefused("calibrate", input, kUsage, {"--no-steps=99999999999999999999"},
                {"--no-steps=99999999999999999999"});
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"in.csv"});
}

// ---- outputs ---------------------------------------------------------------------------

TEST_F(CliTest, OutputInMissingDirectoryFailsBeforeAnyWork) {
  // The input is garbage: an exit 5 (not 2) shows that the outputs were checked before the
  // input was even read.
  const std::string input = dir_ / "garbage.csv";
  WriteFile(input, std::string("\x7f" "ELF\0\0\0", 7));
  for (const char* command : {"grid", "calibrate"}) {
    const RunResult r =
        RunCli({command, input, "--out", dir_ / "no/such/dir/out.json"});
    EXPECT_EQ(r.exit_code, kOutputFailure) << Describe(r);
    ExpectOneLineError(r);
    EXPECT_TRUE(Contains(r.err, "--out")) << r.err;
    EXPECT_TRUE(Contains(r.err, "does not exist")) << r.err;
  }
  const RunResult r = RunCli({"calibrate", input, "--out", dir_ / "cal.json", "--offset-csv",
                           dir_ / "missing/off.csv"});
  EXPECT_EQ(r.exit_code, kOutputFailure) << Describe(r);
  EXPECT_TRUE(Contains(r.err, "--offset-csv")) << r.err;
  const RunResult s = RunCli({"simulate", "--hours", "0.01", "--out", dir_ / "r.csv", "--truth",
                           dir_ / "missing/truth.csv"});
  EXPECT_EQ(s.exit_code, kOutputFailure) << Describe(s);
  EXPECT_TRUE(Contains(s.err, "--truth")) << s.err;
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"garbage.csv"});
}

TEST_F(CliTest, OutputInUnwritableDirectoryFailsBeforeAnyWork) {
  const std::string input = dir_ / "garbage.csv";
  WriteFile(input, std::string("\x7f" "ELF\0\0\0", 7));
  // /proc takes no new files, even from root (for whom permission bits mean nothing).
  std::vector<std::string> unwritable = {"/proc/shankcal_out.json"};
  if (::geteuid() != 0) {
    fs::create_directory(dir_ / "locked");
    ::chmod((dir_ / "locked").c_str(), 0555);
    unwritable.push_back(dir_ / "locked/out.json");
  }
  for (const std::string& out : unwritable) {
    for (const char* command : {"grid", "calibrate"}) {
      const RunResult r = RunCli({command, input, "--out", out});
      EXPECT_EQ(r.exit_code, kOutputFailure) << Describe(r);
      ExpectOneLineError(r);
      EXPECT_TRUE(Contains(r.err, "--out " + out)) << r.err;
      EXPECT_TRUE(Contains(r.err, "not writable")) << r.err;
      EXPECT_FALSE(fs::exists(out));
    }
  }
  if (::geteuid() != 0) {
    EXPECT_TRUE(Entries(dir_ / "locked").empty());
  }
}

TEST_F(CliTest, OutputThatIsTheInputIsRefused) {
  SimulateWalk(dir_ / "walk.csv");
  const std::string before = ReadFile(dir_ / "walk.csv");
  const RunResult r = RunCli({"calibrate", dir_ / "walk.csv", "--out", dir_ / "walk.csv"});
  EXPECT_EQ(r.exit_code, kOutputFailure) << Describe(r);
  EXPECT_TRUE(Contains(r.err, "is the input file")) << r.err;
  const RunResult g = RunCli({"grid", dir_ / "walk.csv", "--out", dir_ / "./walk.csv"});
  EXPECT_EQ(g.exit_code, kOutputFailure) << Describe(g);
  EXPECT_EQ(ReadFile(dir_ / "walk.csv"), before);
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"walk.csv"});
}

TEST_F(CliTest, FailedRunLeavesPreviousOutputsUntouched) {
  WriteFile(dir_ / "cal.json", "previous result\n");
  WriteFile(dir_ / "off.csv", "previous offsets\n");
  WriteFile(dir_ / "bad.csv", ReplaceLine(GoodCsv(300), 57, "0.56,abc,0.1,0.2"));
  const RunResult r = RunCli({"calibrate", dir_ / "bad.csv", "--out", dir_ / "cal.json",
                           "--offset-csv", dir_ / "off.csv"});
  EXPECT_EQ(r.exit_code, kBadInput) << Describe(r);
  EXPECT_EQ(ReadFile(dir_ / "cal.json"), "previous result\n");
  EXPECT_EQ(ReadFile(dir_ / "off.csv"), "previous offsets\n");
  EXPECT_EQ(Entries(dir_.path()), (std::vector<std::string>{"bad.csv", "cal.json", "off.csv"}));
}

}  // namespace
}  // namespace shankcal::cli_test
