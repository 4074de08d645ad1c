// A gyro recording in the sensor frame S (DESIGN.md): y along the shank, z normal to the
// device face, x forward when the mounting offset is zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace shankcal {

struct Recording {
  // Sample times, strictly increasing, in seconds from t_origin_ns. May be irregular
  // (bursts, dropouts).
  std::vector<double> t_s;
  // Where t_s counts from, in nanoseconds of the file's own clock: the first data row's
  // time, read exactly, so that epoch times keep every digit (0 for files without a
  // time column, and for recordings not read from a file).
  std::int64_t t_origin_ns = 0;
  // Angular rate in the sensor frame, rad/s, one per sample. Empty when the recording
  // holds its rates in float32 instead (gyro_f32_rad_s): read them with Gyro(k).
  std::vector<Eigen::Vector3d> gyro_rad_s;
  // The same rates stored as float32, 12 bytes a sample instead of 24 (the CSV reader's
  // CsvReadOptions::float32_gyro, which `grid` and `calibrate` use: a week at 100 Hz is
  // 60 million samples). Each is the double rate rounded once (relative error below
  // 6e-8, far below any gyro's noise); all arithmetic on it stays in double. Empty when
  // gyro_rad_s holds the rates.
  std::vector<Eigen::Vector3f> gyro_f32_rad_s;
  // Specific force in the sensor frame, m/s^2. Empty when the file had no accelerometer.
  std::vector<Eigen::Vector3d> accel_m_s2;
  // Where the samples came from (a path, or a scenario name), for messages and reports.
  std::string source;

  std::size_t size() const { return t_s.size(); }
  bool has_accel() const { return !accel_m_s2.empty(); }
  // Sample k's angular rate, rad/s, from whichever of the two holds the rates.
  Eigen::Vector3d Gyro(std::size_t k) const {
    return gyro_f32_rad_s.empty() ? gyro_rad_s[k] : gyro_f32_rad_s[k].cast<double>();
  }
};

// Which recording a result was made from, as OUT.json's "input" records it, so that a
// calibration is applied to its own recording.
struct RecordingIdentity {
  std::string sha256;  // of the file's bytes, lower-case hex; empty when not known
  std::size_t samples = 0;
  double t_first_s = 0.0, t_last_s = 0.0;  // from t_origin_ns
  std::int64_t t_origin_ns = 0;            // Recording::t_origin_ns

  // What a recording read from the file with that digest would be recorded as.
  static RecordingIdentity Of(const Recording& recording, std::string sha256) {
    RecordingIdentity identity;
    identity.sha256 = std::move(sha256);
    identity.samples = recording.size();
    if (!recording.t_s.empty()) {
      identity.t_first_s = recording.t_s.front();
      identity.t_last_s = recording.t_s.back();
    }
    identity.t_origin_ns = recording.t_origin_ns;
    return identity;
  }
};

}  // namespace shankcal
