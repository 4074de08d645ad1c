// The `shankcal` command-line tool: a thin layer over the library. Each subcommand parses
// its options, checks its outputs can be written, runs, writes atomically and prints a
// short summary. Exit codes: see kExitCodesHelp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "shankcal/calibration.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"
#include "shankcal/output_files.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal::cli {
namespace {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 bad input file, 3 offset unobservable (no walking),\n"
    "4 solver failure, 5 output could not be written.";

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct InputOptions {
  std::string path;
  std::string gyro_unit = "rad/s";
  std::string axes = "x,y,z";

  void AddTo(CLI::App& app) {
    app.add_option("input", path, "Recording CSV (t,gx,gy,gz[,ax,ay,az])")->required();
    app.add_option("--gyro-unit", gyro_unit, "Unit of gx,gy,gz: rad/s or deg/s")
        ->capture_default_str();
    app.add_option("--axes", axes,
                   "File axes onto sensor axes with signs, e.g. -z,y,x (S.x = -file.z, ...)")
        ->capture_default_str();
  }
  CsvReadOptions ReadOptions() const {
    CsvReadOptions options;
    options.gyro_unit = ParseGyroUnit(gyro_unit);
    options.axes = AxisMapping::Parse(axes);
    return options;
  }
};

std::string JoinArguments(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) line += ' ';
    line += argv[i];
  }
  return line;
}

