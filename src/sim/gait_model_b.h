// Gait model B: a second motion model, written for testing, so that the model the
// estimator was tuned on (model A, motion_model.h) is not its only judge. It reuses the
// plan (gait_plan.h: schedule, postures, turns, curves, stairs tilt, fidgets) and the
// error models, and nothing of A's off-axis design. Selected by the scenario's
// "gait_model": "b".
//
// Frames as in motion_model.h: world W (y up), leg L (x forward, y up the shank, z the
// flexion axis), band B (the leg frame carried by the soft tissue under the band).
//
//   world_from_band(t) = R_y(heading + drift) * Q * R_z(flexion) * Q^T * R_x(abduction)
//                        * R_y(axial) * Exp(fidget) * Exp(transient)
//
// What is different from A, and why
// ---------------------------------
// Real level walking (DESIGN.md, "Measured on real gait") has a mean off-axis body rate
// of 6-11 deg/s over a stride (coning) while the stride's rotation still closes. A
// hides this: its off-axis motion has random phase and zero mean. B instead has
//  - Sagittal swing: its own shape, a 6-harmonic Fourier fit to keyframes of the shank
//    angle (heel strike +20 deg, toe-off -32 deg, late swing +26 deg), scaled so the
//    mid-swing rate peaks at the plan's peak rate times the stride's amplitude scale.
//  - Phase-locked off-axis motion: axial rotation and ab/adduction follow the swing
//    with a FIXED phase: both are in phase with the fundamental of the flexion RATE
//    (so in quadrature with the flexion angle), plus a second harmonic. Angles about
//    successive axes in quadrature cone: R_z(f) R_x(a) R_y(b) has the body rate
//    f' (-sin b cos a, sin a, cos a cos b) + a' R_y(b)^T e_x + b' e_y, whose mean over a
//    stride is about (-<f' b>, <f' a>, 0): about -7 deg/s on x and +4 deg/s on y at the
//    defaults, with no drift of the attitude, because every angle is periodic.
//  - Phase-varying amplitude: the off-axis angles carry the envelope
//    0.8 - 0.2 cos(2 pi (p - 0.8)): 1.0 in mid-swing, 0.6 in mid-stance.
//  - Closure by construction: every per-stride varying term enters as X(p) - X(0),
//    with X periodic and evaluated with the stride's (blended) draws, so at each whole
//    stride phase the shank is back at its posture whatever the draws. The truth's
//    stride_start_s gives those instants.
//  - Per-stride variability: amplitude, cadence, coupling strength and a phase jitter
//    of the off-axis terms relative to the swing (Stream::kGaitBStride), blended across
//    each stride as smooth steps.
//  - Soft-tissue wobble: at each heel strike (a whole stride phase) the band rings as a
//    damped 10-20 Hz oscillation about an axis near the shank axis, plus a short shock
//    about an axis near the flexion axis (Stream::kGaitBEvent). Not uniform on the
//    sphere, as A's are: the band rocks on the leg in preferred ways.
//  - Turning while walking: a slow heading drift while stepping (two sinusoids of
//    0.004-0.02 Hz, rate up to gait_b_heading_drift_deg_s; gentle curves of 20 m radius
//    and more), on top of the schedule's curves and sharp turns (Stream::kGaitBDrift).
//
// Why the truth offset is not the mount angle
// -------------------------------------------
// The fixed coupling breaks A's half-turn symmetry: axial rotation b in phase with the
// flexion rate makes the body rate's x/z ratio, -b, correlate with |f'|, and the wobble
// axes are not symmetric either. So the STL optimum in level walking is the mount angle
// plus a functional-axis tilt c (the axis the shank actually swings about, as DESIGN.md
// says of real shanks). A rotation of the sensor about y commutes with that: mounted at
// theta, the optimum is theta + c for every theta. The simulator computes c itself
// (FunctionalAxisTiltDeg in simulator.cc): a long (600 s) noise-free, bias-free level
// walk of model B at theta = 0 and 1.3 m/s with a fixed seed, and the minimiser of the
// summed exact STL (core's WindowStlRad) over a 0.25-degree sweep refined to 0.005
// degree. It is deterministic for a scenario: -2.575 degrees at the defaults (it scales
// with gait_b_axial_coupling_deg). TRUTH offset_deg = theta(t) + c; the bias columns
// stay the true bias. The summed-STL minimiser of level walking at 0.9 and 1.7 m/s sits
// within 0.05 degree of c (gait_model_b_test.cc); curves, turns and stairs are not level
// walking, as in A.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "shankcal/simulator.h"
#include "sim/gait_plan.h"
#include "sim/random.h"

namespace shankcal::sim {

// B's sagittal shank angle over one stride (heel strike at phase 0), a Fourier series,
// in units where the peak of d(angle)/d(phase) is 1.
class SwingShapeB {
 public:
  static constexpr int kHarmonics = 6;
  SwingShapeB();

  double Angle(double phase) const;
  // Phase of the fundamental: its part is r cos(2 pi p - fundamental_phase_rad()).
  double fundamental_phase_rad() const { return fundamental_phase_rad_; }

 private:
  std::array<double, kHarmonics + 1> cos_{}, sin_{};
  double fundamental_phase_rad_ = 0.0;
};

// Per-stride draws of model B.
struct StrideDrawB {
  double amplitude_scale = 1.0;
  double cadence_scale = 1.0;
  double coupling_scale = 1.0;
  double phase_jitter = 0.0;  // stride fractions
};

// The band's motion under model B; the same interface as MotionModel.
class GaitModelB {
 public:
  GaitModelB(const GaitScenario& s, const std::vector<BoutPlan>& plan, std::uint64_t seed);

  // Moves to time t_s (non-decreasing) and returns world_from_band.
  Eigen::Matrix3d Advance(double t_s);
  // The gait weight at the latest Advance (1 stepping, 0 at rest).
  double gait_weight() const { return gait_; }
  // Accelerometer spike of the latest heel strike at t_s, along the shank (m/s^2).
  double HeelStrikeSpike(double t_s) const;
  // Times at which a stride began (the stride phase crossed a whole number), s.
  const std::vector<double>& stride_start_s() const { return stride_start_s_; }

 private:
  struct Strike {
    double time_s = -1e9;
    Eigen::Vector3d wobble_axis = Eigen::Vector3d::UnitY();
    Eigen::Vector3d shock_axis = Eigen::Vector3d::UnitZ();
    double wobble_rate_rad_s = 0.0, wobble_hz = 15.0, wobble_decay_s = 0.05;
    double shock_rate_rad_s = 0.0;
    double spike_m_s2 = 0.0;
    Eigen::Vector3d RotationVector(double t_s) const;
  };
  struct Sinusoid {
    double omega = 1.0, phase = 0.0;
  };

  StrideDrawB DrawStride();
  void StartStrike(double t_s, double gait);
  double HeadingDriftRate(double t_s) const;

  const GaitScenario& scenario_;
  const std::vector<BoutPlan>& plan_;
  SwingShapeB shape_;
  Random stride_rng_, event_rng_;
  std::array<Sinusoid, 2> drift_{};
  std::array<std::array<Sinusoid, 2>, 3> sway_{};
  std::array<StrideDrawB, 2> stride_{};
  std::array<Strike, 2> strikes_{};
  std::vector<double> stride_start_s_;
  std::size_t bout_ = 0;
  double phase_ = 0.0, stride_index_ = 0.0, cadence_now_hz_ = 0.9;
  double time_s_ = 0.0, drift_heading_rad_ = 0.0;
  bool has_time_ = false;
  double gait_ = 0.0;
};

}  // namespace shankcal::sim
