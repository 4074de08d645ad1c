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
#include "shankcal/calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include "core/parallel_for.h"
#include "calibration/problems/priors.h"
#include "calibration/problems/window_moments.h"
#include "calibration/problems/window_stl_cost.h"
#include "calibration/offset_objective.h"
#include "core/median.h"
#include "shankcal/angles.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"

namespace shankcal {
namespace {

using internal::HalfTurnMeanRad;
using internal::HalfTurnMedianRad;
using internal::Median;

// Median of a chi-square variable with one and two degrees of freedom.
constexpr double kChi2Median1 = 0.454936;

// For each i, the median of the values whose times lie within t_i +- half_span_s; `t_s`
// is sorted.
std::vector<double> RollingMedian(const std::vector<double>& values, const std::vector<double>& t_s,
                                  double half_span_s) {
  std::vector<double> medians(values.size());
  std::size_t first = 0, last = 0;
  std::vector<double> local;
  for (std::size_t i = 0; i < values.size(); ++i) {
    while (t_s[first] < t_s[i] - half_span_s) ++first;
    while (last < values.size() && t_s[last] <= t_s[i] + half_span_s) ++last;
    local.assign(values.begin() + static_cast<std::ptrdiff_t>(first),
                 values.begin() + static_cast<std::ptrdiff_t>(last));
    medians[i] = Median(local);
  }
  return medians;
}

// Convergence: the largest knot change in one reweighting, deg (bias: deg/s).
constexpr double kFirstFitToleranceDeg = 1e-2;
// The first fit only proposes steps (of at least --min-step, 2.5 degrees) and warm-starts
// the final one, which converges to kFinalToleranceDeg on its own. Where stairs pull it
// (windows with broad minima, which the final fit's gate rejects), it converges slowly
// (each step 0.8 of the last, seen on 24 h days: 24 reweightings, half of the solve); ten
// leave it within a fraction of a degree.
constexpr int kFirstFitMaxReweightings = 10;
constexpr double kFinalToleranceDeg = 1e-4;

// Reweightings after which the consistency gate's rejections stick (PiecewiseSolve::Reweight).
constexpr int kGateSettlingReweightings = 4;

// Huber threshold on a rest window's standardised misfit.
constexpr double kRestHuberThreshold = 2.0;

double TukeyWeight(double z, double threshold) {
  if (!(std::abs(z) < threshold)) return 0.0;
  const double r = z / threshold;
  return (1.0 - r * r) * (1.0 - r * r);
}

struct WindowFeature {
  Eigen::Vector3d mean_rate_rad_s = Eigen::Vector3d::Zero();
  double spread_rad_s = 0.0;  // rms deviation of |g - mean| over the window
};

WindowFeature ComputeFeature(const Recording& recording, const Window& window) {
  WindowFeature feature;
  double duration_s = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    sum += dt_s * recording.gyro_rad_s[k];
    duration_s += dt_s;
  }
  feature.mean_rate_rad_s = sum / duration_s;
  double deviation2 = 0.0;
  for (std::size_t k = window.first_step; k < window.end_step; ++k) {
    const double dt_s = recording.t_s[k + 1] - recording.t_s[k];
    deviation2 += dt_s * (recording.gyro_rad_s[k] - feature.mean_rate_rad_s).squaredNorm();
  }
  feature.spread_rad_s = std::sqrt(deviation2 / duration_s);
  return feature;
}

// A clipped gyro repeats its rail value: a run of at least kClipRunSamples identical
// samples within 1 % of the axis's largest magnitude, where that magnitude is a plausible
// rail (kMinRailRadS, below any body-worn gyro's range) and not a quiet sensor's
// quantisation.
constexpr int kClipRunSamples = 3;
constexpr double kMinRailRadS = 4.0;

std::vector<bool> FindSaturatedWindows(const Recording& recording, const Segmentation& segmentation) {
  const std::size_t n = recording.size();
  std::vector<bool> clipped(n, false);
  for (int axis = 0; axis < 3; ++axis) {
    double rail = 0.0;
    for (const auto& g : recording.gyro_rad_s) rail = std::max(rail, std::abs(g[axis]));
    if (rail < kMinRailRadS) continue;
    std::size_t run_start = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      const bool continues = k < n && recording.gyro_rad_s[k][axis] == recording.gyro_rad_s[run_start][axis];
      if (continues) continue;
      const bool at_rail = std::abs(recording.gyro_rad_s[run_start][axis]) >= 0.99 * rail;
      if (at_rail && k - run_start >= static_cast<std::size_t>(kClipRunSamples)) {
        for (std::size_t j = run_start; j < k; ++j) clipped[j] = true;
      }
      run_start = k;
    }
  }
  std::vector<bool> saturated(segmentation.windows.size(), false);
  for (std::size_t w = 0; w < segmentation.windows.size(); ++w) {
    const Window& window = segmentation.windows[w];
    for (std::size_t k = window.first_step; k < window.end_step && !saturated[w]; ++k) {
      saturated[w] = clipped[k];
    }
  }
  return saturated;
}

// How one informative window ties into the parameters.
struct WindowLink {
  std::size_t window = 0;  // index into the segmentation
  int piece = 0;
  SplineWeights theta;
  std::vector<int> bias_knots;
  std::vector<double> bias_weights;
};

// Bias: one block for a constant, or the knots of a coarse spline.
struct BiasState {
  BiasModel model = BiasModel::kConstant;
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();
  UniformCubicBSpline<3> spline;

