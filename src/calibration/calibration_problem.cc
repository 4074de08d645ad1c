// The Ceres problem of one solve (src/calibration/calibration_problem.h).
#include "calibration/calibration_problem.h"

#include <cmath>

#include "calibration/problems/tilted_window_stl_cost.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

CalibrationProblem::CalibrationProblem(ParameterLayout& layout, const CalibrationOptions& options)
    : window_models_(layout.links.size()) {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  auto& links = layout.links;
  auto& bias = layout.bias;

  // Consecutive windows on the same offset knots and bias blocks share one residual block.
  // With the tilt estimated, every window's cost also takes the one tilt block
  // (problems/tilted_window_stl_cost.h).
  auto blocks_of = [&](const WindowLink& link) {
    std::vector<double*> blocks;
    auto& knots = layout.pieces[link.piece].spline.mutable_knots();
    for (int k = 0; k < 4; ++k) blocks.push_back(knots[link.theta.first_knot + k].data());
    if (layout.estimate_tilt) blocks.push_back(&layout.tilt_rad);
    for (int knot : link.bias_knots) blocks.push_back(bias.Block(knot));
    return blocks;
  };
  const auto add_windows = [&](auto make_cost) {
    using Cost = typename decltype(make_cost(links[0], window_models_[0]))::element_type;
    std::vector<std::unique_ptr<Cost>> group;
    std::vector<double*> group_blocks;
    auto flush = [&]() {
      if (group.empty()) return;
      problem_->AddResidualBlock(new problems::WindowGroupStlCost<Cost>(std::move(group)),
                                 nullptr, group_blocks);
      group.clear();
    };
    for (std::size_t i = 0; i < links.size(); ++i) {
      const std::vector<double*> blocks = blocks_of(links[i]);
      if (blocks != group_blocks) flush();
      group_blocks = blocks;
      group.push_back(make_cost(links[i], window_models_[i]));
    }
    flush();
  };
  if (layout.estimate_tilt) {
    add_windows([](const WindowLink& link, const problems::WindowStlModel& model) {
      return std::make_unique<problems::TiltedWindowStlCost>(&model, link.theta.weights,
                                                             link.bias_weights);
    });
  } else {
    add_windows([](const WindowLink& link, const problems::WindowStlModel& model) {
      return std::make_unique<problems::WindowStlCost>(&model, link.theta.weights,
                                                       link.bias_weights);
    });
  }

  // The bias is estimated before (bias_estimate.h) and held here.
  for (int j = 0; j < bias.BlockCount(); ++j) {
    if (problem_->HasParameterBlock(bias.Block(j))) problem_->SetParameterBlockConstant(bias.Block(j));
  }

  // Offset smoothness: a random walk, with the recording's drift, between consecutive
  // knots of each piece.
  const double spacing_h = options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  for (Piece& piece : layout.pieces) {
    auto& knots = piece.spline.mutable_knots();
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      auxiliary_blocks_.push_back(problem_->AddResidualBlock(
          new problems::DriftingRandomWalkPrior(sigma_step_rad), nullptr, knots[j].data(),
          knots[j + 1].data(), &layout.offset_drift_rad_per_knot));
    }
  }
  if (layout.estimate_offset_drift) {
    auxiliary_blocks_.push_back(problem_->AddResidualBlock(
        new problems::ZeroMeanPrior(DriftPriorRadPerKnot(options)), nullptr,
        &layout.offset_drift_rad_per_knot));
  } else {
    problem_->SetParameterBlockConstant(&layout.offset_drift_rad_per_knot);
  }
}

double CalibrationProblem::AuxiliaryCost() {
  double auxiliary = 0.0;
  ceres::Problem::EvaluateOptions evaluate_options;
  evaluate_options.residual_blocks = auxiliary_blocks_;
  evaluate_options.apply_loss_function = true;
  problem_->Evaluate(evaluate_options, &auxiliary, nullptr, nullptr, nullptr);
  return auxiliary;
}

}  // namespace shankcal::internal
