// Reading recordings from CSV files (DESIGN.md, "File contract").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "shankcal/axis_mapping.h"
#include "shankcal/recording.h"

namespace shankcal {

enum class GyroUnit { kRadPerSecond, kDegPerSecond };

// Parses "rad/s" or "deg/s"; throws UsageError naming --gyro-unit otherwise.
GyroUnit ParseGyroUnit(std::string_view text);
const char* GyroUnitName(GyroUnit unit);  // "rad/s" or "deg/s"

// The unit the t column counts in.
enum class TimeUnit { kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };

// Parses "s", "ms", "us" or "ns"; throws UsageError naming --time-unit otherwise.
TimeUnit ParseTimeUnit(std::string_view text);
const char* TimeUnitName(TimeUnit unit);  // "s", "ms", "us" or "ns"

// What to do with a row that holds NaN or inf in a column used (--nonfinite).
enum class NonFinitePolicy { kRefuse, kDrop };

// Parses "refuse" or "drop"; throws UsageError naming --nonfinite otherwise.
NonFinitePolicy ParseNonFinitePolicy(std::string_view text);
const char* NonFinitePolicyName(NonFinitePolicy policy);  // "refuse" or "drop"

// The fields a recording is read from, in the order of CsvColumnChoice::by_field; each is
// also the header name that feeds it by default.
inline constexpr std::array<const char*, 7> kCsvFieldNames = {"t",  "gx", "gy", "gz",
                                                              "ax", "ay", "az"};

// Which file column feeds each field (--columns t=NAME,gx=NAME,gy=NAME,gz=NAME[,ax=...]).
struct CsvColumnChoice {
  // Per field of kCsvFieldNames: a header name, a 1-based column number (all digits), or
  // empty for the header column named after the field itself.
  std::array<std::string, 7> by_field;

  // Parses "t=time,gx=3,...". Throws UsageError naming --columns for an entry that is
  // not FIELD=COLUMN, an unknown field, a field given twice, an empty column or column 0.
  static CsvColumnChoice Parse(std::string_view spec);
  // The chosen fields in the same form, in field order; "" when none is chosen.
  std::string ToString() const;
};

// How to read a device's file: everything that decides which numbers a recording holds.
// OUT.json records these fields under "input" (time_unit, rate_hz, ...), so that a later
// run (`calibrate --options-from`, `apply`) reads the file the same way; threads and
// keep_accel cannot change a sample and are not recorded, nor is float32_gyro, which
// each command sets for itself.
struct CsvReadOptions {
  // Unit of the gx,gy,gz columns (--gyro-unit). Default: rad/s (DESIGN.md).
  GyroUnit gyro_unit = GyroUnit::kRadPerSecond;
  // File axes onto sensor axes (--axes). Default: identity.
  AxisMapping axes;
  // Unit of the t column (--time-unit). Default: s. t is read exactly, to the
  // nanosecond, whatever its size (epoch nanoseconds included), and the recording counts
  // from its first row: see Recording::t_origin_ns. A median sample interval outside
  // [kMinSampleIntervalS, kMaxSampleIntervalS] is refused, naming --time-unit.
  TimeUnit time_unit = TimeUnit::kSeconds;
  // Sample rate for a file without a time column (--rate), Hz, in [1, 10000]: row k
  // (counting every data line, dropped ones too) is at k / rate_hz s. Default: 0, the
  // file has a t column.
  double rate_hz = 0.0;
  // Which column feeds which field (--columns). Default: the columns named t, gx, ...
  CsvColumnChoice columns;
  // Whether line 1 is a header (false: --no-header). Without one, the data start on line
  // 1 and every field used is chosen by column number in `columns`. Default: true.
  bool header = true;
  // A row with NaN or inf in t, the gyro or (when read) the accelerometer (--nonfinite):
  // refused, naming its line and column, or dropped, leaving a gap in t that the windows
  // treat as any other (a dropout when longer than the gap factor's intervals, else an
  // irregular step). Default: refuse.
  NonFinitePolicy nonfinite = NonFinitePolicy::kRefuse;
  // Threads that parse a large file in chunks of whole lines (one per thread, at least
  // 4 MB each). The recording, and the first error reported, are the same for any count.
  int threads = 1;
  // Whether the recording keeps the accelerometer columns. They are parsed and checked
  // either way; `grid` and `calibrate` use the gyro only and drop them (about 120 MB of
  // memory on a 14 h day).
  bool keep_accel = true;
  // Whether the rates are kept in float32 (Recording::gyro_f32_rad_s, read with
  // Recording::Gyro) rather than double: half the memory of the gyro (a 7-day recording
  // at 100 Hz: 1.45 GB -> 0.73 GB), at a relative rounding of at most 6e-8 per rate.
  // `grid` and `calibrate` read so; `apply` and the Python module keep every digit.
  // Default: false.
  bool float32_gyro = false;
  // Whether the recording keeps the rates at all. They are parsed and checked either way;
  // `calibrate --low-memory` reads a file's times first without them (Recording::t_s
  // alone), and its rates afterwards in blocks (README, "A week in bounded memory").
  // Default: true.
  bool keep_gyro = true;
  // Whether the rate and accelerometer fields are checked in this read. false: each
  // line's t field alone is read and checked, and the rest of the line is skipped unread
  // (a third of the parse's work), for a read that a second one checks
  // (`calibrate --low-memory`'s rates, read in blocks, which also checks the gyro's
  // plausibility). Any problem the quick read meets is reported as the whole read
  // reports it: the file is then read again, checked, for the first problem in file
  // order. Needs keep_gyro and keep_accel false and NonFinitePolicy::kRefuse (a row that
  // --nonfinite drop would drop cannot be told without its rates). Default: true.
  bool check_rates = true;

