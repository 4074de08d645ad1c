// The offset's uncertainty (src/calibration/covariance.h).
#include "calibration/covariance.h"

#include <cmath>
#include <utility>

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include "calibration/problems/priors.h"
#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

namespace {

// Windows of one walking bout: consecutive used windows of one piece less than this apart
// (the shortest pause a step is looked for in: a turn's few uninformative windows do not
// end a bout).
constexpr double kBoutGapS = 5.0;
// Neighbouring bouts this close show how bouts differ, the offset's creep between them
// being straight.
constexpr double kNeighbourBoutsS = 600.0;
// The initial positive sequence of the autocorrelation stops here.
constexpr std::size_t kMaxLag = 300;

// The used windows (information > 0), their residuals and their bouts.
struct UsedWindows {
  std::vector<std::size_t> link;       // index into layout.links
  std::vector<double> residual_rad;    // theta*_w - theta(t_w)
  std::vector<double> information;     // 1 / rad^2
  std::vector<std::size_t> bout;       // bout index, in time order
  std::size_t bout_count = 0;
};

UsedWindows CollectUsedWindows(const ParameterLayout& layout, const Segmentation& segmentation,
                               const WindowWeights& weights) {
  UsedWindows used;
  const auto& links = layout.links;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (weights.information[i] <= 0.0) continue;
    const Window& window = segmentation.windows[links[i].window];
    if (!used.link.empty()) {
      const WindowLink& last = links[used.link.back()];
      const bool same_bout =
          last.piece == links[i].piece &&
          window.t_start_s - segmentation.windows[last.window].t_end_s < kBoutGapS;
      if (!same_bout) ++used.bout_count;
    }
    used.link.push_back(i);
    used.residual_rad.push_back(weights.theta_star_rad[i] - layout.ThetaAt(links[i]));
    used.information.push_back(weights.information[i]);
    used.bout.push_back(used.bout_count);
  }
  if (!used.link.empty()) ++used.bout_count;
  return used;
}

// The information-weighted mean residual of each bout and its summed information.
void BoutMeans(const UsedWindows& used, std::vector<double>& mean_rad,
               std::vector<double>& information) {
  mean_rad.assign(used.bout_count, 0.0);
  information.assign(used.bout_count, 0.0);
  for (std::size_t k = 0; k < used.link.size(); ++k) {
    mean_rad[used.bout[k]] += used.information[k] * used.residual_rad[k];
    information[used.bout[k]] += used.information[k];
  }
  for (std::size_t b = 0; b < used.bout_count; ++b) mean_rad[b] /= information[b];
}

// 1 + 2 sum rho_lag of the standardised residuals about their bout's mean, over pairs in
// one bout (the initial positive sequence): a stride pattern lasts beyond one window.
double WithinBoutInflation(const UsedWindows& used, const std::vector<double>& bout_mean_rad) {
  std::vector<double> z(used.link.size());
  double zero_lag = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    z[k] = std::sqrt(used.information[k]) * (used.residual_rad[k] - bout_mean_rad[used.bout[k]]);
    zero_lag += z[k] * z[k];
  }
  double inflation = 1.0;
  for (std::size_t lag = 1; lag <= kMaxLag && lag < z.size() && zero_lag > 0.0; ++lag) {
    double sum = 0.0;
    for (std::size_t k = 0; k + lag < z.size(); ++k) {
      if (used.bout[k] == used.bout[k + lag]) sum += z[k] * z[k + lag];
    }
    const double rho = sum / zero_lag;
    if (rho <= 0.0) break;
    inflation += 2.0 * rho;
  }
  return inflation;
}

