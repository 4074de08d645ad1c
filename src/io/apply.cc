#include "shankcal/apply.h"

#include "io/text_format.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"
#include "shankcal/output_files.h"

namespace shankcal {

Recording ApplyCalibration(const Recording& sensor_recording, const CalibrationFile& calibration,
                           ApplyReport* report) {
  if (!calibration.offset_observable || calibration.offset.empty()) {
    std::string message = calibration.path +
                          ": the calibration has no offset estimate "
                          "(offset_observable: false)";
    if (!calibration.unobservable_reason.empty()) message += ": " + calibration.unobservable_reason;
    throw UnobservableError(message + "; there is nothing to apply");
  }
  Recording leg;
  leg.source = sensor_recording.source;
  leg.t_s = sensor_recording.t_s;
  leg.gyro_rad_s.resize(sensor_recording.size());
  if (sensor_recording.has_accel()) leg.accel_m_s2.resize(sensor_recording.size());
  ApplyReport counts;
  for (std::size_t k = 0; k < sensor_recording.size(); ++k) {
    const double t_s = sensor_recording.t_s[k];
    if (t_s < calibration.t_begin_s()) ++counts.samples_before_span;
    if (t_s > calibration.t_end_s()) ++counts.samples_after_span;
    const Eigen::Matrix3d leg_from_sensor = calibration.LegFromSensor(t_s);
    leg.gyro_rad_s[k] =
        leg_from_sensor * (sensor_recording.Gyro(k) - calibration.BiasRadS(t_s));
    if (sensor_recording.has_accel()) {
      leg.accel_m_s2[k] = leg_from_sensor * sensor_recording.accel_m_s2[k];
    }
  }
  if (report != nullptr) *report = counts;
  return leg;
}

void WriteLegRecordingCsv(const std::string& path, const Recording& leg_recording) {
  AtomicFileWriter file(path);
  file.Write(leg_recording.has_accel() ? "t,gx,gy,gz,ax,ay,az\n" : "t,gx,gy,gz\n");
  std::string row;
  for (std::size_t k = 0; k < leg_recording.size(); ++k) {
    row.clear();
    AppendRoundTrip(row, leg_recording.t_s[k]);
    AppendVector(row, leg_recording.gyro_rad_s[k], 10);
    if (leg_recording.has_accel()) AppendVector(row, leg_recording.accel_m_s2[k], 8);
    row.push_back('\n');
    file.Write(row);
  }
  file.Commit();
}

}  // namespace shankcal
