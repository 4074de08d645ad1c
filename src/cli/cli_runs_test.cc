// The `shankcal` tool end to end on faults and whole runs (README, "Bad input and
// faults", "Determinism"): killed runs, memory limits, byte-identical outputs for any
// thread count, reproducing a run from its JSON, and the simulator's flags.
#include "cli/cli_test_support.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace shankcal::cli_test {
namespace {

// ---- faults: kill, memory --------------------------------------------------------------

// Three simulated hours (about 1.1 million rows, 60 MB).
void SimulateThreeHours(const std::string& path) {
  Simulate({"--hours", "3", "--seed", "3"}, path);
}

TEST_F(CliTest, KilledCalibrateLeavesNoOutputAndNoTemporaryFile) {
  const std::string input = dir_ / "day.csv";
  SimulateThreeHours(input);
  const std::size_t input_hash = std::hash<std::string>{}(ReadFile(input));
  const std::vector<std::string> args = {"calibrate", input, "--out", dir_ / "cal.json",
                                         "--offset-csv", dir_ / "off.csv", "--quiet"};
  // How long a whole run takes here, so that the kills below land mid-run.
  const auto start = std::chrono::steady_clock::now();
  const RunResult whole = RunCli(args);
  const std::chrono::duration<double> run_time = std::chrono::steady_clock::now() - start;
  ASSERT_EQ(whole.exit_code, kOk) << Describe(whole);
  fs::remove(dir_ / "cal.json");
  fs::remove(dir_ / "off.csv");

  int killed = 0;
  for (const double fraction : {0.2, 0.5, 0.8}) {
    Child child(args, {});
    std::this_thread::sleep_for(run_time * fraction);
    ::kill(child.pid(), SIGKILL);
    const RunResult r = child.Wait();
    if (r.signal != SIGKILL) {  // finished first (a loaded machine): nothing to check
      fs::remove(dir_ / "cal.json");
      fs::remove(dir_ / "off.csv");
      continue;
    }
    ++killed;
    // Killed while computing: nothing at all. Killed while writing (late kills): at most
    // a hidden temporary of this process, and never a partial output.
    const std::string pid = std::to_string(child.pid());
    for (const std::string& name : Entries(dir_.path())) {
      if (name == "day.csv") continue;
      const bool own_temporary = name.rfind(".cal.json.tmp." + pid + ".", 0) == 0 ||
                                 name.rfind(".off.csv.tmp." + pid + ".", 0) == 0;
      const bool complete_json = name == "cal.json" &&
                                 json::accept(ReadFile(dir_ / "cal.json"));  // written first
      EXPECT_TRUE(own_temporary || complete_json)
          << "killed after " << fraction * run_time.count() << " s of " << run_time.count()
          << " s, it left " << name;
      if (fraction < 0.5) {
        EXPECT_TRUE(false) << "a kill in the middle of the solve left " << name;
      }
      fs::remove(dir_ / name);
    }
  }
  EXPECT_GE(killed, 1) << "every run finished before it was killed";
  EXPECT_EQ(std::hash<std::string>{}(ReadFile(input)), input_hash) << "the input changed";
}

// A writer killed mid-write cannot remove its temporary file. What is left is hidden
// (".NAME.tmp.PID.XXXXXX", README), never the output itself, and the next run that writes
// the same output removes it.
TEST_F(CliTest, WriterKilledMidWriteLeavesOnlyAHiddenTemporaryThatTheNextRunRemoves) {
  const std::string out = dir_ / "day.csv";
  std::optional<std::string> leftover;
  for (int attempt = 0; attempt < 3 && !leftover; ++attempt) {
    Child child({"simulate", "--hours", "3", "--seed", "3", "--out", out}, {});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    bool seen = false;
    // The writer's temporary once it holds data: the output check's probe has the same
    // name and is removed at once (seen on a loaded machine: the kill then came before
    // any temporary existed).
    while (!seen && std::chrono::steady_clock::now() < deadline) {
      for (const std::string& name : Entries(dir_.path())) {
        std::error_code error;
        seen |= name.rfind(".day.csv.tmp.", 0) == 0 &&
                fs::file_size(dir_ / name, error) > 0 && !error;
      }
      if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    ASSERT_TRUE(seen) << "no temporary file appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // some of it written
    ::kill(child.pid(), SIGKILL);
    const RunResult r = child.Wait();
    if (r.signal != SIGKILL) {  // finished first: try again
      fs::remove(out);
      continue;
    }
    EXPECT_FALSE(fs::exists(out)) << "a killed run left its output";
    const std::vector<std::string> names = Entries(dir_.path());
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0].rfind(".day.csv.tmp." + std::to_string(child.pid()) + ".", 0), 0u) << names[0];
    leftover = names[0];
  }
  ASSERT_TRUE(leftover) << "the writer always finished before it could be killed";

