// A minimal swinging-shank generator for unit tests of the STL core and the grid, kept
// independent of the full simulator so that those tests do not share its assumptions.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "shankcal/recording.h"
#include "shankcal/stl.h"

namespace shankcal::testing {

struct SwingOptions {
  double duration_s = 60.0;
  double rate_hz = 100.0;
  double offset_deg = 12.0;
  double swing_peak_rad_s = 6.0;       // ~340 deg/s
  double stride_hz = 0.9;
  double off_axis_rad_s = 0.4;         // ab/adduction and axial rotation amplitude
  double noise_rad_s = 0.005;
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
};

// Swing about the leg's z axis with random-phase off-axis motion, seen through the
// mounting offset: w_sensor = R_y(theta) w_leg + bias + noise.
inline Recording MakeSwingRecording(const SwingOptions& options, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double kTwoPi = 2.0 * 3.14159265358979323846;
  const Eigen::Matrix3d sensor_from_leg = SensorFromLeg(options.offset_deg * kTwoPi / 360.0);
  Recording recording;
  recording.source = "synthetic swing";
  const auto sample_count = static_cast<std::size_t>(options.duration_s * options.rate_hz);
  double phase_x = 0.0, phase_y = 0.0, amp_x = 1.0, amp_y = 1.0;
  long long stride = -1;
  for (std::size_t k = 0; k < sample_count; ++k) {
    const double t = static_cast<double>(k) / options.rate_hz;
    const double stride_phase = t * options.stride_hz;
    const auto stride_index = static_cast<long long>(std::floor(stride_phase));
    if (stride_index != stride) {
      stride = stride_index;
      phase_x = kTwoPi * uniform(rng);
      phase_y = kTwoPi * uniform(rng);
      amp_x = 0.5 + uniform(rng);
      amp_y = 0.5 + uniform(rng);
    }
    const double p = kTwoPi * (stride_phase - static_cast<double>(stride_index));
    // A sharp swing peak plus a gentle stance rate: shaped like a shank's sagittal rate.
    const double swing = options.swing_peak_rad_s * std::pow(std::max(0.0, std::sin(p)), 3) -
                         0.25 * options.swing_peak_rad_s * std::max(0.0, -std::sin(p));
    const Eigen::Vector3d leg_rate(options.off_axis_rad_s * amp_x * std::sin(2 * p + phase_x),
                                   options.off_axis_rad_s * amp_y * std::sin(2 * p + phase_y),
                                   swing);
    Eigen::Vector3d noise;
    std::normal_distribution<double> normal(0.0, options.noise_rad_s);
    noise << normal(rng), normal(rng), normal(rng);
    recording.t_s.push_back(t);
    recording.gyro_rad_s.push_back(sensor_from_leg * leg_rate + options.bias_rad_s + noise);
  }
  return recording;
}

}  // namespace shankcal::testing
