// The `shankcal` tool end to end on bad input and faults (README, "Bad input and faults"):
// every test runs the real binary in a child process and checks its exit code, that its
// one-line message names the file, line, column or option, and that no output (nor any
// temporary file) is left behind. The CSV reader's details are unit-tested in
// csv_reader_test.cc; here the whole command-line path is.
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Exit codes (README, "Exit codes").
constexpr int kOk = 0, kUsage = 1, kBadInput = 2, kUnobservable = 3, kSolverFailure = 4,
              kOutputFailure = 5;

// ---- helpers -------------------------------------------------------------------------

// A directory of its own for each test, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "shankcal_cli_test.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    // Restore permissions a test took away, so that everything can be removed.
    for (auto it = fs::recursive_directory_iterator(path_, ignored);
         it != fs::recursive_directory_iterator(); it.increment(ignored)) {
      if (it->is_directory(ignored)) ::chmod(it->path().c_str(), 0700);
    }
    ::chmod(path_.c_str(), 0700);
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Every entry of `dir`, hidden ones included, sorted.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

struct RunResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string out, err;
};

struct RunOptions {
  std::string cwd;                   // empty: the test's own
  std::optional<rlim_t> address_space_bytes;  // RLIMIT_AS of the child
};

class Child {
 public:
  Child(const std::vector<std::string>& args, const RunOptions& options) {
    char out_pattern[] = "/tmp/shankcal_cli_out.XXXXXX";
    char err_pattern[] = "/tmp/shankcal_cli_err.XXXXXX";
    out_fd_ = ::mkstemp(out_pattern);
    err_fd_ = ::mkstemp(err_pattern);
    ::unlink(out_pattern);
    ::unlink(err_pattern);
    std::vector<std::string> argv_strings = {SHANKCAL_CLI_PATH};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out_fd_, 1);
      ::dup2(err_fd_, 2);
      const int null_fd = ::open("/dev/null", O_RDONLY);
      ::dup2(null_fd, 0);
      if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(126);
      if (options.address_space_bytes) {
        const rlimit limit{*options.address_space_bytes, *options.address_space_bytes};
        ::setrlimit(RLIMIT_AS, &limit);
      }
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      Wait();
    }
    ::close(out_fd_);
    ::close(err_fd_);
  }
  pid_t pid() const { return pid_; }

  RunResult Wait() {
    RunResult result;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    waited_ = true;
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    result.out = Slurp(out_fd_);
    result.err = Slurp(err_fd_);
    return result;
  }

 private:
  static std::string Slurp(int fd) {
    std::string text;
    char buffer[4096];
    ::lseek(fd, 0, SEEK_SET);
    ssize_t n;
    while ((n = ::read(fd, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
    return text;
  }
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  bool waited_ = false;
};

RunResult RunCli(const std::vector<std::string>& args, const RunOptions& options = {}) {
  Child child(args, options);
  return child.Wait();
}

std::string Describe(const RunResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.signal ? " signal " + std::to_string(r.signal) : "") +
         "\nstderr: " + r.err + "\nstdout: " + r.out.substr(0, 2000);
}

// stderr is exactly one line, starting "shankcal: ".
void ExpectOneLineError(const RunResult& r) {
  EXPECT_EQ(r.err.rfind("shankcal: ", 0), 0u) << Describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << Describe(r);
}

// ---- data ------------------------------------------------------------------------------

// A rows-by-row CSV body at 100 Hz with a plausible gyro (rad/s).
std::string Rows(int first, int count) {
  std::string text;
  char row[128];
  for (int i = first; i < first + count; ++i) {
    const double t = 0.01 * i;
    std::snprintf(row, sizeof row, "%.2f,%.4f,%.4f,%.4f\n", t, 0.3 * std::sin(t), 0.1,
                  4.0 * std::sin(6.0 * t));
    text += row;
  }
  return text;
}
// header + `count` rows: the last row is on line count + 1.
std::string GoodCsv(int count) { return "t,gx,gy,gz\n" + Rows(0, count); }

// Replaces line `line` (1-based, header = 1) of `csv` with `replacement`.
std::string ReplaceLine(const std::string& csv, int line, const std::string& replacement) {
  std::size_t begin = 0;
  for (int i = 1; i < line; ++i) begin = csv.find('\n', begin) + 1;
  const std::size_t end = csv.find('\n', begin);
  return csv.substr(0, begin) + replacement + csv.substr(end);
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t Column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

Table ReadTable(const std::string& path) {
  std::istringstream in(ReadFile(path));
  Table table;
  std::string line;
  std::getline(in, line);
  table.header = SplitCommas(line);
  while (std::getline(in, line)) table.rows.push_back(SplitCommas(line));
  return table;
}

std::string WriteTable(const Table& table) {
  std::string text;
  auto join = [&](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) text += (i ? "," : "") + fields[i];
    text += '\n';
  };
  join(table.header);
  for (const auto& row : table.rows) join(row);
  return text;
}

// Simulates into `path`; fails the test if the simulator fails.
void Simulate(const std::vector<std::string>& args, const std::string& path) {
  std::vector<std::string> all = {"simulate"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"--out", path});
  const RunResult r = RunCli(all);
  ASSERT_EQ(r.exit_code, kOk) << Describe(r);
}

