// The whole-day calibration (include/shankcal/calibration.h).
//
// Objective. For the informative windows w, with theta_w = theta(t_w) and b_w = b(t_w),
//
//   J = 1/2 sum_w (rho_w / s0^2) S_w(theta_w, b_w) + rest terms + priors,
//
// S_w the window's pseudo-Huber-smoothed STL (problems/window_moments.h), rho_w a robust
// weight and s0^2 the data term's a-posteriori variance factor. S is a sum of norms, which
// Gauss-Newton handles badly (a kink at w || u, and a rank-one Hessian per window). Each
// outer iteration therefore replaces S_w by its tangent majorizer at the current estimate:
// a weighted quadratic form that only needs the window's weighted rate moments, so one
// Ceres least-squares problem (5 residuals per window) is solved per reweighting and each
// reweighting reads the samples once. With the weights fixed, every outer iteration
// decreases J (majorize-minimize), and its fixed points are the stationary points of J.
//
// Weights. Each window's bound has its own closed-form optimum theta*_w with curvature h_w.
// Under a Gaussian reading of the bound, theta*_w ~ N(theta_w, 2 s0^2 / h_w). s0^2 comes from
// the median of h_w (theta*_w - theta_w)^2 / 2, and Tukey's biweight of the standardised
// residual gives rho_w: stairs and sharp turns, whose swing axis is not the level one, are
// rejected (rho = 0) instead of dragging the spline. Scaling by s0^2 makes the data term a
// log-likelihood in theta, so the random-walk prior in deg/sqrt(h) means what it says.
//
// Tilt. With --estimate-tilt the flexion axis is u(theta, tilt) (shankcal/leg_frame.h),
// one tilt for the recording, a parameter block that every window's bound shares
// (problems/tilted_window_stl_cost.h); without it, the tilt is 0 in the solve and only
// reported at the solution (tilt_estimate.h).
//
// Leg frame. After the solve, the swing about u(theta(t), tilt) and gravity along the
// sensor's y (when the recording holds an accelerometer) decide the half turn that theta
// cannot tell (estimators/axis_detection.h, DecideLegFrame).
#include "shankcal/calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "calibration/bias_estimate.h"
#include "calibration/classified_calibration.h"
#include "calibration/offset_objective.h"
#include "calibration/piecewise_solve.h"
#include "calibration/tilt_estimate.h"
#include "calibration/problems/window_moments.h"
#include "core/parallel_for.h"
#include "estimators/axis_detection.h"
#include "estimators/cross_check.h"
#include "estimators/step_detection.h"
#include "estimators/window_classification.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"