  // Throws UsageError naming the flag (--rate) for a value the reader cannot use.
  void Validate() const;
};

// How a file is read, in the command line's words (--gyro-unit, --axes, --time-unit,
// --columns, --rate, --no-header's opposite, --nonfinite): for the CLI and the Python
// package alike.
struct CsvReadWords {
  std::string gyro_unit = "rad/s";
  std::string axes = "x,y,z";
  std::string time_unit = "s";
  std::string columns;
  double rate_hz = 0.0;
  bool header = true;
  std::string nonfinite = "refuse";
};

// Each word parsed as its flag takes it (a UsageError naming the flag), on `threads`
// threads, then Validate()d.
CsvReadOptions ParseCsvReadOptions(const CsvReadWords& words, int threads);

// The median sample interval an IMU recording may have (10 kHz to 1 Hz).
inline constexpr double kMinSampleIntervalS = 1e-4;
inline constexpr double kMaxSampleIntervalS = 1.0;

// What a read found besides the samples.
struct CsvReadReport {
  std::size_t nonfinite_rows_dropped = 0;  // with NonFinitePolicy::kDrop
  std::size_t first_dropped_line = 0;      // the file line of the first; 0 when none
};

// Reads a recording. Required columns: t (strictly increasing), gx, gy, gz. Optional:
// ax, ay, az (m/s^2). Other columns are ignored; columns may come in any order, and be
// chosen by name or number (CsvReadOptions::columns). A UTF-8
// BOM, CRLF line ends and a missing final newline are accepted. Throws InputError naming
// the file, the line and the column of the first problem.
// `report`, when not null, receives what the read found besides the samples.
Recording ReadRecordingCsv(const std::string& path, const CsvReadOptions& options = {},
                           CsvReadReport* report = nullptr);

// The same on text in memory; `name` stands for the file name in messages.
Recording ParseRecordingCsv(std::string_view text, const std::string& name,
                            const CsvReadOptions& options = {}, CsvReadReport* report = nullptr);

}  // namespace shankcal
