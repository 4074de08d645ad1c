// Micro-benchmarks of shankcal's hot paths (Google Benchmark). See benchmarks/README.md.
//
//   BM_ParseRecordingCsv  ParseRecordingCsv on an in-memory CSV (bytes_per_second)
//   BM_WindowStl          WindowStlRad at one angle over every window (s_per_sample)
//   BM_WindowMoments/P    the window moments' sample loop, path P (0 scalar, 1 AVX-512, 2 AVX2)
//                         over the same windows (s_per_sample)
//   BM_GridSearch         RunGridSearch, 1 thread, 1-degree sweep (s_per_sample_angle)
//   BM_StlCostJacobian    one Ceres cost + Jacobian pass over the hour's data term
//                         (problems/window_stl_cost.h, 120 s knots): s_per_window
//   BM_StlSolve           one Ceres solve of that term plus the random-walk prior, from
//                         the grid's start (one reweighting of the calibration), 1 thread
//   BM_Calibrate          one full Calibrate() on a simulated hour (defaults, 2 threads)
//
// Inputs are simulated once (SimulateGait, daily-life schedule, seed 1) and shared. The
// CSV text is made the way a user's file is: WriteRecordingCsv to a temporary file, then
// read back into memory, so that the parse sees the real writer's number formatting.
// Counters named s_per_* are printed with SI prefixes: "2.1n" is 2.1 ns. The single-thread
// benchmarks' rates are per CPU second (Google Benchmark's default), which a busy shared
// machine disturbs less than wall time; BM_Calibrate runs 2 threads and is timed on the wall.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/grid_search.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"
#include "shankcal/stl.h"
#include "shankcal/uniform_bspline.h"
#include "shankcal/windows.h"

#include "calibration/moment_kernels.h"
#include "calibration/problems/priors.h"
#include "calibration/problems/window_moments.h"
#include "calibration/problems/window_stl_cost.h"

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

