// What the subcommands of the `shankcal` tool share.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "estimators/axis_detection.h"
#include "estimators/window_stream.h"
#include "exit_codes.h"
#include "shankcal/angles.h"
#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"
#include "shankcal/result_io.h"
#include "shankcal/windows.h"

namespace shankcal::cli {

constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 usage error, 2 bad input file, 3 offset unobservable (no walking),\n"
    "4 solver failure, 5 output could not be written, 6 warnings under --strict (outputs\n"
    "written).";


// The input file and how to read it, as every reading command takes them: the flags of
// CsvReadOptions (include/shankcal/csv_reader.h, which documents each).
struct InputOptions {
  std::string path;
  std::string gyro_unit = "rad/s";
  std::string axes = "x,y,z";
  std::string time_unit = "s";
  double rate_hz = 0.0;
  std::string columns;
  bool no_header = false;
  std::string nonfinite = "refuse";

  // `defaults_help`: how the help describes the defaults (apply's come from the
  // calibration).
  void AddTo(CLI::App& app, const char* defaults_help = nullptr);
  // With --axes auto, the mapping is the identity until ReadInput finds it.
  CsvReadOptions ReadOptions(int threads) const;
  bool AutoAxes() const { return axes == "auto"; }

  // A reader flag given on the command line that differs from the recorded options.
  struct Override {
    std::string flag, recorded, given;
  };
  // The options as given, but each reader flag not given on the command line takes
  // `recorded`'s value (OUT.json's input). `overrides`, when not null, receives every
  // flag given with a value other than the recorded one.
  CsvReadOptions ReadOptionsOver(const CsvReadOptions& recorded, int threads,
                                 std::vector<Override>* overrides = nullptr) const;

 private:
  const CLI::App* app_ = nullptr;  // to ask which flags were given
};

class Warnings;

// What ReadInput found besides the samples.
struct InputFound {
  AxesFound axes;  // --axes auto
  // The specific force over the still and the walking seconds, in the sensor frame: from
  // the recording read (--axes auto), else from slices of the file (ForEachRecordingSlice:
  // the recording does not keep its accelerometer). has_accel false without one.
  internal::GravitySums gravity;
};

// Reads input.path with `read`. With --axes auto it reads the file's own axes (and its
// accelerometer), finds the mapping (estimators/axis_detection.h), turns the samples into
// the sensor frame, sets read.axes to the mapping found (so OUT.json records it), prints
// it unless `quiet`, and warns of what it could not tell. With --axes given, it warns when
// gravity (while still, else the mean while walking) lies off +-y (the mapping's y is not the leg axis) and, when
// `warn_half_turn` (grid, which has no leg frame), when the swing runs about -z.
// `found` receives what it found.
Recording ReadInput(const InputOptions& input, CsvReadOptions& read, CsvReadReport* report,
                    bool quiet, Warnings& warnings, InputFound* found = nullptr,
                    bool warn_half_turn = true);

// --low-memory and --no-low-memory (grid and calibrate): whether to read the input twice,
// its times first and then its rates in blocks, holding only what the command needs of
// them (README, "A week in bounded memory").
struct LowMemoryFlags {
  bool low_memory = false, no_low_memory = false;