  // A concurrent writer's temporary (a live process's) must survive the cleanup.
  const std::string live = dir_ / (".day.csv.tmp." + std::to_string(::getpid()) + ".abcdef");
  WriteFile(live, "in progress");
  Simulate({"--scenario", Dataset("straight_walk.json")}, out);
  EXPECT_EQ(Entries(dir_.path()),
            (std::vector<std::string>{fs::path(live).filename().string(), "day.csv"}));
  EXPECT_EQ(ReadFile(out).rfind("t,gx,gy,gz", 0), 0u);
}

TEST_F(CliTest, RecordingLargerThanMemoryFailsClearly) {
  if (kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space";
  const std::string input = dir_ / "day.csv";
  SimulateThreeHours(input);
  // The address space of a run that reads nothing (a usage error), plus 64 MB: about the
  // size of the file, so the recording cannot be held.
  // Measure the tool at rest: the smallest limit (within 25%) under which --version runs.
  std::optional<rlim_t> baseline;
  for (rlim_t mb = 16; mb <= 4096 && !baseline; mb = mb * 5 / 4) {
    RunOptions options;
    options.address_space_bytes = mb << 20;
    if (RunCli({"--version"}, options).exit_code == kOk) baseline = mb << 20;
  }
  ASSERT_TRUE(baseline);
  RunOptions options;
  options.address_space_bytes = *baseline + (64u << 20);
  const RunResult r = RunCli({"calibrate", input, "--out", dir_ / "cal.json", "--offset-csv",
                           dir_ / "off.csv"}, options);
  EXPECT_EQ(r.signal, 0) << "crashed: " << Describe(r);
  EXPECT_EQ(r.exit_code, kBadInput) << Describe(r);
  ExpectOneLineError(r);
  EXPECT_TRUE(Contains(r.err, "memory")) << r.err;
  EXPECT_TRUE(Contains(r.err, input)) << r.err;
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"day.csv"});
}

// ---- determinism -----------------------------------------------------------------------

// The JSON text without its solver.time_s line (README: the one field that may differ
// between runs).
std::string WithoutTime(const std::string& text) {
  std::istringstream in(text);
  std::string kept, line;
  int removed = 0;
  while (std::getline(in, line)) {
    if (Contains(line, "\"time_s\":")) {
      ++removed;
      continue;
    }
    kept += line + "\n";
  }
  EXPECT_EQ(removed, 1) << "solver.time_s not found once";
  return kept;
}

TEST_F(CliTest, OutputsAreByteIdenticalAcrossRunsAndThreadCounts) {
  // 25 minutes of daily life: walking, turns, stairs, rest, a re-seat step.
  Simulate({"--hours", "0.42", "--seed", "11", "--reseat-steps", "1"}, dir_ / "day.csv");
  const std::vector<std::string> thread_counts = {"1", "2", "2", "1"};
  std::map<std::string, std::string> reference;
  for (std::size_t run = 0; run < thread_counts.size(); ++run) {
    const std::string& threads = thread_counts[run];
    const std::string run_dir = dir_ / ("run" + std::to_string(run));
    fs::create_directory(run_dir);
    RunOptions in_run_dir;
    in_run_dir.cwd = run_dir;  // the same relative paths, so the same recorded command line
    const RunResult g = RunCli({"grid", "../day.csv", "--out", "grid.csv", "--threads", threads},
                            in_run_dir);
    ASSERT_EQ(g.exit_code, kOk) << Describe(g);
    const RunResult c = RunCli({"calibrate", "../day.csv", "--out", "cal.json", "--offset-csv",
                             "off.csv", "--threads", threads, "--quiet"},
                            in_run_dir);
    ASSERT_EQ(c.exit_code, kOk) << Describe(c);
    const std::map<std::string, std::string> outputs = {
        {"grid.csv", ReadFile(run_dir + "/grid.csv")},
        {"off.csv", ReadFile(run_dir + "/off.csv")},
        {"cal.json", WithoutTime(ReadFile(run_dir + "/cal.json"))}};
    if (run == 0) {
      reference = outputs;
      continue;
    }
    for (const auto& [name, content] : outputs) {
      EXPECT_TRUE(content == reference[name])
          << name << " of run " << run << " (--threads " << threads << ") differs from run 0";
    }
  }
}

