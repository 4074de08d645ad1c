#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>

#include <sys/stat.h>

#include "core/worker_pool.h"
#include "estimators/axis_detection.h"
#include "io/csv_time.h"
#include "io/recording_blocks.h"
#include "io/recording_slices.h"
#include "shankcal/errors.h"

namespace shankcal::cli {
namespace {

std::string RateText(double rate_hz) {
  if (rate_hz == 0.0) return "(none: the t column)";
  char text[32];
  std::snprintf(text, sizeof text, "%g Hz", rate_hz);
  return text;
}

}  // namespace

void InputOptions::AddTo(CLI::App& app, const char* defaults_help) {
  app_ = &app;
  const std::string defaults = defaults_help != nullptr ? std::string(" ") + defaults_help : "";
  const auto option = [&](CLI::Option* added) {
    if (defaults_help == nullptr) added->capture_default_str();
    return added;
  };
  app.add_option("input", path, "Recording CSV (t,gx,gy,gz[,ax,ay,az])")->required();
  option(app.add_option("--gyro-unit", gyro_unit, "Unit of gx,gy,gz: rad/s or deg/s" + defaults));
  option(app.add_option(
      "--axes", axes,
      "File axes onto sensor axes with signs, e.g. -z,y,x (S.x = -file.z, ...), or auto: "
      "found from gravity and the swing (y up the leg, z to the subject's right)" + defaults));
  option(app.add_option("--time-unit", time_unit,
                        "Unit of the t column: s, ms, us or ns (read exactly; the outputs' "
                        "times count from the first row)" + defaults));
  app.add_option("--rate", rate_hz,
                 "Sample rate, Hz, for a file without a time column: row k is at k / rate s" +
                     defaults)
      ->check(FiniteWithin(1.0, 10000.0));
  app.add_option("--columns", columns,
                 "Which column feeds which field, by header name or 1-based number, as in "
                 "t=time,gx=3,gy=4,gz=5[,ax=...]; fields not given: the column of their name" +
                     defaults);
  option(app.add_option("--nonfinite", nonfinite,
                        "Rows with NaN or inf in a column used: refuse (name the line) or "
                        "drop (count them; they leave a gap in t, like a dropout)" +
                            defaults));
  app.add_flag("--no-header", no_header,
               "Line 1 is data, not a header; give every column by number with --columns" +
                   defaults);
}

CsvReadOptions InputOptions::ReadOptions(int threads) const {
  return ParseCsvReadOptions(
      {gyro_unit, AutoAxes() ? "x,y,z" : axes, time_unit, columns, rate_hz, !no_header, nonfinite},
      threads);
}

CsvReadOptions InputOptions::ReadOptionsOver(const CsvReadOptions& recorded, int threads,
                                             std::vector<Override>* overrides) const {
  CsvReadOptions given = ReadOptions(threads);
  CsvReadOptions merged = recorded;
  merged.threads = threads;
  merged.keep_accel = given.keep_accel;
  // One flag: take the given value if the flag was given, and note a difference.
  const auto take = [&](const char* flag, auto field, auto text) {
    if (app_->count(flag) == 0) return;
    if (overrides != nullptr && text(given) != text(recorded)) {
      overrides->push_back({flag, text(recorded), text(given)});
    }
    field(merged) = field(given);
  };
  take("--gyro-unit", [](CsvReadOptions& o) -> auto& { return o.gyro_unit; },
       [](const CsvReadOptions& o) { return std::string(GyroUnitName(o.gyro_unit)); });
  take("--axes", [](CsvReadOptions& o) -> auto& { return o.axes; },
       [](const CsvReadOptions& o) { return o.axes.ToString(); });
  take("--time-unit", [](CsvReadOptions& o) -> auto& { return o.time_unit; },
       [](const CsvReadOptions& o) { return std::string(TimeUnitName(o.time_unit)); });
  take("--rate", [](CsvReadOptions& o) -> auto& { return o.rate_hz; },
       [](const CsvReadOptions& o) { return RateText(o.rate_hz); });
  take("--columns", [](CsvReadOptions& o) -> auto& { return o.columns; },
       [](const CsvReadOptions& o) { return "'" + o.columns.ToString() + "'"; });
  take("--nonfinite", [](CsvReadOptions& o) -> auto& { return o.nonfinite; },
       [](const CsvReadOptions& o) { return std::string(NonFinitePolicyName(o.nonfinite)); });
  take("--no-header", [](CsvReadOptions& o) -> auto& { return o.header; },
       [](const CsvReadOptions& o) { return std::string(o.header ? "a header" : "none"); });
  merged.Validate();
  return merged;
}

internal::GravitySums GravityFromSlices(const std::string& path, const CsvReadOptions& read) {
  internal::GravitySums gravity;
  CsvReadOptions slice_read = read;
  slice_read.keep_gyro = true;  // still or walking: the rates tell
  slice_read.check_rates = true;
  internal::ForEachRecordingSlice(path, slice_read, [&](const Recording& slice) {
    gravity.Add(internal::SumGravity(slice));
    return slice.has_accel();  // a file without an accelerometer: one slice tells
  });
  return gravity;
}

void WarnOfGravityOffY(const internal::GravitySums& gravity, const CsvReadOptions& read,
                       Warnings& warnings) {
  std::string from;
  const Eigen::Vector3d up = gravity.Direction(&from);
  if (from != "none" && std::abs(up.y()) < 0.8) {
    char what[360];
    std::snprintf(what, sizeof what,
                  "gravity (%s) lies %.0f degrees off the sensor's y (the mean specific "
                  "force's direction is %.2f, %.2f, %.2f with --axes %s): y should be the "
                  "axis that reads +9.8 m/s^2 while standing; check --axes, or use --axes auto",
                  from == "still" ? "while still" : "the mean while walking",
                  std::acos(std::min(1.0, std::abs(up.y()))) * kRadToDeg, up.x(), up.y(),
                  up.z(), read.axes.ToString().c_str());
    warnings.Warn(what);
  }
}

Recording ReadInput(const InputOptions& input, CsvReadOptions& read, CsvReadReport* report,
                    bool quiet, Warnings& warnings, InputFound* found, bool warn_half_turn) {
  InputFound local;
  InputFound& out = found != nullptr ? *found : local;
  if (!input.AutoAxes()) {
    Recording recording = ReadRecordingCsv(input.path, read, report);
    // The offset is a half-turn angle: --axes with x and z both negated gives the same
    // offset and a leg frame turned by 180 degrees. The swing tells which way is forward
    // (calibrate records it in OUT.json's leg_frame; grid can only warn).
    double skewness = 0.0;
    const auto swing_about_z = [&] {
      if (warn_half_turn) skewness = internal::SwingSkewnessAboutZ(recording);
    };
    // Gravity, from slices of the file: the recording keeps no accelerometer.
    std::exception_ptr gravity_error;
    const auto gravity = [&] {
      try {
        if (recording.has_accel()) {
          out.gravity = internal::SumGravity(recording);
          return;
        }
        out.gravity = GravityFromSlices(input.path, read);
      } catch (...) {
        gravity_error = std::current_exception();
      }
    };
    // The two are independent, and the skewness is one pass on one thread (a 14 h day's
    // `grid`: about 25 ms, beside the slices' reads).
    if (warn_half_turn && read.threads > 1) {
      internal::RunOnThreads(2, [&](std::size_t i) {
        if (i == 0) {
          swing_about_z();
        } else {
          gravity();
        }
      });
    } else {
      swing_about_z();
      gravity();
    }
    if (warn_half_turn) WarnOfSwingAboutMinusZ(skewness, warnings);
    if (gravity_error) std::rethrow_exception(gravity_error);
    WarnOfGravityOffY(out.gravity, read, warnings);
    return recording;
  }
  CsvReadOptions file_axes = read;
  file_axes.axes = AxisMapping();
  file_axes.keep_accel = true;  // gravity tells the leg axis
  file_axes.float32_gyro = false;  // rotated first, then rounded once as the reader does
  Recording recording = ReadRecordingCsv(input.path, file_axes, report);
  const internal::AxisDetection detection = internal::DetectAxes(recording);
  read.axes = AxisMapping::Parse(detection.spec);
  for (auto& w : recording.gyro_rad_s) w = detection.sensor_from_file * w;
  for (auto& a : recording.accel_m_s2) a = detection.sensor_from_file * a;
  out.gravity = internal::SumGravity(recording);
  if (!read.keep_accel) recording.accel_m_s2 = {};
  if (read.float32_gyro) {
    recording.gyro_f32_rad_s.reserve(recording.gyro_rad_s.size());
    for (const auto& w : recording.gyro_rad_s) recording.gyro_f32_rad_s.push_back(w.cast<float>());
    recording.gyro_rad_s = {};
  }
  if (!quiet) {
    std::printf("axes auto: --axes=%s (leg axis from %s, alignment %.2f; flexion axis %.2f "
                "of the walking rate; swing skewness %.2f)\n",
                detection.spec.c_str(),
                detection.leg_from == "still"     ? "gravity while still"
                : detection.leg_from == "walking" ? "the mean specific force while walking"
                                                  : "the gyro alone",
                detection.leg_alignment, detection.flexion_alignment, detection.swing_skewness);
  }
  if (!detection.unresolved.empty()) warnings.Warn("--axes auto: " + detection.unresolved);
  out.axes = {true, detection.leg_alignment, detection.flexion_alignment,
              detection.swing_skewness, detection.leg_from, detection.unresolved};
  return recording;
}

namespace {

// Files from this size on are read in blocks (--low-memory): about 40 h at 100 Hz, whose
// times and rates take 0.3 GB held whole.
constexpr std::uint64_t kReadInBlocksBytes = std::uint64_t{1} << 30;

}  // namespace

void LowMemoryFlags::AddTo(CLI::App& app, const std::string& holds,
                           const std::string& not_with) {
  app.add_flag("--low-memory", low_memory,
               "Read the file in blocks (once; twice, its times first, when its rate "
               "changes, with --rate or with --nonfinite drop), holding " + holds +
                   ": a week in well under 1 GB, the same results; on by default for files of "
                   "1 GB or more. Not with " + not_with);
  app.add_flag("--no-low-memory", no_low_memory,
               "Read the file once and hold it whole, however large (faster where the "
               "memory allows: a week at 100 Hz takes about 1.2 GB of samples)");
}

bool LowMemoryFlags::ReadInBlocks(const InputOptions& input,
                                  std::vector<std::string> needing_every_sample) const {
  if (low_memory && no_low_memory) {
    throw UsageError("--low-memory and --no-low-memory contradict each other");
  }
  if (no_low_memory) return false;
  struct stat info {};
  // A file that is not there is the read's to refuse (exit 2, naming it).
  if (::stat(input.path.c_str(), &info) != 0) return false;
  if (input.AutoAxes()) {
    needing_every_sample.push_back("find --axes auto, which reads every sample");
  }
  const bool regular = S_ISREG(info.st_mode);
  if (!low_memory) {
    return regular && needing_every_sample.empty() &&
           static_cast<std::uint64_t>(info.st_size) >= kReadInBlocksBytes;
  }
  if (!needing_every_sample.empty()) {
    throw UsageError("--low-memory cannot " + needing_every_sample.front());
  }
  if (!regular) {
    throw UsageError("--low-memory may read the input twice: " + input.path +
                     " is not a regular file");
  }
  return true;
}

void ReadTimesFirst(CsvReadOptions& read) {
  read.keep_gyro = false;
  read.check_rates = read.nonfinite == NonFinitePolicy::kDrop;
}

namespace {

// `read` for the rates in blocks: the gyro in float32, every field checked (a first read
// may have read the times alone), no accelerometer kept.
CsvReadOptions RatesInBlocks(const CsvReadOptions& read) {
  CsvReadOptions rates = read;
  rates.keep_gyro = true;
  rates.keep_accel = false;
  rates.check_rates = true;
  rates.float32_gyro = true;
  return rates;
}

}  // namespace

internal::ReducedRecording ReadRatesAgain(const std::string& path, Recording times,
                                          Segmentation segmentation, const CsvReadOptions& read,
                                          const GridOptions& grid_options,
                                          const CalibrationOptions& options,
                                          const internal::WindowStreamOptions& stream_options) {
  const std::size_t samples = times.size();
  internal::WindowStream stream(std::move(times), std::move(segmentation), grid_options, options,
                                stream_options);
  const auto changed = [&](const char* what) {
    throw InputError(path, 0, "",
                     std::string("the file changed while it was read (its second read, for "
                                 "the rates, found ") + what + " rows than its first)");
  };
  const CsvReadOptions rates = RatesInBlocks(read);
  internal::ForEachRecordingBlock(path, rates, [&](const Recording& block) {
    if (stream.samples_added() + block.size() > samples) changed("more");
    stream.Add(block.gyro_f32_rad_s);
  });
  if (stream.samples_added() != samples) changed("fewer");
  return *stream.Finish();  // with the times first, always cut as they are
}

std::optional<internal::ReducedRecording> ReadTimesAndRatesOnce(
    const std::string& path, const CsvReadOptions& read, const GridOptions& grid_options,
    const CalibrationOptions& options, const internal::WindowStreamOptions& stream_options) {
  // --rate counts each block's times from its own first row; --nonfinite drop reports
  // the rows it dropped, which the blocks do not count.
  if (read.rate_hz != 0.0 || read.nonfinite != NonFinitePolicy::kRefuse) return std::nullopt;
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return std::nullopt;
  const CsvReadOptions rates = RatesInBlocks(read);
  constexpr std::size_t kBlockBytes = std::size_t{8} << 20;
  std::optional<internal::WindowStream> stream;
  double last_t_s = 0.0;
  internal::ForEachRecordingBlock(
      path, rates,
      [&](const Recording& block) {
        if (block.t_s.empty()) return;
        if (!stream) {
          // Room for the times, from the first block's rows per byte (10 % spare); only
          // what is written takes memory.
          const double rows_per_byte =
              static_cast<double>(block.size()) / static_cast<double>(kBlockBytes);
          const auto expected = static_cast<std::size_t>(
              1.1 * rows_per_byte * static_cast<double>(info.st_size));
          stream.emplace(std::max(expected, block.size()), grid_options, options,
                         stream_options);
        } else if (!(block.t_s.front() > last_t_s)) {
          // t goes back across two blocks: the whole file's read names the line.
          internal::FailAsTheWholeFileReads(path, rates, "t not increasing between blocks");
        }
        last_t_s = block.t_s.back();
        stream->AddBlock(block);
      },
      kBlockBytes, /*times_from_file_start=*/true);
  // No row at all: the whole file's read says why (empty, a header alone).
  if (!stream) internal::FailAsTheWholeFileReads(path, rates, "no rows");
  // The reader's check that needs every time (the whole file's read makes it last).
  internal::csv::CheckSampleIntervalPlausible(path, read.time_unit, stream->times());
  std::optional<internal::ReducedRecording> reduced = stream->Finish();
  if (reduced) {
    const double span_s = reduced->identity.t_last_s - reduced->identity.t_first_s;
    RequireAtLeastOneWindow(path, reduced->identity.samples, span_s, reduced->segmentation,
                            options.windows.length_s);
  }
  return reduced;
}

void WarnOfSwingAboutMinusZ(double skewness, Warnings& warnings) {
  if (!(skewness < -0.3)) return;
  char what[320];
  std::snprintf(what, sizeof what,
                "the forward swing turns about -z (skewness %.2f of the rate about z): z "
                "points to the subject's left, so the leg frame is turned by 180 degrees "
                "about y; negate the x and z entries of --axes, or use --axes auto",
                skewness);
  warnings.Warn(what);
}

void Warnings::Warn(const std::string& what) {
  std::fprintf(stderr, "shankcal: warning: %s\n", what.c_str());
  ++count_;
}

int Warnings::ExitStatus(bool strict) const {
  return static_cast<int>(strict && count_ > 0 ? ExitCode::kWarnings : ExitCode::kOk);
}

void Warnings::AddStrictFlag(CLI::App& app, bool* strict) {
  app.add_flag("--strict", *strict,
               "Exit with code 6 when the run warned (warnings go to stderr, --quiet or not; "
               "the outputs are still written)");
}

void PrintDroppedRows(const CsvReadReport& report) {
  if (report.nonfinite_rows_dropped == 0) return;
  std::printf("dropped %zu rows with NaN or inf (--nonfinite drop), the first on line %zu\n",
              report.nonfinite_rows_dropped, report.first_dropped_line);
}

CLI::Validator FiniteWithin(double min, double max) {
  char range[64];
  std::snprintf(range, sizeof range, "[%g, %g]", min, max);
  const std::string description = std::string("a finite number in ") + range;
  return CLI::Validator(
      [min, max, description](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || value < min ||
            value > max) {
          return "'" + text + "' is not " + description;
        }
        return {};
      },
      description);
}

}  // namespace shankcal::cli
