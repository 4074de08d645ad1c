// Jacobian checks for every hand-written Ceres cost function in problems/: each one is
// probed by ceres::GradientChecker (Ridders' finite differences) at several random points.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/numeric_diff_options.h>

#include "calibration/problems/priors.h"
#include "calibration/problems/tilted_window_stl_cost.h"
#include "calibration/problems/window_stl_cost.h"
#include "shankcal/angles.h"
#include "shankcal/uniform_bspline.h"

namespace shankcal {
namespace {

// Relative precision of every Jacobian check. Ridders' extrapolation reaches ~1e-10 on
// these smooth residuals, so 1e-6 leaves room without hiding a wrong term.
constexpr double kJacobianPrecision = 1e-6;
constexpr int kProbesPerCase = 8;

const std::vector<const ceres::Manifold*>* const kNoManifolds = nullptr;

// Parameter storage for one probe: blocks of the cost's sizes, and the pointer array.
struct ParameterBlocks {
  std::vector<std::vector<double>> values;
  std::vector<const double*> pointers;

  ParameterBlocks(const ceres::CostFunction& cost, std::mt19937_64& rng, double scale) {
    std::uniform_real_distribution<double> value(-scale, scale);
    for (const int size : cost.parameter_block_sizes()) {
      values.emplace_back(static_cast<std::size_t>(size));
      for (double& v : values.back()) v = value(rng);
    }
    for (const auto& block : values) pointers.push_back(block.data());
  }
  const double* const* data() const { return pointers.data(); }
};

// Probes `cost` at kProbesPerCase random points (uniform in +-scale per parameter).
void ExpectJacobiansMatch(const ceres::CostFunction& cost, std::uint64_t seed, double scale) {
  std::mt19937_64 rng(seed);
  const ceres::GradientChecker checker(&cost, kNoManifolds, ceres::NumericDiffOptions());
  for (int probe = 0; probe < kProbesPerCase; ++probe) {
    const ParameterBlocks parameters(cost, rng, scale);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters.data(), kJacobianPrecision, &results))
        << "probe " << probe << ": " << results.error_log;
    EXPECT_TRUE(results.return_value);
    EXPECT_LT(results.maximum_relative_error, kJacobianPrecision);
  }
}

// A window model shaped like a real one: L0 a symmetric root of a random PSD scatter,
// m0 and the mean rate of gait magnitudes.
problems::WindowStlModel RandomWindowModel(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i) = normal(rng);
  problems::WindowStlModel model;
  model.weight = 0.3 + 3.0 * uniform(rng);
  model.scatter_root = 0.5 * (a + a.transpose());  // any L0 works; symmetric like the real one
  model.m0 = 0.5 + 20.0 * uniform(rng);
  model.mean_rate_rad_s = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  return model;
}

std::vector<double> ToVector(const Eigen::Vector4d& weights) {
  return {weights[0], weights[1], weights[2], weights[3]};
}

TEST(WindowStlCostJacobian, ConstantBiasPassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0x57c0417;
  std::mt19937_64 rng(kSeed);
  const Eigen::Vector4d theta_weights = UniformCubicBSpline<1>::BlendingWeights(0.37);
  for (int trial = 0; trial < 4; ++trial) {
    const problems::WindowStlModel model = RandomWindowModel(rng);
    const problems::WindowStlCost cost(&model, theta_weights, {1.0});
    ASSERT_EQ(cost.num_residuals(), problems::WindowStlCost::kResiduals);
    ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<std::int32_t>{1, 1, 1, 1, 3}));
    // Knots over +-pi: the checker sees every quadrant of the offset.
    ExpectJacobiansMatch(cost, kSeed + static_cast<std::uint64_t>(trial), kPi);
  }
}

TEST(WindowStlCostJacobian, BiasSplinePassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0x5b11e4;
  std::mt19937_64 rng(kSeed);
  const Eigen::Vector4d theta_weights = UniformCubicBSpline<1>::BlendingWeights(0.81);
  const std::vector<double> bias_weights =
      ToVector(UniformCubicBSpline<1>::BlendingWeights(0.37));
  for (int trial = 0; trial < 4; ++trial) {
    const problems::WindowStlModel model = RandomWindowModel(rng);
    const problems::WindowStlCost cost(&model, theta_weights, bias_weights);
    ASSERT_EQ(cost.parameter_block_sizes(),
              (std::vector<std::int32_t>{1, 1, 1, 1, 3, 3, 3, 3}));
    ExpectJacobiansMatch(cost, kSeed + static_cast<std::uint64_t>(trial), kPi);
  }
}

