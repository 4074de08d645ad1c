// A recording from samples in memory (the Python module's numpy arrays), checked as the
// CSV reader checks a file's rows (csv_reader.h).
#pragma once

#include <cstddef>
#include <string>

#include "shankcal/csv_reader.h"
#include "shankcal/recording.h"

namespace shankcal {

// `count` samples, row-major: t_s[k] (s), gyro[3k + i] (options.gyro_unit) and
// accel_m_s2[3k + i] (m/s^2; nullptr: none), both in the caller's axes (options.axes maps
// them onto the sensor's).
struct SampleArrays {
  std::size_t count = 0;
  const double* t_s = nullptr;
  const double* gyro = nullptr;
  const double* accel_m_s2 = nullptr;
};

// The recording in the sensor frame, gyro in rad/s (in float32 when options.float32_gyro,
// rounded once as the CSV reader rounds); the accelerometer is checked either way and kept
// when options.keep_accel (threads is not used). Throws InputError naming
// `name` and the sample ("t_s[57] = 0.98 goes back from t_s[56] = 0.99") for a value that
// is not finite, a time that does not increase, or a gyro rate that no body-worn gyro
// measures (deg/s given as rad/s).
Recording RecordingFromArrays(const std::string& name, const SampleArrays& samples,
                              const CsvReadOptions& options);

}  // namespace shankcal