  void Link(double t_s, std::vector<int>& knots, std::vector<double>& weights) const {
    knots.clear();
    weights.clear();
    if (model == BiasModel::kConstant) {
      knots.push_back(0);
      weights.push_back(1.0);
      return;
    }
    const SplineWeights w = spline.WeightsClamped(SecondsToNs(t_s));
    for (int i = 0; i < 4; ++i) {
      knots.push_back(w.first_knot + i);
      weights.push_back(w.weights[i]);
    }
  }
  double* Block(int knot) {
    return model == BiasModel::kConstant ? constant.data() : spline.mutable_knots()[knot].data();
  }
  Eigen::Vector3d At(const std::vector<int>& knots, const std::vector<double>& weights) const {
    if (model == BiasModel::kConstant) return constant;
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < knots.size(); ++i) b += weights[i] * spline.knots()[knots[i]];
    return b;
  }
  int BlockCount() const {
    return model == BiasModel::kConstant ? 1 : spline.knot_count();
  }
};

struct Piece {
  double t_begin_s = 0.0, t_end_s = 0.0;
  UniformCubicBSpline<1> spline;

  // The offset at t, held at the spline's ends outside its span.
  double OffsetRadAt(double t_s) const {
    return spline.EvaluateClamped(SecondsToNs(t_s))[0];
  }
};

// The piece whose span holds t; a time exactly at a step belongs to the later piece.
std::size_t PieceIndexAt(const std::vector<Piece>& pieces, double t_s) {
  std::size_t p = 0;
  while (p + 1 < pieces.size() && t_s >= pieces[p + 1].t_begin_s) ++p;
  return p;
}

// The jump between consecutive pieces, both evaluated at the step time.
double StepSizeRad(const Piece& before, const Piece& after) {
  return after.OffsetRadAt(after.t_begin_s) - before.OffsetRadAt(after.t_begin_s);
}

// Everything the solve shares.
struct Context {
  const Recording& recording;
  const Segmentation& segmentation;
  const std::vector<GridWindowResult>& grid;
  const CalibrationOptions& options;
  std::vector<WindowRole> roles;
  std::vector<std::size_t> informative;  // window indices, in time order
  std::vector<std::size_t> rest;
  std::vector<WindowFeature> features;
  double rest_noise_rad_s = 0.0;  // per-axis white noise, from rest windows
};

// One solve with the offset broken at `step_times_s`.
class PiecewiseSolve {
 public:
  // `consistency_gate`: reject stretches that disagree with the spline as a whole. Off
  // for the first fit, where an undetected re-seat step would look like one.
  PiecewiseSolve(const Context& context, std::vector<double> step_times_s, bool consistency_gate)
      : ctx_(context), step_times_s_(std::move(step_times_s)), consistency_gate_(consistency_gate) {}

  // Starts from the grid, or, when `warm_start` has the same pieces, from its solution
  // (the consistency gate only removes windows, so the first fit is close).
  // Stops when no knot moves by more than tolerance_deg (bias: deg/s) in a reweighting.
  // At most max_reweightings reweightings.
  void Run(const PiecewiseSolve* warm_start, double tolerance_deg, int max_reweightings);

  std::vector<Piece> pieces;
  BiasState bias;
  std::vector<WindowLink> links;  // parallel to ctx_.informative
  std::vector<problems::WindowStlModel> models;
  std::vector<double> window_theta_star_rad;  // each window's own optimum, unwrapped
  std::vector<double> window_curvature;
  std::vector<double> robust_weight;
  // Information of each window's own optimum about theta, rad^-2 (0 when rejected).
  std::vector<double> window_information;
  double variance_factor = 1.0;
  double autocorrelation_inflation = 1.0;
  SolverReport report;
  // Per piece, per knot j: cov(knot j, knot j + d), d = 0..3, rad^2. Empty on failure.
  std::vector<std::vector<std::array<double, 4>>> knot_covariance_rad2;

 private:
  void LayOutParameters();
  // Offset knots, then bias knots, flattened (rad, rad/s).
  std::vector<double> Parameters();
  void SetParameters(const std::vector<double>& values);
  void InitialiseFromGrid();
  // From a solve with other pieces (the first fit, for the final one): each knot takes
  // that solve's offset at its time. Near a new step the first fit is smeared over a few
  // knots, which a few reweightings mend; elsewhere it is a far better start than the
  // grid's medians (measured on 2 days: 17 final reweightings from the grid, fewer so).
  void InitialiseFrom(const PiecewiseSolve& other);
  void BuildProblem();
  void Reweight();
  double Objective();
  void ComputeCovariance();
  double ThetaAt(const WindowLink& link) const {
    return pieces[link.piece].spline.Blend(link.theta)[0];
  }

  const Context& ctx_;
  std::vector<double> step_times_s_;
  bool consistency_gate_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ceres::ResidualBlockId> auxiliary_blocks_;
  // Rest windows in time order, grouped by the bias knots they blend.
  struct RestGroup {
    std::vector<int> knots;
    std::vector<std::size_t> windows;
    std::vector<std::vector<double>> knot_weights;
  };
  std::vector<RestGroup> rest_groups_;
  std::vector<problems::RestGroupModel> rest_models_;
  double epsilon_rad_s_ = 0.0;
  // The consistency gate's decisions, and the reweightings of this run so far.
  std::vector<char> gated_;
  int reweightings_done_ = 0;
};