  // `holds`: what the command holds when it reads in blocks, and `not_with`, the options that
  // need every sample, for the help.
  void AddTo(CLI::App& app, const std::string& holds, const std::string& not_with);
  // Whether to read in blocks: asked for, or a regular file of 1 GB or more unless
  // --no-low-memory or a need for every sample says not to. `needing_every_sample`: the
  // given options that need every sample, as what they do ("write --report, which plots
  // every sample"); --axes auto is one. Throws UsageError when --low-memory is asked for
  // with one of them, for a pipe, or with --no-low-memory.
  bool ReadInBlocks(const InputOptions& input,
                    std::vector<std::string> needing_every_sample) const;
};

// The first of --low-memory's two reads: the times, without the rates, and checking the
// t field alone (CsvReadOptions::check_rates: a third of the work), since ReadRatesAgain
// checks the rest; every field with --nonfinite drop, whose dropped rows the rates tell.
void ReadTimesFirst(CsvReadOptions& read);

// --low-memory's second read: the windows of `times` (the file's times, read without
// rates), classified from the file's rates read again in blocks with `read`
// (estimators/window_stream.h). Throws InputError naming the file when the second read
// finds other rows than the first.
internal::ReducedRecording ReadRatesAgain(const std::string& path, Recording times,
                                          Segmentation segmentation, const CsvReadOptions& read,
                                          const GridOptions& grid_options,
                                          const CalibrationOptions& options,
                                          const internal::WindowStreamOptions& stream);

// --low-memory in one read: the file's times and rates together in blocks, each window
// cut and classified as its samples are in (estimators/window_stream.h), with every check
// of the whole file's read (its messages too: a problem found in a block is reported as
// the whole file's read reports it). Empty, having read the file, when the windows need
// the times first: the whole file's median step cuts them otherwise than its first
// block's (a recording whose rate changes); empty at once with --rate (each block's times
// would count from its own first row) and --nonfinite drop (its count of dropped rows).
// Throws InputError, as CalibrateReadingRatesAgain does, when no window fits.
std::optional<internal::ReducedRecording> ReadTimesAndRatesOnce(
    const std::string& path, const CsvReadOptions& read, const GridOptions& grid_options,
    const CalibrationOptions& options, const internal::WindowStreamOptions& stream);

// Gravity (internal::GravitySums) from up to 32 slices of the file at `path`, read with
// `read` (ForEachRecordingSlice): for a recording that does not keep its accelerometer.
internal::GravitySums GravityFromSlices(const std::string& path, const CsvReadOptions& read);

// Warns when gravity (while still, else the mean while walking) lies more than 37 degrees
// off +-y: the mapping's y (`read.axes`) is not the leg axis.
void WarnOfGravityOffY(const internal::GravitySums& gravity, const CsvReadOptions& read,
                       Warnings& warnings);

// Warns, when the swing's skewness about S.z (internal::SwingSkewnessAboutZ) is below
// -0.3, that z points to the subject's left (ReadInput's warn_half_turn).
void WarnOfSwingAboutMinusZ(double skewness, Warnings& warnings);

// The run's warnings: each is printed to stderr at once ("shankcal: warning: ..."),
// whatever --quiet says, and counted, so that --strict can end the run with
// ExitCode::kWarnings once its outputs are written.
class Warnings {
 public:
  void Warn(const std::string& what);
  // The exit code of a run that got this far: kOk, or kWarnings under --strict when
  // anything was warned of.
  int ExitStatus(bool strict) const;
  static void AddStrictFlag(CLI::App& app, bool* strict);

 private:
  std::size_t count_ = 0;
};

// Prints, when rows were dropped (--nonfinite drop), how many and the first one's line.
void PrintDroppedRows(const CsvReadReport& report);

// A CLI11 check that the option's value is a finite number in [min, max]: NaN, infinities
// and values that would overflow the library's integer-nanosecond time are usage errors
// naming the option, not undefined behaviour later.
CLI::Validator FiniteWithin(double min, double max);

// A registered subcommand: its CLI11 app, and what runs it once parsed. `command_line`
// is the whole invocation, for reproducibility records.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const std::string& command_line)> run;
};

Subcommand AddSimulateCommand(CLI::App& parent);
Subcommand AddGridCommand(CLI::App& parent);
Subcommand AddCalibrateCommand(CLI::App& parent);
Subcommand AddApplyCommand(CLI::App& parent);

// The whole command line: the top-level app with every subcommand registered, neither
// parsed nor run (src/cli/app.cc). After app->parse(), the subcommand whose app was
// parsed is the one to run.
struct App {
  std::unique_ptr<CLI::App> app;
  std::vector<Subcommand> subcommands;
};
App BuildApp();

}  // namespace shankcal::cli
