// Reading a calibration back from the JSON that `shankcal calibrate --out` wrote
// (README, "OUT.json"), so that it can be applied to recordings later.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "shankcal/calibration.h"
#include "shankcal/uniform_bspline.h"

namespace shankcal {

// What applying a calibration needs: theta(t) and b(t), evaluated exactly as
// CalibrationResult::OffsetDeg and BiasRadS evaluate them.
struct CalibrationFile {
  std::string path;  // for messages
  bool offset_observable = false;
  std::string unobservable_reason;  // set when !offset_observable

  // The offset spline pieces, in time order (one per stretch between re-seat steps).
  // Only spline_rad, t_begin_s, t_end_s and knot_sigma_deg are filled: the file holds no
  // knot covariance.
  std::vector<OffsetSegment> offset;
  std::vector<ReseatStep> steps;

  BiasModel bias_model = BiasModel::kConstant;
  UniformCubicBSpline<3> bias_spline_rad_s;                       // kSpline only
  Eigen::Vector3d bias_constant_rad_s = Eigen::Vector3d::Zero();  // kConstant only

  // How the calibrated recording was read ("input" in the JSON), so that a later
  // recording can be read the same way. Empty when the file does not say.
  std::string gyro_unit;
  std::string axes;

  // Both are clamped to the spline's span, like CalibrationResult's.
  double OffsetDeg(double t_s) const;
  Eigen::Vector3d BiasRadS(double t_s) const;
  // The span the offset was estimated over: first segment's begin to last one's end.
  double t_begin_s() const { return offset.empty() ? 0.0 : offset.front().t_begin_s; }
  double t_end_s() const { return offset.empty() ? 0.0 : offset.back().t_end_s; }
};

// Reads OUT.json. Throws InputError naming the file and the field (for example
// "offset.segments[1].knots_deg") for unreadable or inconsistent content. An unobservable
// calibration (offset_observable: false) is read without error: the result says so.
CalibrationFile LoadCalibrationJson(const std::string& path);

// The same on text in memory; `name` stands for the file name in messages.
CalibrationFile ParseCalibrationJson(std::string_view text, const std::string& name);

}  // namespace shankcal
