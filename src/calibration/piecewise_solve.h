// One majorize-minimize solve with the offset broken at given step times (internal):
// lay out the parameters, start them, build the problem, then alternate a reweighting and
// a Ceres solve until no knot moves by more than the tolerance, jumping along steady steps
// (a guarded geometric-series extrapolation). Ceres' pose_graph_3d splits its driver into
// Build, Solve and IsSolutionUsable the same way: each part is its own file here. The
// covariance is a step of its own (ComputeCovariance), taken on the final solve only.
#pragma once

#include <memory>
#include <vector>

#include "calibration/calibration_problem.h"
#include "calibration/covariance.h"
#include "calibration/parameter_layout.h"
#include "calibration/reweighting.h"
#include "estimators/window_classification.h"
#include "shankcal/calibration_options.h"
#include "shankcal/calibration_result.h"
#include "shankcal/grid_result.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

// What every solve of one calibration shares.
struct SolveInputs {
  const Recording& recording;
  const Segmentation& segmentation;
  const std::vector<GridWindowResult>& grid;
  const CalibrationOptions& options;
  const WindowClasses& classes;
  const BiasState& bias;  // estimated before the offset (bias_estimate.h), held fixed
};

class PiecewiseSolve {
 public:
  PiecewiseSolve(const SolveInputs& inputs, std::vector<double> step_times_s, bool consistency_gate);

  // Starts from the grid, or from `warm_start` (its knots as they are when it has the
  // same pieces, else its offset at each knot's time). Stops when no knot moves by more
  // than tolerance_deg (bias: deg/s) in a reweighting, after at most max_reweightings.
  // Throws SolverError when a Ceres solve fails or the solution is not finite.
  // `trusted`: one flag per informative window, which windows may start a piece that
  // warm_start does not have (ParameterLayout::InitialiseFrom); empty: all.
  void Run(const PiecewiseSolve* warm_start, double tolerance_deg, int max_reweightings,
           const std::vector<char>& trusted = {});
  // The knots' covariance at Run's solution and final weights (when
  // options.compute_covariance), with its report fields. The refits need it (their steps'
  // sigmas decide which steps stay); the first fit does not.
  void ComputeCovariance();

  const ParameterLayout& layout() const { return *layout_; }
  const std::vector<double>& step_times_s() const { return step_times_s_; }
  const WindowWeights& weights() const { return reweighter_.weights(); }
  // The objective weight of window i (rho_i / s0^2) in the last reweighting.
  double ObjectiveWeight(std::size_t i) const { return problem_->window_models()[i].weight; }
  const KnotCovariance& covariance() const { return covariance_; }
  SolverReport report;

 private:
  // J at the current parameters with the current weights (the smoothed STL itself, not
  // its bound), so that costs at different parameters compare.
  double Objective();
  // The same from each window's smoothed STL at the current parameters.
  double ObjectiveFrom(const std::vector<double>& smoothed_stl_rad);
  const std::vector<problems::WindowMoments>& Moments();

  const SolveInputs& inputs_;
  std::vector<double> step_times_s_;
  Reweighter reweighter_;
  // The layout owns the knots the problem points at: built first, destroyed last.
  std::unique_ptr<ParameterLayout> layout_;
  std::unique_ptr<CalibrationProblem> problem_;
  // The moments at the last parameters they were needed at: a reweighting after an
  // objective evaluation there (and the final objective after the final reweighting)
  // reads them instead of another pass over the samples.
  WindowMomentsAt moments_;
  KnotCovariance covariance_;
};

}  // namespace shankcal::internal
