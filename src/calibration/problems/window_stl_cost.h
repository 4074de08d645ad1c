// The data term: one window's majorized, smoothed STL (problems/window_moments.h) as a
// 5-vector whose squared norm is the bound tr(P_u C(b)), scaled by the window's weight, less
// a part that depends on neither theta nor b (ConstantCost).
//
// Parameters: the four offset knots that touch the window's centre (1 double each, rad),
// then the bias blocks that touch it (3 doubles each, rad/s; one block for a constant bias,
// four for a bias spline). With knot weights alpha_i, beta_j:
//
//   theta = sum_i alpha_i theta_i,        b = sum_j beta_j b_j,
//   e1 = (cos theta, 0, -sin theta),      e2 = (0, 1, 0)     (an orthonormal basis of u's
//                                                             normal plane, so P_u = E E^T)
//
//   residual = sqrt(weight) [ L0^T e1 ; sqrt(m0) e1^T (b - m) ; sqrt(m0) e2^T (b - m) ]
//
// where L0 L0^T = C0. The bound is e1^T C0 e1 + e2^T C0 e2 + m0 |P_u (b - m)|^2; its
// middle term is constant, so it is left out of the residual (three rows of 8 that
// Ceres would otherwise carry through every Jacobian and J^T J) and given by
// ConstantCost. Derivatives: d e1 / d theta = -u, and e2 is constant.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

#include "shankcal/stl.h"

namespace shankcal::problems {

struct WindowStlModel {
  double weight = 0.0;  // window weight over the variance factor
  Eigen::Matrix3d scatter_root = Eigen::Matrix3d::Zero();  // L0
  double m0 = 0.0;
  Eigen::Vector3d mean_rate_rad_s = Eigen::Vector3d::Zero();
};

// The knot-weighted sums above, from a window cost's parameter blocks: theta from the
// four offset knots parameters[0..3], b from the bias blocks starting at
// parameters[first_bias_block] (WindowStlCost and TiltedWindowStlCost).
inline double KnotWeightedTheta(double const* const* parameters, const Eigen::Vector4d& weights) {
  double theta = 0.0;
  for (int i = 0; i < 4; ++i) theta += weights[i] * parameters[i][0];
  return theta;
}
inline Eigen::Vector3d KnotWeightedBias(double const* const* parameters,
                                        std::size_t first_bias_block,
                                        const std::vector<double>& weights) {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < weights.size(); ++j) {
    bias += weights[j] * Eigen::Map<const Eigen::Vector3d>(parameters[first_bias_block + j]);
  }
  return bias;
}

// The chain rule through those sums: each offset knot's column is its weight times
// d r / d theta, each bias block's its weight times d r / d b (null ones skipped).
template <int kRows>
void WriteKnotJacobians(double** jacobians, const Eigen::Matrix<double, kRows, 1>& d_theta,
                        const Eigen::Vector4d& theta_weights, std::size_t first_bias_block,
                        const Eigen::Matrix<double, kRows, 3>& d_bias,
                        const std::vector<double>& bias_weights) {
  for (int i = 0; i < 4; ++i) {
    if (jacobians[i] == nullptr) continue;
    Eigen::Map<Eigen::Matrix<double, kRows, 1>> jacobian(jacobians[i]);
    jacobian = theta_weights[i] * d_theta;
  }
  for (std::size_t j = 0; j < bias_weights.size(); ++j) {
    if (jacobians[first_bias_block + j] == nullptr) continue;
    Eigen::Map<Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>> jacobian(
        jacobians[first_bias_block + j]);
    jacobian = bias_weights[j] * d_bias;
  }
}

class WindowStlCost : public ceres::CostFunction {
 public:
  static constexpr int kResiduals = 5;

  // The bound's part that the residual leaves out: weight e2^T C0 e2.
  static double ConstantCost(const WindowStlModel& model) {
    return model.weight * model.scatter_root.row(1).squaredNorm();
  }

