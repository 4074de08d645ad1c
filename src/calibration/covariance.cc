// The offset's uncertainty (src/calibration/covariance.h).
#include "calibration/covariance.h"

#include <cmath>
#include <utility>

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include "calibration/problems/priors.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

KnotCovariance ComputeKnotCovariance(ParameterLayout& layout, const WindowWeights& weights,
                                     const CalibrationOptions& options) {
  KnotCovariance result;
  const auto& links = layout.links;
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (weights.information[i] <= 0.0) continue;
    const WindowLink& link = links[i];
    auto& knots = layout.pieces[link.piece].spline.mutable_knots();
    problem.AddResidualBlock(
        new problems::WindowAxisObservation(weights.theta_star_rad[i], weights.information[i],
                                            link.theta.weights),
        nullptr, knots[link.theta.first_knot].data(), knots[link.theta.first_knot + 1].data(),
        knots[link.theta.first_knot + 2].data(), knots[link.theta.first_knot + 3].data());
  }
  const double spacing_h = options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  for (Piece& piece : layout.pieces) {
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
  for (Piece& piece : layout.pieces) {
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
    if (weights.information[i] <= 0.0) continue;
    standardised.push_back(std::sqrt(weights.information[i]) *
                           (weights.theta_star_rad[i] - layout.ThetaAt(links[i])));
  }
  double zero_lag = 0.0;
  for (double e : standardised) zero_lag += e * e;
  double inflation = 1.0;
  for (std::size_t lag = 1; lag <= 300 && lag < standardised.size() && zero_lag > 0.0; ++lag) {
    double sum = 0.0;
    for (std::size_t i = 0; i + lag < standardised.size(); ++i) {
      sum += standardised[i] * standardised[i + lag];
    }
    const double rho = sum / zero_lag;
    if (rho <= 0.0) break;
    inflation += 2.0 * rho;
  }
  result.autocorrelation_inflation = inflation;

  ceres::Covariance::Options covariance_options;
  covariance_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  covariance_options.num_threads = options.threads;
  ceres::Covariance covariance(covariance_options);
  if (!covariance.Compute(pairs, &problem)) return result;
  for (const Piece& piece : layout.pieces) {
    const auto& knots = piece.spline.knots();
    std::vector<std::array<double, 4>> band(knots.size(), std::array<double, 4>{0, 0, 0, 0});
    for (std::size_t j = 0; j < knots.size(); ++j) {
      for (std::size_t d = 0; d < 4 && j + d < knots.size(); ++d) {
        covariance.GetCovarianceBlock(knots[j].data(), knots[j + d].data(), &band[j][d]);
        band[j][d] *= inflation;
      }
    }
    result.band_rad2.push_back(std::move(band));
  }
  return result;
}

}  // namespace shankcal::internal