// The variance of a bout's own offset, rad^2. The spline follows each bout (its knots are
// 2 minutes apart, bouts minutes apart), so the residuals do not show it: their bout means
// are near zero (0.005 degrees on gait model B, whose spline errs by 0.065). The bouts'
// own optima do: each bout's mean theta* against the straight line between its two
// neighbours' (within 10 minutes each side, where the band's creep is straight),
//   delta_k = m_k - (lambda m_k-1 + (1 - lambda) m_k+1),
//   var(delta_k) = tau^2 (1 + lambda^2 + (1 - lambda)^2) + v_k + lambda^2 v_k-1 + ...,
// v the bouts' within variances, estimated by BoutVarianceFromTriplesRad2 (covariance.h),
// from as few as three triples (the moment estimate used before needed 5; 2 h gait days with
// 3 or 4 had no bout term at all, and RMS(error / sigma) up to 2.8).
double BetweenBoutVarianceRad2(const UsedWindows& used, const ParameterLayout& layout,
                               const Segmentation& segmentation, const WindowWeights& weights,
                               const std::vector<double>& bout_information, double inflation) {
  const std::size_t n = used.bout_count;
  std::vector<double> mean_rad(n, 0.0), mean_t_s(n, 0.0), first_start_s(n, 0.0),
      last_end_s(n, 0.0);
  std::vector<int> piece(n, 0);
  for (std::size_t k = 0; k < used.link.size(); ++k) {
    const WindowLink& link = layout.links[used.link[k]];
    const Window& window = segmentation.windows[link.window];
    const std::size_t b = used.bout[k];
    if (k == 0 || used.bout[k - 1] != b) first_start_s[b] = window.t_start_s;
    last_end_s[b] = window.t_end_s;
    piece[b] = link.piece;
    mean_rad[b] += used.information[k] * weights.theta_star_rad[used.link[k]];
    mean_t_s[b] += used.information[k] * window.t_center_s();
  }
  for (std::size_t b = 0; b < n; ++b) {
    mean_rad[b] /= bout_information[b];
    mean_t_s[b] /= bout_information[b];
  }
  const auto neighbours = [&](std::size_t a, std::size_t b) {
    return piece[a] == piece[b] && first_start_s[b] - last_end_s[a] <= kNeighbourBoutsS;
  };
  std::vector<double> scaled;  // delta_k / sqrt(1 + lambda^2 + (1 - lambda)^2)
  std::vector<double> own;     // the within part of var(delta_k), scaled alike
  for (std::size_t b = 1; b + 1 < n; ++b) {
    if (!neighbours(b - 1, b) || !neighbours(b, b + 1)) continue;
    const double lambda = (mean_t_s[b + 1] - mean_t_s[b]) / (mean_t_s[b + 1] - mean_t_s[b - 1]);
    const double delta = mean_rad[b] - (lambda * mean_rad[b - 1] + (1.0 - lambda) * mean_rad[b + 1]);
    const double gain = 1.0 + lambda * lambda + (1.0 - lambda) * (1.0 - lambda);
    scaled.push_back(delta / std::sqrt(gain));
    own.push_back(inflation *
                  (1.0 / bout_information[b] + lambda * lambda / bout_information[b - 1] +
                   (1.0 - lambda) * (1.0 - lambda) / bout_information[b + 1]) /
                  gain);
  }
  return BoutVarianceFromTriplesRad2(scaled, own);
}

}  // namespace

