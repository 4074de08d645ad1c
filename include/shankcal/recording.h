// A gyro recording in the sensor frame S (DESIGN.md): y along the shank, z normal to the
// device face, x forward when the mounting offset is zero.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace shankcal {

struct Recording {
  // Sample times, strictly increasing, in seconds. May be irregular (bursts, dropouts).
  std::vector<double> t_s;
  // Angular rate in the sensor frame, rad/s, one per sample.
  std::vector<Eigen::Vector3d> gyro_rad_s;
  // Specific force in the sensor frame, m/s^2. Empty when the file had no accelerometer.
  std::vector<Eigen::Vector3d> accel_m_s2;
  // Where the samples came from (a path, or a scenario name), for messages and reports.
  std::string source;

  std::size_t size() const { return t_s.size(); }
  bool has_accel() const { return !accel_m_s2.empty(); }
};

}  // namespace shankcal