// The JSON without solver.time_s and input.command_line, the two lines a re-run may change.
std::string WithoutTimeAndCommandLine(const std::string& text) {
  std::istringstream in(WithoutTime(text));
  std::string kept, line;
  while (std::getline(in, line)) {
    if (!Contains(line, "\"command_line\":")) kept += line + "\n";
  }
  return kept;
}

// --low-memory reads the times, then the rates in blocks, keeping only the walking's
// samples: nothing in the outputs may tell (README, "A week in bounded memory").
TEST_F(CliTest, LowMemoryWritesWhatReadingTheWholeFileWrites) {
  Simulate({"--hours", "0.42", "--seed", "11", "--reseat-steps", "1"}, dir_ / "day.csv");
  std::map<std::string, std::string> outputs[2];
  for (int low = 0; low < 2; ++low) {
    const std::string json = dir_ / ("cal" + std::to_string(low) + ".json");
    const std::string csv = dir_ / ("off" + std::to_string(low) + ".csv");
    std::vector<std::string> args = {"calibrate", dir_ / "day.csv", "--out", json,
                                     "--offset-csv", csv, "--threads", "2"};
    if (low) args.push_back("--low-memory");
    const RunResult r = RunCli(args);
    ASSERT_EQ(r.exit_code, kOk) << Describe(r);
    outputs[low] = {{"off.csv", ReadFile(csv)},
                    {"cal.json", WithoutTimeAndCommandLine(ReadFile(json))}};
    if (low) EXPECT_TRUE(Contains(r.out, "re-seat step")) << r.out;
  }
  for (const auto& [name, content] : outputs[0]) {
    EXPECT_TRUE(content == outputs[1][name]) << name << " differs with --low-memory";
  }
}

// `a` and `b` alike but for their numbers, which agree to 12 digits: the covariance's
// last digits move with the memory layout (README, "A week in bounded memory").
void ExpectTheSameTo12Digits(const std::string& a, const std::string& b, const char* what) {
  static const std::regex number("-?[0-9]+(\\.[0-9]+)?(e-?[0-9]+)?");
  const auto split = [](const std::string& text, std::vector<double>& numbers) {
    std::string words;
    auto last = text.cbegin();
    for (std::sregex_iterator it(text.begin(), text.end(), number), end; it != end; ++it) {
      words.append(last, text.cbegin() + it->position());
      words += '#';
      numbers.push_back(std::strtod(it->str().c_str(), nullptr));
      last = text.cbegin() + it->position() + it->length();
    }
    return words.append(last, text.cend());
  };
  std::vector<double> numbers_a, numbers_b;
  EXPECT_EQ(split(a, numbers_a), split(b, numbers_b)) << what;
  ASSERT_EQ(numbers_a.size(), numbers_b.size()) << what;
  for (std::size_t i = 0; i < numbers_a.size(); ++i) {
    EXPECT_NEAR(numbers_a[i], numbers_b[i], 1e-12 * std::abs(numbers_a[i])) << what << " #" << i;
  }
}

