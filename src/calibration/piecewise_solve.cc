// One majorize-minimize solve (src/calibration/piecewise_solve.h).
#include "calibration/piecewise_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>
#include <string>

#include <ceres/ceres.h>

#include "calibration/problems/window_moments.h"
#include "core/parallel_for.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"

namespace shankcal::internal {
namespace {

constexpr int kNewStepGateDelayReweightings = 2;

}  // namespace

PiecewiseSolve::PiecewiseSolve(const SolveInputs& inputs, std::vector<double> step_times_s,
                               bool consistency_gate)
    : inputs_(inputs), step_times_s_(std::move(step_times_s)),
      reweighter_(inputs.recording, inputs.segmentation, inputs.options, consistency_gate) {}

double PiecewiseSolve::Objective() {
  const auto& windows = inputs_.segmentation.windows;
  const auto& links = layout_->links;
  const double epsilon_rad_s = inputs_.options.smoothing_deg_s * kDegToRad;
  std::vector<double> data(links.size(), 0.0);
  ParallelForBlocks(links.size(), inputs_.options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const WindowLink& link = links[i];
      const auto m = problems::ReweightedMoments(inputs_.recording, windows[link.window],
                                                 layout_->ThetaAt(link), layout_->BiasAt(link),
                                                 epsilon_rad_s, layout_->tilt_rad);
      data[i] = 0.5 * problem_->window_models()[i].weight * m.smoothed_stl_rad;
    }
  });
  const double auxiliary = problem_->AuxiliaryCost();
  // Summed in index order: the same for any thread count.
  return std::accumulate(data.begin(), data.end(), 0.0) + auxiliary;
}

void PiecewiseSolve::Run(const PiecewiseSolve* warm_start, double tolerance_deg,
                         int max_reweightings, const std::vector<char>& trusted) {
  const auto start = std::chrono::steady_clock::now();
  const CalibrationOptions& options = inputs_.options;
  layout_ = std::make_unique<ParameterLayout>(inputs_.segmentation, inputs_.classes.informative,
                                              step_times_s_, options);
  if (warm_start != nullptr && warm_start->step_times_s_ == step_times_s_) {
    layout_->CopyFrom(*warm_start->layout_);
  } else if (warm_start != nullptr) {
    // New steps: let the pieces next to them reach their windows before the gate judges.
    reweighter_.StartGateAfter(kNewStepGateDelayReweightings);
    layout_->InitialiseFrom(*warm_start->layout_, inputs_.segmentation, inputs_.grid, trusted);
  } else {
    layout_->InitialiseFromGrid(inputs_.segmentation, inputs_.grid, inputs_.classes);
  }
  layout_->bias.constant = inputs_.bias.constant;
  layout_->bias.spline = inputs_.bias.spline;
  // After the knots have their storage for good: their addresses are the blocks.
  problem_ = std::make_unique<CalibrationProblem>(*layout_, options);

  // The initial parameters, to report the cost there with the final weights.
  const std::vector<double> initial = layout_->Flatten();

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver_options.num_threads = options.threads;
  solver_options.max_num_iterations = 50;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.minimizer_progress_to_stdout = options.verbose;
  solver_options.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;

  report = SolverReport{};
  ceres::Solver::Summary summary;
  std::vector<double> previous_step;
  bool extrapolated_last = false;
  for (int outer = 0; outer < max_reweightings; ++outer) {
    const std::vector<double> before = layout_->Flatten();
    reweighter_.Reweight(*layout_, *problem_);
    ceres::Solve(solver_options, &problem_->problem(), &summary);
    if (options.verbose) std::cout << summary.BriefReport() << "\n";
    ++report.reweightings;
    report.ceres_iterations += static_cast<int>(summary.iterations.size());
    report.termination = ceres::TerminationTypeToString(summary.termination_type);
    if (!summary.IsSolutionUsable()) {
      throw SolverError("the Ceres solve failed (" + report.termination + "): " + summary.message);
    }
    const std::vector<double> after = layout_->Flatten();
    std::vector<double> step(after.size());
    double max_change_rad = 0.0, step_norm2 = 0.0, previous_norm2 = 0.0;
    for (std::size_t i = 0; i < after.size(); ++i) {
      step[i] = after[i] - before[i];
      max_change_rad = std::max(max_change_rad, std::abs(step[i]));
      step_norm2 += step[i] * step[i];
      if (!previous_step.empty()) previous_norm2 += previous_step[i] * previous_step[i];
    }
    // Knots are in rad, bias in rad/s: one tolerance, in degrees and deg/s, serves both.
    if (max_change_rad < tolerance_deg * kDegToRad) {
      report.converged = true;
      break;
    }
    // Majorize-minimize converges linearly (each step about half the last on gait). When
    // two steps show a steady rate r, jump to where the geometric series would end,
    // after + step r / (1 - r), and keep the jump only if it lowers the objective.
    const double rate = previous_norm2 > 0.0 ? std::sqrt(step_norm2 / previous_norm2) : 0.0;
    if (!extrapolated_last && rate > 0.0 && rate < 0.95) {
      const double objective_after = Objective();
      std::vector<double> jumped = after;
      for (std::size_t i = 0; i < jumped.size(); ++i) jumped[i] += step[i] * rate / (1.0 - rate);
      layout_->Assign(jumped);
      if (Objective() < objective_after) {
        extrapolated_last = true;
        ++report.extrapolations;
      } else {
        layout_->Assign(after);
      }
    } else {
      extrapolated_last = false;
    }
    previous_step = std::move(step);
  }
  // The final weights, for the costs and the covariance.
  reweighter_.Reweight(*layout_, *problem_);
  report.final_cost = Objective();
  const std::vector<double> final_parameters = layout_->Flatten();
  // Ceres reports success on a problem whose scale overflows (a prior of 1e-300 deg/sqrt(h)
  // squares to infinity): refuse a result that is not a number rather than write it.
  const bool finite = std::isfinite(report.final_cost) &&
                      std::all_of(final_parameters.begin(), final_parameters.end(),
                                  [](double value) { return std::isfinite(value); });
  if (!finite) {
    throw SolverError("the solution is not finite (cost " + std::to_string(report.final_cost) +
                      "): the priors or weights overflow double precision; check "
                      "--offset-random-walk, --bias-random-walk and --bias-prior");
  }
  layout_->Assign(initial);
  report.initial_cost = Objective();
  layout_->Assign(final_parameters);
  report.variance_factor = reweighter_.weights().variance_factor;
  if (options.compute_covariance) covariance_ = ComputeKnotCovariance(*layout_, inputs_.segmentation, reweighter_.weights(), options);
  report.covariance_inflation = covariance_.autocorrelation_inflation;
  report.bout_sigma_deg = covariance_.bout_sigma_rad * kRadToDeg;
  report.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace shankcal::internal
