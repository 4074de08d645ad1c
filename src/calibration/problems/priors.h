// Prior and auxiliary residuals of the calibration problem, one functor each.
#pragma once

#include <vector>

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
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

// Rest windows measure the bias directly: a rest window's mean rate is the bias plus
// noise. The windows that share the same bias knots x = (b_1 .. b_k) are summed into one
// residual block, so that a day's tens of thousands of rest windows cost a handful:
//
//   sum_w rho_w n_w / sigma^2 |m_w - sum_j beta_wj b_j|^2  =  x^T A x - 2 c^T x + const,
//
// (rho_w a robust weight), and with A = V D V^T the residual
//
//   r = D^(1/2) V^T x - D^(-1/2) V^T c
//
// has |r|^2 equal to it up to the constant. Parameters: the k bias blocks (3 doubles each).
struct RestGroupModel {
  Eigen::MatrixXd design;  // D^(1/2) V^T, 3k x 3k (rows of zero eigenvalues are zero)
  Eigen::VectorXd target;  // D^(-1/2) V^T c
};

// The axes do not mix (A = B kron I3), so the k x k knot information B is decomposed once
// and each eigenvector gives one residual per axis.
class RestGroupAccumulator {
 public:
  explicit RestGroupAccumulator(int block_count)
      : information_(Eigen::MatrixXd::Zero(block_count, block_count)),
        moment_(Eigen::MatrixXd::Zero(3, block_count)) {}

  // One rest window: its mean rate, the weight n_w rho_w / sigma^2, and its knot weights.
  void Add(const Eigen::Vector3d& mean_rate_rad_s, double weight, const std::vector<double>& knot_weights) {
    const Eigen::Map<const Eigen::VectorXd> beta(knot_weights.data(),
                                                 static_cast<Eigen::Index>(knot_weights.size()));
    information_.noalias() += weight * beta * beta.transpose();
    moment_.noalias() += weight * mean_rate_rad_s * beta.transpose();
  }

  RestGroupModel Model() const {
    const Eigen::Index k = information_.rows();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(information_);
    const Eigen::VectorXd& eigenvalues = solver.eigenvalues();
    const double floor = 1e-12 * std::max(1e-300, eigenvalues.cwiseAbs().maxCoeff());
    RestGroupModel model;
    model.design = Eigen::MatrixXd::Zero(3 * k, 3 * k);
    model.target = Eigen::VectorXd::Zero(3 * k);
    for (Eigen::Index i = 0; i < k; ++i) {
      if (eigenvalues[i] <= floor) continue;  // a direction no rest window sees
      const double root = std::sqrt(eigenvalues[i]);
      const Eigen::VectorXd u = solver.eigenvectors().col(i);
      for (Eigen::Index axis = 0; axis < 3; ++axis) {
        for (Eigen::Index j = 0; j < k; ++j) model.design(3 * i + axis, 3 * j + axis) = root * u[j];
        model.target[3 * i + axis] = moment_.row(axis).dot(u) / root;
      }
    }
    return model;
  }

 private:
  Eigen::MatrixXd information_;  // B = sum_w weight beta beta^T
  Eigen::MatrixXd moment_;       // sum_w weight m_w beta^T, one row per axis
};

class RestGroupBiasCost : public ceres::CostFunction {
 public:
  // `model` is read at each evaluation, so the caller can reweight between solves.
  RestGroupBiasCost(const RestGroupModel* model, int block_count) : model_(model) {
    set_num_residuals(3 * block_count);
    for (int j = 0; j < block_count; ++j) mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = num_residuals();
    Eigen::VectorXd x(n);
    for (int j = 0; j < n / 3; ++j) x.segment<3>(3 * j) = Eigen::Map<const Eigen::Vector3d>(parameters[j]);
    Eigen::Map<Eigen::VectorXd> r(residuals, n);
    r = model_->design * x - model_->target;
    if (jacobians == nullptr) return true;
    for (int j = 0; j < n / 3; ++j) {
      if (jacobians[j] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> jacobian(jacobians[j], n, 3);
      jacobian = model_->design.middleCols<3>(3 * j);
    }
    return true;
  }

 private:
  const RestGroupModel* model_;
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
