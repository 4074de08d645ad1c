// The sensor's error models: the gyro bias (initial vector, warm-up and slow,
// temperature-like drift) and the white noise added to the gyro and accelerometer.
// Each draws from its own random stream (Stream::kBias, Stream::kNoise).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "shankcal/simulator.h"
#include "sim/random.h"

namespace shankcal::sim {

// Sensor-frame bias: the initial vector (of magnitude bias_initial_deg_s), a warm-up
// settling over the first tens of minutes and two slow, temperature-like swings with
// periods of hours. The drift terms start at zero, so bias(0) is the initial vector.
class BiasModel {
 public:
  BiasModel(const GaitScenario& s, Random& rng);

  // The bias at t_s, rad/s, sensor frame.
  Eigen::Vector3d BiasRadS(double t_s) const;

 private:
  Eigen::Vector3d initial_, warmup_;
  double warmup_time_s_ = 1200.0;
  std::array<Eigen::Vector3d, 2> swing_;
  std::array<double, 2> swing_omega_{}, swing_phase_{}, swing_start_{};
};

// Zero-mean white noise, one independent normal vector per call. The gyro and the
// accelerometer share the stream, drawing in turn, sample by sample.
class WhiteNoise {
 public:
  explicit WhiteNoise(std::uint64_t seed) : rng_(seed, Stream::kNoise) {}

  // Three independent normals of standard deviation std_dev.
  Eigen::Vector3d Draw(double std_dev) { return std_dev * rng_.NormalVector(); }

 private:
  Random rng_;
};

}  // namespace shankcal::sim