// The checker is only worth something if it catches a wrong term at this precision: drop
// the bias part of d r3 / d theta (-sqrt(w m0) u.(b - m)), the easiest term to forget.
class ForgetfulWindowStlCost : public ceres::CostFunction {
 public:
  explicit ForgetfulWindowStlCost(const problems::WindowStlCost* inner) : inner_(inner) {
    set_num_residuals(inner->num_residuals());
    *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
    if (jacobians != nullptr) {
      for (int i = 0; i < 4; ++i) {
        if (jacobians[i] != nullptr) jacobians[i][3] = 0.0;
      }
    }
    return true;
  }

 private:
  const problems::WindowStlCost* inner_;
};

TEST(WindowStlCostJacobian, TheCheckerRejectsAJacobianWithAMissingTerm) {
  constexpr std::uint64_t kSeed = 0xbad7e57;
  std::mt19937_64 rng(kSeed);
  const problems::WindowStlModel model = RandomWindowModel(rng);
  const problems::WindowStlCost cost(&model, UniformCubicBSpline<1>::BlendingWeights(0.37),
                                     {1.0});
  const ForgetfulWindowStlCost wrong(&cost);
  const ceres::GradientChecker checker(&wrong, kNoManifolds, ceres::NumericDiffOptions());
  for (int probe = 0; probe < kProbesPerCase; ++probe) {
    const ParameterBlocks parameters(wrong, rng, kPi);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_FALSE(checker.Probe(parameters.data(), kJacobianPrecision, &results));
    EXPECT_GT(results.maximum_relative_error, 1e-3);
  }
}

