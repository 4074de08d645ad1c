// The data term with the band's tilt (--estimate-tilt): one window's majorized, smoothed
// STL (problems/window_moments.h) about the tilted flexion axis (shankcal/leg_frame.h)
//
//   u(theta, tilt) = T u0(theta),  T = R_x(-tilt),  u0(theta) = (sin theta, 0, cos theta),
//
// as an 8-vector whose squared norm is the whole bound tr(P_u C(b)), scaled by the window's
// weight. WindowStlCost (window_stl_cost.h) is this at tilt 0, less the bound's part that
// does not depend on theta there; with a tilt it does, so nothing is left out.
//
// Parameters: the four offset knots that touch the window's centre (1 double each, rad),
// the recording's tilt (1 double, rad), then the bias blocks that touch it (3 doubles
// each, rad/s). With knot weights alpha_i, beta_j:
//
//   theta = sum_i alpha_i theta_i,        b = sum_j beta_j b_j,
//   e1 = T (cos theta, 0, -sin theta),    e2 = T (0, 1, 0)   (an orthonormal basis of u's
//                                                            normal plane: P_u = E E^T)
//
//   residual = sqrt(weight) [ L0^T e1 ; L0^T e2 ; sqrt(m0) e1^T (b - m) ; sqrt(m0) e2^T (b - m) ]
//
// where L0 L0^T = C0, so that |residual|^2 = weight (e1^T C0 e1 + e2^T C0 e2
// + m0 |P_u (b - m)|^2) = weight tr(P_u C(b)). Derivatives: d e1 / d theta = -u, and, since
// d T / d tilt = -[e_x]x T, d e / d tilt = -e_x x e for e1 and e2.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

#include "calibration/problems/window_stl_cost.h"
#include "shankcal/leg_frame.h"

namespace shankcal::problems {

class TiltedWindowStlCost : public ceres::CostFunction {
 public:
  static constexpr int kResiduals = 8;

  // `model` is read at each evaluation, so the caller can reweight between solves.
  TiltedWindowStlCost(const WindowStlModel* model, const Eigen::Vector4d& theta_knot_weights,
                      std::vector<double> bias_knot_weights)
      : model_(model), theta_weights_(theta_knot_weights),
        bias_weights_(std::move(bias_knot_weights)) {
    set_num_residuals(kResiduals);
    for (int i = 0; i < 5; ++i) mutable_parameter_block_sizes()->push_back(1);
    for (std::size_t j = 0; j < bias_weights_.size(); ++j) {
      mutable_parameter_block_sizes()->push_back(3);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double theta = KnotWeightedTheta(parameters, theta_weights_);
    const double tilt = parameters[4][0];
    const Eigen::Vector3d bias = KnotWeightedBias(parameters, 5, bias_weights_);
    const double scale = std::sqrt(model_->weight);
    const double root_m0 = std::sqrt(model_->m0);
    const double ct = std::cos(tilt), st = std::sin(tilt);
    // T = R_x(-tilt) applied to (cos theta, 0, -sin theta), (0, 1, 0), u0(theta).
    const Eigen::Vector3d e1(std::cos(theta), -st * std::sin(theta), -ct * std::sin(theta));
    const Eigen::Vector3d e2(0.0, ct, -st);
    const Eigen::Vector3d u = TiltedFlexionAxis(theta, tilt);
    const Eigen::Matrix3d& l0 = model_->scatter_root;
    const Eigen::Vector3d offset = bias - model_->mean_rate_rad_s;

    Eigen::Map<Eigen::Matrix<double, kResiduals, 1>> r(residuals);
    r.segment<3>(0) = scale * (l0.transpose() * e1);
    r.segment<3>(3) = scale * (l0.transpose() * e2);
    r[6] = scale * root_m0 * e1.dot(offset);
    r[7] = scale * root_m0 * e2.dot(offset);
    if (jacobians == nullptr) return true;

    // d r / d theta; each theta knot's column is this times its weight.
    Eigen::Matrix<double, kResiduals, 1> d_theta = Eigen::Matrix<double, kResiduals, 1>::Zero();
    d_theta.segment<3>(0) = -scale * (l0.transpose() * u);
    d_theta[6] = -scale * root_m0 * u.dot(offset);
    // d r / d tilt.
    if (jacobians[4] != nullptr) {
      const Eigen::Vector3d d_e1 = -Eigen::Vector3d::UnitX().cross(e1);
      const Eigen::Vector3d d_e2 = -Eigen::Vector3d::UnitX().cross(e2);
      Eigen::Map<Eigen::Matrix<double, kResiduals, 1>> jacobian(jacobians[4]);
      jacobian.segment<3>(0) = scale * (l0.transpose() * d_e1);
      jacobian.segment<3>(3) = scale * (l0.transpose() * d_e2);
      jacobian[6] = scale * root_m0 * d_e1.dot(offset);
      jacobian[7] = scale * root_m0 * d_e2.dot(offset);
    }
    // d r / d b: only the last two rows depend on the bias.
    Eigen::Matrix<double, kResiduals, 3> d_bias = Eigen::Matrix<double, kResiduals, 3>::Zero();
    d_bias.row(6) = scale * root_m0 * e1.transpose();
    d_bias.row(7) = scale * root_m0 * e2.transpose();
    WriteKnotJacobians<kResiduals>(jacobians, d_theta, theta_weights_, 5, d_bias, bias_weights_);
    return true;
  }

 private:
  const WindowStlModel* model_;
  Eigen::Vector4d theta_weights_;
  std::vector<double> bias_weights_;
};

}  // namespace shankcal::problems