namespace shankcal {
namespace {

using internal::ClassifyWindows;
using internal::ComputeCrossCheck;
using internal::PiecewiseSolve;
using internal::SolveInputs;
using internal::WindowClasses;

// Convergence: the largest knot change in one reweighting, deg (bias: deg/s).
constexpr double kFirstFitToleranceDeg = 1e-2;
// The first fit only proposes steps (of at least --min-step, 2.25 degrees) and warm-starts
// the final one, which converges to kFinalToleranceDeg on its own. Where stairs pull it
// (windows with broad minima, which the final fit's gate rejects), it converges slowly
// (each step 0.7-0.8 of the last). Nothing downstream needs it closer than a degree there:
// the steps are read from the windows' own optima (the fit only picks their half-turn
// branch), the final fit's gate then takes the stairs out (its first reweightings move
// those knots by up to 9 degrees whatever the first fit did), and the rest of the fit has
// converged within 0.01 deg by then. So four: on the 7-day week the first fit's largest
// knot change is still 1.2 deg (a stairs flight) after four and 0.18 deg after ten, and
// the final fit took 12 reweightings after either; the 50 synthetic days, 16 held-out
// days and 115 real-gait runs give the same steps, the same used windows and offsets
// within 0.0002 deg as with ten, in 571 reweightings instead of 631 (week 22 -> 16).
constexpr int kFirstFitMaxReweightings = 4;
constexpr double kFinalToleranceDeg = 1e-4;

// A prior whose sigma squares to zero or infinity makes no problem Ceres can solve (a
// random walk of 1e-300 deg/sqrt(h) once gave null costs and exit 0): refuse it first.
void CheckPriorsAreFinite(const CalibrationOptions& options) {
  const double offset_step_rad = options.offset_random_walk_deg_sqrt_h *
                                 std::sqrt(options.knot_spacing_s / 3600.0) * kDegToRad;
  const double bias_step_rad_s = options.bias_random_walk_deg_s_sqrt_h *
                                 std::sqrt(options.bias_knot_spacing_s / 3600.0) * kDegToRad;
  const double bias_prior_rad_s = options.bias_prior_deg_s * kDegToRad;
  for (double sigma : {offset_step_rad, bias_step_rad_s, bias_prior_rad_s}) {
    const double information = 1.0 / (sigma * sigma);
    if (!std::isfinite(information) || !(information > 0.0)) {
      throw SolverError("the priors are not finite: 1 / sigma^2 overflows double precision; "
                        "check --offset-random-walk, --bias-random-walk and --bias-prior");
    }
  }
}

internal::StepDetectionOptions StepDetection(const CalibrationOptions& options) {
  internal::StepDetectionOptions detection;
  detection.side_windows = options.step_window_count;
  detection.min_side_windows = std::min(detection.min_side_windows, options.step_window_count);
  detection.min_step_deg = options.min_step_deg;
  return detection;
}

// The informative windows' own optima, as evidence for re-seat steps in the pauses
// between them (on the half-turn branch next to the first fit). The first fit's theta* is
// the bound's optimum at that fit, which is off where the fit is: a fit pulled 25 degrees
// by fidget windows once turned a 1-degree change into a 3.6-degree step.
std::vector<internal::DetectedStep> ProposeSteps(const Recording& recording,
                                                 const Segmentation& segmentation,
                                                 const WindowClasses& classes,
                                                 const std::vector<GridWindowResult>& grid,
                                                 const PiecewiseSolve& solve,
                                                 const CalibrationOptions& options) {
  const auto& links = solve.layout().links;
  const double epsilon_rad_s = options.smoothing_deg_s * kDegToRad;
  std::vector<internal::StepEvidence> evidence(links.size());
  internal::ParallelForBlocks(links.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Window& window = segmentation.windows[links[i].window];
      const double fit_rad = solve.layout().ThetaAt(links[i]);
      const double own_rad = problems::OwnOptimumRad(
          recording, window, grid[links[i].window].grid_deg * kDegToRad,
          solve.layout().BiasAt(links[i]), epsilon_rad_s, 4, solve.layout().tilt_rad);
      evidence[i] = {window.t_start_s, window.t_end_s,
                     fit_rad + WrapHalfTurnRad(own_rad - fit_rad), fit_rad,
                     classes.features[links[i].window].spread_rad_s()};
    }
  });
  return internal::DetectSteps(evidence, StepDetection(options));
}

// Which windows may start the pieces next to new steps: those the previous solve kept
// (robust weight at least 1/2; clipped swings 60 degrees off kept 0.02), and those next to
// a step (which a fit without it may have rejected) whose grid
// minimiser is within consistency_max_deg of their side's level.
std::vector<char> TrustedWindows(const Segmentation& segmentation,
                                 const std::vector<GridWindowResult>& grid,
                                 const PiecewiseSolve& previous,
                                 const std::vector<internal::DetectedStep>& steps,
                                 const CalibrationOptions& options) {
  const auto& links = previous.layout().links;
  std::vector<char> trusted(links.size(), 0);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const double t = segmentation.windows[links[i].window].t_center_s();
    bool near_step = false;
    for (const auto& step : steps) {
      if (t < step.near_begin_s || t > step.near_end_s) continue;
      const double level_rad = t < step.t_s ? step.level_before_rad : step.level_after_rad;
      near_step |= std::abs(WrapHalfTurnRad(grid[links[i].window].grid_deg * kDegToRad -
                                            level_rad)) <= options.consistency_max_deg * kDegToRad;
    }
    trusted[i] = previous.weights().robust_weight[i] >= 0.5 || near_step ? 1 : 0;
  }
  return trusted;
}

