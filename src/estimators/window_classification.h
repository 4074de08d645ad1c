// Which windows inform what (internal to the estimators and the calibration): rest windows
// measure the bias, informative (single-axis swinging) windows the offset, saturated ones
// are left out, and the rest is ignored (README, "OFF.csv": role).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct WindowFeature {
  Eigen::Vector3d mean_rate_rad_s = Eigen::Vector3d::Zero();  // dt-weighted
  // The rms deviation of each axis' rate about its mean over the window, rad/s.
  Eigen::Vector3d axis_spread_rad_s = Eigen::Vector3d::Zero();
  // The same of the rate vector, |g - mean|: the per-axis spreads' norm.
  double spread_rad_s() const { return axis_spread_rad_s.norm(); }
  // The window's integration steps (Window::step_count), for what weighs a rest window
  // without reading its samples again.
  std::size_t steps = 0;
};

WindowFeature ComputeWindowFeature(const Recording& recording, const Window& window);

// A clipped gyro repeats its rail value: a window holding a run of at least 3 identical
// samples within 1 % of an axis's largest magnitude, when that is a plausible rail (at
// least 4 rad/s, below any body-worn gyro's range, never a quiet sensor's quantisation).
// The same windows for any thread count.
std::vector<bool> FindSaturatedWindows(const Recording& recording,
                                       const Segmentation& segmentation, int threads = 1);

// FindSaturatedWindows for rates that arrive one sample at a time, in order (`calibrate
// --low-memory`, which never holds them all): the same windows.
class SaturationStream {
 public:
  void Add(const Eigen::Vector3f& rate_rad_s);  // the next sample's rate, as stored
  // After the last sample: one flag per window of `segmentation` (of these samples).
  std::vector<bool> SaturatedWindows(const Segmentation& segmentation);

 private:
  struct Run {
    std::size_t begin, end;  // samples [begin, end)
    double magnitude_rad_s;
    int axis;
  };
  void CloseRun(int axis);

  std::size_t samples_ = 0;
  double rail_rad_s_[3] = {0.0, 0.0, 0.0};  // each axis' largest magnitude so far
  float run_value_[3] = {0.0f, 0.0f, 0.0f};
  std::size_t run_begin_[3] = {0, 0, 0};
  // Runs long enough and large enough to be at a plausible rail; which are at the rail
  // is known after the last sample.
  std::vector<Run> candidates_;
};

// A window swings like the recording's walking when its rate spread
// (WindowFeature::spread_rad_s()) is at least this fraction of the median over the
// informative windows. Seated fidgeting gives informative windows too, whose optima agree
// with each other up to 90 degrees off the axis, at about a quarter of walking's swing:
// over the 50 synthetic days of benchmarks/README.md ("Re-seat steps on the synthetic
// days") fidget runs swing at 0.19-0.33 of their day's median; over the 18 shared real
// recordings every walking run at 0.40 or more (NCSU s002_04's slow walking; the others
// 0.58 or more). The margin to real walking is thin: a slower stroll is not walking here.
inline constexpr double kWalkingSwingFraction = 0.35;

struct WindowClasses {
  std::vector<WindowRole> roles;          // one per window
  std::vector<WindowFeature> features;    // one per window
  std::vector<std::size_t> informative;   // window indices, in time order
  std::vector<std::size_t> rest;          // window indices, in time order
  std::size_t saturated_count = 0;
  // Per-axis white noise of the gyro, rad/s, from the rest windows' spreads
  // (PerAxisNoiseRadS).
  double rest_noise_rad_s = 0.0;
};

// Rest: spread below rest_spread_max_deg_s, each axis' below rest_axis_spread_max_deg_s
// and mean rate below rest_mean_max_deg_s (by spread, not magnitude: a bias shifts the
// magnitude, DESIGN.md). Informative: the grid's
// single-axis score at least min_single_axis_score and its mean STL at least
// min_motion_deg.
WindowClasses ClassifyWindows(const Recording& recording, const Segmentation& segmentation,
                              const std::vector<GridWindowResult>& grid,
                              const CalibrationOptions& options);

// ClassifyWindows' last step: the roles from each window's feature, saturation and grid
// result (one each per window).
WindowClasses ClassesFromFeatures(std::vector<WindowFeature> features,
                                  const std::vector<bool>& saturated,
                                  const std::vector<GridWindowResult>& grid,
                                  const CalibrationOptions& options);

// Whether a window with feature `f` is rest (before saturation, which comes first).
bool IsRestFeature(const WindowFeature& f, const CalibrationOptions& options);

// Whether it is quiet enough for a quiet pause (CalibrationOptions::quiet_axis_spread_max_
// deg_s): every axis below that bound and the mean rate below rest_mean_max_deg_s.
bool IsQuietFeature(const WindowFeature& f, const CalibrationOptions& options);

// The gyro's white noise per axis, rad/s, from the spreads of the windows `windows`
// (their median; the spread of |g - mean| over three axes is sqrt(3) times an axis'),
// floored at 1e-4 deg/s so that an ideal, noise-free window does not weigh infinitely.
double PerAxisNoiseRadS(const std::vector<WindowFeature>& features,
                        const std::vector<std::size_t>& windows);

// Whether a window with feature `f` and result `grid` is informative unless it is
// saturated: the windows whose samples the calibration reads again.
bool MayInform(const WindowFeature& f, const GridWindowResult& grid,
               const CalibrationOptions& options);

}  // namespace shankcal::internal
