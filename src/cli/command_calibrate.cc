#include "cli_common.h"
#include "progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "calibration/classified_calibration.h"
#include "io/options_json.h"
#include "shankcal/errors.h"
#include "shankcal/file_digest.h"
#include "shankcal/output_files.h"
#include "shankcal/report.h"
#include "shankcal/result_io.h"
#include "shankcal/calibration.h"
#include "shankcal/grid_search.h"

namespace shankcal::cli {
namespace {

struct CalibrateCommand {
  InputOptions input;
  std::string out_path, offset_csv_path, report_path;
  CalibrationOptions options;
  std::string bias_model = "spline";
  std::string options_from_path;
  CsvReadOptions recorded_read;  // --options-from's input
  bool quiet = false;
  bool strict = false;
  LowMemoryFlags memory;
  const CLI::App* app_ = nullptr;  // to ask which flags were given

  void AddTo(CLI::App& app) {
    app_ = &app;
    input.AddTo(app);
    app.add_option("--out", out_path, "Calibration JSON to write")->required();
    app.add_option("--offset-csv", offset_csv_path, "Per-window CSV to write");
    app.add_option("--report", report_path,
                   "Self-contained HTML report to write (plots of the offset, STL and bias; "
                   "an hourly table); also written when the offset is unobservable");
    app.add_option("--window", options.windows.length_s, "Window length, s")
        ->capture_default_str()
        ->check(FiniteWithin(0.01, 86400.0));
    // Spline time is int64 ns: 1e7 s (116 days) keeps every knot time far from overflow.
    app.add_option("--knot-spacing", options.knot_spacing_s, "Offset spline knot spacing, s")
        ->capture_default_str()
        ->check(FiniteWithin(0.0, 1e7));
    app.add_option("--offset-random-walk", options.offset_random_walk_deg_sqrt_h,
                   "Offset smoothness prior, deg/sqrt(h)")->capture_default_str();
    app.add_option("--bias-model", bias_model, "constant or spline")->capture_default_str();
    app.add_option("--bias-knot-spacing", options.bias_knot_spacing_s,
                   "Bias spline knot spacing, s")
        ->capture_default_str()
        ->check(FiniteWithin(0.0, 1e7));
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
    app.add_flag("--estimate-tilt", options.estimate_tilt,
                 "Estimate the band's tilt about the sensor's x jointly with the offset; the "
                 "leg frame (apply) then uses it (without: reported only)");
    app.add_option("--offset-drift-prior", options.offset_drift_prior_deg_per_h,
                   "Zero-mean prior on the offset's drift (one rate for the recording), "
                   "deg/h; 0 holds it at zero")->capture_default_str();
    app.add_option("--threads", options.threads, "Worker threads")->capture_default_str();
    memory.AddTo(app, "only the samples that the solve reads again (the walking)",
                 "--report (which plots every sample) or --axes auto");
    app.add_flag("--verbose", options.verbose, "Print Ceres' iterations");
    app.add_flag("--quiet", quiet, "Print nothing but errors and warnings");
    Warnings::AddStrictFlag(app, &strict);
    app.add_option("--options-from", options_from_path,
                   "Calibration JSON whose recorded options (and the way it read its input: "
                   "--gyro-unit, --axes, --time-unit, ...) to run with; flags given here "
                   "override them");
  }

  bool Given(const char* flag) const { return app_->count(flag) > 0; }