  // `model` is read at each evaluation, so the caller can reweight between solves.
  WindowStlCost(const WindowStlModel* model, const Eigen::Vector4d& theta_knot_weights,
                std::vector<double> bias_knot_weights)
      : model_(model), theta_weights_(theta_knot_weights),
        bias_weights_(std::move(bias_knot_weights)) {
    set_num_residuals(kResiduals);
    for (int i = 0; i < 4; ++i) mutable_parameter_block_sizes()->push_back(1);
    for (std::size_t j = 0; j < bias_weights_.size(); ++j) {
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double theta = KnotWeightedTheta(parameters, theta_weights_);
    const Eigen::Vector3d bias = KnotWeightedBias(parameters, 4, bias_weights_);
    const double scale = std::sqrt(model_->weight);
    const double root_m0 = std::sqrt(model_->m0);
    const Eigen::Vector3d u = FlexionAxis(theta);
    const Eigen::Vector3d e1(std::cos(theta), 0.0, -std::sin(theta));
    const Eigen::Matrix3d& l0 = model_->scatter_root;
    const Eigen::Vector3d offset = bias - model_->mean_rate_rad_s;

    Eigen::Map<Eigen::Matrix<double, kResiduals, 1>> r(residuals);
    r.segment<3>(0) = scale * (l0.transpose() * e1);
    r[3] = scale * root_m0 * e1.dot(offset);
    r[4] = scale * root_m0 * offset.y();
    if (jacobians == nullptr) return true;

    // d r / d theta; each theta knot's column is this times its weight.
    Eigen::Matrix<double, kResiduals, 1> d_theta = Eigen::Matrix<double, kResiduals, 1>::Zero();
    d_theta.segment<3>(0) = -scale * (l0.transpose() * u);
    d_theta[3] = -scale * root_m0 * u.dot(offset);
    // d r / d b: only the last two rows depend on the bias.
    Eigen::Matrix<double, kResiduals, 3> d_bias = Eigen::Matrix<double, kResiduals, 3>::Zero();
    d_bias.row(3) = scale * root_m0 * e1.transpose();
    d_bias.row(4) = scale * root_m0 * Eigen::RowVector3d::UnitY();
    WriteKnotJacobians<kResiduals>(jacobians, d_theta, theta_weights_, 4, d_bias, bias_weights_);
    return true;
  }

 private:
  const WindowStlModel* model_;
  Eigen::Vector4d theta_weights_;
  std::vector<double> bias_weights_;
};

}  // namespace shankcal::problems

namespace shankcal::problems {

// The windows that touch the same offset knots and the same bias blocks, as one residual
// block of Member::kResiduals (5; 8 with the tilt, tilted_window_stl_cost.h) residuals per
// window: the same sum of squares as one block per window, but Ceres' per-block costs
// (ordering, Jacobian layout, the J^T J pattern) are paid once per knot span instead of
// once per second of walking.
template <typename Member = WindowStlCost>
class WindowGroupStlCost : public ceres::CostFunction {
 public:
  // All members must share the parameter blocks of the first one.
  explicit WindowGroupStlCost(std::vector<std::unique_ptr<Member>> members)
      : members_(std::move(members)) {
    set_num_residuals(Member::kResiduals * static_cast<int>(members_.size()));
    *mutable_parameter_block_sizes() = members_.front()->parameter_block_sizes();
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    std::vector<double*> member_jacobians(sizes.size(), nullptr);
    for (std::size_t m = 0; m < members_.size(); ++m) {
      const std::size_t row = m * Member::kResiduals;
      if (jacobians != nullptr) {
        for (std::size_t j = 0; j < sizes.size(); ++j) {
          member_jacobians[j] =
              jacobians[j] == nullptr ? nullptr : jacobians[j] + row * static_cast<std::size_t>(sizes[j]);
        }
      }
      if (!members_[m]->Evaluate(parameters, residuals + row,
                                 jacobians == nullptr ? nullptr : member_jacobians.data())) {
        return false;
      }
    }
    return true;
  }

 private:
  std::vector<std::unique_ptr<Member>> members_;
};

}  // namespace shankcal::problems