// The refit's jump at a step, each piece evaluated at its own data edge next to the pause
// (the end of the last window before it, the start of the first after it), so that
// neither piece is extrapolated across the pause.
double EdgeStepSizeRad(const internal::Piece& before, const internal::Piece& after,
                       const internal::DetectedStep& step) {
  return after.OffsetRadAt(step.pause_end_s) - before.OffsetRadAt(step.pause_begin_s);
}

// The pieces of a solve as the result's offset segments, with the knots' covariance in
// deg^2 (none when the solve has not computed it).
std::vector<OffsetSegment> OffsetSegments(const PiecewiseSolve& solve) {
  std::vector<OffsetSegment> segments;
  for (std::size_t p = 0; p < solve.layout().pieces.size(); ++p) {
    OffsetSegment segment;
    segment.t_begin_s = solve.layout().pieces[p].t_begin_s;
    segment.t_end_s = solve.layout().pieces[p].t_end_s;
    segment.spline_rad = solve.layout().pieces[p].spline;
    if (p < solve.covariance().band_rad2.size()) {
      for (const auto& band : solve.covariance().band_rad2[p]) {
        std::array<double, 4> band_deg2{};
        for (int d = 0; d < 4; ++d) band_deg2[d] = band[d] * kRadToDeg * kRadToDeg;
        segment.knot_covariance_deg2.push_back(band_deg2);
        segment.knot_sigma_deg.push_back(std::sqrt(std::max(0.0, band_deg2[0])));
      }
    }
    segments.push_back(std::move(segment));
  }
  return segments;
}

// The sigma of the step between segments p - 1 and p: the larger of the pieces'
// covariance at their data edges next to the pause and the detection's (from the medians
// and the windows' own scatter next to the pause); the covariance alone at a short piece's
// end came out far too small (0.02 deg on 15-window pieces of a real recording).
double StepSigmaDeg(const std::vector<OffsetSegment>& segments, std::size_t p,
                    const internal::DetectedStep& detected) {
  const double sigma_before_deg = segments[p - 1].SigmaDeg(detected.pause_begin_s);
  const double sigma_after_deg = segments[p].SigmaDeg(detected.pause_end_s);
  return std::max(std::hypot(sigma_before_deg, sigma_after_deg), detected.sigma_rad * kRadToDeg);
}

}  // namespace

namespace internal {

double OffsetObjective(const Recording& recording, const Segmentation& segmentation,
                       const CalibrationResult& result, const CalibrationOptions& options) {
  const double epsilon_rad_s = options.smoothing_deg_s * kDegToRad;
  double data = 0.0;
  for (std::size_t w = 0; w < result.windows.size(); ++w) {
    const WindowEstimate& e = result.windows[w];
    if (e.objective_weight <= 0.0) continue;
    const auto moments = problems::ReweightedMoments(
        recording, segmentation.windows[w], result.OffsetDeg(e.t_center_s) * kDegToRad,
        result.BiasRadS(e.t_center_s), epsilon_rad_s, result.leg_frame.tilt_rad);
    data += 0.5 * e.objective_weight * moments.smoothed_stl_rad;
  }
  const double sigma_step_rad = options.offset_random_walk_deg_sqrt_h *
                                std::sqrt(options.knot_spacing_s / 3600.0) * kDegToRad;
  const double drift_rad_per_knot = DriftRadPerKnot(result.offset_drift_deg_per_h, options);
  const double drift_prior =
      options.offset_drift_prior_deg_per_h > 0.0
          ? 0.5 * std::pow(drift_rad_per_knot / DriftPriorRadPerKnot(options), 2)
          : 0.0;
  double prior = 0.0;
  for (const OffsetSegment& segment : result.offset) {
    const auto& knots = segment.spline_rad.knots();
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      prior += 0.5 * std::pow((knots[j + 1][0] - knots[j][0] - drift_rad_per_knot) /
                                  sigma_step_rad, 2);
    }
  }
  return data + prior + drift_prior;
}

}  // namespace internal

