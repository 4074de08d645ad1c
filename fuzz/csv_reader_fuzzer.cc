// libFuzzer target: shankcal::ParseRecordingCsv on arbitrary bytes.
//
// The first byte picks the read options (bit 0 the gyro unit, bits 1-3 the axis mapping,
// bits 4-5 the time unit, bit 6 --rate 100 instead of a t column, bit 7 --no-header with
// --columns t=1,gx=2,gy=3,gz=4, or gx=1,gy=2,gz=3 with --rate). The second byte's bit 0
// picks --nonfinite drop. The rest is the file.
// Beyond "no crash, no leak, no UB", every outcome is checked against the reader's
// contract: either an InputError whose line lies inside the file, or a recording whose
// times are strictly increasing and finite, whose rates are finite and plausible, and
// whose accelerometer rows are all present or all absent. Anything else aborts.
// With --nonfinite refuse, the read of the times alone (CsvReadOptions::check_rates false,
// `--low-memory`'s first read) is checked against the whole read: the same times where
// the whole read succeeds; where it fails, either the same message or a recording (the
// problem lay in the fields it skips, which the rates' read then reports).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"

namespace {

constexpr const char* kMappings[] = {"x,y,z", "-z,y,x", "y,-x,z", "z,x,y",
                                     "-x,-y,z", "x,-z,y", "-y,-z,x", "z,-y,x"};

void Check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  shankcal::CsvReadOptions options;
  options.gyro_unit = (data[0] & 1) != 0 ? shankcal::GyroUnit::kDegPerSecond
                                         : shankcal::GyroUnit::kRadPerSecond;
  options.axes = shankcal::AxisMapping::Parse(kMappings[(data[0] >> 1) & 7]);
  constexpr shankcal::TimeUnit kTimeUnits[] = {
      shankcal::TimeUnit::kSeconds, shankcal::TimeUnit::kMilliseconds,
      shankcal::TimeUnit::kMicroseconds, shankcal::TimeUnit::kNanoseconds};
  options.time_unit = kTimeUnits[(data[0] >> 4) & 3];
  if ((data[0] & 0x40) != 0) options.rate_hz = 100.0;
  if ((data[0] & 0x80) != 0) {
    options.header = false;
    options.columns = shankcal::CsvColumnChoice::Parse(
        options.rate_hz > 0.0 ? "gx=1,gy=2,gz=3" : "t=1,gx=2,gy=3,gz=4");
  }
  if (size < 2) return 0;
  if ((data[1] & 1) != 0) options.nonfinite = shankcal::NonFinitePolicy::kDrop;
  const std::string_view text(reinterpret_cast<const char*>(data + 2), size - 2);

  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n';

  if (options.nonfinite == shankcal::NonFinitePolicy::kRefuse) {
    shankcal::CsvReadOptions times = options;
    times.keep_gyro = false;
    times.keep_accel = false;
    shankcal::CsvReadOptions quick = times;
    quick.check_rates = false;
    std::string whole_error, quick_error;
    shankcal::Recording whole, alone;
    try {
      whole = shankcal::ParseRecordingCsv(text, "fuzz.csv", times);
    } catch (const shankcal::InputError& error) {
      whole_error = error.what();
    }
    try {
      alone = shankcal::ParseRecordingCsv(text, "fuzz.csv", quick);
    } catch (const shankcal::InputError& error) {
      quick_error = error.what();
    }
    if (whole_error.empty()) {
      Check(quick_error.empty());
      Check(alone.t_s == whole.t_s && alone.t_origin_ns == whole.t_origin_ns);
    } else {
      Check(quick_error.empty() || quick_error == whole_error);
    }
  }

  try {
    const shankcal::Recording recording = shankcal::ParseRecordingCsv(text, "fuzz.csv", options);
    Check(recording.size() >= 1);
    // The header is a line of its own.
    Check(recording.size() <= (options.header ? lines - 1 : lines));
    Check(recording.gyro_rad_s.size() == recording.size());
    Check(recording.accel_m_s2.empty() || recording.accel_m_s2.size() == recording.size());
    for (std::size_t k = 0; k < recording.size(); ++k) {
      Check(std::isfinite(recording.t_s[k]));
      if (k > 0) Check(recording.t_s[k] > recording.t_s[k - 1]);
      Check(recording.gyro_rad_s[k].allFinite());
      Check(recording.gyro_rad_s[k].cwiseAbs().maxCoeff() <= 50.0 + 1e-9);
      if (recording.has_accel()) Check(recording.accel_m_s2[k].allFinite());
    }
  } catch (const shankcal::InputError& error) {
    Check(error.line() <= lines);
    const std::string message = error.what();
    Check(message.rfind("fuzz.csv", 0) == 0);
    Check(message.find('\n') == std::string::npos);  // one line
  }
  return 0;
}
