// A recording from arrays in memory (include/shankcal/recording_arrays.h): the CSV reader's
// row checks (src/io/csv_rows.cc), with messages that name the array and the sample
// instead of a file's line and column.
#include "shankcal/recording_arrays.h"

#include <cmath>
#include <string>

#include "io/csv_rows.h"
#include "io/csv_time.h"
#include "io/csv_text.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"

namespace shankcal {
namespace {

using internal::csv::FormatNumber;

std::string Element(const std::string& array, std::size_t k) {
  return array + "[" + std::to_string(k) + "]";
}
std::string Element(const std::string& array, std::size_t k, int axis) {
  return array + "[" + std::to_string(k) + ", " + std::to_string(axis) + "]";
}

// Refuses a non-finite value of the n x 3 array `values` (the CSV reader refuses nan and
// inf in any column).
void RequireFinite(const std::string& name, const std::string& array, const double* values,
                   std::size_t count) {
  for (std::size_t i = 0; i < 3 * count; ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(name, 0, "",
                       Element(array, i / 3, static_cast<int>(i % 3)) + " = " +
                           FormatNumber(values[i]) + " is not a finite number");
    }
  }
}

void RequireTimesIncrease(const std::string& name, const double* t_s, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) {
    if (!std::isfinite(t_s[k]) || std::abs(t_s[k]) > internal::csv::kMaxAbsTimeS) {
      throw InputError(name, 0, "",
                       Element("t_s", k) + " = " + FormatNumber(t_s[k]) +
                           (std::isfinite(t_s[k])
                                ? " s is beyond the +-4e9 s that shankcal's nanosecond clock "
                                  "holds (milliseconds?)"
                                : " is not a finite number"));
    }
    if (k > 0 && !(t_s[k] > t_s[k - 1])) {
      throw InputError(name, 0, "",
                       Element("t_s", k) + " = " + FormatNumber(t_s[k]) +
                           (t_s[k] == t_s[k - 1] ? " repeats " : " goes back from ") +
                           Element("t_s", k - 1) + " = " + FormatNumber(t_s[k - 1]) +
                           "; times must be strictly increasing");
    }
  }
}

// The largest |rate| in rad/s, as the CSV reader judges a file's (csv_rows.cc).
void RequireGyroPlausible(const std::string& name, const std::string& array, GyroUnit unit,
                          const double* gyro, std::size_t count) {
  std::size_t largest = 0;
  for (std::size_t i = 1; i < 3 * count; ++i) {
    if (std::abs(gyro[i]) > std::abs(gyro[largest])) largest = i;
  }
  if (count == 0) return;
  const bool in_deg_s = unit == GyroUnit::kDegPerSecond;
  const double largest_rad_s = std::abs(gyro[largest]) * (in_deg_s ? kDegToRad : 1.0);
  if (largest_rad_s <= internal::csv::kMaxPlausibleGyroRadS) return;
  const std::string reading = "|" + Element(array, largest / 3, static_cast<int>(largest % 3)) +
                              "| = " + FormatNumber(std::abs(gyro[largest]));
  const std::string limit = FormatNumber(internal::csv::kMaxPlausibleGyroRadS) + " rad/s";
  throw InputError(name, 0, "",
                   in_deg_s ? reading + " deg/s is " + FormatNumber(largest_rad_s) +
                                  " rad/s, more than any body-worn gyro measures (" + limit +
                                  "); check the gyro unit and the columns"
                            : reading + " exceeds " + limit +
                                  ", more than any body-worn gyro measures: the values look "
                                  "like deg/s; if so, convert them to rad/s");
}

}  // namespace

Recording RecordingFromArrays(const std::string& name, const SampleArrays& samples,
                              const CsvReadOptions& options) {
  const bool in_deg_s = options.gyro_unit == GyroUnit::kDegPerSecond;
  const std::string gyro_array = in_deg_s ? "gyro_deg_s" : "gyro_rad_s";
  RequireTimesIncrease(name, samples.t_s, samples.count);
  RequireFinite(name, gyro_array, samples.gyro, samples.count);
  RequireGyroPlausible(name, gyro_array, options.gyro_unit, samples.gyro, samples.count);
  if (samples.accel_m_s2 != nullptr) {
    RequireFinite(name, "accel_m_s2", samples.accel_m_s2, samples.count);
  }

  const Eigen::Matrix3d sensor_from_file = options.axes.sensor_from_file();
  const Eigen::Matrix3d gyro_rad_s_from_file = sensor_from_file * (in_deg_s ? kDegToRad : 1.0);
  Recording recording;
  recording.source = name;
  // The CSV reader's clock, each time in whole nanoseconds (the same doubles as a file of
  // the same numbers from t = 0 gives; times are checked to fit above). Unlike a file's,
  // the caller's times are kept, not counted from the first: the caller evaluates the
  // calibration on its own time axis.
  recording.t_s.resize(samples.count);
  for (std::size_t k = 0; k < samples.count; ++k) {
    std::int64_t t_ns = 0;
    internal::csv::TimeValueToNs(samples.t_s[k], internal::csv::NsDigits(TimeUnit::kSeconds), &t_ns);
    internal::csv::SecondsFromOrigin(t_ns, 0, &recording.t_s[k]);
  }
  if (options.float32_gyro) {
    recording.gyro_f32_rad_s.resize(samples.count);
  } else {
    recording.gyro_rad_s.resize(samples.count);
  }
  for (std::size_t k = 0; k < samples.count; ++k) {
    const Eigen::Vector3d gyro_rad_s =
        gyro_rad_s_from_file * Eigen::Vector3d::Map(samples.gyro + 3 * k);
    if (options.float32_gyro) {
      recording.gyro_f32_rad_s[k] = gyro_rad_s.cast<float>();
    } else {
      recording.gyro_rad_s[k] = gyro_rad_s;
    }
  }
  if (samples.accel_m_s2 != nullptr && options.keep_accel) {
    recording.accel_m_s2.resize(samples.count);
    for (std::size_t k = 0; k < samples.count; ++k) {
      recording.accel_m_s2[k] = sensor_from_file * Eigen::Vector3d::Map(samples.accel_m_s2 + 3 * k);
    }
  }
  return recording;
}

}  // namespace shankcal