CalibrationResult Calibrate(const Recording& recording, const CalibrationOptions& options) {
  options.Validate();
  const Segmentation segmentation = SegmentIntoWindows(recording.t_s, options.windows);
  GridOptions grid_options;
  grid_options.threads = options.threads;
  const std::vector<GridWindowResult> grid = RunGridSearch(recording, segmentation, grid_options);
  return Calibrate(recording, segmentation, grid, options);
}

CalibrationResult Calibrate(const Recording& recording, const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationOptions& options) {
  options.Validate();
  if (grid.size() != segmentation.windows.size()) {
    throw std::invalid_argument("grid and segmentation differ in length");
  }
  return internal::CalibrateClassified(recording, segmentation, grid,
                                       ClassifyWindows(recording, segmentation, grid, options),
                                       nullptr, options);
}

namespace internal {

CalibrationResult CalibrateClassified(const Recording& recording,
                                      const Segmentation& segmentation,
                                      const std::vector<GridWindowResult>& grid,
                                      const WindowClasses& classes,
                                      const std::vector<SampleRange>* swing_blocks,
                                      const CalibrationOptions& options) {
  options.Validate();
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    throw SolverError("this Ceres build has no SuiteSparse; install libsuitesparse-dev and "
                      "a Ceres built with it (Debian's libceres-dev is)");
  }
  if (grid.size() != segmentation.windows.size()) {
    throw std::invalid_argument("grid and segmentation differ in length");
  }
  CheckPriorsAreFinite(options);
  const auto& windows = segmentation.windows;
  if (windows.empty()) {
    // Dropouts closer than half a window everywhere (or a recording shorter than that):
    // nothing to estimate the bias or the offset from, and no time for a bias spline.
    CalibrationResult result;
    result.bias_model = options.bias_model;
    result.gap_count = segmentation.gap_count;
    result.offset_observable = false;
    result.unobservable_reason =
        "the offset is unobservable: no window (no stretch of half a window without a "
        "dropout)";
    return result;
  }
  const internal::BiasEstimate bias = internal::EstimateBias(segmentation, classes, options);
  const SolveInputs inputs{recording, segmentation, grid, options, classes, bias.bias};

  CalibrationResult result;
  result.bias_model = options.bias_model;
  result.gap_count = segmentation.gap_count;
  result.rest_windows = classes.rest.size();
  result.saturated_windows = classes.saturated_count;
  result.informative_windows = classes.informative.size();
  result.bias_sigma_rad_s = bias.sigma_rad_s;
  result.bias_source = bias.source;
  result.quiet_windows = bias.quiet_windows;
  result.quiet_pauses = bias.quiet_pauses;
  result.windows.resize(windows.size());
  for (std::size_t w = 0; w < windows.size(); ++w) {
    WindowEstimate& e = result.windows[w];
    e.t_center_s = windows[w].t_center_s();
    e.role = classes.roles[w];
    if (grid[w].stl_mean_rad > 0.0) e.grid_deg = static_cast<int>(grid[w].grid_deg);
  }
  if (classes.informative.size() < static_cast<std::size_t>(options.min_informative_windows)) {
    result.offset_observable = false;
    std::ostringstream reason;
    reason << "the offset is unobservable: " << classes.informative.size()
           << " informative (walking) windows, fewer than the " << options.min_informative_windows
           << " needed";
    result.unobservable_reason = reason.str();
    return result;
  }
  result.offset_observable = true;

