// Micro-benchmarks of shankcal's hot paths (Google Benchmark). See benchmarks/README.md.
//
//   BM_ParseRecordingCsv  ParseRecordingCsv on an in-memory CSV (bytes_per_second)
//   BM_WindowStl          WindowStlRad at one angle over every window (s_per_sample)
//   BM_GridSearch         RunGridSearch, 1 thread, 1-degree sweep (s_per_sample_angle)
//   BM_Calibrate          one full Calibrate() on a simulated hour (defaults, 2 threads)
//
// Inputs are simulated once (SimulateGait, daily-life schedule, seed 1) and shared. The
// CSV text is made the way a user's file is: WriteRecordingCsv to a temporary file, then
// read back into memory, so that the parse sees the real writer's number formatting.
// Counters named s_per_* are printed with SI prefixes: "2.1n" is 2.1 ns. The single-thread
// benchmarks' rates are per CPU second (Google Benchmark's default), which a busy shared
// machine disturbs less than wall time; BM_Calibrate runs 2 threads and is timed on the wall.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <benchmark/benchmark.h>

#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/grid_search.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "shankcal/windows.h"

namespace shankcal {
namespace {

// A simulated daily-life hour: long enough to hold walking, stairs, turns, rest and fidget.
constexpr double kCalibrateHours = 1.0;
// The parse text: the first rows of the hour, up to about this many bytes.
constexpr std::size_t kParseTargetBytes = 20u << 20;  // 20 MiB
// Windows that the STL and grid benchmarks sweep (10 min at 1 s).
constexpr std::size_t kSweepWindows = 600;

struct Inputs {
  Recording hour;
  Segmentation hour_windows;
  Segmentation sweep_windows;  // the first kSweepWindows windows of the hour
  std::size_t sweep_steps = 0;
  std::string csv_text;        // ~kParseTargetBytes of CSV, whole rows
  std::size_t csv_rows = 0;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const Inputs& SharedInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    GaitScenario scenario;
    scenario.name = "bench_hour";
    scenario.hours = kCalibrateHours;
    in.hour = SimulateGait(scenario, 1).recording;
    in.hour_windows = SegmentIntoWindows(in.hour.t_s, WindowOptions{});
    in.sweep_windows = in.hour_windows;
    if (in.sweep_windows.windows.size() > kSweepWindows) {
      in.sweep_windows.windows.resize(kSweepWindows);
    }
    for (const Window& w : in.sweep_windows.windows) in.sweep_steps += w.step_count();

    char path[] = "/tmp/shankcal_bench_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) {
      std::perror("mkstemp");
      std::exit(1);
    }
    close(fd);
    const std::string csv_path = std::string(path) + ".csv";
    std::remove(path);
    WriteRecordingCsv(csv_path, in.hour);
    std::string text = ReadWholeFile(csv_path);
    std::remove(csv_path.c_str());
    // Cut after a whole row, near the target size.
    if (text.size() > kParseTargetBytes) {
      const std::size_t end = text.find('\n', kParseTargetBytes);
      if (end != std::string::npos) text.resize(end + 1);
    }
    for (char c : text) in.csv_rows += (c == '\n');
    in.csv_rows -= 1;  // the header
    in.csv_text = std::move(text);
    return in;
  }();
  return inputs;
}

void BM_ParseRecordingCsv(benchmark::State& state) {
  const Inputs& in = SharedInputs();
  for (auto _ : state) {
    Recording recording = ParseRecordingCsv(in.csv_text, "bench.csv");
    benchmark::DoNotOptimize(recording.t_s.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(in.csv_text.size()));
  state.counters["rows"] = static_cast<double>(in.csv_rows);
  state.counters["MB"] = static_cast<double>(in.csv_text.size()) / 1e6;
}
BENCHMARK(BM_ParseRecordingCsv)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_WindowStl(benchmark::State& state) {
  const Inputs& in = SharedInputs();
  const double theta_rad = 12.0 * 3.14159265358979323846 / 180.0;
  for (auto _ : state) {
    double total_rad = 0.0;
    for (const Window& w : in.sweep_windows.windows) {
      total_rad += WindowStlRad(in.hour, w, theta_rad);
    }
    benchmark::DoNotOptimize(total_rad);
  }
  state.counters["s_per_sample"] = benchmark::Counter(
      static_cast<double>(in.sweep_steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WindowStl)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void BM_GridSearch(benchmark::State& state) {
  const Inputs& in = SharedInputs();
  GridOptions options;
  options.threads = 1;
  const double angles = static_cast<double>(SweepAnglesDeg(options.step_deg).size());
  for (auto _ : state) {
    std::vector<GridWindowResult> grid = RunGridSearch(in.hour, in.sweep_windows, options);
    benchmark::DoNotOptimize(grid.data());
  }
  state.counters["s_per_sample_angle"] = benchmark::Counter(
      static_cast<double>(in.sweep_steps) * angles,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["s_per_sample"] = benchmark::Counter(
      static_cast<double>(in.sweep_steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GridSearch)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_Calibrate(benchmark::State& state) {
  const Inputs& in = SharedInputs();
  CalibrationOptions options;  // the CLI's defaults (2 threads, covariance on)
  for (auto _ : state) {
    CalibrationResult result = Calibrate(in.hour, options);
    benchmark::DoNotOptimize(result.windows.data());
  }
  state.counters["samples"] = static_cast<double>(in.hour.size());
}
BENCHMARK(BM_Calibrate)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace shankcal

BENCHMARK_MAIN();