void PiecewiseSolve::LayOutParameters() {
  const auto& windows = ctx_.segmentation.windows;
  const double t_first = windows[ctx_.informative.front()].t_center_s();
  const double t_last = windows[ctx_.informative.back()].t_center_s();
  std::vector<double> bounds = {t_first};
  for (double t : step_times_s_) bounds.push_back(t);
  bounds.push_back(t_last);
  const auto spacing_ns = SecondsToNs(ctx_.options.knot_spacing_s);
  pieces.clear();
  for (std::size_t p = 0; p + 1 < bounds.size(); ++p) {
    Piece piece;
    piece.t_begin_s = bounds[p];
    piece.t_end_s = bounds[p + 1];
    const std::int64_t begin_ns = SecondsToNs(piece.t_begin_s);
    const int knot_count = UniformCubicBSpline<1>::KnotCountToCover(
        begin_ns, SecondsToNs(piece.t_end_s), spacing_ns);
    piece.spline = UniformCubicBSpline<1>(
        begin_ns, spacing_ns,
        std::vector<Eigen::Matrix<double, 1, 1>>(knot_count, Eigen::Matrix<double, 1, 1>::Zero()));
    pieces.push_back(std::move(piece));
  }

  bias = BiasState{};
  bias.model = ctx_.options.bias_model;
  if (bias.model == BiasModel::kSpline) {
    const double t_begin = windows.front().t_center_s();
    const double t_end = windows.back().t_center_s();
    const auto bias_spacing_ns = SecondsToNs(ctx_.options.bias_knot_spacing_s);
    const int count = UniformCubicBSpline<3>::KnotCountToCover(
        SecondsToNs(t_begin), SecondsToNs(t_end), bias_spacing_ns);
    bias.spline = UniformCubicBSpline<3>(SecondsToNs(t_begin), bias_spacing_ns,
                                         std::vector<Eigen::Vector3d>(count, Eigen::Vector3d::Zero()));
  }

  links.clear();
  for (std::size_t w : ctx_.informative) {
    WindowLink link;
    link.window = w;
    const double t = windows[w].t_center_s();
    const std::size_t p = PieceIndexAt(pieces, t);
    link.piece = static_cast<int>(p);
    const auto& spline = pieces[p].spline;
    link.theta = spline.WeightsClamped(SecondsToNs(t));
    bias.Link(t, link.bias_knots, link.bias_weights);
    links.push_back(std::move(link));
  }
}

void PiecewiseSolve::InitialiseFromGrid() {
  const auto& windows = ctx_.segmentation.windows;
  // Offset: a half-turn median of the grid minimisers near each knot, then unwrapped
  // along the knots so that the spline never jumps by 180 degrees.
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    auto& spline = pieces[p].spline;
    const double half_span_s = 1.5 * NsToSeconds(spline.spacing_ns());
    // The piece's windows, in time order (links are), with their grid angles.
    std::vector<double> t_s, angles_rad;
    for (const WindowLink& link : links) {
      if (link.piece != static_cast<int>(p)) continue;
      t_s.push_back(windows[link.window].t_center_s());
      angles_rad.push_back(ctx_.grid[link.window].grid_deg * kDegToRad);
    }
    double previous = HalfTurnMedianRad(angles_rad, HalfTurnMeanRad(angles_rad));
    // Knot times increase, so the windows within +-half_span of each form a sliding range.
    std::size_t first = 0, last = 0;
    for (int j = 0; j < spline.knot_count(); ++j) {
      const double knot_t = NsToSeconds(spline.knot_time_ns(j));
      while (first < t_s.size() && t_s[first] < knot_t - half_span_s) ++first;
      last = std::max(last, first);
      while (last < t_s.size() && t_s[last] <= knot_t + half_span_s) ++last;
      if (last > first) {
        previous = HalfTurnMedianRad(
            std::vector<double>(angles_rad.begin() + static_cast<std::ptrdiff_t>(first),
                                angles_rad.begin() + static_cast<std::ptrdiff_t>(last)),
            previous);
      }
      spline.mutable_knots()[j][0] = previous;
    }
  }
  // Bias: the mean rate of the rest windows, or zero.
  Eigen::Vector3d rest_mean = Eigen::Vector3d::Zero();
  if (!ctx_.rest.empty()) {
    std::vector<double> x, y, z;
    for (std::size_t w : ctx_.rest) {
      x.push_back(ctx_.features[w].mean_rate_rad_s.x());
      y.push_back(ctx_.features[w].mean_rate_rad_s.y());
      z.push_back(ctx_.features[w].mean_rate_rad_s.z());
    }
    rest_mean = Eigen::Vector3d(Median(x), Median(y), Median(z));
  }
  bias.constant = rest_mean;
  for (auto& knot : bias.spline.mutable_knots()) knot = rest_mean;
}

void PiecewiseSolve::InitialiseFrom(const PiecewiseSolve& other) {
  for (Piece& piece : pieces) {
    auto& spline = piece.spline;
    for (int j = 0; j < spline.knot_count(); ++j) {
      const double knot_t = std::clamp(NsToSeconds(spline.knot_time_ns(j)), piece.t_begin_s,
                                       piece.t_end_s);
      const Piece& source = other.pieces[PieceIndexAt(other.pieces, knot_t)];
      spline.mutable_knots()[j][0] = source.OffsetRadAt(knot_t);
    }
  }
  bias.constant = other.bias.constant;
  bias.spline = other.bias.spline;
}

