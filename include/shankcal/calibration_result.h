// What the whole-day calibration returns: the calibration model, and per-window
// estimates, counts, the grid cross-check and the solver's report (README, "OUT.json",
// "OFF.csv").
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "shankcal/calibration_model.h"

namespace shankcal {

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
  double covariance_inflation = 1.0;  // for serially correlated window errors in a bout
  double bout_sigma_deg = 0.0;        // a walking bout's own offset about theta(t), 1-sigma
};

// The band's tilt about the sensor's x (leg_frame.h), always reported: a flexion axis
// with a y part shows a band that sits tilted.
struct TiltReport {
  bool estimated = false;  // jointly with the offset (--estimate-tilt), and applied
  // The recording-wide tilt, deg: the joint estimate when estimated, else the one that
  // minimises the used windows' weighted bounds at the calibrated offset and bias.
  double tilt_deg = 0.0;
  // Each used window's own best tilt at the calibrated offset, over the windows whose
  // offset is within 60 degrees of the lateral side (|theta| <= 60: a tilt about x moves
  // an axis along x little): median and median absolute deviation, deg, and the count.
  double window_median_deg = 0.0;
  double window_mad_deg = 0.0;
  std::size_t windows = 0;
};

// A calibration with what the fit saw on the way: per-window estimates, counts, the
// grid cross-check and the solver's report.
struct CalibrationResult : Calibration {
  Eigen::Vector3d bias_mean_rad_s = Eigen::Vector3d::Zero();
  // 1-sigma of bias_mean_rad_s per axis, and what decided each axis: "rest" (there are
  // rest windows; they alone decide), "quiet" (no rest: the quiet pauses, 3 s or more of
  // standing or sitting with sway, decide; quiet_windows of them) or "prior" (neither:
  // the zero-mean prior).
  // The STL never does: gait biases it (src/calibration/bias_estimate.h).
  Eigen::Vector3d bias_sigma_rad_s = Eigen::Vector3d::Zero();
  std::array<std::string, 3> bias_source = {"prior", "prior", "prior"};

  std::vector<WindowEstimate> windows;
  std::size_t rest_windows = 0, informative_windows = 0, used_windows = 0;
  std::size_t quiet_windows = 0, quiet_pauses = 0;  // when the bias came from quiet pauses
  std::size_t saturated_windows = 0;
  std::size_t gap_count = 0;

  // The drift of the offset's random walk, deg/h: one rate for the recording, estimated
  // with the spline (CalibrationOptions::estimate_offset_drift; else 0). The spline holds
  // it already: it is reported, not applied again.
  double offset_drift_deg_per_h = 0.0;

  CrossCheck cross_check;
  SolverReport solver;
  TiltReport tilt;
};

// Where the bias came from, in words, for messages: "from 12 rest windows", "from the
// zero-mean prior: the recording has no rest windows", or per axis when they differ.
std::string BiasSourceText(const CalibrationResult& result);

}  // namespace shankcal