  // First fit: one spline, per-window weights only. Its windows show any re-seat steps.
  // It only proposes steps and warm-starts the final fit, so a loose tolerance does.
  // It holds the offset's drift at zero: with a re-seat that it does not have, a drift
  // tilts the whole spline towards the step (an injected -3 deg step in 16 minutes of NCSU
  // walking came out as -11.7 deg/h), and at a short piece by the recording's edge it bends
  // the spline towards whatever windows sit there, which the refit then starts from and
  // trusts (a stairs flight after the last pause of a clipped simulated day: a false
  // 20 deg step). The refits estimate the drift, starting from zero.
  CalibrationOptions first_fit_options = options;
  first_fit_options.offset_drift_prior_deg_per_h = 0.0;
  const SolveInputs first_fit_inputs{recording, segmentation, grid, first_fit_options, classes,
                                     bias.bias};
  auto solve = std::make_unique<PiecewiseSolve>(first_fit_inputs, std::vector<double>{}, false);
  solve->Run(nullptr, kFirstFitToleranceDeg,
             std::min(options.max_reweightings, kFirstFitMaxReweightings));
  std::vector<internal::DetectedStep> steps;
  if (options.detect_steps) {
    steps = ProposeSteps(recording, segmentation, classes, grid, *solve, options);
  }
  // Final fit: broken at the steps (the middle of each pause), with the consistency gate.
  // The medians only propose steps: one that does not stand in the refit (smaller than
  // min_step_deg between the pieces' data edges next to the pause, or within 3 of its own
  // sigmas of zero: internal::StepStands) is taken out again, and the rest refitted. Each
  // round drops at least one step, so the rounds end.
  const internal::StepDetectionOptions step_rule = StepDetection(options);
  std::vector<OffsetSegment> segments;
  while (true) {
    std::vector<double> step_times;
    for (const auto& step : steps) step_times.push_back(step.t_s);
    const SolverReport previous = solve->report;
    auto refit = std::make_unique<PiecewiseSolve>(inputs, step_times, true);
    refit->Run(solve.get(), kFinalToleranceDeg, options.max_reweightings,
               TrustedWindows(segmentation, grid, *solve, steps, options));
    solve = std::move(refit);
    solve->report.reweightings += previous.reweightings;
    solve->report.extrapolations += previous.extrapolations;
    solve->report.ceres_iterations += previous.ceres_iterations;
    solve->report.time_s += previous.time_s;
    // The steps' sigmas need the pieces' covariance at their edges.
    solve->ComputeCovariance();
    segments = OffsetSegments(*solve);
    std::vector<internal::DetectedStep> kept;
    for (std::size_t p = 1; p < segments.size(); ++p) {
      const double size_rad = EdgeStepSizeRad(solve->layout().pieces[p - 1],
                                              solve->layout().pieces[p], steps[p - 1]);
      const double sigma_rad = StepSigmaDeg(segments, p, steps[p - 1]) * kDegToRad;
      if (internal::StepStands(WrapHalfTurnRad(size_rad), sigma_rad, step_rule)) {
        kept.push_back(steps[p - 1]);
      }
    }
    if (kept.size() == steps.size()) break;
    steps = kept;
  }

