// The whole-day calibration: one Ceres problem for the drifting mounting offset theta(t)
// (a uniform cubic B-spline, broken at detected re-seat steps) and the gyro bias
// (constant, or a coarse spline), by minimising the summed z-axis STL of the recording.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/grid_search.h"
#include "shankcal/recording.h"
#include "shankcal/uniform_bspline.h"
#include "shankcal/windows.h"

namespace shankcal {

enum class BiasModel { kConstant, kSpline };

struct CalibrationOptions {
  WindowOptions windows;

  // Offset spline knot spacing, s. Default: 120 s (README, "Choosing the defaults").
  double knot_spacing_s = 120.0;
  // Random-walk smoothness prior of the offset, deg/sqrt(h). Default: 2.
  double offset_random_walk_deg_sqrt_h = 2.0;

  // Bias model. Default: a coarse spline, since a MEMS gyro's bias drifts with
  // temperature over a day (a constant is the rest-weighted mean, which misses the
  // recording's mean by 0.013 deg/s on a simulated 2 h day; the spline by 0.002).
  BiasModel bias_model = BiasModel::kSpline;
  // Bias spline knot spacing, s (kSpline only). Default: 3600 s.
  double bias_knot_spacing_s = 3600.0;
  // Random-walk prior of the bias spline, deg/s per sqrt(h). Default: 0.05.
  double bias_random_walk_deg_s_sqrt_h = 0.05;
  // Zero-mean prior on the bias, deg/s. It decides the bias component along the flexion
  // axis (which STL cannot see) only when the recording has no rest. Default: 1.
  double bias_prior_deg_s = 1.0;

  // Pseudo-Huber scale of the smoothed STL, deg/s: |w x u| is replaced by
  // sqrt(|w x u|^2 + eps^2) - eps. Default: 1 (a few times a MEMS gyro's noise).
  double smoothing_deg_s = 1.0;

  // A window is rest when its rate spread is below this, deg/s, and its mean rate below
  // rest_mean_max_deg_s. Defaults: 2 and 5.
  double rest_spread_max_deg_s = 2.0;
  double rest_mean_max_deg_s = 5.0;
  // A non-rest window informs the offset when the grid's single-axis score
  // 1 - STL_min / STL_mean reaches this, and its mean STL this many degrees. Defaults:
  // 0.3 and 20.
  double min_single_axis_score = 0.3;
  double min_motion_deg = 20.0;

  // Tukey's biweight threshold on the standardised window residual. Default: 4.685.
  double outlier_threshold = 4.685;

  // A stretch of +-consistency_half_span_s whose windows' median disagrees with the
  // spline by more than consistency_max_deg is rejected. Defaults: 10 s, 3 deg.
  double consistency_half_span_s = 10.0;
  double consistency_max_deg = 3.0;

  // Re-seat step detection: the smallest step, deg (default 2.5), judged on medians of
  // this many informative windows on each side (default 120).
  bool detect_steps = true;
  double min_step_deg = 2.5;
  int step_window_count = 120;

  // Fewest informative windows for the offset to count as observable. Default: 20.
  int min_informative_windows = 20;

  int max_reweightings = 30;  // outer (majorize-minimize) iterations. Default: 30.
  int threads = 2;            // result does not depend on it
  bool compute_covariance = true;
  bool verbose = false;       // print Ceres' per-iteration log

