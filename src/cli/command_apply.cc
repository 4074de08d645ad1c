// `shankcal apply`: a recording rotated into the leg frame with a calibration from
// `shankcal calibrate --out`.
#include <cstdio>
#include <memory>
#include <string>

#include "cli_common.h"
#include "shankcal/apply.h"
#include "shankcal/calibration_file.h"
#include "shankcal/errors.h"
#include "shankcal/output_files.h"

namespace shankcal::cli {
namespace {

struct ApplyCommand {
  std::string input_path, calibration_path, out_path;
  // Empty: read the recording the way the calibrated one was read (the JSON's "input").
  std::string gyro_unit, axes;
  bool quiet = false;
  int threads = 2;

  void AddTo(CLI::App& app) {
    app.add_option("input", input_path, "Recording CSV (t,gx,gy,gz[,ax,ay,az])")->required();
    app.add_option("--calibration", calibration_path, "Calibration JSON from 'calibrate --out'")
        ->required();
    app.add_option("--out", out_path,
                   "Leg-frame CSV to write: t,gx,gy,gz[,ax,ay,az] in rad/s and m/s^2, x forward, "
                   "y along the shank, z the flexion axis")
        ->required();
    app.add_option("--gyro-unit", gyro_unit,
                   "Unit of gx,gy,gz: rad/s or deg/s (default: as the calibration recorded)");
    app.add_option("--axes", axes,
                   "File axes onto sensor axes with signs, e.g. -z,y,x (default: as the "
                   "calibration recorded)");
    app.add_option("--threads", threads, "Threads that read the recording")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--quiet", quiet, "Print nothing but errors");
  }

  // The option as given, else the calibration's, else the file contract's default; a
  // given value that differs from the calibration's is most likely a mistake, so say so.
  static std::string Resolve(const std::string& given, const std::string& recorded,
                             const char* fallback, const char* option) {
    if (given.empty()) return recorded.empty() ? fallback : recorded;
    if (!recorded.empty() && given != recorded) {
      std::fprintf(stderr,
                   "shankcal: warning: the calibration was made with %s %s; applying with %s\n",
                   option, recorded.c_str(), given.c_str());
    }
    return given;
  }

  int Run() const {
    CheckOutputPath(out_path, "--out", {input_path, calibration_path});
    const CalibrationFile calibration = LoadCalibrationJson(calibration_path);
    if (!calibration.offset_observable) {
      // Refused before reading a possibly large recording.
      throw UnobservableError(calibration_path + ": offset_observable is false (" +
                              calibration.unobservable_reason +
                              "); a calibration without an offset cannot be applied");
    }
    InputOptions input;
    input.path = input_path;
    input.gyro_unit = Resolve(gyro_unit, calibration.gyro_unit, "rad/s", "--gyro-unit");
    input.axes = Resolve(axes, calibration.axes, "x,y,z", "--axes");
    const Recording recording = ReadRecordingCsv(input_path, input.ReadOptions(threads));
    ApplyReport report;
    const Recording leg = ApplyCalibration(recording, calibration, &report);
    WriteLegRecordingCsv(out_path, leg);
    // The offset spans the first to the last walking window, so a few samples outside it
    // are normal; most of them outside suggests a calibration of another recording.
    const std::size_t outside = report.samples_before_span + report.samples_after_span;
    if (2 * outside > recording.size()) {
      std::fprintf(stderr,
                   "shankcal: warning: %zu of %zu samples lie outside the calibrated span "
                   "[%.1f, %.1f] s; is this the calibrated recording?\n",
                   outside, recording.size(), calibration.t_begin_s(), calibration.t_end_s());
    }
    if (!quiet) PrintSummary(recording, calibration, input, outside);
    return 0;
  }

  void PrintSummary(const Recording& recording, const CalibrationFile& calibration,
                    const InputOptions& input, std::size_t outside) const {
    std::printf("applied %s to %s (%zu samples, --gyro-unit %s, --axes %s)\n",
                calibration_path.c_str(), input_path.c_str(), recording.size(),
                input.gyro_unit.c_str(), input.axes.c_str());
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
    std::printf("wrote %s (leg frame: x forward, y along the shank, z flexion axis; rad/s%s)\n",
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
