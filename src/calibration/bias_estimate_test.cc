// The bias from rest and priors, on rest windows whose bias is known
// (src/calibration/bias_estimate.h).
#include "calibration/bias_estimate.h"

#include <random>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// `count` one-second windows of 100 samples; the windows in `rest` are rest windows with
// mean rate `bias` plus `scatter_deg_s` of sway and per-axis noise `noise_deg_s`.
struct Fixture {
  Fixture(std::size_t count, const std::vector<std::size_t>& rest_windows,
          const Eigen::Vector3d& bias_rad_s, double scatter_deg_s, double noise_deg_s,
          std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> sway(0.0, scatter_deg_s * kDegToRad);
    for (std::size_t w = 0; w < count; ++w) {
      Window window;
      window.first_step = 100 * w;
      window.end_step = 100 * (w + 1);
      window.t_start_s = static_cast<double>(w);
      window.t_end_s = static_cast<double>(w + 1);
      segmentation.windows.push_back(window);
    }
    classes.features.resize(count);
    classes.roles.assign(count, WindowRole::kInformative);
    for (std::size_t w : rest_windows) {
      classes.roles[w] = WindowRole::kRest;
      classes.rest.push_back(w);
      classes.features[w].mean_rate_rad_s = bias_rad_s + Eigen::Vector3d(sway(rng), sway(rng), sway(rng));
      classes.features[w].spread_rad_s = std::sqrt(3.0) * noise_deg_s * kDegToRad;
      classes.features[w].steps = segmentation.windows[w].step_count();
    }
  }
  Segmentation segmentation;
  WindowClasses classes;
};

const Eigen::Vector3d kBias = Eigen::Vector3d(0.3, -0.2, 0.5) * kDegToRad;

TEST(EstimateBias, AFewSecondsOfRestGiveTheBiasWhateverTheWalkingAround) {
  // 4 rest windows among 3600: the STL of the walking windows plays no part. Each window
  // counts as 4 independent samples (0.25 s correlation) of its 0.2 deg/s noise, so the
  // four together measure the bias to 0.2 / sqrt(16) = 0.05 deg/s per axis.
  const Fixture f(3600, {100, 101, 2000, 2001}, kBias, 0.01, 0.2, testing::SeedFromTestName());
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, CalibrationOptions{});
  const double expected_sigma = 0.05 * kDegToRad;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(estimate.source[axis], "rest");
    EXPECT_NEAR(estimate.sigma_rad_s[axis], expected_sigma, 0.1 * expected_sigma);
    EXPECT_LT(std::abs(estimate.mean_rad_s[axis] - kBias[axis]), 3.0 * expected_sigma);
  }
}

TEST(EstimateBias, WithoutRestTheMeanIsThePriorsZeroWithThePriorsSigma) {
  const Fixture f(3600, {}, kBias, 0.0, 0.2, testing::SeedFromTestName());
  CalibrationOptions options;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  EXPECT_LT(estimate.mean_rad_s.norm(), 1e-12);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(estimate.source[axis], "prior");
    // The prior is on the recording's mean bias, not on each knot: its sigma is the
    // prior's, however many knots the spline has.
    EXPECT_NEAR(estimate.sigma_rad_s[axis], options.bias_prior_deg_s * kDegToRad,
                0.01 * options.bias_prior_deg_s * kDegToRad);
  }
}

TEST(EstimateBias, TheSigmaShowsTheRestWindowsScatter) {
  // Rest that sways by 0.2 deg/s between windows, ten times the floor: the variance
  // factor scales the sigma to what the windows show, about 0.2 / sqrt(200).
  std::vector<std::size_t> rest;
  for (std::size_t w = 0; w < 200; ++w) rest.push_back(10 * w);
  const Fixture f(2000, rest, kBias, 0.2, 0.2, testing::SeedFromTestName());
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(estimate.sigma_rad_s[axis], 0.5 * 0.2 / std::sqrt(200.0) * kDegToRad);
    EXPECT_LT(estimate.sigma_rad_s[axis], 2.0 * 0.2 / std::sqrt(200.0) * kDegToRad);
    EXPECT_LT(std::abs(estimate.mean_rad_s[axis] - kBias[axis]), 4.0 * estimate.sigma_rad_s[axis]);
  }
}

TEST(EstimateBias, AMisreadRestWindowPullsLittle) {
  // 20 rest windows, one of which is slow motion read as rest (3 deg/s off).
  std::vector<std::size_t> rest;
  for (std::size_t w = 0; w < 20; ++w) rest.push_back(50 * w);
  Fixture f(1000, rest, kBias, 0.01, 0.2, testing::SeedFromTestName());
  f.classes.features[rest[7]].mean_rate_rad_s += Eigen::Vector3d(3.0, 0.0, 0.0) * kDegToRad;
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  EXPECT_LT(std::abs(estimate.mean_rad_s.x() - kBias.x()), 0.05 * kDegToRad);
}

}  // namespace
}  // namespace shankcal::internal