  // --options-from: the file's options, and the flags given on the command line over them.
  // The options that have no flag always come from the file; threads and verbose, which
  // it does not record, from the command line.
  void TakeOptionsFrom(const std::string& path) {
    const RecordedRun recorded = ReadRecordedRunJson(path);
    CalibrationOptions merged = recorded.options;
    const CalibrationOptions& given = options;
    if (Given("--window")) merged.windows.length_s = given.windows.length_s;
    if (Given("--knot-spacing")) merged.knot_spacing_s = given.knot_spacing_s;
    if (Given("--offset-random-walk")) {
      merged.offset_random_walk_deg_sqrt_h = given.offset_random_walk_deg_sqrt_h;
    }
    if (Given("--bias-model")) merged.bias_model = given.bias_model;
    if (Given("--bias-knot-spacing")) merged.bias_knot_spacing_s = given.bias_knot_spacing_s;
    if (Given("--bias-random-walk")) {
      merged.bias_random_walk_deg_s_sqrt_h = given.bias_random_walk_deg_s_sqrt_h;
    }
    if (Given("--bias-prior")) merged.bias_prior_deg_s = given.bias_prior_deg_s;
    if (Given("--smoothing")) merged.smoothing_deg_s = given.smoothing_deg_s;
    if (Given("--outlier-threshold")) merged.outlier_threshold = given.outlier_threshold;
    if (Given("--min-step")) merged.min_step_deg = given.min_step_deg;
    if (Given("--no-steps")) merged.detect_steps = given.detect_steps;
    if (Given("--estimate-tilt")) merged.estimate_tilt = given.estimate_tilt;
    if (Given("--offset-drift-prior")) {
      merged.offset_drift_prior_deg_per_h = given.offset_drift_prior_deg_per_h;
    }
    merged.threads = given.threads;
    merged.verbose = given.verbose;
    options = merged;
    recorded_read = recorded.read;
  }

  int Run(const std::string& command_line) {
    std::vector<std::string> inputs = {input.path};
    if (!options_from_path.empty()) inputs.push_back(options_from_path);
    CheckOutputPath(out_path, "--out", inputs);
    if (!offset_csv_path.empty()) {
      CheckOutputPath(offset_csv_path, "--offset-csv", inputs);
      if (offset_csv_path == out_path) throw UsageError("--offset-csv and --out are the same file");
    }
    if (!report_path.empty()) {
      CheckOutputPath(report_path, "--report", inputs);
      if (report_path == out_path || report_path == offset_csv_path) {
        throw UsageError("--report must differ from --out and --offset-csv");
      }
    }
    if (bias_model == "constant") {
      options.bias_model = BiasModel::kConstant;
    } else if (bias_model == "spline") {
      options.bias_model = BiasModel::kSpline;
    } else {
      throw UsageError("--bias-model must be 'constant' or 'spline', got '" + bias_model + "'");
    }
    if (!options_from_path.empty()) TakeOptionsFrom(options_from_path);
    options.Validate();
    CsvReadOptions read_options = options_from_path.empty()
                                      ? input.ReadOptions(options.threads)
                                      : input.ReadOptionsOver(recorded_read, options.threads);
    read_options.keep_accel = false;  // the calibration reads the gyro only
    read_options.float32_gyro = true;  // half the memory (csv_reader.h)
    std::vector<std::string> needing_every_sample;
    if (!report_path.empty()) {
      needing_every_sample.push_back("write --report, which plots every sample");
    }
    const bool in_blocks = memory.ReadInBlocks(input, needing_every_sample);
    // --verbose prints Ceres' log on stdout, which a progress line would garble.
    Progress progress(quiet || options.verbose);
    progress.Step(0, 4, "reading " + input.path);
    // The input's digest, for OUT.json (apply checks it), read once the solve starts: the
    // solve leaves a core idle part of the time, while the parse and the grid use both
    // (README, "Issue 15, the digest at the solve").
    std::future<std::string> sha256;
    const auto start_digest = [&] {
      sha256 = std::async(std::launch::async, [path = input.path] { return Sha256OfFile(path); });
    };
    CsvReadReport read_report;
    Warnings warnings;
    InputFound found;
    GridOptions grid_options;
    grid_options.threads = options.threads;
    // --low-memory: the times and rates in one read where it can, else the times first.
    std::optional<internal::ReducedRecording> reduced;
    if (in_blocks) {
      reduced = ReadTimesAndRatesOnce(input.path, read_options, grid_options, options, {});
    }
    Recording recording;
    if (reduced) {
      found.gravity = GravityFromSlices(input.path, read_options);
      WarnOfGravityOffY(found.gravity, read_options, warnings);
    } else {
      if (in_blocks) ReadTimesFirst(read_options);
      // No half-turn warning: the leg frame below resolves it.
      recording = ReadInput(input, read_options, &read_report, quiet, warnings, &found, false);
    }
    const RecordingIdentity identity =
        reduced ? reduced->identity : RecordingIdentity::Of(recording, "");
    const bool has_accel = recording.has_accel();
    progress.Step(1, 4, "grid search");
    RecordingGrid gridded;
    CalibrationResult result;
    if (reduced) {
      progress.Step(2, 4, "solving");
      start_digest();
      result = internal::CalibrateClassified(reduced->recording, reduced->segmentation,
                                             reduced->grid, reduced->classes,
                                             &reduced->swing_blocks, options);
      reduced.reset();
    } else if (in_blocks) {
      progress.Step(2, 4, "grid search and solving");
      result = CalibrateReadingRatesAgain(std::move(recording), read_options, grid_options,
                                          start_digest);
    } else {
      gridded = GridRecording(input.path, recording, options.windows, grid_options);
      progress.Step(2, 4, "solving");
      start_digest();
      result = Calibrate(recording, gridded.segmentation, gridded.grid, options);
    }
    if (result.offset_observable && !has_accel) {
      // The recording keeps no accelerometer; gravity came from the file's slices.
      result.leg_frame = internal::DecideLegFrame(
          {result.leg_frame.swing_skewness, result.leg_frame.walking_blocks}, found.gravity,
          result.leg_frame.tilt_rad);
    }

    progress.Step(3, 4, "writing outputs");
    RecordingIdentity input_identity = identity;
    input_identity.sha256 = sha256.get();
    RunInfo run{input.path, read_options, command_line, input_identity, read_report, found.axes};
    WriteCalibrationJson(out_path, result, options, run);
    if (!offset_csv_path.empty()) WriteOffsetCsv(offset_csv_path, result);
    const double report_s =
        WriteReportIfAsked(recording, gridded.segmentation, gridded.grid, result, run);
    progress.Clear();
    if (!result.cross_check.warning.empty()) warnings.Warn(result.cross_check.warning);
    if (!result.offset_observable) {
      std::fprintf(stderr, "shankcal: %s: %s\n", input.path.c_str(),
                   result.unobservable_reason.c_str());
      return static_cast<int>(ExitCode::kUnobservable);
    }
    WarnOfLegFrame(result.leg_frame, warnings);
    if (!quiet) PrintSummary(result);
    if (!quiet) PrintDroppedRows(read_report);
    if (!quiet && !report_path.empty()) {
      std::printf("wrote %s (report, %.2f s)\n", report_path.c_str(), report_s);
    }
    return warnings.ExitStatus(strict);
  }

