// The calibration as a model that can be evaluated: the mounting offset theta(t), a
// uniform cubic B-spline in pieces that meet at re-seat steps, and the gyro bias b(t),
// constant or a coarse spline. One type, used by the calibration's result, the JSON
// reader, `apply` and the report, so that every one of them evaluates theta and b the
// same way (README, "OUT.json").
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/leg_frame.h"
#include "shankcal/uniform_bspline.h"

namespace shankcal {

enum class BiasModel { kConstant, kSpline };

// One unbroken piece of the offset spline (pieces meet at re-seat steps).
struct OffsetSegment {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  UniformCubicBSpline<1> spline_rad;
  std::vector<double> knot_sigma_deg;  // empty without covariance
  // knot_covariance_deg2[j][d] = cov(knot j, knot j + d), d = 0..3: all that a time's
  // variance needs, since four consecutive knots blend into it. Empty when read back from
  // a file, which holds only knot_sigma_deg.
  std::vector<std::array<double, 4>> knot_covariance_deg2;

  // This piece's own spline at t, held at its ends outside its span.
  double OffsetDeg(double t_s) const;
  double SigmaDeg(double t_s) const;  // 0 without covariance
};

struct ReseatStep {
  double t_s = 0.0;        // where the offset jumps: the middle of its pause, s
  double size_deg = 0.0;   // after minus before, between the pieces' data edges next to the
                           // pause (never extrapolated across it), deg
  double sigma_deg = 0.0;  // its standard deviation, deg; 0 when unknown (an older file)
  // The pause the step sits in: the end of the last informative window before it and the
  // start of the first after it, s; both t_s when unknown (an older file).
  double pause_begin_s = 0.0, pause_end_s = 0.0;
};

struct Calibration {
  bool offset_observable = false;
  std::string unobservable_reason;  // set when !offset_observable

  std::vector<OffsetSegment> offset;  // in time order
  std::vector<ReseatStep> steps;      // one between each two segments

  BiasModel bias_model = BiasModel::kConstant;
  UniformCubicBSpline<3> bias_spline_rad_s;                       // kSpline only
  Eigen::Vector3d bias_constant_rad_s = Eigen::Vector3d::Zero();  // kConstant only

  // Which way the leg frame points (leg_frame.h): the half turn that the swing and
  // gravity decide, and the tilt applied. A file without it (written before it was) reads
  // as no turn and no tilt: w_leg = R_y(theta)^T (g - b), as such files always meant.
  LegFrame leg_frame;

  // The segment whose span holds t (a time exactly at a step belongs to the later one);
  // the first or last outside them all; nullptr without segments.
  const OffsetSegment* SegmentAt(double t_s) const;
  // theta(t), deg, unwrapped (continuous through +-90); held at the span's ends. 0 without
  // segments.
  double OffsetDeg(double t_s) const;
  double OffsetSigmaDeg(double t_s) const;
  // b(t), rad/s, held at the bias spline's ends.
  Eigen::Vector3d BiasRadS(double t_s) const;
  // The rotation from the sensor frame into the leg frame at t (leg_frame.h).
  Eigen::Matrix3d LegFromSensor(double t_s) const;
  // The span the offset was estimated over: first segment's begin to last one's end.
  double t_begin_s() const { return offset.empty() ? 0.0 : offset.front().t_begin_s; }
  double t_end_s() const { return offset.empty() ? 0.0 : offset.back().t_end_s; }
};

}  // namespace shankcal