  void Validate() const;  // throws UsageError naming the option
};

// kSaturated: the gyro clipped in the window, which is left out of the fit.
enum class WindowRole { kRest, kInformative, kUninformative, kSaturated };
const char* WindowRoleLabel(WindowRole role);

struct WindowEstimate {
  double t_center_s = 0.0;
  double offset_deg = 0.0;   // the spline, unwrapped (continuous through +-90)
  double sigma_deg = 0.0;    // 1-sigma of the spline at this time
  std::optional<int> grid_deg;  // the window's own 1-degree grid minimiser
  double weight = 0.0;       // robust weight in the fit, 0 = rejected
  double objective_weight = 0.0;  // lambda_w: the window's smoothed STL's weight in J
  WindowRole role = WindowRole::kUninformative;
  bool used() const { return weight > 0.0; }
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
};

// One unbroken piece of the offset spline (pieces meet at re-seat steps).
struct OffsetSegment {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  UniformCubicBSpline<1> spline_rad;
  std::vector<double> knot_sigma_deg;  // empty without covariance
  // knot_covariance_deg2[j][d] = cov(knot j, knot j + d), d = 0..3: all that a time's
  // variance needs, since four consecutive knots blend into it.
  std::vector<std::array<double, 4>> knot_covariance_deg2;
  double SigmaDeg(double t_s) const;  // 0 without covariance
};

struct ReseatStep {
  double t_s = 0.0;        // where the offset jumps
  double size_deg = 0.0;   // after minus before
};

struct CrossCheck {
  double within_5deg_fraction = 0.0;  // informative windows whose grid is within 5 deg
  double median_difference_deg = 0.0; // grid minus spline, over informative windows
  struct Span { double t_begin_s, t_end_s, median_difference_deg; };
  std::vector<Span> disagreeing_spans;  // runs of >= 30 s where they differ by > 5 deg
  bool systematic_disagreement = false;
  std::string warning;
};

struct SolverReport {
  int reweightings = 0;
  int extrapolations = 0;  // accepted jumps along the reweighting steps
  int ceres_iterations = 0;
  double initial_cost = 0.0;  // the smoothed objective at the grid initialisation
  double final_cost = 0.0;    // ... and at the solution (same weights)
  std::string termination;
  bool converged = false;
  double time_s = 0.0;
  double variance_factor = 0.0;       // a-posteriori, of the data term
  double covariance_inflation = 1.0;  // for serially correlated window errors
};

struct CalibrationResult {
  bool offset_observable = false;
  std::string unobservable_reason;

  std::vector<OffsetSegment> offset;
  std::vector<ReseatStep> steps;
  BiasModel bias_model = BiasModel::kConstant;
  UniformCubicBSpline<3> bias_spline_rad_s;  // kSpline: the bias; kConstant: unused
  Eigen::Vector3d bias_constant_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_mean_rad_s = Eigen::Vector3d::Zero();
  bool bias_axis_from_rest = false;  // false: the along-axis bias comes from the prior

  std::vector<WindowEstimate> windows;
  std::size_t rest_windows = 0, informative_windows = 0, used_windows = 0;
  std::size_t saturated_windows = 0;
  std::size_t gap_count = 0;

  CrossCheck cross_check;
  SolverReport solver;

  double OffsetDeg(double t_s) const;    // clamped to the recording's span
  double OffsetSigmaDeg(double t_s) const;
  const OffsetSegment* SegmentAt(double t_s) const;
  Eigen::Vector3d BiasRadS(double t_s) const;
};

// Runs the grid, then the calibration. Does not throw for an unobservable offset: the
// result says so. Throws SolverError when the solver fails.
CalibrationResult Calibrate(const Recording& recording, const CalibrationOptions& options);

// The same from a grid already computed on `segmentation` (bias zero, 1-degree step).
CalibrationResult Calibrate(const Recording& recording, const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationOptions& options);

// The offset part of the objective J at `result`'s spline, with the weights of its last
// reweighting: 1/2 sum_w lambda_w S_w(theta(t_w), b(t_w)) plus the offset random-walk
// prior. For checking that a solution is stationary; `result` may be edited first.
double OffsetObjective(const Recording& recording, const Segmentation& segmentation,
                       const CalibrationResult& result, const CalibrationOptions& options);

// Wraps an angle difference into (-90, 90] degrees (theta is defined modulo 180).
double WrapHalfTurnDeg(double angle_deg);

}  // namespace shankcal