  // Results.
  result.solver = solve->report;
  result.offset = std::move(segments);
  // Report theta in (-90, 90] at the start; the spline stays continuous from there.
  const double shift_rad =
      WrapHalfTurnRad(result.offset.front().spline_rad.knots()[1][0]) -
      result.offset.front().spline_rad.knots()[1][0];
  for (OffsetSegment& segment : result.offset) {
    for (auto& knot : segment.spline_rad.mutable_knots()) knot[0] += shift_rad;
  }
  // Each piece on its predecessor's half-turn branch, so that one leg frame serves them
  // all: a piece started from its own windows near +-90 degrees may have begun on the
  // other one (the steps are half-turn differences either way).
  for (std::size_t p = 1; p < result.offset.size(); ++p) {
    const internal::DetectedStep& detected = steps[p - 1];
    const double raw_rad = result.offset[p].spline_rad.EvaluateClamped(
                               SecondsToNs(detected.pause_end_s))[0] -
                           result.offset[p - 1].spline_rad.EvaluateClamped(
                               SecondsToNs(detected.pause_begin_s))[0];
    const double branch_rad = std::round((WrapHalfTurnRad(raw_rad) - raw_rad) / kPi) * kPi;
    if (branch_rad == 0.0) continue;
    for (auto& knot : result.offset[p].spline_rad.mutable_knots()) knot[0] += branch_rad;
  }
  // Each step: the refit's jump between the pieces' data edges next to the pause, with its
  // sigma (StepSigmaDeg).
  for (std::size_t p = 1; p < result.offset.size(); ++p) {
    const internal::DetectedStep& detected = steps[p - 1];
    ReseatStep step;
    step.t_s = result.offset[p].t_begin_s;
    step.size_deg = WrapHalfTurnDeg(EdgeStepSizeRad(solve->layout().pieces[p - 1],
                                                    solve->layout().pieces[p], detected) *
                                    kRadToDeg);
    step.sigma_deg = StepSigmaDeg(result.offset, p, detected);
    step.pause_begin_s = detected.pause_begin_s;
    step.pause_end_s = detected.pause_end_s;
    result.steps.push_back(step);
  }
  result.offset_drift_deg_per_h =
      internal::DriftDegPerHour(solve->layout().offset_drift_rad_per_knot, options);
  result.bias_constant_rad_s = solve->layout().bias.constant;
  result.bias_spline_rad_s = solve->layout().bias.spline;

  std::vector<double> link_weight(windows.size(), 0.0), objective_weight(windows.size(), 0.0);
  const auto& links = solve->layout().links;
  for (std::size_t i = 0; i < links.size(); ++i) {
    link_weight[links[i].window] = solve->weights().robust_weight[i];
    objective_weight[links[i].window] = solve->ObjectiveWeight(i);
  }
  Eigen::Vector3d bias_sum = Eigen::Vector3d::Zero();
  for (std::size_t w = 0; w < windows.size(); ++w) {
    WindowEstimate& e = result.windows[w];
    e.offset_deg = result.OffsetDeg(e.t_center_s);
    e.sigma_deg = result.OffsetSigmaDeg(e.t_center_s);
    e.bias_rad_s = result.BiasRadS(e.t_center_s);
    e.weight = link_weight[w];
    e.objective_weight = objective_weight[w];
    bias_sum += e.bias_rad_s;
    if (e.weight > 0.0) ++result.used_windows;
  }
  result.bias_mean_rad_s = windows.empty() ? Eigen::Vector3d::Zero().eval()
                                           : (bias_sum / static_cast<double>(windows.size())).eval();
  result.cross_check = ComputeCrossCheck(result.windows);
  // The tilt: estimated with the offset, or reported at it.
  const double joint_tilt_rad = solve->layout().tilt_rad;
  result.tilt = internal::EstimateTiltAtOffset(recording, segmentation, result, options,
                                               options.estimate_tilt ? &joint_tilt_rad : nullptr);
  const double applied_tilt_rad = options.estimate_tilt ? joint_tilt_rad : 0.0;
  // Which way is forward, and up (with the accelerometer, when the recording has it).
  result.leg_frame = internal::DecideLegFrame(
      swing_blocks != nullptr
          ? internal::SwingAboutFlexionAxis(recording, *swing_blocks, result, applied_tilt_rad)
          : internal::SwingAboutFlexionAxis(recording, result, applied_tilt_rad),
      internal::SumGravity(recording), applied_tilt_rad);
  return result;
}

}  // namespace internal

}  // namespace shankcal