double BoutVarianceFromTriplesRad2(const std::vector<double>& delta_rad,
                                   const std::vector<double>& own_rad2) {
  // The objective in tau: log tau + sum_k l_k(tau), with
  //   l_k(tau) = -1/2 log(tau^2 + own_k) - 1/2 min(delta_k^2 / (tau^2 + own_k), 9).
  double scale_rad2 = 0.0;
  for (std::size_t k = 0; k < delta_rad.size(); ++k) {
    scale_rad2 = std::max(scale_rad2, delta_rad[k] * delta_rad[k] + own_rad2[k]);
  }
  if (delta_rad.size() < 3 || !(scale_rad2 > 0.0) || !std::isfinite(scale_rad2)) return 0.0;
  const auto objective = [&](double tau_rad) {
    double sum = std::log(tau_rad);
    for (std::size_t k = 0; k < delta_rad.size(); ++k) {
      const double variance = tau_rad * tau_rad + own_rad2[k];
      sum -= 0.5 * (std::log(variance) + std::min(delta_rad[k] * delta_rad[k] / variance, 9.0));
    }
    return sum;
  };
  // The objective falls towards both ends (log tau at zero, and (1 - n) log tau far above
  // every triple), so its maximum is inside: a grid of 40 points per decade over six
  // decades below 10 times the largest triple finds its neighbourhood (the cap can make
  // it bumpy), and a golden-section search refines it.
  const double tau_max_rad = 10.0 * std::sqrt(scale_rad2);
  constexpr int kPerDecade = 40;
  constexpr int kGridPoints = 6 * kPerDecade + 1;
  const auto grid_tau = [&](int j) {
    return tau_max_rad * std::pow(10.0, static_cast<double>(j - (kGridPoints - 1)) / kPerDecade);
  };
  int best = 0;
  double best_value = objective(grid_tau(0));
  for (int j = 1; j < kGridPoints; ++j) {
    const double value = objective(grid_tau(j));
    if (value > best_value) {
      best_value = value;
      best = j;
    }
  }
  double low = grid_tau(std::max(best - 1, 0)), high = grid_tau(std::min(best + 1, kGridPoints - 1));
  const double inverse_golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = high - inverse_golden * (high - low), b = low + inverse_golden * (high - low);
  double value_a = objective(a), value_b = objective(b);
  for (int iteration = 0; iteration < 60; ++iteration) {
    if (value_a > value_b) {
      high = b;
      b = a;
      value_b = value_a;
      a = high - inverse_golden * (high - low);
      value_a = objective(a);
    } else {
      low = a;
      a = b;
      value_a = value_b;
      b = low + inverse_golden * (high - low);
      value_b = objective(b);
    }
  }
  const double tau_rad = 0.5 * (low + high);
  return tau_rad * tau_rad;
}

