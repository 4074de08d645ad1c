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

// A random walk with drift between consecutive knots of a scalar spline:
//
//   residual = (x_{j+1} - x_j - delta) / sigma_step,
//
// delta the drift per knot interval, one parameter shared by every pair of the recording.
// A band creeps steadily (about 10 degrees over 14 hours), and a walk without drift is
// flat where its data end: at a piece's edge the spline then lags a steady creep by about
// one knot interval, which a step measured between two edges adds to its size (+0.33 deg
// for a 2 deg ramp over 16 minutes of NCSU s004_02; benchmarks/README.md).
// Parameters: x_j, x_{j+1}, delta (one double each).
class DriftingRandomWalkPrior : public ceres::SizedCostFunction<1, 1, 1, 1> {
 public:
  explicit DriftingRandomWalkPrior(double sigma_step) : inverse_sigma_(1.0 / sigma_step) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = inverse_sigma_ * (parameters[1][0] - parameters[0][0] - parameters[2][0]);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) jacobians[0][0] = -inverse_sigma_;
    if (jacobians[1] != nullptr) jacobians[1][0] = inverse_sigma_;
    if (jacobians[2] != nullptr) jacobians[2][0] = -inverse_sigma_;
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

// The same observation, with its walking bout's own offset beta (a random effect):
//
//   residual = sqrt(information) (sum_i alpha_i theta_i + beta - theta_window).
//
// A bout's pace, turning and terrain move all its windows' optima together, so windows of
// one bout do not average out as independent ones do.
// Parameters: the four knots, then beta (one double each).
class WindowAxisObservationInBout : public ceres::SizedCostFunction<1, 1, 1, 1, 1, 1> {
 public:
  WindowAxisObservationInBout(double theta_window_rad, double information,
                              const Eigen::Vector4d& knot_weights)
      : theta_window_rad_(theta_window_rad), root_information_(std::sqrt(information)),
        knot_weights_(knot_weights) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double theta = parameters[4][0];
    for (int i = 0; i < 4; ++i) theta += knot_weights_[i] * parameters[i][0];
    residuals[0] = root_information_ * (theta - theta_window_rad_);
    if (jacobians == nullptr) return true;
    for (int i = 0; i < 4; ++i) {
      if (jacobians[i] != nullptr) jacobians[i][0] = root_information_ * knot_weights_[i];
    }
    if (jacobians[4] != nullptr) jacobians[4][0] = root_information_;
    return true;
  }

 private:
  double theta_window_rad_;
  double root_information_;
  Eigen::Vector4d knot_weights_;
};

// A zero-mean prior on one scalar: residual = x / sigma.
class ZeroMeanPrior : public ceres::SizedCostFunction<1, 1> {
 public:
  explicit ZeroMeanPrior(double sigma) : inverse_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = inverse_sigma_ * parameters[0][0];
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = inverse_sigma_;
    return true;
  }

 private:
  double inverse_sigma_;
};

}  // namespace shankcal::problems
