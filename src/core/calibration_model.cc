// Evaluating the calibration model (include/shankcal/calibration_model.h).
#include "shankcal/calibration_model.h"

#include <algorithm>
#include <cmath>

#include "shankcal/angles.h"

namespace shankcal {

double OffsetSegment::OffsetDeg(double t_s) const {
  return spline_rad.EvaluateClamped(SecondsToNs(t_s))[0] * kRadToDeg;
}

double OffsetSegment::SigmaDeg(double t_s) const {
  if (knot_covariance_deg2.empty()) return 0.0;
  const SplineWeights w = spline_rad.WeightsClamped(SecondsToNs(t_s));
  double variance = 0.0;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      const int low = std::min(a, b);
      const int d = std::abs(a - b);
      variance += w.weights[a] * w.weights[b] * knot_covariance_deg2[w.first_knot + low][d];
    }
  }
  return std::sqrt(std::max(0.0, variance));
}

const OffsetSegment* Calibration::SegmentAt(double t_s) const {
  if (offset.empty()) return nullptr;
  std::size_t p = 0;
  while (p + 1 < offset.size() && t_s >= offset[p + 1].t_begin_s) ++p;
  return &offset[p];
}

double Calibration::OffsetDeg(double t_s) const {
  const OffsetSegment* segment = SegmentAt(t_s);
  return segment == nullptr ? 0.0 : segment->OffsetDeg(t_s);
}

double Calibration::OffsetSigmaDeg(double t_s) const {
  const OffsetSegment* segment = SegmentAt(t_s);
  return segment == nullptr ? 0.0 : segment->SigmaDeg(t_s);
}

Eigen::Vector3d Calibration::BiasRadS(double t_s) const {
  if (bias_model == BiasModel::kConstant) return bias_constant_rad_s;
  return bias_spline_rad_s.EvaluateClamped(SecondsToNs(t_s));
}

Eigen::Matrix3d Calibration::LegFromSensor(double t_s) const {
  return leg_frame.LegFromSensor(OffsetDeg(t_s) * kDegToRad);
}

}  // namespace shankcal
