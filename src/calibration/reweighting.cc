// One majorizer refresh (src/calibration/reweighting.h).
#include "calibration/reweighting.h"

#include <algorithm>
#include <cmath>

#include "calibration/problems/window_moments.h"
#include "core/parallel_for.h"
#include "estimators/robust_weights.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// Reweightings of the gate after which its rejections stick.
constexpr int kGateSettlingReweightings = 4;

}  // namespace

const std::vector<problems::WindowMoments>& MomentsAtCurrent(const Recording& recording,
                                                             const Segmentation& segmentation,
                                                             const ParameterLayout& layout,
                                                             const CalibrationOptions& options,
                                                             WindowMomentsAt& cache) {
  std::vector<double> parameters = layout.Flatten();
  parameters.push_back(layout.tilt_rad);  // a fixed tilt too (Flatten has it only when estimated)
  if (parameters == cache.parameters && cache.moments.size() == layout.links.size()) {
    return cache.moments;
  }
  const auto& windows = segmentation.windows;
  const auto& links = layout.links;
  const double epsilon_rad_s = options.smoothing_deg_s * kDegToRad;
  cache.moments.resize(links.size());
  ParallelForBlocks(links.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const WindowLink& link = links[i];
      cache.moments[i] = problems::ReweightedMoments(recording, windows[link.window],
                                                     layout.ThetaAt(link), layout.BiasAt(link),
                                                     epsilon_rad_s, layout.tilt_rad);
    }
  });
  cache.parameters = std::move(parameters);
  return cache.moments;
}

Reweighter::Reweighter(const Segmentation& segmentation, const CalibrationOptions& options,
                       bool consistency_gate)
    : segmentation_(segmentation), options_(options), consistency_gate_(consistency_gate) {}

void Reweighter::Reweight(const ParameterLayout& layout,
                          const std::vector<problems::WindowMoments>& moments,
                          CalibrationProblem& problem) {
  const auto& windows = segmentation_.windows;
  const auto& links = layout.links;
  const std::size_t count = links.size();
  WindowWeights& out = weights_;
  out.theta_star_rad.assign(count, 0.0);
  out.curvature.assign(count, 0.0);
  std::vector<double> deviation(count, 0.0);
  ParallelForBlocks(count, options_.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const WindowLink& link = links[i];
      const double theta = layout.ThetaAt(link);
      const problems::WindowAxisFit fit = problems::FitWindowAxis(moments[i], layout.BiasAt(link),
                                                                  layout.tilt_rad);
      deviation[i] = WrapHalfTurnRad(fit.theta_rad - theta);
      out.theta_star_rad[i] = theta + deviation[i];
      out.curvature[i] = std::max(fit.curvature, 1e-12);
    }
  });

  std::vector<double> window_t(count);
  for (std::size_t i = 0; i < count; ++i) window_t[i] = windows[links[i].window].t_center_s();

  // Reading the bound as a log-likelihood, window i's optimum has information h_i / 2 up
  // to the variance factor. (Weighting windows by a fitted power of h instead was
  // measured, and was worse: benchmarks/README.md.)
  std::vector<double> scaled_residual2(count);
  for (std::size_t i = 0; i < count; ++i) {
    scaled_residual2[i] = 0.5 * out.curvature[i] * deviation[i] * deviation[i];
  }
  out.variance_factor = VarianceFactorFromMedian(scaled_residual2);

  out.robust_weight.assign(count, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    out.robust_weight[i] = TukeyWeight(std::sqrt(scaled_residual2[i] / out.variance_factor),
                                       options_.outlier_threshold);
  }
  // Consistency: a stretch whose windows agree with each other but not with the spline
  // (stairs, whose swing axis is not the level one) is rejected as a whole. One window
  // cannot show this, since a stair window's minimum is broad.
  // The gate is a hard switch, so a window on its edge can flip in and out at every
  // reweighting and hold the knots near it in a 2-cycle (seen on 24 h days: one window of
  // 1672, a knot moving 0.011 degrees back and forth for good). Once the first
  // reweightings have settled the gate, a window it rejects stays rejected.
  if (consistency_gate_ && reweightings_done_ >= gate_start_) {
    const std::vector<double> local = RollingMedian(
        deviation, window_t, options_.consistency_half_span_s, options_.threads);
    const double limit_rad = options_.consistency_max_deg * kDegToRad;
    const bool sticky = reweightings_done_ >= gate_start_ + kGateSettlingReweightings;
    gated_.resize(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
      const bool gate = std::abs(local[i]) > limit_rad || (sticky && gated_[i] != 0);
      gated_[i] = gate ? 1 : 0;
      if (gate) out.robust_weight[i] = 0.0;
    }
  }
  ++reweightings_done_;
  out.information.assign(count, 0.0);
  // Each window's 3 x 3 eigen-decomposition (its square root) on the workers too.
  ParallelForBlocks(count, options_.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      problems::WindowStlModel& model = problem.window_models()[i];
      model.weight = out.robust_weight[i] / out.variance_factor;
      model.scatter_root = problems::SymmetricSquareRoot(moments[i].scatter);
      model.m0 = moments[i].m0;
      model.mean_rate_rad_s = moments[i].mean_rate_rad_s;
      out.information[i] = out.robust_weight[i] * out.curvature[i] / (2.0 * out.variance_factor);
    }
  });
}

}  // namespace shankcal::internal