void PiecewiseSolve::BuildProblem() {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  auxiliary_blocks_.clear();
  const auto& windows = ctx_.segmentation.windows;

  models.assign(links.size(), problems::WindowStlModel{});
  window_information.assign(links.size(), 0.0);
  robust_weight.clear();
  // Consecutive windows on the same offset knots and bias blocks share one residual block.
  auto blocks_of = [&](const WindowLink& link) {
    std::vector<double*> blocks;
    auto& knots = pieces[link.piece].spline.mutable_knots();
    for (int k = 0; k < 4; ++k) blocks.push_back(knots[link.theta.first_knot + k].data());
    for (int knot : link.bias_knots) blocks.push_back(bias.Block(knot));
    return blocks;
  };
  std::vector<std::unique_ptr<problems::WindowStlCost>> group;
  std::vector<double*> group_blocks;
  auto flush = [&]() {
    if (group.empty()) return;
    problem_->AddResidualBlock(new problems::WindowGroupStlCost(std::move(group)), nullptr,
                               group_blocks);
    group.clear();
  };
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::vector<double*> blocks = blocks_of(links[i]);
    if (blocks != group_blocks) flush();
    group_blocks = blocks;
    group.push_back(std::make_unique<problems::WindowStlCost>(&models[i], links[i].theta.weights,
                                                              links[i].bias_weights));
  }
  flush();

  // Rest windows measure the bias, summed per set of bias knots (problems/priors.h).
  rest_groups_.clear();
  for (std::size_t w : ctx_.rest) {
    RestGroup window_group;
    std::vector<double> weights;
    bias.Link(windows[w].t_center_s(), window_group.knots, weights);
    if (rest_groups_.empty() || rest_groups_.back().knots != window_group.knots) {
      rest_groups_.push_back(std::move(window_group));
    }
    rest_groups_.back().windows.push_back(w);
    rest_groups_.back().knot_weights.push_back(std::move(weights));
  }
  rest_models_.assign(rest_groups_.size(), problems::RestGroupModel{});
  for (std::size_t g = 0; g < rest_groups_.size(); ++g) {
    std::vector<double*> blocks;
    for (int knot : rest_groups_[g].knots) blocks.push_back(bias.Block(knot));
    auxiliary_blocks_.push_back(problem_->AddResidualBlock(
        new problems::RestGroupBiasCost(&rest_models_[g], static_cast<int>(blocks.size())),
        nullptr, blocks));
  }

  // Offset smoothness: a random walk between consecutive knots of each piece.
  const double spacing_h = ctx_.options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      ctx_.options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  for (Piece& piece : pieces) {
    auto& knots = piece.spline.mutable_knots();
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      auxiliary_blocks_.push_back(problem_->AddResidualBlock(
          new problems::RandomWalkPrior<1>(sigma_step_rad), nullptr, knots[j].data(),
          knots[j + 1].data()));
    }
  }

  const double bias_prior_rad_s = ctx_.options.bias_prior_deg_s * kDegToRad;
  for (int j = 0; j < bias.BlockCount(); ++j) {
    auxiliary_blocks_.push_back(problem_->AddResidualBlock(
        new problems::ZeroMeanPrior<3>(bias_prior_rad_s), nullptr, bias.Block(j)));
  }
  if (bias.model == BiasModel::kSpline) {
    const double bias_spacing_h = ctx_.options.bias_knot_spacing_s / 3600.0;
    const double sigma_bias_step = ctx_.options.bias_random_walk_deg_s_sqrt_h *
                                   std::sqrt(bias_spacing_h) * kDegToRad;
    for (int j = 0; j + 1 < bias.BlockCount(); ++j) {
      auxiliary_blocks_.push_back(problem_->AddResidualBlock(
          new problems::RandomWalkPrior<3>(sigma_bias_step), nullptr, bias.Block(j),
          bias.Block(j + 1)));
    }
  }
}

// Majorizer refresh: one pass over the informative windows' samples, then the weights.
void PiecewiseSolve::Reweight() {
  const auto& windows = ctx_.segmentation.windows;
  const std::size_t count = links.size();
  std::vector<problems::WindowMoments> moments(count);
  window_theta_star_rad.assign(count, 0.0);
  window_curvature.assign(count, 0.0);
  std::vector<double> deviation(count, 0.0);
  internal::ParallelForBlocks(count, ctx_.options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const WindowLink& link = links[i];
      const double theta = ThetaAt(link);
      const Eigen::Vector3d b = bias.At(link.bias_knots, link.bias_weights);
      moments[i] = problems::ReweightedMoments(ctx_.recording, windows[link.window], theta, b,
                                               epsilon_rad_s_);
      const problems::WindowAxisFit fit = problems::FitWindowAxis(moments[i], b);
      deviation[i] = WrapHalfTurnRad(fit.theta_rad - theta);
      window_theta_star_rad[i] = theta + deviation[i];
      window_curvature[i] = std::max(fit.curvature, 1e-12);
    }
  });

  std::vector<double> window_t(count);
  for (std::size_t i = 0; i < count; ++i) window_t[i] = windows[links[i].window].t_center_s();

  // Reading the bound as a log-likelihood, window i's optimum has information h_i / 2 up
  // to the variance factor. (Weighting windows by a fitted power of h instead was
  // measured, and was worse: benchmarks/README.md.)
  std::vector<double> scaled_residual2(count);
  for (std::size_t i = 0; i < count; ++i) {
    scaled_residual2[i] = 0.5 * window_curvature[i] * deviation[i] * deviation[i];
  }
  variance_factor = std::max(Median(scaled_residual2) / kChi2Median1, 1e-300);

  robust_weight.assign(count, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    robust_weight[i] = TukeyWeight(std::sqrt(scaled_residual2[i] / variance_factor),
                                   ctx_.options.outlier_threshold);
  }
  // Consistency: a stretch whose windows agree with each other but not with the spline
  // (stairs, whose swing axis is not the level one) is rejected as a whole. One window
  // cannot show this, since a stair window's minimum is broad.
  // The gate is a hard switch, so a window on its edge can flip in and out at every
  // reweighting and hold the knots near it in a 2-cycle (seen on 24 h days: one window of
  // 1672, a knot moving 0.011 degrees back and forth for good). Once the first
  // reweightings have settled the gate, a window it rejects stays rejected.
  if (consistency_gate_) {
    const std::vector<double> local = RollingMedian(deviation, window_t,
                                                    ctx_.options.consistency_half_span_s);
    const double limit_rad = ctx_.options.consistency_max_deg * kDegToRad;
    const bool sticky = reweightings_done_ >= kGateSettlingReweightings;
    gated_.resize(count, 0);
    for (std::size_t i = 0; i < count; ++i) {
      const bool gate = std::abs(local[i]) > limit_rad || (sticky && gated_[i] != 0);
      gated_[i] = gate ? 1 : 0;
      if (gate) robust_weight[i] = 0.0;
    }
  }
  ++reweightings_done_;
  // Rest windows: Huber weights (threshold 2 sigma) on their mean rate's misfit, so that a
  // misread rest window does not pull hard, then the summed models.
  for (std::size_t g = 0; g < rest_groups_.size(); ++g) {
    const RestGroup& group = rest_groups_[g];
    problems::RestGroupAccumulator accumulator(static_cast<int>(group.knots.size()));
    for (std::size_t r = 0; r < group.windows.size(); ++r) {
      const std::size_t w = group.windows[r];
      const double information = static_cast<double>(windows[w].step_count()) /
                                 (ctx_.rest_noise_rad_s * ctx_.rest_noise_rad_s);
      const Eigen::Vector3d misfit =
          ctx_.features[w].mean_rate_rad_s - bias.At(group.knots, group.knot_weights[r]);
      const double z = misfit.norm() * std::sqrt(information);
      const double huber = z <= kRestHuberThreshold ? 1.0 : kRestHuberThreshold / z;
      accumulator.Add(ctx_.features[w].mean_rate_rad_s, huber * information, group.knot_weights[r]);
    }
    rest_models_[g] = accumulator.Model();
  }
  for (std::size_t i = 0; i < count; ++i) {
    problems::WindowStlModel& model = models[i];
    model.weight = robust_weight[i] / variance_factor;
    model.scatter_root = problems::SymmetricSquareRoot(moments[i].scatter);
    model.m0 = moments[i].m0;
    model.mean_rate_rad_s = moments[i].mean_rate_rad_s;
    window_information[i] = robust_weight[i] * window_curvature[i] / (2.0 * variance_factor);
  }
}

