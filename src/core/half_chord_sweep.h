// The grid sweep's inner loop (internal): a window's steps as half chords, so that its
// STL at many angles costs one arcsine per step and angle (stl.h has the geometry).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal {

// Per-step quantities that make a sweep over theta cheap: with v = sin(phi/2) n, the arc is
// 2 asin(|v x u|) = 2 asin(sqrt(|v|^2 - (v.u)^2)).
struct StepHalfChord {
  double vx, vz;   // the components of v that u(theta) sees
  double v_norm2;  // |v|^2
};
StepHalfChord MakeStepHalfChord(const Eigen::Vector3d& rate_rad_s, double dt_s);
// 2 asin(sqrt(half_chord2)): the arc of a step from its squared half chord.
double ArcFromHalfChordRad(double half_chord2);
double StepArcRad(const StepHalfChord& step, double sin_theta, double cos_theta);

// One window's steps as half chords, laid out for sweeping theta: STL at one angle is the
// sum of the step arcs, taken four steps at a time (lane k % 4, lanes added as
// (0 + 1) + (2 + 3)). The sums are the same bit for bit with or without SIMD (AVX-512,
// AVX or SSE2, chosen at run time), so a grid result does not depend on the CPU it ran on.
class HalfChordSweep {
 public:
  // Takes the steps of `window`, the bias removed from each rate.
  void Assign(const Recording& recording, const Window& window,
              const Eigen::Vector3d& bias_rad_s = Eigen::Vector3d::Zero());

  // STL, rad, at the angle whose sine and cosine these are.
  double StlRad(double sin_theta, double cos_theta) const;
  // STL at two angles, stl_rad[a] = StlRad(sin_theta[a], cos_theta[a]) bit for bit; with
  // AVX-512, one pass over the steps takes both (half the time of two StlRad calls).
  void StlRadPair(const double sin_theta[2], const double cos_theta[2], double stl_rad[2]) const;

  std::size_t step_count() const { return step_count_; }
  // A bound on |d STL / d theta|, rad per rad: each half chord changes no faster than
  // rho = |(vx, vz)|, and d asin(x) / dx = 1 / sqrt(1 - x^2), so each arc no faster than
  // 2 rho / sqrt(1 - |v|^2).
  double slope_bound() const { return slope_bound_; }

 private:
  // Padded with zero steps (arc exactly 0) to a whole number of lanes.
  std::vector<double> vx_, vz_, v_norm2_;
  std::size_t step_count_ = 0;
  double slope_bound_ = 0.0;
  // Every |v|^2 within the arcsine series' range: the whole window takes the SIMD path.
  bool series_exact_ = true;
};

}  // namespace shankcal