KnotCovariance ComputeKnotCovariance(const ParameterLayout& layout, const Segmentation& segmentation,
                                     const WindowWeights& weights, const CalibrationOptions& options) {
  KnotCovariance result;
  const auto& links = layout.links;
  const UsedWindows used = CollectUsedWindows(layout, segmentation, weights);
  std::vector<double> bout_mean_rad, bout_information;
  BoutMeans(used, bout_mean_rad, bout_information);
  // Window errors are correlated twice over: from window to window within a bout (a stride
  // pattern), counted by shrinking each window's information by the integrated
  // autocorrelation; and as a whole bout (its pace, turning, terrain), counted by giving
  // each bout an offset of its own with variance tau^2, which the knots' covariance then
  // includes. Once, a single inflation for both gave RMS(error / sigma) of 1.5-2.1 on
  // gait model B (benchmarks/README.md).
  const double inflation = WithinBoutInflation(used, bout_mean_rad);
  const double tau2 = BetweenBoutVarianceRad2(used, layout, segmentation, weights,
                                              bout_information, inflation);
  result.autocorrelation_inflation = inflation;
  result.bout_sigma_rad = std::sqrt(tau2);

  // Every parameter of this problem in one array, in a fixed order (the pieces' knots,
  // the drift, the bouts' offsets): Ceres' covariance depends on the blocks' addresses
  // (the order it keeps them in), and blocks allocated apart lay in an order that moved
  // from run to run with --threads 2, and with it the last digits of every sigma once the
  // drift ties all knots together (the layout's own knots had served as the blocks).
  // The problem is linear, so the values do not matter; the knots' are copied all the same.
  std::vector<std::size_t> first_knot_of_piece;
  std::size_t parameter_count = 0;
  for (const Piece& piece : layout.pieces) {
    first_knot_of_piece.push_back(parameter_count);
    parameter_count += piece.spline.knots().size();
  }
  const std::size_t drift_index = parameter_count++;
  const std::size_t first_bout_index = parameter_count;
  parameter_count += used.bout_count;
  std::vector<double> parameters(parameter_count, 0.0);
  for (std::size_t p = 0; p < layout.pieces.size(); ++p) {
    const auto& knots = layout.pieces[p].spline.knots();
    for (std::size_t j = 0; j < knots.size(); ++j) {
      parameters[first_knot_of_piece[p] + j] = knots[j][0];
    }
  }
  parameters[drift_index] = layout.offset_drift_rad_per_knot;
  const auto knot = [&](std::size_t piece, std::size_t j) {
    return &parameters[first_knot_of_piece[piece] + j];
  };
  double* const drift = &parameters[drift_index];

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (std::size_t k = 0; k < used.link.size(); ++k) {
    const WindowLink& link = links[used.link[k]];
    const auto piece = static_cast<std::size_t>(link.piece);
    const auto first = static_cast<std::size_t>(link.theta.first_knot);
    const double theta_star = weights.theta_star_rad[used.link[k]];
    const double information = used.information[k] / inflation;
    double* k0 = knot(piece, first);
    double* k1 = knot(piece, first + 1);
    double* k2 = knot(piece, first + 2);
    double* k3 = knot(piece, first + 3);
    if (tau2 > 0.0) {
      problem.AddResidualBlock(
          new problems::WindowAxisObservationInBout(theta_star, information, link.theta.weights),
          nullptr, k0, k1, k2, k3, &parameters[first_bout_index + used.bout[k]]);
    } else {
      problem.AddResidualBlock(
          new problems::WindowAxisObservation(theta_star, information, link.theta.weights),
          nullptr, k0, k1, k2, k3);
    }
  }
  if (tau2 > 0.0) {
    for (std::size_t b = 0; b < used.bout_count; ++b) {
      problem.AddResidualBlock(new problems::ZeroMeanPrior(std::sqrt(tau2)), nullptr,
                               &parameters[first_bout_index + b]);
    }
  }
  const double spacing_h = options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  // The drift as in the solve: estimated, its uncertainty is the knots' too (at a piece's
  // edge most of all, where it carries the level past the last windows).
  for (std::size_t p = 0; p < layout.pieces.size(); ++p) {
    const std::size_t knot_count = layout.pieces[p].spline.knots().size();
    for (std::size_t j = 0; j < knot_count; ++j) {
      if (!problem.HasParameterBlock(knot(p, j))) problem.AddParameterBlock(knot(p, j), 1);
    }
    for (std::size_t j = 0; j + 1 < knot_count; ++j) {
      problem.AddResidualBlock(new problems::DriftingRandomWalkPrior(sigma_step_rad), nullptr,
                               knot(p, j), knot(p, j + 1), drift);
    }
  }
  if (layout.estimate_offset_drift) {
    problem.AddResidualBlock(new problems::ZeroMeanPrior(DriftPriorRadPerKnot(options)), nullptr,
                             drift);
  } else if (problem.HasParameterBlock(drift)) {
    problem.SetParameterBlockConstant(drift);
  }
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t p = 0; p < layout.pieces.size(); ++p) {
    const std::size_t knot_count = layout.pieces[p].spline.knots().size();
    for (std::size_t j = 0; j < knot_count; ++j) {
      for (std::size_t d = 0; d < 4 && j + d < knot_count; ++d) {
        pairs.emplace_back(knot(p, j), knot(p, j + d));
      }
    }
  }

  ceres::Covariance::Options covariance_options;
  covariance_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  covariance_options.num_threads = options.threads;
  ceres::Covariance covariance(covariance_options);
  if (!covariance.Compute(pairs, &problem)) return result;
  for (std::size_t p = 0; p < layout.pieces.size(); ++p) {
    const std::size_t knot_count = layout.pieces[p].spline.knots().size();
    std::vector<std::array<double, 4>> band(knot_count, std::array<double, 4>{0, 0, 0, 0});
    for (std::size_t j = 0; j < knot_count; ++j) {
      for (std::size_t d = 0; d < 4 && j + d < knot_count; ++d) {
        covariance.GetCovarianceBlock(knot(p, j), knot(p, j + d), &band[j][d]);
      }
    }
    result.band_rad2.push_back(std::move(band));
  }
  return result;
}

}  // namespace shankcal::internal