// J at the current parameters with the current weights (the smoothed STL itself, not its
// bound), so that costs at different parameters compare.
double PiecewiseSolve::Objective() {
  const auto& windows = ctx_.segmentation.windows;
  std::vector<double> data(links.size(), 0.0);
  internal::ParallelForBlocks(links.size(), ctx_.options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const WindowLink& link = links[i];
      const auto m = problems::ReweightedMoments(
          ctx_.recording, windows[link.window], ThetaAt(link),
          bias.At(link.bias_knots, link.bias_weights), epsilon_rad_s_);
      data[i] = 0.5 * models[i].weight * m.smoothed_stl_rad;
    }
  });
  double auxiliary = 0.0;
  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.residual_blocks = auxiliary_blocks_;
  evaluate_options.apply_loss_function = true;
  problem_->Evaluate(evaluate_options, &auxiliary, nullptr, nullptr, nullptr);
  // Summed in index order: the same for any thread count.
  return std::accumulate(data.begin(), data.end(), 0.0) + auxiliary;
}

std::vector<double> PiecewiseSolve::Parameters() {
  std::vector<double> values;
  for (const Piece& piece : pieces) {
    for (const auto& knot : piece.spline.knots()) values.push_back(knot[0]);
  }
  for (int j = 0; j < bias.BlockCount(); ++j) {
    const double* block = bias.Block(j);
    values.insert(values.end(), block, block + 3);
  }
  return values;
}

void PiecewiseSolve::SetParameters(const std::vector<double>& values) {
  std::size_t i = 0;
  for (Piece& piece : pieces) {
    for (auto& knot : piece.spline.mutable_knots()) knot[0] = values[i++];
  }
  for (int j = 0; j < bias.BlockCount(); ++j) {
    double* block = bias.Block(j);
    for (int d = 0; d < 3; ++d) block[d] = values[i++];
  }
}

void PiecewiseSolve::Run(const PiecewiseSolve* warm_start, double tolerance_deg,
                         int max_reweightings) {
  const auto start = std::chrono::steady_clock::now();
  epsilon_rad_s_ = ctx_.options.smoothing_deg_s * kDegToRad;
  LayOutParameters();
  if (warm_start != nullptr && warm_start->step_times_s_ == step_times_s_) {
    for (std::size_t p = 0; p < pieces.size(); ++p) pieces[p].spline = warm_start->pieces[p].spline;
    bias.constant = warm_start->bias.constant;
    bias.spline = warm_start->bias.spline;
  } else if (warm_start != nullptr) {
    InitialiseFrom(*warm_start);
  } else {
    InitialiseFromGrid();
  }
  BuildProblem();

  // The initial parameters, to report the cost there with the final weights.
  const std::vector<double> initial = Parameters();

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver_options.num_threads = ctx_.options.threads;
  solver_options.max_num_iterations = 50;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.minimizer_progress_to_stdout = ctx_.options.verbose;
  solver_options.logging_type = ctx_.options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;

  report = SolverReport{};
  ceres::Solver::Summary summary;
  std::vector<double> previous_step;
  bool extrapolated_last = false;
  for (int outer = 0; outer < max_reweightings; ++outer) {
    const std::vector<double> before = Parameters();
    Reweight();
    ceres::Solve(solver_options, problem_.get(), &summary);
    if (ctx_.options.verbose) std::cout << summary.BriefReport() << "\n";
    ++report.reweightings;
    report.ceres_iterations += static_cast<int>(summary.iterations.size());
    report.termination = ceres::TerminationTypeToString(summary.termination_type);
    if (!summary.IsSolutionUsable()) {
      throw SolverError("the Ceres solve failed (" + report.termination + "): " + summary.message);
    }
    const std::vector<double> after = Parameters();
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
      SetParameters(jumped);
      if (Objective() < objective_after) {
        extrapolated_last = true;
        ++report.extrapolations;
      } else {
        SetParameters(after);
      }
    } else {
      extrapolated_last = false;
    }
    previous_step = std::move(step);
  }
  // The final weights, for the costs and the covariance.
  Reweight();
  report.final_cost = Objective();
  const std::vector<double> final_parameters = Parameters();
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
  SetParameters(initial);
  report.initial_cost = Objective();
  SetParameters(final_parameters);
  report.variance_factor = variance_factor;
  if (ctx_.options.compute_covariance) ComputeCovariance();
  report.covariance_inflation = autocorrelation_inflation;
  report.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// sigma_theta at the knots from the local quadratic model of each used window (its exact