std::string Dataset(const std::string& name) {
  return std::string(SHANKCAL_SOURCE_DIR) + "/datasets/" + name;
}

// Five minutes of straight walking with a 12-degree offset (datasets/straight_walk.json).
void SimulateWalk(const std::string& path) {
  Simulate({"--scenario", Dataset("straight_walk.json"), "--seed", "5"}, path);
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// ---- fixture ---------------------------------------------------------------------------

class CliTest : public ::testing::Test {
 protected:
  // Runs `command input --out <dir>/out.<ext> args...` and checks that it failed with
  // `code`, a one-line message holding every one of `needles`, and wrote nothing.
  RunResult ExpectRefused(const std::string& command, const std::string& input, int code,
                          const std::vector<std::string>& needles,
                          const std::vector<std::string>& args = {}) {
    const std::vector<std::string> before = Entries(dir_.path());
    std::vector<std::string> all = {command, input, "--out",
                                    dir_ / (command == "calibrate" ? "out.json" : "out.csv")};
    if (command == "calibrate") all.insert(all.end(), {"--offset-csv", dir_ / "off.csv"});
    all.insert(all.end(), args.begin(), args.end());
    const RunResult r = RunCli(all);
    EXPECT_EQ(r.exit_code, code) << Describe(r);
    ExpectOneLineError(r);
    for (const std::string& needle : needles) {
      EXPECT_TRUE(Contains(r.err, needle)) << "no '" << needle << "' in: " << r.err;
    }
    EXPECT_EQ(Entries(dir_.path()), before) << "the failed run left files behind";
    return r;
  }
  RunResult ExpectBadInput(const std::string& name, const std::string& content,
                           const std::vector<std::string>& needles,
                           const std::vector<std::string>& args = {}) {
    const std::string path = dir_ / name;
    WriteFile(path, content);
    RunResult r;
    for (const char* command : {"grid", "calibrate"}) {
      r = ExpectRefused(command, path, kBadInput, needles, args);
      EXPECT_TRUE(Contains(r.err, path)) << "the message does not name the file: " << r.err;
    }
    return r;
  }

  TempDir dir_;
};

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

// The JSON without solver.time_s and input.command_line, the two lines a re-run may change.
std::string WithoutTimeAndCommandLine(const std::string& text) {
  std::istringstream in(WithoutTime(text));
  std::string kept, line;
  while (std::getline(in, line)) {
    if (!Contains(line, "\"command_line\":")) kept += line + "\n";
  }
  return kept;
}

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

// A file of epoch milliseconds (t ~ 1.7e12 s) would overflow the splines' int64 nanosecond
// clock: refused on its line, naming column t, before any output is written.
TEST_F(CliTest, TimeBeyondTheNanosecondClockNamesLineAndColumn) {
  ExpectBadInput("epoch_ms.csv", ReplaceLine(GoodCsv(300), 57, "1.7e12,0.1,0.2,0.3"),
                 {"epoch_ms.csv:57: column 't'", "t = 1.7e+12 s is beyond the +-4e9 s"});
}

}  // namespace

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