// --low-memory reads a file's times and rates in one pass, cutting the windows under its
// first 8 MB block's median step, and reads the times first when the whole file's median
// would cut them otherwise: here 100 Hz for the first 126 000 rows (8.5 MB), then 50 Hz for
// the other 144 000 with a step of 50 ms every 50 rows (long steps under the first block's
// 10 ms, not under the whole's 20 ms).
TEST_F(CliTest, LowMemoryWithARateThatChangesWritesWhatReadingTheWholeFileWrites) {
  Simulate({"--hours", "0.75", "--seed", "12"}, dir_ / "day.csv");
  std::stringstream in(ReadFile(dir_ / "day.csv"));
  std::string line, text;
  std::getline(in, line);
  text = line + "\n";
  double t_s = 0.0;
  for (std::size_t row = 0; std::getline(in, line); ++row) {
    char time[32];
    std::snprintf(time, sizeof time, "%.5f", t_s);
    text += time + line.substr(line.find(','))  + "\n";
    t_s += row < 126000 ? 0.01 : (row % 50 == 0 ? 0.05 : 0.02);
  }
  ASSERT_GT(text.size(), std::size_t{16} << 20);
  WriteFile(dir_ / "changing.csv", text);
  for (const char* command : {"calibrate", "grid"}) {
    std::string outputs[2], stdouts[2];
    for (int low = 0; low < 2; ++low) {
      const std::string out = dir_ / ("out" + std::to_string(low));
      std::vector<std::string> args = {command, dir_ / "changing.csv", "--out", out};
      args.push_back(low ? "--low-memory" : "--no-low-memory");
      const RunResult r = RunCli(args);
      ASSERT_EQ(r.exit_code, kOk) << Describe(r);
      outputs[low] = std::string(command) == "grid" ? ReadFile(out)
                                                    : WithoutTimeAndCommandLine(ReadFile(out));
      stdouts[low] = std::regex_replace(std::regex_replace(r.out, std::regex("out[01]"), "out"),
                                        std::regex("iterations, [0-9.]+ s"), "iterations");
    }
    ExpectTheSameTo12Digits(outputs[0], outputs[1], command);
    EXPECT_EQ(stdouts[0], stdouts[1]) << command;
    EXPECT_TRUE(Contains(stdouts[0], "dropouts") || std::string(command) == "calibrate");
  }
}

// Its one read in blocks meets a time that goes back where two blocks meet (the first
// row after the first 8 MB): reported as reading the whole file reports it.
TEST_F(CliTest, LowMemoryReportsATimeGoingBackBetweenItsBlocksAsTheWholeFile) {
  Simulate({"--hours", "0.42", "--seed", "11"}, dir_ / "day.csv");
  std::string text = ReadFile(dir_ / "day.csv");
  ASSERT_GT(text.size(), std::size_t{8} << 20);
  const std::size_t second_block = text.rfind('\n', (std::size_t{8} << 20) - 1) + 1;
  const std::size_t previous = text.rfind('\n', second_block - 2) + 1;
  const std::string previous_t = text.substr(previous, text.find(',', previous) - previous);
  const std::size_t line = 1 + static_cast<std::size_t>(
                                   std::count(text.begin(), text.begin() + second_block, '\n'));
  text = text.substr(0, second_block) + previous_t + text.substr(text.find(',', second_block));
  WriteFile(dir_ / "bad.csv", text);
  const std::string needle = "bad.csv:" + std::to_string(line) + ": column 't'";
  for (const char* command : {"calibrate", "grid"}) {
    const RunResult whole =
        ExpectRefused(command, dir_ / "bad.csv", kBadInput, {needle}, {"--no-low-memory"});
    const RunResult low =
        ExpectRefused(command, dir_ / "bad.csv", kBadInput, {needle}, {"--low-memory"});
    EXPECT_EQ(low.err, whole.err) << command;
  }
}

