// Prior and auxiliary residuals of the calibration problem, one functor each.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

namespace shankcal::problems {

// Random-walk smoothness between consecutive knots of a Dim-dimensional spline:
//
//   residual = (x_{j+1} - x_j) / sigma_step,   sigma_step = sigma_rw * sqrt(spacing).
//
// Parameters: x_j, x_{j+1} (Dim doubles each).
template <int Dim>
class RandomWalkPrior : public ceres::SizedCostFunction<Dim, Dim, Dim> {
 public:
  explicit RandomWalkPrior(double sigma_step) : inverse_sigma_(1.0 / sigma_step) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int d = 0; d < Dim; ++d) {
      residuals[d] = inverse_sigma_ * (parameters[1][d] - parameters[0][d]);
    }
    if (jacobians == nullptr) return true;
    for (int block = 0; block < 2; ++block) {
      if (jacobians[block] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>> j(jacobians[block]);
      j.setIdentity();
      j *= (block == 0 ? -inverse_sigma_ : inverse_sigma_);
    }
    return true;
  }

 private:
  double inverse_sigma_;
};

// A rest window measures the bias directly: its mean rate is the bias plus noise.
//
//   residual = (m_rest - b(t)) sqrt(n) / sigma_noise,   b(t) = sum_j beta_j b_j
//
// Parameters: the bias blocks that touch the window (3 doubles each).
class RestBiasCost : public ceres::CostFunction {
 public:
  RestBiasCost(const Eigen::Vector3d& mean_rate_rad_s, double sigma_mean_rad_s,
               std::vector<double> bias_knot_weights)
      : mean_rate_rad_s_(mean_rate_rad_s), inverse_sigma_(1.0 / sigma_mean_rad_s),
        bias_weights_(std::move(bias_knot_weights)) {
    set_num_residuals(3);
    for (std::size_t j = 0; j < bias_weights_.size(); ++j) {
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < bias_weights_.size(); ++j) {
      bias += bias_weights_[j] * Eigen::Map<const Eigen::Vector3d>(parameters[j]);
    }
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = inverse_sigma_ * (mean_rate_rad_s_ - bias);
    if (jacobians == nullptr) return true;
    for (std::size_t j = 0; j < bias_weights_.size(); ++j) {
      if (jacobians[j] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jac(jacobians[j]);
      jac = -inverse_sigma_ * bias_weights_[j] * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  Eigen::Vector3d mean_rate_rad_s_;
  double inverse_sigma_;
  std::vector<double> bias_weights_;
};

// A zero-mean prior on a Dim-vector: residual = x / sigma. It keeps a direction that the
// data cannot see (the bias along the flexion axis, without rest) at a stated value.
template <int Dim>
class ZeroMeanPrior : public ceres::SizedCostFunction<Dim, Dim> {
 public:
  explicit ZeroMeanPrior(double sigma) : inverse_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int d = 0; d < Dim; ++d) residuals[d] = inverse_sigma_ * parameters[0][d];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Dim, Dim, Eigen::RowMajor>> j(jacobians[0]);
      j.setIdentity();
      j *= inverse_sigma_;
    }
    return true;
  }

 private:
  double inverse_sigma_;
};

// The local quadratic model of a window's cost in theta alone, for the covariance:
//
//   residual = sqrt(information) (sum_i alpha_i theta_i - theta_window),
//
// linear in the knots, so Gauss-Newton's J^T J is its exact Hessian.
class WindowAxisObservation : public ceres::SizedCostFunction<1, 1, 1, 1, 1> {
 public:
  WindowAxisObservation(double theta_window_rad, double information,
                        const Eigen::Vector4d& knot_weights)
      : theta_window_rad_(theta_window_rad), root_information_(std::sqrt(information)),
        knot_weights_(knot_weights) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double theta = 0.0;
    for (int i = 0; i < 4; ++i) theta += knot_weights_[i] * parameters[i][0];
    residuals[0] = root_information_ * (theta - theta_window_rad_);
    if (jacobians == nullptr) return true;
    for (int i = 0; i < 4; ++i) {
      if (jacobians[i] != nullptr) jacobians[i][0] = root_information_ * knot_weights_[i];
    }
    return true;
  }

 private:
  double theta_window_rad_;
  double root_information_;
  Eigen::Vector4d knot_weights_;
};

}  // namespace shankcal::problems
