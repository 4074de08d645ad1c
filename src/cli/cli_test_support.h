// What the CLI tests share (internal to the tests): a temporary directory per test, the
// real `shankcal` binary run in a child process, CSV builders and the CliTest fixture
// whose ExpectRefused / ExpectBadInput check the exit code, the one-line message and that
// nothing was left behind.
#pragma once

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

namespace shankcal::cli_test {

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
              kOutputFailure = 5, kWarnings = 6;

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

inline void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Every entry of `dir`, hidden ones included, sorted.
inline std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

inline bool Contains(const std::string& haystack, const std::string& needle) {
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

inline RunResult RunCli(const std::vector<std::string>& args, const RunOptions& options = {}) {
  Child child(args, options);
  return child.Wait();
}

inline std::string Describe(const RunResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.signal ? " signal " + std::to_string(r.signal) : "") +
         "\nstderr: " + r.err + "\nstdout: " + r.out.substr(0, 2000);
}

// stderr is exactly one line, starting "shankcal: ".
inline void ExpectOneLineError(const RunResult& r) {
  EXPECT_EQ(r.err.rfind("shankcal: ", 0), 0u) << Describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << Describe(r);
}

// ---- data ------------------------------------------------------------------------------

// A rows-by-row CSV body at 100 Hz with a plausible gyro (rad/s).
inline std::string Rows(int first, int count) {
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
inline std::string GoodCsv(int count) { return "t,gx,gy,gz\n" + Rows(0, count); }

// Replaces line `line` (1-based, header = 1) of `csv` with `replacement`.
inline std::string ReplaceLine(const std::string& csv, int line, const std::string& replacement) {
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

inline std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

inline Table ReadTable(const std::string& path) {
  std::istringstream in(ReadFile(path));
  Table table;
  std::string line;
  std::getline(in, line);
  table.header = SplitCommas(line);
  while (std::getline(in, line)) table.rows.push_back(SplitCommas(line));
  return table;
}

inline std::string WriteTable(const Table& table) {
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
inline void Simulate(const std::vector<std::string>& args, const std::string& path) {
  std::vector<std::string> all = {"simulate"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"--out", path});
  const RunResult r = RunCli(all);
  ASSERT_EQ(r.exit_code, kOk) << Describe(r);
}

inline std::string Dataset(const std::string& name) {
  return std::string(SHANKCAL_SOURCE_DIR) + "/datasets/" + name;
}

// Five minutes of straight walking with a 12-degree offset (datasets/straight_walk.json).
inline void SimulateWalk(const std::string& path) {
  Simulate({"--scenario", Dataset("straight_walk.json"), "--seed", "5"}, path);
}

inline double Median(std::vector<double> v) {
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

}  // namespace shankcal::cli_test