// COLMAP's habit: NaN-filled buffers, so an entry the cost forgets to write shows up.
// Requesting only some Jacobian blocks must not change the blocks that are requested.
TEST(WindowStlCost, WritesEveryOutputAndHonoursMissingJacobianBlocks) {
  constexpr std::uint64_t kSeed = 0xfa11ed;
  std::mt19937_64 rng(kSeed);
  const problems::WindowStlModel model = RandomWindowModel(rng);
  const std::vector<double> bias_weights =
      ToVector(UniformCubicBSpline<1>::BlendingWeights(0.37));
  const problems::WindowStlCost cost(&model, UniformCubicBSpline<1>::BlendingWeights(0.62),
                                     bias_weights);
  const ParameterBlocks parameters(cost, rng, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t blocks = cost.parameter_block_sizes().size();

  constexpr std::size_t kRows = problems::WindowStlCost::kResiduals;
  std::vector<double> residuals(kRows, nan);
  std::vector<std::vector<double>> full(blocks);
  std::vector<double*> full_pointers;
  for (std::size_t i = 0; i < blocks; ++i) {
    full[i].assign(kRows * static_cast<std::size_t>(cost.parameter_block_sizes()[i]), nan);
    full_pointers.push_back(full[i].data());
  }
  ASSERT_TRUE(cost.Evaluate(parameters.data(), residuals.data(), full_pointers.data()));
  for (double r : residuals) EXPECT_TRUE(std::isfinite(r));
  for (const auto& block : full) {
    for (double j : block) EXPECT_TRUE(std::isfinite(j));
  }

  // Residuals alone are the same with and without Jacobians.
  std::vector<double> plain(kRows, nan);
  ASSERT_TRUE(cost.Evaluate(parameters.data(), plain.data(), nullptr));
  for (std::size_t i = 0; i < kRows; ++i) EXPECT_EQ(plain[i], residuals[i]);

  // Every other block requested (theta knot 1 and 3, bias knot 1 and 3).
  std::vector<std::vector<double>> partial(blocks);
  std::vector<double*> partial_pointers(blocks, nullptr);
  for (std::size_t i = 1; i < blocks; i += 2) {
    partial[i].assign(full[i].size(), nan);
    partial_pointers[i] = partial[i].data();
  }
  ASSERT_TRUE(cost.Evaluate(parameters.data(), plain.data(), partial_pointers.data()));
  for (std::size_t i = 1; i < blocks; i += 2) {
    for (std::size_t e = 0; e < full[i].size(); ++e) EXPECT_EQ(partial[i][e], full[i][e]);
  }
}

TEST(RandomWalkPriorJacobian, OneAndThreeDimensionsPassTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0x4a1d3a;
  const problems::RandomWalkPrior<1> scalar(0.02);
  const problems::RandomWalkPrior<3> vector(0.7);
  ExpectJacobiansMatch(scalar, kSeed, 1.5);
  ExpectJacobiansMatch(vector, kSeed + 1, 0.1);

  const double x0[3] = {0.1, -0.2, 0.3};
  const double x1[3] = {0.4, 0.2, -0.1};
  const double* parameters[2] = {x0, x1};
  double residuals[3];
  ASSERT_TRUE(vector.Evaluate(parameters, residuals, nullptr));
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(residuals[d], (x1[d] - x0[d]) / 0.7, 1e-15);
  ASSERT_TRUE(scalar.Evaluate(parameters, residuals, nullptr));
  EXPECT_NEAR(residuals[0], (x1[0] - x0[0]) / 0.02, 1e-13);
}

// The drift is subtracted from each knot difference: a spline that rises by exactly the
// drift per knot interval costs nothing.
TEST(DriftingRandomWalkPriorJacobian, PassesTheGradientCheckerAndIsZeroOnTheDrift) {
  const problems::DriftingRandomWalkPrior prior(0.006);
  ExpectJacobiansMatch(prior, 0x4a1d3b, 0.05);

  const double x0 = 0.1, x1 = 0.104, on_the_drift = 0.004, flat = 0.0;
  const double* along[3] = {&x0, &x1, &on_the_drift};
  const double* without[3] = {&x0, &x1, &flat};
  double residual = 1.0;
  ASSERT_TRUE(prior.Evaluate(along, &residual, nullptr));
  EXPECT_NEAR(residual, 0.0, 1e-12);
  ASSERT_TRUE(prior.Evaluate(without, &residual, nullptr));
  EXPECT_NEAR(residual, 0.004 / 0.006, 1e-12);
}

// A group of windows is the members' residuals stacked, with the same Jacobians.
TEST(WindowGroupStlCost, StacksItsMembersAndPassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0x9a0b;
  std::mt19937_64 rng(kSeed);
  std::vector<problems::WindowStlModel> models;
  for (int m = 0; m < 3; ++m) models.push_back(RandomWindowModel(rng));
  const std::vector<double> bias_weights = ToVector(UniformCubicBSpline<1>::BlendingWeights(0.37));
  std::vector<std::unique_ptr<problems::WindowStlCost>> members;
  for (int m = 0; m < 3; ++m) {
    members.push_back(std::make_unique<problems::WindowStlCost>(
        &models[m], UniformCubicBSpline<1>::BlendingWeights(0.2 + 0.3 * m), bias_weights));
  }
  const problems::WindowStlCost second(&models[1], UniformCubicBSpline<1>::BlendingWeights(0.5),
                                       bias_weights);
  const problems::WindowGroupStlCost group(std::move(members));
  ExpectJacobiansMatch(group, kSeed, 0.1);

  const ParameterBlocks parameters(group, rng, 0.1);
  std::vector<double> stacked(static_cast<std::size_t>(group.num_residuals()));
  ASSERT_TRUE(group.Evaluate(parameters.data(), stacked.data(), nullptr));
  double alone[problems::WindowStlCost::kResiduals];
  ASSERT_TRUE(second.Evaluate(parameters.data(), alone, nullptr));
  for (int r = 0; r < problems::WindowStlCost::kResiduals; ++r) {
    EXPECT_EQ(stacked[problems::WindowStlCost::kResiduals + r], alone[r]);
  }
}

// The tilted window term (--estimate-tilt): its Jacobians, including the tilt's, against
// finite differences, with a constant bias and a bias spline.
TEST(TiltedWindowStlCostJacobian, PassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0x7117ed;
  std::mt19937_64 rng(kSeed);
  const std::vector<double> spline_weights =
      ToVector(UniformCubicBSpline<1>::BlendingWeights(0.37));
  for (int trial = 0; trial < 4; ++trial) {
    const problems::WindowStlModel model = RandomWindowModel(rng);
    const problems::TiltedWindowStlCost cost(
        &model, UniformCubicBSpline<1>::BlendingWeights(0.81),
        trial % 2 == 0 ? std::vector<double>{1.0} : spline_weights);
    ASSERT_EQ(cost.num_residuals(), problems::TiltedWindowStlCost::kResiduals);
    ASSERT_EQ(cost.parameter_block_sizes()[4], 1);  // the tilt
    ExpectJacobiansMatch(cost, kSeed + static_cast<std::uint64_t>(trial), kPi);
  }
}

// Its squared norm is the whole bound tr(P_u C(b)) about u(theta, tilt); at tilt 0 that is
// WindowStlCost's plus the part it leaves out (ConstantCost).
TEST(TiltedWindowStlCost, IsTheWholeBoundAndWindowStlCostAtTiltZero) {
  constexpr std::uint64_t kSeed = 0x7117;
  std::mt19937_64 rng(kSeed);
  for (int trial = 0; trial < 4; ++trial) {
    const problems::WindowStlModel model = RandomWindowModel(rng);
    const Eigen::Vector4d weights = UniformCubicBSpline<1>::BlendingWeights(0.4);
    const problems::TiltedWindowStlCost tilted(&model, weights, {1.0});
    const problems::WindowStlCost plain(&model, weights, {1.0});
    const double knots[4] = {0.3, 0.35, 0.4, 0.45};
    const Eigen::Vector3d bias(0.01, -0.02, 0.03);
    for (const double tilt : {0.0, 0.14, -0.3}) {
      const double* parameters[6] = {&knots[0], &knots[1], &knots[2], &knots[3], &tilt,
                                     bias.data()};
      double r[problems::TiltedWindowStlCost::kResiduals];
      ASSERT_TRUE(tilted.Evaluate(parameters, r, nullptr));
      double norm2 = 0.0;
      for (double v : r) norm2 += v * v;
      double theta = 0.0;
      for (int i = 0; i < 4; ++i) theta += weights[i] * knots[i];
      const Eigen::Vector3d u = TiltedFlexionAxis(theta, tilt);
      const Eigen::Vector3d offset = bias - model.mean_rate_rad_s;
      const Eigen::Matrix3d c = model.scatter_root * model.scatter_root.transpose() +
                                model.m0 * offset * offset.transpose();
      const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - u * u.transpose();
      EXPECT_NEAR(norm2, model.weight * (p * c).trace(), 1e-9 * (1.0 + norm2));
      if (tilt != 0.0) continue;
      const double* plain_parameters[5] = {&knots[0], &knots[1], &knots[2], &knots[3],
                                           bias.data()};
      double q[problems::WindowStlCost::kResiduals];
      ASSERT_TRUE(plain.Evaluate(plain_parameters, q, nullptr));
      double plain2 = problems::WindowStlCost::ConstantCost(model);
      for (double v : q) plain2 += v * v;
      EXPECT_NEAR(norm2, plain2, 1e-9 * (1.0 + norm2));
    }
  }
}

// The summed rest term, against the rest windows it sums.
TEST(WindowAxisObservationJacobian, PassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0xa815;
  const Eigen::Vector4d weights = UniformCubicBSpline<1>::BlendingWeights(0.37);
  const problems::WindowAxisObservation observation(0.21, 450.0, weights);
  ExpectJacobiansMatch(observation, kSeed, 1.0);
  // All knots at theta_window: zero residual (the weights sum to one).
  const double knot = 0.21;
  const double* parameters[4] = {&knot, &knot, &knot, &knot};
  double residual = 1.0;
  ASSERT_TRUE(observation.Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, 0.0, 1e-12);
}

TEST(WindowAxisObservationInBoutJacobian, PassesTheGradientChecker) {
  constexpr std::uint64_t kSeed = 0xb0a7;
  const Eigen::Vector4d weights = UniformCubicBSpline<1>::BlendingWeights(0.61);
  const problems::WindowAxisObservationInBout observation(0.21, 450.0, weights);
  ExpectJacobiansMatch(observation, kSeed, 1.0);
  // The knots 0.03 below theta_window, the bout's own offset making up the rest: zero.
  const double knot = 0.18, beta = 0.03;
  const double* parameters[5] = {&knot, &knot, &knot, &knot, &beta};
  double residual = 1.0;
  ASSERT_TRUE(observation.Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, 0.0, 1e-12);
}

TEST(ZeroMeanPriorJacobian, PassesTheGradientChecker) {
  const problems::ZeroMeanPrior prior(0.004);
  ExpectJacobiansMatch(prior, 0x5e70, 0.01);
  const double x = 0.002;
  const double* parameters[1] = {&x};
  double residual = 0.0;
  ASSERT_TRUE(prior.Evaluate(parameters, &residual, nullptr));
  EXPECT_DOUBLE_EQ(residual, 0.5);
}

}  // namespace
}  // namespace shankcal