TEST_F(CliTest, GridWithLowMemoryWritesAndWarnsAsReadingTheWholeFile) {
  SimulateWalk(dir_ / "walk.csv");
  RunResult runs[2];
  for (int low = 0; low < 2; ++low) {
    // z to the subject's left: the half-turn warning, from the read in blocks.
    std::vector<std::string> args = {"grid", dir_ / "walk.csv", "--axes=-x,y,-z", "--out",
                                     dir_ / ("grid" + std::to_string(low) + ".csv")};
    if (low) args.push_back("--low-memory");
    runs[low] = RunCli(args);
    ASSERT_EQ(runs[low].exit_code, kOk) << Describe(runs[low]);
  }
  EXPECT_TRUE(ReadFile(dir_ / "grid0.csv") == ReadFile(dir_ / "grid1.csv"));
  EXPECT_TRUE(Contains(runs[1].err, "turns about -z")) << runs[1].err;
  EXPECT_EQ(runs[1].err, runs[0].err);
  EXPECT_EQ(runs[1].out, std::regex_replace(runs[0].out, std::regex("grid0"), "grid1"));
  ExpectRefused("grid", dir_ / "walk.csv", kUsage, {"--low-memory", "--sweep-csv"},
                {"--low-memory", "--sweep-csv", dir_ / "sweep.csv"});
}

// --low-memory's first read checks the times alone (a third of the parse), and its rates'
// read the rest: a bad row is reported as reading the whole file reports it, nothing
// written, whichever read meets it.
TEST_F(CliTest, LowMemoryReportsABadRowAsReadingTheWholeFile) {
  SimulateWalk(dir_ / "walk.csv");
  const std::string text = ReadFile(dir_ / "walk.csv");
  ASSERT_EQ(text.substr(0, text.find('\n')), "t,gx,gy,gz,ax,ay,az");
  // Line 20001's fields, then each broken in turn: a rate, the accelerometer, a gyro no
  // body-worn sensor reads (deg/s read as rad/s), a short row, and a bad time.
  std::size_t begin = 0;
  for (int line = 1; line < 20001; ++line) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  std::vector<std::string> fields;
  std::stringstream row(text.substr(begin, end - begin));
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  ASSERT_EQ(fields.size(), 7u);
  const auto with = [&](int column, const std::string& value) {
    std::vector<std::string> changed = fields;
    changed[column] = value;
    std::string joined;
    for (const std::string& field : changed) joined += (joined.empty() ? "" : ",") + field;
    return text.substr(0, begin) + joined + text.substr(end);
  };
  const struct {
    std::string text, needle;
  } broken[] = {
      {with(2, "abc"), "bad.csv:20001: column 'gy': 'abc' is not a number"},
      {with(5, "oops"), "bad.csv:20001: column 'ay'"},
      {with(3, "60"), "bad.csv:20001: column 'gz'"},
      {text.substr(0, begin) + "1,2" + text.substr(end), "bad.csv:20001"},
      {with(0, "12.3.4"), "bad.csv:20001: column 't'"},
  };
  for (const auto& file : broken) {
    WriteFile(dir_ / "bad.csv", file.text);
    for (const char* command : {"calibrate", "grid"}) {
      const RunResult whole = ExpectRefused(command, dir_ / "bad.csv", kBadInput, {file.needle},
                                            {"--no-low-memory"});
      const RunResult low =
          ExpectRefused(command, dir_ / "bad.csv", kBadInput, {file.needle}, {"--low-memory"});
      EXPECT_EQ(low.err, whole.err) << command;
    }
  }
}

TEST_F(CliTest, LowMemoryRefusesWhatNeedsEverySample) {
  SimulateWalk(dir_ / "walk.csv");
  ExpectRefused("calibrate", dir_ / "walk.csv", kUsage, {"--low-memory", "--report"},
                {"--low-memory", "--report", dir_ / "report.html"});
  ExpectRefused("calibrate", dir_ / "walk.csv", kUsage, {"--low-memory", "--axes auto"},
                {"--low-memory", "--axes", "auto"});
  ExpectRefused("calibrate", "/dev/null", kUsage, {"--low-memory", "not a regular file"},
                {"--low-memory"});
  ExpectRefused("calibrate", dir_ / "walk.csv", kUsage, {"contradict"},
                {"--low-memory", "--no-low-memory"});
}

// stderr here is a file, not a terminal: a successful run prints no progress at all.
TEST_F(CliTest, ProgressNeverAppearsWhenStderrIsNotATerminal) {
  SimulateWalk(dir_ / "walk.csv");
  const RunResult calibrate = RunCli({"calibrate", dir_ / "walk.csv", "--out", dir_ / "cal.json"});
  ASSERT_EQ(calibrate.exit_code, 0) << Describe(calibrate);
  EXPECT_EQ(calibrate.err, "");
  const RunResult grid = RunCli({"grid", dir_ / "walk.csv", "--out", dir_ / "grid.csv"});
  ASSERT_EQ(grid.exit_code, 0) << Describe(grid);
  EXPECT_EQ(grid.err, "");
}