// Hessian in theta, bias held at its estimate) and the smoothness prior.
void PiecewiseSolve::ComputeCovariance() {
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (window_information[i] <= 0.0) continue;
    const WindowLink& link = links[i];
    auto& knots = pieces[link.piece].spline.mutable_knots();
    problem.AddResidualBlock(
        new problems::WindowAxisObservation(window_theta_star_rad[i], window_information[i],
                                            link.theta.weights),
        nullptr, knots[link.theta.first_knot].data(), knots[link.theta.first_knot + 1].data(),
        knots[link.theta.first_knot + 2].data(), knots[link.theta.first_knot + 3].data());
  }
  const double spacing_h = ctx_.options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      ctx_.options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  for (Piece& piece : pieces) {
    auto& knots = piece.spline.mutable_knots();
    for (std::size_t j = 0; j < knots.size(); ++j) {
      if (!problem.HasParameterBlock(knots[j].data())) problem.AddParameterBlock(knots[j].data(), 1);
    }
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      problem.AddResidualBlock(new problems::RandomWalkPrior<1>(sigma_step_rad), nullptr,
                               knots[j].data(), knots[j + 1].data());
    }
  }
  std::vector<std::pair<const double*, const double*>> pairs;
  for (Piece& piece : pieces) {
    const auto& knots = piece.spline.knots();
    for (std::size_t j = 0; j < knots.size(); ++j) {
      for (std::size_t d = 0; d < 4 && j + d < knots.size(); ++d) {
        pairs.emplace_back(knots[j].data(), knots[j + d].data());
      }
    }
  }
  // The windows' errors are serially correlated (a stride pattern or a bout's character
  // lasts beyond one window), so the independent-window covariance is inflated by the
  // integrated autocorrelation of the standardised residuals (the initial positive
  // sequence, at most 300 lags).
  std::vector<double> standardised;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (window_information[i] <= 0.0) continue;
    standardised.push_back(std::sqrt(window_information[i]) *
                           (window_theta_star_rad[i] - ThetaAt(links[i])));
  }
  double zero_lag = 0.0;
  for (double e : standardised) zero_lag += e * e;
  autocorrelation_inflation = 1.0;
  for (std::size_t lag = 1; lag <= 300 && lag < standardised.size() && zero_lag > 0.0; ++lag) {
    double sum = 0.0;
    for (std::size_t i = 0; i + lag < standardised.size(); ++i) {
      sum += standardised[i] * standardised[i + lag];
    }
    const double rho = sum / zero_lag;
    if (rho <= 0.0) break;
    autocorrelation_inflation += 2.0 * rho;
  }

  ceres::Covariance::Options covariance_options;
  covariance_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  covariance_options.num_threads = ctx_.options.threads;
  ceres::Covariance covariance(covariance_options);
  knot_covariance_rad2.clear();
  if (!covariance.Compute(pairs, &problem)) return;
  for (const Piece& piece : pieces) {
    const auto& knots = piece.spline.knots();
    std::vector<std::array<double, 4>> band(knots.size(), std::array<double, 4>{0, 0, 0, 0});
    for (std::size_t j = 0; j < knots.size(); ++j) {
      for (std::size_t d = 0; d < 4 && j + d < knots.size(); ++d) {
        covariance.GetCovarianceBlock(knots[j].data(), knots[j + d].data(), &band[j][d]);
        band[j][d] *= autocorrelation_inflation;
      }
    }
    knot_covariance_rad2.push_back(std::move(band));
  }
}

