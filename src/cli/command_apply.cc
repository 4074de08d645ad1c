// `shankcal apply`: a recording rotated into the leg frame with a calibration from
// `shankcal calibrate --out`.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_common.h"
#include "shankcal/apply.h"
#include "shankcal/calibration_file.h"
#include "shankcal/errors.h"
#include "shankcal/file_digest.h"
#include "shankcal/output_files.h"

namespace shankcal::cli {
namespace {

struct ApplyCommand {
  // The reader flags not given read the recording the way the calibrated one was read
  // (the JSON's "input").
  InputOptions input;
  std::string calibration_path, out_path;
  bool quiet = false;
  bool strict = false;
  bool force = false;
  int threads = 2;

  void AddTo(CLI::App& app) {
    input.AddTo(app, "(default: as the calibration recorded)");
    app.add_option("--calibration", calibration_path, "Calibration JSON from 'calibrate --out'")
        ->required();
    app.add_option("--out", out_path,
                   "Leg-frame CSV to write: t,gx,gy,gz[,ax,ay,az] in rad/s and m/s^2, x forward, "
                   "y up the shank, z to the subject's right (the calibration's leg_frame)")
        ->required();
    app.add_option("--threads", threads, "Threads that read the recording")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--quiet", quiet, "Print nothing but errors and warnings");
    Warnings::AddStrictFlag(app, &strict);
    app.add_flag("--force", force,
                 "Apply a calibration made from another recording (one whose input.sha256 "
                 "differs), with a warning");
  }

  int Run() const {
    const std::string& input_path = input.path;
    CheckOutputPath(out_path, "--out", {input_path, calibration_path});
    const CalibrationFile calibration = LoadCalibrationJson(calibration_path);
    if (!calibration.offset_observable) {
      // Refused before reading a possibly large recording.
      throw UnobservableError(calibration_path + ": offset_observable is false (" +
                              calibration.unobservable_reason +
                              "); a calibration without an offset cannot be applied");
    }
    Warnings warnings;
    CheckSameRecording(calibration, warnings);
    // A given value that differs from the calibration's is most likely a mistake: say so.
    std::vector<InputOptions::Override> overrides;
    if (input.AutoAxes()) {
      throw UsageError("apply reads the recording with the axes its calibration recorded; "
                       "--axes auto is for grid and calibrate");
    }
    const CsvReadOptions read = input.ReadOptionsOver(calibration.read, threads, &overrides);
    for (const InputOptions::Override& o : overrides) {
      warnings.Warn("the calibration was made with " + o.flag + " " + o.recorded +
                    "; applying with " + o.given);
    }
    CsvReadReport read_report;
    const Recording recording = ReadRecordingCsv(input_path, read, &read_report);
    ApplyReport report;
    const Recording leg = ApplyCalibration(recording, calibration, &report);
    WriteLegRecordingCsv(out_path, leg);
    // The offset spans the first to the last walking window, so a few samples outside it
    // are normal; most of them outside suggests a calibration of another recording.
    const std::size_t outside = report.samples_before_span + report.samples_after_span;
    if (2 * outside > recording.size()) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "%zu of %zu samples lie outside the calibrated span [%.1f, %.1f] s; is this "
                    "the calibrated recording?",
                    outside, recording.size(), calibration.t_begin_s(), calibration.t_end_s());
      warnings.Warn(what);
    }
    if (!quiet) PrintSummary(recording, calibration, read, outside);
    if (!quiet) PrintDroppedRows(read_report);
    return warnings.ExitStatus(strict);
  }

  // Refuses, unless --force, a recording other than the one the calibration was made
  // from (its sha256 differs). Also before reading the recording, which may be large.
  void CheckSameRecording(const CalibrationFile& calibration, Warnings& warnings) const {
    const RecordingIdentity& recorded = calibration.recording;
    const std::string cannot_check = "; cannot check that " + input.path + " is its recording";
    if (recorded.sha256.empty()) {
      warnings.Warn(calibration_path + " does not record its recording's sha256 (input.sha256)" +
                    cannot_check);
      return;
    }
    const std::string sha256 = Sha256OfFile(input.path);
    if (sha256.empty()) {
      warnings.Warn(input.path + " is not a regular file" + cannot_check);
      return;
    }
    if (sha256 == recorded.sha256) return;
    char what[400];
    std::snprintf(what, sizeof what,
                  "not the recording that %s was made from (that one: %zu samples over %.1f s, "
                  "sha256 %.12s...; this file: sha256 %.12s...)",
                  calibration_path.c_str(), recorded.samples,
                  recorded.t_last_s - recorded.t_first_s, recorded.sha256.c_str(),
                  sha256.c_str());
    if (!force) throw InputError(input.path, 0, "", std::string(what) + "; pass --force to apply it anyway");
    warnings.Warn(input.path + ": " + what + "; applying it anyway (--force)");
  }

  void PrintSummary(const Recording& recording, const CalibrationFile& calibration,
                    const CsvReadOptions& read, std::size_t outside) const {
    std::printf("applied %s to %s (%zu samples, --gyro-unit %s, --axes %s)\n",
                calibration_path.c_str(), input.path.c_str(), recording.size(),
                GyroUnitName(read.gyro_unit), read.axes.ToString().c_str());
    if (!recording.t_s.empty()) {
      std::printf("offset: %.2f deg at start, %.2f deg at end; %zu re-seat steps\n",
                  calibration.OffsetDeg(recording.t_s.front()),
                  calibration.OffsetDeg(recording.t_s.back()), calibration.steps.size());
    }
    if (outside > 0) {
      std::printf(
          "%zu samples before the first or after the last walking window got the "
          "nearest offset\n",
          outside);
    }
    const LegFrame& frame = calibration.leg_frame;
    std::printf("leg frame: %s, tilt %.2f deg%s\n", frame.TurnName().c_str(),
                frame.tilt_rad * kRadToDeg,
                !calibration.leg_frame_recorded ? " (the calibration records none: as --axes)"
                : !frame.forward_resolved       ? " (forward not resolved: as --axes)"
                                                : "");
    std::printf("wrote %s (leg frame: x forward, y up the shank, z to the subject's right; "
                "rad/s%s)\n",
                out_path.c_str(), recording.has_accel() ? ", m/s^2" : "");
  }
};

}  // namespace

Subcommand AddApplyCommand(CLI::App& parent) {
  auto command = std::make_shared<ApplyCommand>();
  CLI::App* app = parent.add_subcommand(
      "apply", "Rotate a recording into the leg frame and remove the bias, with a calibration");
  command->AddTo(*app);
  app->footer(
      std::string("Example: shankcal apply rec.csv --calibration cal.json --out leg.csv\n") +
      kExitCodesHelp);
  return {app, [command](const std::string& command_line) {
            (void)command_line;
            return command->Run();
          }};
}

}  // namespace shankcal::cli