  // --low-memory: `times`, the file's times (read without rates), cut into windows; the
  // rates read again in blocks, each window classified and its samples kept only when the
  // solve reads them again (estimators/window_stream.h).
  // `before_solve` is called between the rates' read and the solve.
  CalibrationResult CalibrateReadingRatesAgain(Recording times, const CsvReadOptions& read,
                                               const GridOptions& grid_options,
                                               const std::function<void()>& before_solve) const {
    Segmentation segmentation = SegmentIntoWindows(times.t_s, options.windows);
    RequireAtLeastOneWindow(input.path, times.t_s, segmentation, options.windows.length_s);
    const internal::ReducedRecording reduced =
        ReadRatesAgain(input.path, std::move(times), std::move(segmentation), read, grid_options,
                       options, {});
    before_solve();
    return internal::CalibrateClassified(reduced.recording, reduced.segmentation, reduced.grid,
                                         reduced.classes, &reduced.swing_blocks, options);
  }

  // The forward direction, when the swing cannot tell it (leg_frame.h): the leg frame
  // takes --axes' word for it.
  void WarnOfLegFrame(const LegFrame& frame, Warnings& warnings) const {
    if (!frame.forward_resolved) {
      char what[300];
      std::snprintf(what, sizeof what,
                    "the forward direction is not clear from the swing (skewness %.2f about the "
                    "flexion axis over %d walking seconds; at least 10 with |skewness| >= 0.3 "
                    "needed): the leg frame takes z of --axes to point to the subject's right",
                    frame.swing_skewness, frame.walking_blocks);
      warnings.Warn(what);
    }
    // Gravity off y is warned of as the input is read (ReadInput).
  }