// ---- reproducing a run (--options-from) ------------------------------------------------

// A copy of the recording `from` whose gyro columns are stored as (z, x, y): read with
// --axes=y,z,x it is the same recording, read without it a different one.
void WriteRotatedCopy(const std::string& from, const std::string& to) {
  Table table = ReadTable(from);
  const std::size_t gx = table.Column("gx"), gy = table.Column("gy"), gz = table.Column("gz");
  for (auto& row : table.rows) {
    const std::string x = row[gx], y = row[gy], z = row[gz];
    row[gx] = z;
    row[gy] = x;
    row[gz] = y;
  }
  WriteFile(to, WriteTable(table));
}

TEST_F(CliTest, OptionsFromReproducesTheRunByteForByte) {
  SimulateWalk(dir_ / "walk.csv");
  WriteRotatedCopy(dir_ / "walk.csv", dir_ / "rotated.csv");
  const RunResult first = RunCli(
      {"calibrate", dir_ / "rotated.csv", "--out", dir_ / "first.json", "--offset-csv",
       dir_ / "first.csv", "--axes=y,z,x", "--knot-spacing", "300", "--bias-model", "constant",
       "--min-step", "3", "--outlier-threshold", "4", "--smoothing", "0.5", "--no-steps",
       "--quiet"});
  ASSERT_EQ(first.exit_code, kOk) << Describe(first);
  // Neither the options nor the axes are given again: both come from first.json.
  const RunResult again =
      RunCli({"calibrate", dir_ / "rotated.csv", "--out", dir_ / "again.json", "--offset-csv",
              dir_ / "again.csv", "--options-from", dir_ / "first.json", "--threads", "1",
              "--quiet"});
  ASSERT_EQ(again.exit_code, kOk) << Describe(again);
  EXPECT_TRUE(ReadFile(dir_ / "again.csv") == ReadFile(dir_ / "first.csv"))
      << "the offset CSV of the re-run differs";
  const std::string first_json = ReadFile(dir_ / "first.json");
  const std::string again_json = ReadFile(dir_ / "again.json");
  EXPECT_EQ(WithoutTimeAndCommandLine(again_json), WithoutTimeAndCommandLine(first_json));
  // The re-run's command line records where its options came from.
  EXPECT_TRUE(Contains(json::parse(again_json)["input"]["command_line"].get<std::string>(),
                       "--options-from"));
  // The first run's options are recorded, not the defaults.
  const json options = json::parse(first_json)["options"];
  EXPECT_EQ(options["knot_spacing_s"], 300.0);
  EXPECT_EQ(options["bias_model"], "constant");
  EXPECT_EQ(options["detect_steps"], false);
  EXPECT_EQ(json::parse(first_json)["input"]["axes"], "y,z,x");
}

TEST_F(CliTest, FlagsGivenWithOptionsFromOverrideTheFile) {
  SimulateWalk(dir_ / "walk.csv");
  const RunResult first =
      RunCli({"calibrate", dir_ / "walk.csv", "--out", dir_ / "first.json", "--knot-spacing",
              "300", "--bias-model", "constant", "--no-steps", "--smoothing", "0.5", "--quiet"});
  ASSERT_EQ(first.exit_code, kOk) << Describe(first);
  const RunResult again =
      RunCli({"calibrate", dir_ / "walk.csv", "--out", dir_ / "again.json", "--options-from",
              dir_ / "first.json", "--knot-spacing=200", "--bias-model", "spline", "--quiet"});
  ASSERT_EQ(again.exit_code, kOk) << Describe(again);
  const json options = json::parse(ReadFile(dir_ / "again.json"))["options"];
  EXPECT_EQ(options["knot_spacing_s"], 200.0);    // from the command line
  EXPECT_EQ(options["bias_model"], "spline");     // from the command line
  EXPECT_EQ(options["smoothing_deg_s"], 0.5);     // from the file
  EXPECT_EQ(options["detect_steps"], false);      // from the file
  EXPECT_EQ(options["outlier_threshold"], 4.685); // the default, recorded in the file
}

