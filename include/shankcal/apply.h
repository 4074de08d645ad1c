// Applying a calibration: every sample rotated from the sensor frame into the leg frame
// by the offset at its time, with the gyro bias removed.
//
// The leg frame L (leg_frame.h): x forward, y up the shank, z = x cross y, to the
// subject's right, for either leg. The sensor sits rotated by theta about its y axis
// (stl.h: w_sensor = SensorFromLeg(theta) w_leg), up to the half turn and the tilt that
// the calibration's leg_frame records, so
//
//   w_leg(t) = turn R_y(theta(t))^T R_x(tilt) (g(t) - b(t)),
//   a_leg(t) = turn R_y(theta(t))^T R_x(tilt) a(t)     (the accelerometer has no bias model).
//
// A calibration without a leg_frame (a file from before it was written) has no turn and
// no tilt: w_leg = R_y(theta(t))^T (g - b), as before.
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