// Re-seat steps: where the median of the windows' own optima changes by more than
// min_step_deg (and by more than noise) between the n informative windows before and
// after. A median of n = 120 windows stays put under a stairs bout of up to 40 windows.
std::vector<double> DetectStepTimes(const Context& ctx, const PiecewiseSolve& solve) {
  const auto& windows = ctx.segmentation.windows;
  const int n = ctx.options.step_window_count;
  std::vector<std::size_t> kept;  // indices into solve.links
  for (std::size_t i = 0; i < solve.links.size(); ++i) kept.push_back(i);
  const std::size_t count = kept.size();
  std::vector<double> steps;
  if (count < static_cast<std::size_t>(2 * n)) return steps;
  std::vector<double> x(count), deviations(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t link = kept[i];
    x[i] = solve.window_theta_star_rad[link];
    deviations[i] = std::abs(
        x[i] - solve.pieces[solve.links[link].piece].spline.Blend(solve.links[link].theta)[0]);
  }
  // The jump of the medians over `side` windows on each side (fewer at the ends).
  auto median_jump = [&](std::size_t i, std::size_t side) {
    const std::size_t begin = i >= side ? i - side : 0;
    const std::size_t end = std::min(count, i + side);
    const std::vector<double> left(x.begin() + static_cast<std::ptrdiff_t>(begin),
                                   x.begin() + static_cast<std::ptrdiff_t>(i));
    const std::vector<double> right(x.begin() + static_cast<std::ptrdiff_t>(i),
                                    x.begin() + static_cast<std::ptrdiff_t>(end));
    return Median(right) - Median(left);
  };
  // A re-seat persists: the jump must hold over n and over 2n windows, which an excursion
  // such as a stairs bout between two stretches of walking does not.
  // Both scales must see different windows, so each side needs more than n windows: a
  // short stretch at either end (a stairs bout after the last walk, say) cannot pose as
  // a re-seat. A step closer to an end than that is left to the spline.
  const auto side = static_cast<std::size_t>(n);
  std::vector<double> jump(count, 0.0);
  for (std::size_t i = side + 1; i + side < count; ++i) {
    const double near = median_jump(i, side);
    const double far = median_jump(i, 2 * side);
    jump[i] = (near * far > 0.0) ? std::copysign(std::min(std::abs(near), std::abs(far)), near) : 0.0;
  }
  // The noise of a difference of two medians of n windows (a median's variance is pi/2
  // times the mean's).
  const double sigma = 1.4826 * Median(deviations);
  const double threshold = std::max(ctx.options.min_step_deg * kDegToRad,
                                    5.0 * 1.2533 * sigma * std::sqrt(2.0 / n));
  for (std::size_t i = side + 1; i + side < count; ++i) {
    if (std::abs(jump[i]) < threshold) continue;
    bool is_peak = true;
    for (std::size_t j = i >= static_cast<std::size_t>(n) ? i - n : 0; j < i + n && j < count; ++j) {
      if (std::abs(jump[j]) > std::abs(jump[i]) || (std::abs(jump[j]) == std::abs(jump[i]) && j < i)) {
        is_peak = false;
        break;
      }
    }
    if (!is_peak) continue;
    // The medians place the jump to within a few windows; a band is re-seated when the
    // leg is not swinging, so the step goes into the longest pause among them.
    std::size_t best = i;
    double longest_pause_s = -1.0;
    for (std::size_t j = std::max<std::size_t>(1, i - std::min<std::size_t>(i, 5));
         j <= std::min(count - 1, i + 5); ++j) {
      const double pause_s = windows[solve.links[kept[j]].window].t_start_s -
                             windows[solve.links[kept[j - 1]].window].t_end_s;
      if (pause_s > longest_pause_s) {
        longest_pause_s = pause_s;
        best = j;
      }
    }
    const double t_before = windows[solve.links[kept[best - 1]].window].t_end_s;
    const double t_after = windows[solve.links[kept[best]].window].t_start_s;
    steps.push_back(0.5 * (t_before + t_after));
  }
  return steps;
}