TEST_F(CliTest, MalformedOptionsFileIsBadInputNamingTheFileAndField) {
  const std::string input = dir_ / "in.csv";
  WriteFile(input, GoodCsv(500));
  const std::string options_path = dir_ / "options.json";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {R"({"options": {"knot_spacing_s": "abc"}})", {"options.knot_spacing_s"}},
      {R"({"options": {"knot_spacing_s": -5}})", {"options.knot_spacing_s", "positive"}},
      {R"({"options": {"knot_spacing_s": 1.5}})", {"options.knot_spacing_s", "two windows"}},
      {R"({"options": {"min_informative_windows": 0}})", {"options.min_informative_windows"}},
      {R"({"options": {"consistency_half_span_s": -1}})", {"options.consistency_half_span_s"}},
      {R"({"options": {"step_window_count": 12.5}})", {"options.step_window_count", "integer"}},
      {R"({"options": {"detect_steps": 1}})", {"options.detect_steps"}},
      {R"({"options": {"bias_model": "quadratic"}})", {"options.bias_model", "quadratic"}},
      {R"({"options": {"threads": 4}})", {"options.threads"}},  // not recorded, so unknown
      {R"({"options": {"frobnicate": 1}})", {"options.frobnicate"}},
      {R"({"options": 3})", {"options"}},
      {R"({"offset_observable": true})", {"options", "required"}},
      {R"({"options": {}, "input": {"axes": "x,x,z"}})", {"input.axes"}},
      {R"({"options": {}, "input": {"gyro_unit": "rpm"}})", {"input.gyro_unit"}},
      {R"({"options": {"knot_spacing_s": 1)", {"not valid JSON"}},
  };
  for (const auto& [content, needles] : cases) {
    SCOPED_TRACE(content);
    WriteFile(options_path, content);
    std::vector<std::string> all_needles = needles;
    all_needles.push_back(options_path);
    ExpectRefused("calibrate", input, kBadInput, all_needles, {"--options-from", options_path});
  }
  fs::remove(options_path);
  ExpectRefused("calibrate", input, kBadInput, {options_path},
                {"--options-from", options_path});  // no such file
  // The options file is an input: writing over it is refused like writing over IN.csv.
  WriteFile(dir_ / "out.json", R"({"options": {}})");
  ExpectRefused("calibrate", input, kOutputFailure, {"--out"},
                {"--options-from", dir_ / "out.json"});
}

// A millisecond time among seconds (t ~ 1.7e12 s) would overflow the splines' int64
// nanosecond clock: refused on its line, naming column t and --time-unit, before any
// output is written.
TEST_F(CliTest, TimeBeyondTheNanosecondClockNamesLineAndColumn) {
  ExpectBadInput("epoch_ms.csv", ReplaceLine(GoodCsv(300), 57, "1.7e12,0.1,0.2,0.3"),
                 {"epoch_ms.csv:57: column 't'",
                  "t = 1.7e12 s is beyond the +-292 years", "--time-unit"});
}


TEST_F(CliTest, GaitModelFlagPicksTheSecondModelAndRefusesOthers) {
  const RunResult a = RunCli({"simulate", "--hours", "0.02", "--out", dir_ / "a.csv"});
  const RunResult b = RunCli({"simulate", "--hours", "0.02", "--gait-model", "b", "--out",
                              dir_ / "b.csv"});
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  ASSERT_EQ(b.exit_code, 0) << Describe(b);
  EXPECT_NE(ReadFile(dir_ / "a.csv"), ReadFile(dir_ / "b.csv"));
  const RunResult bad = RunCli({"simulate", "--hours", "0.02", "--gait-model", "c", "--out",
                                dir_ / "c.csv"});
  EXPECT_EQ(bad.exit_code, kUsage) << Describe(bad);
  EXPECT_TRUE(Contains(bad.err, "--gait-model")) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.csv"));
}

}  // namespace
}  // namespace shankcal::cli_test