  // Returns the seconds the report took (0 when not asked for).
  double WriteReportIfAsked(const Recording& recording, const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationResult& result, const RunInfo& run) const {
    if (report_path.empty()) return 0.0;
    const auto start = std::chrono::steady_clock::now();
    WriteCalibrationReport(report_path, recording, segmentation, grid, result, options, run);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void PrintSummary(const CalibrationResult& result) const {
    const double t_begin = result.windows.front().t_center_s;
    const double t_end = result.windows.back().t_center_s;
    std::printf("calibrated %s: %.2f h, %zu windows (%zu informative, %zu used, %zu rest, "
                "%zu saturated, %zu dropouts)\n",
                input.path.c_str(), (t_end - t_begin) / 3600.0, result.windows.size(),
                result.informative_windows, result.used_windows, result.rest_windows,
                result.saturated_windows, result.gap_count);
    std::printf("offset: %.2f deg at start, %.2f deg at end (sigma %.2f deg; drift %+.2f deg/h)",
                result.OffsetDeg(t_begin), result.OffsetDeg(t_end),
                result.OffsetSigmaDeg(0.5 * (t_begin + t_end)), result.offset_drift_deg_per_h);
    for (const ReseatStep& step : result.steps) {
      std::printf("; re-seat step %+.2f +- %.2f deg at %.0f s (pause %.0f-%.0f s)",
                  step.size_deg, step.sigma_deg, step.t_s, step.pause_begin_s, step.pause_end_s);
    }
    const Eigen::Vector3d bias_deg_s = result.bias_mean_rad_s * kRadToDeg;
    const Eigen::Vector3d sigma_deg_s = result.bias_sigma_rad_s * kRadToDeg;
    std::printf("\nbias: (%.4f, %.4f, %.4f) +- (%.4f, %.4f, %.4f) deg/s, %s\n", bias_deg_s.x(),
                bias_deg_s.y(), bias_deg_s.z(), sigma_deg_s.x(), sigma_deg_s.y(), sigma_deg_s.z(),
                BiasSourceText(result).c_str());
    const LegFrame& frame = result.leg_frame;
    const std::string up = frame.gravity_from == "none"
                               ? "--axes (no accelerometer)"
                               : "gravity " + frame.gravity_from +
                                     (frame.up_resolved ? "" : ", not clear: assumed");
    std::printf("leg frame: %s (forward from the swing: skewness %+.2f%s; up from %s)\n",
                frame.TurnName().c_str(), frame.swing_skewness,
                frame.forward_resolved ? "" : ", not clear: assumed", up.c_str());
    std::printf("tilt about the sensor's x: %+.2f deg (%s; the windows' own: median %+.2f, "
                "MAD %.2f deg, %zu windows)\n",
                result.tilt.tilt_deg,
                result.tilt.estimated ? "estimated with the offset, applied"
                                      : "at the offset, not applied: --estimate-tilt",
                result.tilt.window_median_deg, result.tilt.window_mad_deg, result.tilt.windows);
    std::printf("grid cross-check: %.1f%% of informative windows within 5 deg, median "
                "difference %+.2f deg\n",
                100.0 * result.cross_check.within_5deg_fraction,
                result.cross_check.median_difference_deg);
    std::printf("solver: %s after %d reweightings, %d Ceres iterations, %.2f s\n",
                result.solver.termination.c_str(), result.solver.reweightings,
                result.solver.ceres_iterations, result.solver.time_s);
    std::printf("wrote %s%s%s\n", out_path.c_str(), offset_csv_path.empty() ? "" : " and ",
                offset_csv_path.c_str());
  }
};


}  // namespace

Subcommand AddCalibrateCommand(CLI::App& parent) {
  auto command = std::make_shared<CalibrateCommand>();
  CLI::App* app = parent.add_subcommand("calibrate", "Whole-recording offset spline and gyro bias");
  command->AddTo(*app);
  app->footer(std::string("Example: shankcal calibrate rec.csv --out cal.json --offset-csv offsets.csv\n") + kExitCodesHelp);
  return {app, [command](const std::string& command_line) { return command->Run(command_line); }};
}

}  // namespace shankcal::cli