void FillCrossCheck(const std::vector<WindowEstimate>& estimates, CrossCheck& check) {
  std::vector<double> differences;
  std::size_t within = 0;
  struct Sample { double t, d; };
  std::vector<Sample> samples;
  for (const WindowEstimate& e : estimates) {
    if (e.role != WindowRole::kInformative || !e.grid_deg) continue;
    const double d = WrapHalfTurnDeg(*e.grid_deg - e.offset_deg);
    differences.push_back(d);
    samples.push_back({e.t_center_s, d});
    if (std::abs(d) <= 5.0) ++within;
  }
  if (differences.empty()) return;
  check.within_5deg_fraction = static_cast<double>(within) / static_cast<double>(differences.size());
  check.median_difference_deg = Median(differences);
  // Runs of disagreement, tolerating two agreeing windows inside a run.
  std::size_t i = 0;
  while (i < samples.size()) {
    if (std::abs(samples[i].d) <= 5.0) {
      ++i;
      continue;
    }
    std::size_t last = i, agreeing = 0;
    std::vector<double> run = {samples[i].d};
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      if (std::abs(samples[j].d) > 5.0) {
        last = j;
        agreeing = 0;
        run.push_back(samples[j].d);
      } else if (++agreeing > 2) {
        break;
      }
    }
    if (samples[last].t - samples[i].t >= 30.0) {
      check.disagreeing_spans.push_back({samples[i].t, samples[last].t, Median(run)});
    }
    i = last + 1;
  }
  check.systematic_disagreement =
      std::abs(check.median_difference_deg) > 2.0 || check.within_5deg_fraction < 0.7;
  if (check.systematic_disagreement) {
    std::ostringstream message;
    message << "the grid and the calibration disagree systematically: median difference "
            << check.median_difference_deg << " deg, " << 100.0 * check.within_5deg_fraction
            << "% of informative windows within 5 deg";
    check.warning = message.str();
  }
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
        result.BiasRadS(e.t_center_s), epsilon_rad_s);
    data += 0.5 * e.objective_weight * moments.smoothed_stl_rad;
  }
  const double sigma_step_rad = options.offset_random_walk_deg_sqrt_h *
                                std::sqrt(options.knot_spacing_s / 3600.0) * kDegToRad;
  double prior = 0.0;
  for (const OffsetSegment& segment : result.offset) {
    const auto& knots = segment.spline_rad.knots();
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      prior += 0.5 * std::pow((knots[j + 1][0] - knots[j][0]) / sigma_step_rad, 2);
    }
  }
  return data + prior;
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
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    throw SolverError("this Ceres build has no SuiteSparse; install libsuitesparse-dev and "
                      "a Ceres built with it (Debian's libceres-dev is)");
  }
  if (grid.size() != segmentation.windows.size()) {
    throw std::invalid_argument("grid and segmentation differ in length");
  }
  Context ctx{recording, segmentation, grid, options, {}, {}, {}, {}, 0.0};
  const auto& windows = segmentation.windows;
  ctx.features.resize(windows.size());
  ctx.roles.assign(windows.size(), WindowRole::kUninformative);
  internal::ParallelForBlocks(windows.size(), options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t w = begin; w < end; ++w) ctx.features[w] = ComputeFeature(recording, windows[w]);
  });
  const std::vector<bool> saturated = FindSaturatedWindows(recording, segmentation);
  std::vector<double> rest_spreads;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const WindowFeature& f = ctx.features[w];
    if (saturated[w]) {
      ctx.roles[w] = WindowRole::kSaturated;
    } else if (f.spread_rad_s < options.rest_spread_max_deg_s * kDegToRad &&
        f.mean_rate_rad_s.norm() < options.rest_mean_max_deg_s * kDegToRad) {
      ctx.roles[w] = WindowRole::kRest;
      ctx.rest.push_back(w);
      rest_spreads.push_back(f.spread_rad_s / std::sqrt(3.0));
    } else if (grid[w].single_axis_score() >= options.min_single_axis_score &&
               grid[w].stl_mean_rad >= options.min_motion_deg * kDegToRad) {
      ctx.roles[w] = WindowRole::kInformative;
      ctx.informative.push_back(w);
    }
  }
  // A floor keeps an ideal, noise-free rest from weighing infinitely.
  ctx.rest_noise_rad_s = std::max(Median(rest_spreads), 1e-4 * kDegToRad);

  CalibrationResult result;
  result.bias_model = options.bias_model;
  result.gap_count = segmentation.gap_count;
  result.rest_windows = ctx.rest.size();
  result.saturated_windows = static_cast<std::size_t>(std::count(saturated.begin(), saturated.end(), true));
  result.informative_windows = ctx.informative.size();
  result.bias_axis_from_rest = ctx.rest.size() >= 10;
  result.windows.resize(windows.size());
  for (std::size_t w = 0; w < windows.size(); ++w) {
    WindowEstimate& e = result.windows[w];
    e.t_center_s = windows[w].t_center_s();
    e.role = ctx.roles[w];
    if (grid[w].stl_mean_rad > 0.0) e.grid_deg = static_cast<int>(grid[w].grid_deg);
  }
  if (ctx.informative.size() < static_cast<std::size_t>(options.min_informative_windows)) {
    result.offset_observable = false;
    std::ostringstream reason;
    reason << "the offset is unobservable: " << ctx.informative.size()
           << " informative (walking) windows, fewer than the " << options.min_informative_windows
           << " needed";
    result.unobservable_reason = reason.str();
    return result;
  }
  result.offset_observable = true;

  // First fit: one spline, per-window weights only. Its windows show any re-seat steps.
  // It only proposes steps and warm-starts the final fit, so a loose tolerance does.
  auto solve = std::make_unique<PiecewiseSolve>(ctx, std::vector<double>{}, false);
  solve->Run(nullptr, kFirstFitToleranceDeg,
             std::min(options.max_reweightings, kFirstFitMaxReweightings));
  std::vector<double> step_times;
  if (options.detect_steps) step_times = DetectStepTimes(ctx, *solve);
  // Final fit: broken at the steps, with the consistency gate. The medians only propose
  // steps: one that the refit finds smaller than min_step_deg is taken out again.
  for (int round = 0; round < 3; ++round) {
    const SolverReport previous = solve->report;
    auto refit = std::make_unique<PiecewiseSolve>(ctx, step_times, true);
    refit->Run(solve.get(), kFinalToleranceDeg, options.max_reweightings);
    solve = std::move(refit);
    solve->report.reweightings += previous.reweightings;
    solve->report.extrapolations += previous.extrapolations;
    solve->report.ceres_iterations += previous.ceres_iterations;
    solve->report.time_s += previous.time_s;
    std::vector<double> kept;
    for (std::size_t p = 1; p < solve->pieces.size(); ++p) {
      const double size_rad = StepSizeRad(solve->pieces[p - 1], solve->pieces[p]);
      if (std::abs(size_rad) >= options.min_step_deg * kDegToRad) {
        kept.push_back(step_times[p - 1]);
      }
    }
    if (kept.size() == step_times.size()) break;
    step_times = kept;
  }

  // Results.
  result.solver = solve->report;
  for (std::size_t p = 0; p < solve->pieces.size(); ++p) {
    OffsetSegment segment;
    segment.t_begin_s = solve->pieces[p].t_begin_s;
    segment.t_end_s = solve->pieces[p].t_end_s;
    segment.spline_rad = solve->pieces[p].spline;
    if (p < solve->knot_covariance_rad2.size()) {
      for (const auto& band : solve->knot_covariance_rad2[p]) {
        std::array<double, 4> band_deg2{};
        for (int d = 0; d < 4; ++d) band_deg2[d] = band[d] * kRadToDeg * kRadToDeg;
        segment.knot_covariance_deg2.push_back(band_deg2);
        segment.knot_sigma_deg.push_back(std::sqrt(std::max(0.0, band_deg2[0])));
      }
    }
    result.offset.push_back(std::move(segment));
  }
  // Report theta in (-90, 90] at the start; the spline stays continuous from there.
  const double shift_rad =
      WrapHalfTurnRad(result.offset.front().spline_rad.knots()[1][0]) -
      result.offset.front().spline_rad.knots()[1][0];
  for (OffsetSegment& segment : result.offset) {
    for (auto& knot : segment.spline_rad.mutable_knots()) knot[0] += shift_rad;
  }
  for (std::size_t p = 1; p < result.offset.size(); ++p) {
    const double t = result.offset[p].t_begin_s;
    ReseatStep step;
    step.t_s = t;
    step.size_deg = WrapHalfTurnDeg(StepSizeRad(solve->pieces[p - 1], solve->pieces[p]) * kRadToDeg);
    result.steps.push_back(step);
  }
  result.bias_constant_rad_s = solve->bias.constant;
  result.bias_spline_rad_s = solve->bias.spline;

  std::vector<double> link_weight(windows.size(), 0.0), objective_weight(windows.size(), 0.0);
  for (std::size_t i = 0; i < solve->links.size(); ++i) {
    link_weight[solve->links[i].window] = solve->robust_weight[i];
    objective_weight[solve->links[i].window] = solve->models[i].weight;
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
  FillCrossCheck(result.windows, result.cross_check);
  return result;
}

}  // namespace shankcal