double MedianOf(std::vector<double> values) {
  if (values.empty()) return 0.0;
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// ---- simulate ---------------------------------------------------------------------------
struct SimulateCommand {
  std::string scenario_path;
  double hours = -1.0;
  std::uint64_t seed = 1;
  double offset_deg = NAN;
  double drift_deg_per_h = NAN;
  int reseat_steps = -1;
  std::string out_path, truth_path;

  void AddTo(CLI::App& app) {
    app.add_option("--scenario", scenario_path, "Scenario JSON (datasets/*.json)");
    app.add_option("--hours", hours, "Daily-life recording of this many hours (overrides the "
                                     "scenario's schedule)");
    app.add_option("--seed", seed, "Random seed")->capture_default_str();
    app.add_option("--offset-deg", offset_deg, "Initial mounting offset, deg");
    app.add_option("--drift-deg-per-h", drift_deg_per_h, "Offset drift, deg/h");
    app.add_option("--reseat-steps", reseat_steps, "Number of sudden re-seat steps");
    app.add_option("--out", out_path, "Recording CSV to write")->required();
    app.add_option("--truth", truth_path, "Truth CSV to write (t,offset_deg,bx,by,bz,activity)");
  }

  int Run() const {
    CheckOutputPath(out_path, "--out", {});
    if (!truth_path.empty()) CheckOutputPath(truth_path, "--truth", {});
    GaitScenario scenario;
    if (!scenario_path.empty()) scenario = LoadScenario(scenario_path);
    if (hours >= 0.0) {
      if (!(hours > 0.0)) throw UsageError("--hours must be positive");
      scenario.hours = hours;
    }
    if (scenario.hours <= 0.0 && scenario.bouts.empty()) {
      throw UsageError("nothing to simulate: give --scenario FILE or --hours H");
    }
    if (!std::isnan(offset_deg)) scenario.offset_initial_deg = offset_deg;
    if (!std::isnan(drift_deg_per_h)) scenario.offset_drift_deg_per_h = drift_deg_per_h;
    if (reseat_steps >= 0) scenario.reseat_steps = reseat_steps;
    const Simulation simulation = SimulateGait(scenario, seed);
    WriteRecordingCsv(out_path, simulation.recording);
    if (!truth_path.empty()) WriteTruthCsv(truth_path, simulation.truth);
    const auto& t = simulation.recording.t_s;
    const auto& truth = simulation.truth;
    std::printf("simulated '%s': %zu samples, %.2f h at %.0f Hz; offset %.2f -> %.2f deg\n",
                scenario.name.c_str(), t.size(), (t.back() - t.front()) / 3600.0,
                scenario.sample_rate_hz, truth.offset_deg.front(), truth.offset_deg.back());
    std::printf("wrote %s%s%s\n", out_path.c_str(), truth_path.empty() ? "" : " and ",
                truth_path.c_str());
    return 0;
  }
};

// ---- grid -------------------------------------------------------------------------------
struct GridCommand {
  InputOptions input;
  std::string out_path, sweep_csv_path;
  double window_s = 1.0;
  int step_deg = 1;
  int threads = 2;

  void AddTo(CLI::App& app) {
    input.AddTo(app);
    app.add_option("--out", out_path, "Grid CSV to write (t,grid_deg,stl_min_rad,stl_mean_rad)")
        ->required();
    app.add_option("--window", window_s, "Window length, s")->capture_default_str();
    app.add_option("--step", step_deg, "Sweep step, deg (divides 180)")->capture_default_str();
    app.add_option("--threads", threads, "Worker threads")->capture_default_str();
    app.add_option("--sweep-csv", sweep_csv_path,
                   "Also write the STL summed over all windows at each sweep angle "
                   "(theta_deg,stl_sum_rad): the paper's Fig. 2");
  }

  int Run() const {
    CheckOutputPath(out_path, "--out", {input.path});
    if (!sweep_csv_path.empty()) CheckOutputPath(sweep_csv_path, "--sweep-csv", {input.path});
    WindowOptions window_options;
    window_options.length_s = window_s;
    window_options.Validate();
    GridOptions grid_options;
    grid_options.step_deg = step_deg;
    grid_options.threads = threads;
    grid_options.Validate();
    const Recording recording = ReadRecordingCsv(input.path, input.ReadOptions());
    const Segmentation segmentation = SegmentIntoWindows(recording.t_s, window_options);
    if (segmentation.windows.empty()) {
      throw InputError(input.path, 0, "", "too short: no complete window of " +
                                              std::to_string(window_s) + " s");
    }
    const std::vector<GridWindowResult> grid = RunGridSearch(recording, segmentation, grid_options);
    WriteGridCsv(out_path, grid);
    if (!sweep_csv_path.empty()) WriteSweep(recording, segmentation, grid_options);
    std::vector<double> moving;
    for (const auto& window : grid) {
      if (window.single_axis_score() >= 0.3 && window.stl_mean_rad * kRadToDeg >= 20.0) {
        moving.push_back(window.grid_deg);
      }
    }
    std::printf("grid: %zu windows of %.2f s (%zu dropouts); %zu with swinging motion\n",
                grid.size(), window_s, segmentation.gap_count, moving.size());
    if (!moving.empty()) {
      const double median = MedianOf(moving);
      std::vector<double> deviations;
      for (double g : moving) deviations.push_back(std::abs(WrapHalfTurnDeg(g - median)));
      std::printf("grid offset: median %.0f deg, MAD %.1f deg over swinging windows\n", median,
                  MedianOf(deviations));
    }
    std::printf("wrote %s\n", out_path.c_str());
    return 0;
  }

  void WriteSweep(const Recording& recording, const Segmentation& segmentation,
                  const GridOptions& grid_options) const {
    const std::vector<int> angles_deg = SweepAnglesDeg(grid_options.step_deg);
    std::vector<double> total_rad(angles_deg.size(), 0.0);
    for (const Window& window : segmentation.windows) {
      const std::vector<double> curve = WindowStlCurveRad(recording, window, grid_options);
      for (std::size_t i = 0; i < curve.size(); ++i) total_rad[i] += curve[i];
    }
    AtomicFileWriter file(sweep_csv_path);
    file.Write("theta_deg,stl_sum_rad\n");
    std::size_t best = 0;
    for (std::size_t i = 0; i < angles_deg.size(); ++i) {
      std::string row = std::to_string(angles_deg[i]) + ",";
      AppendFixed(row, total_rad[i], 6);
      file.Write(row + "\n");
      if (total_rad[i] < total_rad[best]) best = i;
    }
    file.Commit();
    std::printf("sweep: summed STL lowest at %d deg (%d-degree steps); wrote %s\n",
                angles_deg[best], grid_options.step_deg, sweep_csv_path.c_str());
  }
};

// ---- calibrate --------------------------------------------------------------------------
struct CalibrateCommand {
  InputOptions input;
  std::string out_path, offset_csv_path;
  CalibrationOptions options;
  std::string bias_model = "spline";
  bool quiet = false;

  void AddTo(CLI::App& app) {
    input.AddTo(app);
    app.add_option("--out", out_path, "Calibration JSON to write")->required();
    app.add_option("--offset-csv", offset_csv_path, "Per-window CSV to write");
    app.add_option("--window", options.windows.length_s, "Window length, s")->capture_default_str();
    app.add_option("--knot-spacing", options.knot_spacing_s, "Offset spline knot spacing, s")
        ->capture_default_str();
    app.add_option("--offset-random-walk", options.offset_random_walk_deg_sqrt_h,
                   "Offset smoothness prior, deg/sqrt(h)")->capture_default_str();
    app.add_option("--bias-model", bias_model, "constant or spline")->capture_default_str();
    app.add_option("--bias-knot-spacing", options.bias_knot_spacing_s,
                   "Bias spline knot spacing, s")->capture_default_str();
    app.add_option("--bias-random-walk", options.bias_random_walk_deg_s_sqrt_h,
                   "Bias spline prior, deg/s per sqrt(h)")->capture_default_str();
    app.add_option("--bias-prior", options.bias_prior_deg_s,
                   "Zero-mean bias prior, deg/s")->capture_default_str();
    app.add_option("--smoothing", options.smoothing_deg_s,
                   "Pseudo-Huber scale of the smoothed STL, deg/s")->capture_default_str();
    app.add_option("--outlier-threshold", options.outlier_threshold,
                   "Tukey threshold on standardised window residuals")->capture_default_str();
    app.add_option("--min-step", options.min_step_deg, "Smallest re-seat step to detect, deg")
        ->capture_default_str();
    app.add_flag("!--no-steps", options.detect_steps, "Do not detect re-seat steps");
    app.add_option("--threads", options.threads, "Worker threads")->capture_default_str();
    app.add_flag("--verbose", options.verbose, "Print Ceres' iterations");
    app.add_flag("--quiet", quiet, "Print nothing but errors");
  }

  int Run(const std::string& command_line) {
    CheckOutputPath(out_path, "--out", {input.path});
    if (!offset_csv_path.empty()) {
      CheckOutputPath(offset_csv_path, "--offset-csv", {input.path});
      if (offset_csv_path == out_path) throw UsageError("--offset-csv and --out are the same file");
    }
    if (bias_model == "constant") {
      options.bias_model = BiasModel::kConstant;
    } else if (bias_model == "spline") {
      options.bias_model = BiasModel::kSpline;
    } else {
      throw UsageError("--bias-model must be 'constant' or 'spline', got '" + bias_model + "'");
    }
    options.Validate();
    const CsvReadOptions read_options = input.ReadOptions();
    const Recording recording = ReadRecordingCsv(input.path, read_options);
    const Segmentation segmentation = SegmentIntoWindows(recording.t_s, options.windows);
    if (segmentation.windows.empty()) {
      throw InputError(input.path, 0, "", "too short: no complete window of " +
                                              std::to_string(options.windows.length_s) + " s");
    }
    GridOptions grid_options;
    grid_options.threads = options.threads;
    const auto grid = RunGridSearch(recording, segmentation, grid_options);
    const CalibrationResult result = Calibrate(recording, segmentation, grid, options);

    RunInfo run{input.path, input.gyro_unit, input.axes, command_line};
    WriteCalibrationJson(out_path, result, options, run);
    if (!offset_csv_path.empty()) WriteOffsetCsv(offset_csv_path, result);
    if (!result.offset_observable) {
      std::fprintf(stderr, "shankcal: %s: %s\n", input.path.c_str(),
                   result.unobservable_reason.c_str());
      return static_cast<int>(ExitCode::kUnobservable);
    }
    if (!quiet) PrintSummary(result);
    return 0;
  }

  void PrintSummary(const CalibrationResult& result) const {
    const double t_begin = result.windows.front().t_center_s;
    const double t_end = result.windows.back().t_center_s;
    std::printf("calibrated %s: %.2f h, %zu windows (%zu informative, %zu used, %zu rest, "
                "%zu dropouts)\n",
                input.path.c_str(), (t_end - t_begin) / 3600.0, result.windows.size(),
                result.informative_windows, result.used_windows, result.rest_windows,
                result.gap_count);
    std::printf("offset: %.2f deg at start, %.2f deg at end (sigma %.2f deg)",
                result.OffsetDeg(t_begin), result.OffsetDeg(t_end),
                result.OffsetSigmaDeg(0.5 * (t_begin + t_end)));
    for (const ReseatStep& step : result.steps) {
      std::printf("; re-seat step %+.2f deg at %.0f s", step.size_deg, step.t_s);
    }
    std::printf("\nbias: (%.4f, %.4f, %.4f) deg/s%s\n", result.bias_mean_rad_s.x() * kRadToDeg,
                result.bias_mean_rad_s.y() * kRadToDeg, result.bias_mean_rad_s.z() * kRadToDeg,
                result.bias_axis_from_rest ? "" : " (along-axis part from the prior: no rest)");
    std::printf("grid cross-check: %.1f%% of informative windows within 5 deg, median "
                "difference %+.2f deg\n",
                100.0 * result.cross_check.within_5deg_fraction,
                result.cross_check.median_difference_deg);
    if (!result.cross_check.warning.empty()) {
      std::printf("warning: %s\n", result.cross_check.warning.c_str());
    }
    std::printf("solver: %s after %d reweightings, %d Ceres iterations, %.2f s\n",
                result.solver.termination.c_str(), result.solver.reweightings,
                result.solver.ceres_iterations, result.solver.time_s);
    std::printf("wrote %s%s%s\n", out_path.c_str(), offset_csv_path.empty() ? "" : " and ",
                offset_csv_path.c_str());
  }
};

int Main(int argc, char** argv) {
  CLI::App app{"shankcal: calibrate a shank-worn IMU's mounting offset and gyro bias from "
               "walking (spherical trace length, one Ceres problem per recording)"};
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", std::string("shankcal ") + SHANKCAL_VERSION);
  app.require_subcommand(1);

  SimulateCommand simulate;
  auto* simulate_app = app.add_subcommand("simulate", "Synthetic gait with known truth");
  simulate.AddTo(*simulate_app);
  simulate_app->footer("Example: shankcal simulate --scenario datasets/day_2h.json --seed 1 "
                       "--out rec.csv --truth truth.csv");
  GridCommand grid;
  auto* grid_app = app.add_subcommand("grid", "The paper's per-window 1-degree sweep");
  grid.AddTo(*grid_app);
  grid_app->footer("Example: shankcal grid rec.csv --axes=-z,y,x --out grid.csv");
  CalibrateCommand calibrate;
  auto* calibrate_app =
      app.add_subcommand("calibrate", "Whole-recording offset spline and gyro bias");
  calibrate.AddTo(*calibrate_app);
  calibrate_app->footer(std::string("Example: shankcal calibrate rec.csv --out cal.json "
                                    "--offset-csv offsets.csv\n") + kExitCodesHelp);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "shankcal: %s\nRun 'shankcal --help' or 'shankcal <command> --help'.\n",
                 e.what());
    return static_cast<int>(ExitCode::kUsage);
  }

  try {
    if (simulate_app->parsed()) return simulate.Run();
    if (grid_app->parsed()) return grid.Run();
    if (calibrate_app->parsed()) return calibrate.Run(JoinArguments(argc, argv));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kUsage);
  } catch (const InputError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const UnobservableError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kUnobservable);
  } catch (const SolverError& e) {
    std::fprintf(stderr, "shankcal: solver failure: %s\n", e.what());
    return static_cast<int>(ExitCode::kSolverFailure);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "shankcal: %s\n", e.what());
    return static_cast<int>(ExitCode::kOutputFailure);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "shankcal: out of memory: the recording is larger than this machine "
                         "can hold\n");
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shankcal: internal error: %s\n", e.what());
    return static_cast<int>(ExitCode::kSolverFailure);
  }
  return static_cast<int>(ExitCode::kUsage);
}

}  // namespace
}  // namespace shankcal::cli

int main(int argc, char** argv) { return shankcal::cli::Main(argc, argv); }
