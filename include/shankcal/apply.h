// Applying a calibration: every sample rotated from the sensor frame into the leg frame
// by the offset at its time, with the gyro bias removed.
//
// The leg frame L: x forward, y along the shank, z the flexion axis. The sensor sits
// rotated by theta about the shared y axis (stl.h: w_sensor = SensorFromLeg(theta) w_leg),
// so
//
//   w_leg(t) = SensorFromLeg(theta(t))^T (g(t) - b(t)),
//   a_leg(t) = SensorFromLeg(theta(t))^T a(t)          (the accelerometer has no bias model).
#pragma once

#include <cstddef>
#include <string>

#include "shankcal/calibration_file.h"
#include "shankcal/recording.h"

namespace shankcal {

struct ApplyReport {
  // Samples outside the span the offset was estimated over, which got the nearest
  // estimate (the spline is clamped there): many of them suggest the wrong calibration.
  std::size_t samples_before_span = 0;
  std::size_t samples_after_span = 0;
};

// The recording in the leg frame: gyro (rad/s) and, if present, accel (m/s^2). Throws
// UnobservableError for a calibration without an offset (offset_observable: false).
Recording ApplyCalibration(const Recording& sensor_recording, const CalibrationFile& calibration,
                           ApplyReport* report = nullptr);

// t,gx,gy,gz[,ax,ay,az] in the leg frame, rad/s and m/s^2, atomically. Times keep every
// digit (shortest round-trip form), rates 10 decimals (1e-10 rad/s), accel 8.
void WriteLegRecordingCsv(const std::string& path, const Recording& leg_recording);

}  // namespace shankcal
