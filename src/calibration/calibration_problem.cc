// The Ceres problem of one solve (src/calibration/calibration_problem.h).
#include "calibration/calibration_problem.h"

#include <cmath>

#include "shankcal/angles.h"

namespace shankcal::internal {

CalibrationProblem::CalibrationProblem(ParameterLayout& layout, const Segmentation& segmentation,
                                       const std::vector<std::size_t>& rest,
                                       const CalibrationOptions& options)
    : window_models_(layout.links.size()) {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  const auto& windows = segmentation.windows;
  auto& links = layout.links;
  auto& bias = layout.bias;

  // Consecutive windows on the same offset knots and bias blocks share one residual block.
  auto blocks_of = [&](const WindowLink& link) {
    std::vector<double*> blocks;
    auto& knots = layout.pieces[link.piece].spline.mutable_knots();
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
    group.push_back(std::make_unique<problems::WindowStlCost>(&window_models_[i], links[i].theta.weights,
                                                              links[i].bias_weights));
  }
  flush();

  // Rest windows measure the bias, summed per set of bias knots (problems/priors.h).
  for (std::size_t w : rest) {
    RestGroup window_group;
    std::vector<double> weights;
    bias.Link(windows[w].t_center_s(), window_group.knots, weights);
    if (rest_groups_.empty() || rest_groups_.back().knots != window_group.knots) {
      rest_groups_.push_back(std::move(window_group));
    }
    rest_groups_.back().windows.push_back(w);
    rest_groups_.back().knot_weights.push_back(std::move(weights));
  }
  rest_models_ = FixedArray<problems::RestGroupModel>(rest_groups_.size());
  for (std::size_t g = 0; g < rest_groups_.size(); ++g) {
    std::vector<double*> blocks;
    for (int knot : rest_groups_[g].knots) blocks.push_back(bias.Block(knot));
    auxiliary_blocks_.push_back(problem_->AddResidualBlock(
        new problems::RestGroupBiasCost(&rest_models_[g], static_cast<int>(blocks.size())),
        nullptr, blocks));
  }

  // Offset smoothness: a random walk between consecutive knots of each piece.
  const double spacing_h = options.knot_spacing_s / 3600.0;
  const double sigma_step_rad =
      options.offset_random_walk_deg_sqrt_h * std::sqrt(spacing_h) * kDegToRad;
  for (Piece& piece : layout.pieces) {
    auto& knots = piece.spline.mutable_knots();
    for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
      auxiliary_blocks_.push_back(problem_->AddResidualBlock(
          new problems::RandomWalkPrior<1>(sigma_step_rad), nullptr, knots[j].data(),
          knots[j + 1].data()));
    }
  }

  const double bias_prior_rad_s = options.bias_prior_deg_s * kDegToRad;
  for (int j = 0; j < bias.BlockCount(); ++j) {
    auxiliary_blocks_.push_back(problem_->AddResidualBlock(
        new problems::ZeroMeanPrior<3>(bias_prior_rad_s), nullptr, bias.Block(j)));
  }
  if (bias.model == BiasModel::kSpline) {
    const double bias_spacing_h = options.bias_knot_spacing_s / 3600.0;
    const double sigma_bias_step = options.bias_random_walk_deg_s_sqrt_h *
                                   std::sqrt(bias_spacing_h) * kDegToRad;
    for (int j = 0; j + 1 < bias.BlockCount(); ++j) {
      auxiliary_blocks_.push_back(problem_->AddResidualBlock(
          new problems::RandomWalkPrior<3>(sigma_bias_step), nullptr, bias.Block(j),
          bias.Block(j + 1)));
    }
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
