// The motion model: the band's orientation in the world, world_from_band(t), from the
// plan (gait_plan.h), sample time by sample time. It carries the shank's kinematics:
// the sagittal swing of the stride templates (stride_template.h) with stride-to-stride
// variability, the off-axis motion (ab/adduction, axial rotation), heel-strike shock
// and band wobble, postural sway, fidgeting, sitting and standing postures, and the
// heading of curves and turns, all blended smoothly across bout boundaries.
//
// Frames
// ------
// World frame W: y is the vertical (up); heading is a rotation about it. Leg frame L:
// x forward, y along the shank (up), z the flexion axis (pointing to the wearer's
// right, so a positive z rate swings the foot forward). Band frame B: the leg frame
// carried by the soft tissue under the band (heel-strike shock and wobble).
//
//   world_from_band(t) = R_y(heading) * Q * R_z(flexion) * Q^T * R_x(abduction)
//                        * R_y(axial) * Exp(fidget) * Exp(shock) * Exp(wobble)
//
// Q = R_y(swing tilt) is the identity on level ground and turns the stair swing axis
// away from the level one. The sensor sits in the band at the mounting offset theta
// (mounting_offset.h); simulator.cc composes the two.
//
// Why the truth offset is theta(t) itself
// ---------------------------------------
// TRUTH offset_deg is meant to be the offset that the STL criterion finds in level
// walking. The gait is designed so that this is the mounting angle: in level walking
// every off-axis motion is symmetric, in distribution, under the half-turn about the
// flexion axis, (x, y, z) -> (-x, -y, z) in L. That half-turn maps STL(theta + d) onto
// STL(theta - d), so the expected STL is even about theta and the functional swing axis
// is the mount axis. Concretely:
//  - ab/adduction and axial rotation are per-stride Fourier terms (1st and 2nd
//    harmonic of the stride) with zero-mean Gaussian cosine and sine coefficients: a
//    random phase relative to the swing, zero mean over a stride, and an equal chance
//    of either sign. There is deliberately no fixed coupling between axial rotation and
//    swing, which would tilt the functional axis by a few degrees.
//  - heel-strike shock and band wobble turn about axes drawn uniformly on the sphere.
// Each window still sees one draw of these motions, which scatters the per-window
// minimiser (src/sim/simulator_test.cc measures it); only the median sits on theta.
// Curves, turns and stairs are not level walking: their windows may read otherwise,
// stairs by about stairs_axis_tilt_deg by design.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "shankcal/simulator.h"
#include "sim/gait_plan.h"
#include "sim/random.h"
#include "sim/stride_template.h"

namespace shankcal::sim {

// Per-stride draws: stride-to-stride variability of the swing and the off-axis
// Fourier coefficients (unit normals, scaled at use). Index 0/1: harmonic 1/2.
struct StrideDraw {
  double amplitude_scale = 1.0;
  double cadence_scale = 1.0;
  std::array<double, 2> abduction_cos{}, abduction_sin{}, axial_cos{}, axial_sin{};
};

// A heel strike's transient on the band: a one-sided shock (rate jumps to its peak and
// relaxes) and a damped 10-20 Hz wobble, each about a random axis.
struct HeelStrike {
  double time_s = -1e9;
  Eigen::Vector3d shock_axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d wobble_axis = Eigen::Vector3d::UnitX();
  double shock_rate_rad_s = 0.0;
  double wobble_rate_rad_s = 0.0;
  double wobble_hz = 15.0;
  double wobble_decay_s = 0.06;
  double spike_m_s2 = 0.0;  // accelerometer spike along the shank

  static constexpr double kShockTime_s = 0.015;

  // Rotation vector of the band relative to the leg at t_s (zero before the strike and
  // from 1 s after it).
  Eigen::Vector3d RotationVector(double t_s) const;
};

// The band's motion over one scenario. Draws strides from Stream::kStride, heel strikes
// from Stream::kEvent and the sway's frequencies from Stream::kSway.
class MotionModel {
 public:
  MotionModel(const GaitScenario& s, const std::vector<BoutPlan>& plan,
              std::uint64_t seed);

  // Moves to time t_s (non-decreasing) and returns world_from_band.
  Eigen::Matrix3d Advance(double t_s);

  // The gait weight at the latest Advance: 1 while stepping, 0 at rest, between in a
  // gait start or stop.
  double gait_weight() const { return gait_; }
  // Accelerometer spike of the latest heel strike at time t_s, along the shank (m/s^2).
  double HeelStrikeSpike(double t_s) const;

 private:
  struct SwayTerm {
    double omega = 1.0, phase = 0.0;
  };

  // Postural sway about one axis: a sum of two slow sinusoids, in [-1, 1].
  double Sway(int axis, double t_s) const;
  StrideDraw DrawStride();
  void StartHeelStrike(double t_s, const MotionTargets& m);

  const GaitScenario& scenario_;
  const std::vector<BoutPlan>& plan_;
  StrideTemplate level_, stairs_up_, stairs_down_;
  Random stride_rng_, event_rng_;
  std::array<std::array<SwayTerm, 2>, 3> sway_{};
  std::array<StrideDraw, 2> stride_{};   // the current stride and the next
  std::array<HeelStrike, 2> strikes_{};  // the previous and the latest
  std::size_t bout_ = 0;
  double phase_ = 0.0, stride_index_ = 0.0;
  double cadence_now_hz_ = 0.9;
  double time_s_ = 0.0;
  bool has_time_ = false;
  double gait_ = 0.0;
};

}  // namespace shankcal::sim