// The window moments' sample loop (calibration/moment_kernels.h) over the sweep windows,
// on one path: 0 the scalar reference, 1 AVX-512, 2 AVX2 (each skipped without it). The rates are the
// simulator's doubles; the CLI reads float32, through the same loop.
void BM_WindowMoments(benchmark::State& state) {
  const Inputs& in = SharedInputs();
  const auto path = state.range(0) == 0   ? internal::MomentPath::kScalar
                    : state.range(0) == 1 ? internal::MomentPath::kAvx512
                                          : internal::MomentPath::kAvx2;
  if (!internal::MomentPathAvailable(path)) {
    state.SkipWithError("this CPU lacks the path");
    return;
  }
  internal::MomentInputs inputs;
  inputs.t_s = in.hour.t_s.data();
  inputs.gyro_f64 = reinterpret_cast<const double*>(in.hour.gyro_rad_s.data());
  const double theta_rad = 12.0 * 3.14159265358979323846 / 180.0;
  inputs.axis[0] = std::sin(theta_rad);
  inputs.axis[2] = std::cos(theta_rad);
  inputs.epsilon_rad_s = 3.14159265358979323846 / 180.0;
  for (auto _ : state) {
    double total = 0.0;
    for (const Window& w : in.sweep_windows.windows) {
      inputs.first_step = w.first_step;
      inputs.end_step = w.end_step;
      total += internal::SumWindowMoments(path, inputs).m0;
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["s_per_sample"] = benchmark::Counter(
      static_cast<double>(in.sweep_steps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WindowMoments)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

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

// The calibration's data term on the hour, built as src/calibration.cc builds it: an offset
// spline with 120 s knots started from each knot's median grid angle, a constant bias, one
// majorizer per swinging window (at the start), windows on the same knots in one block.
struct StlProblem {
  UniformCubicBSpline<1> offset;
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  std::vector<problems::WindowStlModel> models;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double> start;  // the knots at the start
  std::size_t windows = 0;

  void Reset() {
    for (int j = 0; j < offset.knot_count(); ++j) offset.mutable_knots()[j][0] = start[j];
    bias_rad_s.setZero();
  }
};

StlProblem& SharedStlProblem() {
  static StlProblem built = [] {
    const Inputs& in = SharedInputs();
    const std::vector<GridWindowResult> grid = RunGridSearch(in.hour, in.hour_windows);
    std::vector<std::size_t> swinging;
    for (std::size_t w = 0; w < grid.size(); ++w) {
      const double drop = 1.0 - grid[w].stl_min_rad / std::max(grid[w].stl_mean_rad, 1e-12);
      if (grid[w].stl_mean_rad >= 20.0 * 3.14159265358979323846 / 180.0 && drop >= 0.3) {
        swinging.push_back(w);
      }
    }
    StlProblem p;
    const auto& windows = in.hour_windows.windows;
    const std::int64_t begin_ns = SecondsToNs(windows[swinging.front()].t_center_s());
    const std::int64_t end_ns = SecondsToNs(windows[swinging.back()].t_center_s());
    const std::int64_t spacing_ns = SecondsToNs(120.0);
    const int knot_count = UniformCubicBSpline<1>::KnotCountToCover(begin_ns, end_ns, spacing_ns);
    // Each knot starts at the mean grid angle of the swinging windows (a plain start: the
    // benchmark times the solve, not the initialiser).
    double mean_rad = 0.0;
    for (std::size_t w : swinging) mean_rad += grid[w].grid_deg * 3.14159265358979323846 / 180.0;
    mean_rad /= static_cast<double>(swinging.size());
    p.start.assign(knot_count, mean_rad);
    p.offset = UniformCubicBSpline<1>(
        begin_ns, spacing_ns,
        std::vector<Eigen::Matrix<double, 1, 1>>(knot_count, Eigen::Matrix<double, 1, 1>::Zero()));
    p.Reset();

    ceres::Problem::Options options;
    options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    p.problem = std::make_unique<ceres::Problem>(options);
    p.models.resize(swinging.size());
    std::vector<std::unique_ptr<problems::WindowStlCost>> group;
    int group_knot = -1;
    auto flush = [&] {
      if (group.empty()) return;
      std::vector<double*> blocks;
      for (int k = 0; k < 4; ++k) blocks.push_back(p.offset.mutable_knots()[group_knot + k].data());
      blocks.push_back(p.bias_rad_s.data());
      p.problem->AddResidualBlock(new problems::WindowGroupStlCost(std::move(group)), nullptr,
                                  blocks);
      group.clear();
    };
    for (std::size_t i = 0; i < swinging.size(); ++i) {
      const Window& window = windows[swinging[i]];
      const SplineWeights weights = p.offset.Weights(
          std::clamp(SecondsToNs(window.t_center_s()), begin_ns, p.offset.end_ns() - 1));
      const double theta = p.offset.Blend(weights)[0];
      const problems::WindowMoments moments = problems::ReweightedMoments(
          in.hour, window, theta, p.bias_rad_s, 1.0 * 3.14159265358979323846 / 180.0);
      problems::WindowStlModel& model = p.models[i];
      model.weight = 1.0;
      model.scatter_root = problems::SymmetricSquareRoot(moments.scatter);
      model.m0 = moments.m0;
      model.mean_rate_rad_s = moments.mean_rate_rad_s;
      if (weights.first_knot != group_knot) flush();
      group_knot = weights.first_knot;
      group.push_back(
          std::make_unique<problems::WindowStlCost>(&model, weights.weights, std::vector<double>{1.0}));
    }
    flush();
    const double sigma_step_rad = 2.0 * std::sqrt(120.0 / 3600.0) * 3.14159265358979323846 / 180.0;
    for (int j = 0; j + 1 < knot_count; ++j) {
      p.problem->AddResidualBlock(new problems::RandomWalkPrior<1>(sigma_step_rad), nullptr,
                                  p.offset.mutable_knots()[j].data(),
                                  p.offset.mutable_knots()[j + 1].data());
    }
    p.windows = swinging.size();
    return p;
  }();
  return built;
}

void BM_StlCostJacobian(benchmark::State& state) {
  StlProblem& p = SharedStlProblem();
  p.Reset();
  double cost = 0.0;
  std::vector<double> gradient;
  ceres::CRSMatrix jacobian;
  for (auto _ : state) {
    p.problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, &gradient, &jacobian);
    benchmark::DoNotOptimize(cost);
  }
  state.counters["windows"] = static_cast<double>(p.windows);
  state.counters["s_per_window"] = benchmark::Counter(
      static_cast<double>(p.windows),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_StlCostJacobian)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void BM_StlSolve(benchmark::State& state) {
  StlProblem& p = SharedStlProblem();
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.num_threads = 1;
  options.max_num_iterations = 50;
  options.logging_type = ceres::SILENT;
  int iterations = 0;
  for (auto _ : state) {
    p.Reset();
    ceres::Solver::Summary summary;
    ceres::Solve(options, p.problem.get(), &summary);
    iterations = static_cast<int>(summary.iterations.size());
    benchmark::DoNotOptimize(summary.final_cost);
  }
  state.counters["windows"] = static_cast<double>(p.windows);
  state.counters["ceres_iterations"] = iterations;
}
BENCHMARK(BM_StlSolve)->Unit(benchmark::kMillisecond)->MinTime(0.5);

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
