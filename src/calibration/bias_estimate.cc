// The gyro bias from rest and priors (src/calibration/bias_estimate.h).
#include "calibration/bias_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "core/median.h"
#include "estimators/robust_weights.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// A rest window's mean rate is not as good as its n samples of white noise suggest:
// postural sway is slow, so its samples are correlated over a fraction of a second (the
// means of real still windows scatter by 0.2-0.7 deg/s on NCSU, several times what their
// white noise predicts). So a window of T seconds counts as T / kRestCorrelationTimeS
// independent samples of its own measured noise: a still window weighs far more than
// one that sways.
constexpr double kRestCorrelationTimeS = 0.25;
// Huber threshold on a rest window's standardised misfit (3 axes).
constexpr double kRestHuberThreshold = 2.0;
// Median of a chi-square variable with three degrees of freedom.
constexpr double kChi2Median3 = 2.365974;
constexpr int kMaxIterations = 30;
constexpr double kToleranceDegS = 1e-6;

struct RestMeasurement {
  Eigen::Vector3d mean_rate_rad_s;
  double information = 0.0;  // I_w, (rad/s)^-2
  std::vector<int> knots;
  std::vector<double> weights;
};

}  // namespace

BiasEstimate EstimateBias(const Segmentation& segmentation, const WindowClasses& classes,
                          const CalibrationOptions& options) {
  BiasEstimate estimate;
  estimate.bias = MakeBiasState(segmentation, options);
  BiasState& bias = estimate.bias;
  const int knot_count = bias.BlockCount();
  const Eigen::Index n = 3 * knot_count;
  const auto& windows = segmentation.windows;

  // The mean over the windows is linear in the knots: mean = sum_j c_j b_j.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(knot_count);
  std::vector<int> knots;
  std::vector<double> weights;
  for (const Window& window : windows) {
    bias.Link(window.t_center_s(), knots, weights);
    for (std::size_t i = 0; i < knots.size(); ++i) c[knots[i]] += weights[i];
  }
  if (!windows.empty()) c /= static_cast<double>(windows.size());

  std::vector<RestMeasurement> rest;
  for (std::size_t w : classes.rest) {
    RestMeasurement m;
    m.mean_rate_rad_s = classes.features[w].mean_rate_rad_s;
    // The spread of |g - mean| is over three axes: per axis, a third of its square.
    const double noise_rad_s =
        std::max(classes.features[w].spread_rad_s / std::sqrt(3.0), 1e-4 * kDegToRad);
    const double independent =
        std::min(static_cast<double>(classes.features[w].steps),
                 (windows[w].t_end_s - windows[w].t_start_s) / kRestCorrelationTimeS);
    m.information = independent / (noise_rad_s * noise_rad_s);
    bias.Link(windows[w].t_center_s(), m.knots, m.weights);
    rest.push_back(std::move(m));
  }

  // The priors: the random walk between bias knots and the zero mean. They do not change
  // between iterations.
  // Every term is a scalar times the 3x3 identity (the axes are independent and alike),
  // so the information is kron(S, I3): S is accumulated, knot by knot, and expanded once
  // per solve, to the same digits as accumulating the 3x3 blocks.
  Eigen::MatrixXd prior_scalar = Eigen::MatrixXd::Zero(knot_count, knot_count);
  const double prior_rad_s = options.bias_prior_deg_s * kDegToRad;
  for (int a = 0; a < knot_count; ++a) {
    for (int b = 0; b < knot_count; ++b) {
      prior_scalar(a, b) += c[a] * c[b] / (prior_rad_s * prior_rad_s);
    }
  }
  if (bias.model == BiasModel::kSpline) {
    const double step_rad_s = options.bias_random_walk_deg_s_sqrt_h *
                              std::sqrt(options.bias_knot_spacing_s / 3600.0) * kDegToRad;
    const double step_information = 1.0 / (step_rad_s * step_rad_s);
    for (int j = 0; j + 1 < knot_count; ++j) {
      for (int a : {j, j + 1}) {
        for (int b : {j, j + 1}) {
          prior_scalar(a, b) += (a == b ? 1.0 : -1.0) * step_information;
        }
      }
    }
  }
  const auto expand = [&](const Eigen::MatrixXd& scalar) {
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(n, n);
    for (int a = 0; a < knot_count; ++a) {
      for (int b = 0; b < knot_count; ++b) {
        for (int d = 0; d < 3; ++d) full(3 * a + d, 3 * b + d) = scalar(a, b);
      }
    }
    return full;
  };
  std::vector<double> robust(rest.size(), 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd information = expand(prior_scalar);
  double variance_factor = 1.0;
  auto bias_at = [&](const RestMeasurement& m) {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m.knots.size(); ++i) b += m.weights[i] * x.segment<3>(3 * m.knots[i]);
    return b;
  };
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    Eigen::MatrixXd scalar = prior_scalar;
    Eigen::VectorXd moment = Eigen::VectorXd::Zero(n);
    for (std::size_t r = 0; r < rest.size(); ++r) {
      const RestMeasurement& m = rest[r];
      const double weight = robust[r] * m.information;
      for (std::size_t a = 0; a < m.knots.size(); ++a) {
        moment.segment<3>(3 * m.knots[a]) += weight * m.weights[a] * m.mean_rate_rad_s;
        for (std::size_t b = 0; b < m.knots.size(); ++b) {
          scalar(m.knots[a], m.knots[b]) += weight * m.weights[a] * m.weights[b];
        }
      }
    }
    information = expand(scalar);
    const Eigen::VectorXd previous = x;
    x = information.ldlt().solve(moment);
    ++estimate.iterations;
    // Huber weights on the misfits, standardised by their own robust scale.
    std::vector<double> z2(rest.size());
    for (std::size_t r = 0; r < rest.size(); ++r) {
      z2[r] = (rest[r].mean_rate_rad_s - bias_at(rest[r])).squaredNorm() * rest[r].information;
    }
    variance_factor = rest.size() >= 5 ? std::max(1.0, Median(z2) / kChi2Median3) : 1.0;
    for (std::size_t r = 0; r < rest.size(); ++r) {
      robust[r] = HuberWeight(std::sqrt(z2[r] / variance_factor), kRestHuberThreshold);
    }
    if ((x - previous).cwiseAbs().maxCoeff() < kToleranceDegS * kDegToRad) break;
  }

  for (int j = 0; j < knot_count; ++j) {
    double* block = bias.Block(j);
    for (int d = 0; d < 3; ++d) block[d] = x[3 * j + d];
  }
  const Eigen::MatrixXd covariance =
      variance_factor * information.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd selector = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < knot_count; ++j) selector[3 * j + axis] = c[j];
    estimate.mean_rad_s[axis] = selector.dot(x);
    const double variance = selector.dot(covariance * selector);
    estimate.sigma_rad_s[axis] = std::sqrt(std::max(0.0, variance));
    // Rest carries at least 90 % of the information about the mean: the posterior
    // variance is at most a tenth of the prior's.
    if (!rest.empty() && variance <= 0.1 * prior_rad_s * prior_rad_s) estimate.source[axis] = "rest";
  }
  return estimate;
}

}  // namespace shankcal::internal
