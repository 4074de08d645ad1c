// The bias from rest and priors, on rest windows whose bias is known
// (src/calibration/bias_estimate.h).
#include "calibration/bias_estimate.h"

#include <algorithm>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// `count` one-second windows of 100 samples; the windows in `rest` are rest windows with
// mean rate `bias` plus `scatter_deg_s` of sway and per-axis noise `noise_deg_s` (the
// recording's rest noise too).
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
      classes.features[w].axis_spread_rad_s = Eigen::Vector3d::Constant(noise_deg_s * kDegToRad);
      classes.features[w].steps = segmentation.windows[w].step_count();
    }
    classes.rest_noise_rad_s = noise_deg_s * kDegToRad;  // per axis, as ClassesFromFeatures
  }
  Segmentation segmentation;
  WindowClasses classes;
};

const Eigen::Vector3d kBias = Eigen::Vector3d(0.3, -0.2, 0.5) * kDegToRad;

// Per axis: the sigma between lower_fraction and twice expected_sigma, and the mean
// within 4 of it from the bias.
void ExpectSigmaNear(const BiasEstimate& estimate, double expected_sigma, double lower_fraction) {
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(estimate.sigma_rad_s[axis], lower_fraction * expected_sigma);
    EXPECT_LT(estimate.sigma_rad_s[axis], 2.0 * expected_sigma);
    EXPECT_LT(std::abs(estimate.mean_rad_s[axis] - kBias[axis]), 4.0 * estimate.sigma_rad_s[axis]);
  }
}

TEST(EstimateBias, AFewSecondsOfRestGiveTheBiasWhateverTheWalkingAround) {
  // Two pauses of 10 s among an hour of walking: the STL of the walking windows plays no
  // part. Their 20 windows of 0.2 deg/s noise would measure the bias to 0.02 deg/s, but
  // each pause may end with the shank turned by its 1 deg: sqrt(2) deg over 20 s is the
  // sigma, 0.07 deg/s per axis.
  std::vector<std::size_t> rest;
  for (std::size_t w = 0; w < 10; ++w) {
    rest.push_back(100 + w);
    rest.push_back(2000 + w);
  }
  std::sort(rest.begin(), rest.end());
  const Fixture f(3600, rest, kBias, 0.01, 0.2, testing::SeedFromTestName());
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, CalibrationOptions{});
  const double expected_sigma = std::sqrt(2.0) / 20.0 * kDegToRad;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(estimate.source[axis], "rest");
    EXPECT_NEAR(estimate.sigma_rad_s[axis], expected_sigma, 0.1 * expected_sigma);
    EXPECT_LT(std::abs(estimate.mean_rad_s[axis] - kBias[axis]), 0.02 * kDegToRad);
  }
}

TEST(EstimateBias, OneRestSecondGivesItsOwnMeanNotOnePulledTowardsThePriorsZero) {
  // A bias of 1.2 deg/s, as on HuGaDB, and a single 1 s rest window in an hour: the rest
  // decides every axis. The zero-mean prior (1 deg/s) would have pulled the mean 9 %
  // towards zero, 0.1 deg/s, twice what issue 11 allows.
  const Eigen::Vector3d bias = Eigen::Vector3d(1.2, -0.5, -0.9) * kDegToRad;
  const Fixture f(3600, {1800}, bias, 0.0, 0.3, testing::SeedFromTestName());
  for (BiasModel model : {BiasModel::kConstant, BiasModel::kSpline}) {
    CalibrationOptions options;
    options.bias_model = model;
    const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(estimate.source[axis], "rest");
      EXPECT_NEAR(estimate.mean_rad_s[axis], bias[axis], 1e-3 * kDegToRad) << "axis " << axis;
      // The one pause's turn, 1 deg over its 1 s, is the sigma.
      EXPECT_NEAR(estimate.sigma_rad_s[axis], 1.0 * kDegToRad, 0.05 * kDegToRad);
    }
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

// Windows [first, first + count) of `f` as a quiet pause: uninformative, every axis
// swaying by `spread_deg_s`, their means the bias plus a sway that turns back (x: +a, -a,
// +a, ... deg/s, summing to zero over an even count).
void MakeQuietPause(Fixture& f, std::size_t first, std::size_t count, double spread_deg_s,
                    double sway_deg_s = 2.0) {
  for (std::size_t k = 0; k < count; ++k) {
    WindowFeature& feature = f.classes.features[first + k];
    f.classes.roles[first + k] = WindowRole::kUninformative;
    const double sway = (k % 2 == 0 ? 1.0 : -1.0) * sway_deg_s * kDegToRad;
    feature.mean_rate_rad_s = kBias + Eigen::Vector3d(sway, 0.0, 0.0);
    feature.axis_spread_rad_s = Eigen::Vector3d::Constant(spread_deg_s * kDegToRad);
    feature.steps = f.segmentation.windows[first + k].step_count();
  }
}

TEST(EstimateBias, WithoutRestQuietPausesGiveTheBias) {
  // An hour of walking with two 6 s pauses of standing sway (3 deg/s on every axis, above
  // rest's 1.5): their mean is the bias, and they alone decide it.
  Fixture f(3600, {}, kBias, 0.0, 0.2, testing::SeedFromTestName());
  MakeQuietPause(f, 1000, 6, 3.0);
  MakeQuietPause(f, 2500, 6, 3.0);
  CalibrationOptions options;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(estimate.source[axis], "quiet");
    EXPECT_NEAR(estimate.mean_rad_s[axis], kBias[axis], 1e-3 * kDegToRad) << axis;
    // Each pause's net turn (1 deg) over its 6 s: about 1 / (6 sqrt(2)) deg/s for the two.
    EXPECT_GT(estimate.sigma_rad_s[axis], 0.5 / (6.0 * std::sqrt(2.0)) * kDegToRad);
    EXPECT_LT(estimate.sigma_rad_s[axis], 1.0 * kDegToRad);
  }
  EXPECT_EQ(estimate.quiet_windows, 12u);
  EXPECT_EQ(estimate.quiet_pauses, 2u);
}

TEST(EstimateBias, QuietRunsThatAreNoPauseLeaveThePrior) {
  CalibrationOptions options;
  const auto source_with = [&](const std::function<void(Fixture&)>& make) {
    Fixture f(600, {}, kBias, 0.0, 0.2, testing::SeedFromTestName());
    make(f);
    return EstimateBias(f.segmentation, f.classes, options).source[0];
  };
  EXPECT_EQ(source_with([](Fixture& f) { MakeQuietPause(f, 100, 3, 3.0); }), "quiet");
  // Shorter than quiet_min_pause_s (3 s).
  EXPECT_EQ(source_with([](Fixture& f) { MakeQuietPause(f, 100, 2, 3.0); }), "prior");
  // Swaying faster than quiet_axis_spread_max_deg_s (5 deg/s) on every axis.
  EXPECT_EQ(source_with([](Fixture& f) { MakeQuietPause(f, 100, 6, 6.0); }), "prior");
  // Turning faster than rest_mean_max_deg_s (5 deg/s): a turn, not sway.
  EXPECT_EQ(source_with([](Fixture& f) { MakeQuietPause(f, 100, 6, 3.0, 6.0); }), "prior");
  // A dropout after 2 s splits the 4 s into two runs too short.
  EXPECT_EQ(source_with([](Fixture& f) {
              MakeQuietPause(f, 100, 4, 3.0);
              for (std::size_t w = 102; w < f.segmentation.windows.size(); ++w) {
                f.segmentation.windows[w].t_start_s += 0.5;
                f.segmentation.windows[w].t_end_s += 0.5;
              }
            }),
            "prior");
}

TEST(EstimateBias, WithRestQuietPausesAreNotUsed) {
  Fixture f(600, {300}, kBias, 0.0, 0.2, testing::SeedFromTestName());
  MakeQuietPause(f, 100, 6, 3.0, 2.0);
  for (std::size_t k = 100; k < 106; ++k) {
    f.classes.features[k].mean_rate_rad_s = kBias + Eigen::Vector3d::Constant(1.0 * kDegToRad);
  }
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, CalibrationOptions{});
  EXPECT_EQ(estimate.source[0], "rest");
  // The pause reads 1 deg/s off: unused.
  EXPECT_NEAR(estimate.mean_rad_s[0], kBias[0], 1e-3 * kDegToRad);
}

TEST(EstimateBias, TheSigmaShowsTheRestWindowsScatter) {
  // Ten pauses of 20 s whose windows sway by 0.5 deg/s each, independently: the variance
  // factor scales the sigma to what the windows show, about 0.5 / sqrt(200), above the
  // pauses' turns (sqrt(10) deg over 200 s).
  std::vector<std::size_t> rest;
  for (std::size_t p = 0; p < 10; ++p) {
    for (std::size_t w = 0; w < 20; ++w) rest.push_back(100 * p + w);
  }
  const Fixture f(1000, rest, kBias, 0.5, 0.2, testing::SeedFromTestName());
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  ExpectSigmaNear(estimate, 0.5 / std::sqrt(200.0) * kDegToRad, 0.5);
}

TEST(EstimateBias, SwayThatTurnsBackLeavesThePlainMeanOverThePauseAtTheBias) {
  // One 20 s pause in which the shank turns slowly and steadily by 2 deg (10 quiet
  // windows at +0.2 deg/s) and back again (10 swaying windows at -0.2 deg/s, three times
  // the spread): its rates integrate to the bias. Weighting the windows by their own
  // spread would favour the quiet half and read 0.16 deg/s too much.
  std::vector<std::size_t> rest;
  for (std::size_t w = 100; w < 120; ++w) rest.push_back(w);
  Fixture f(1000, rest, kBias, 0.0, 0.2, testing::SeedFromTestName());
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const bool turning_back = i >= 10;
    f.classes.features[rest[i]].mean_rate_rad_s +=
        Eigen::Vector3d((turning_back ? -0.2 : 0.2) * kDegToRad, 0.0, 0.0);
    f.classes.features[rest[i]].axis_spread_rad_s *= turning_back ? 3.0 : 1.0;
  }
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  EXPECT_NEAR(estimate.mean_rad_s.x(), kBias.x(), 0.002 * kDegToRad);
}

TEST(EstimateBias, ThePausesNotTheWindowsSetTheSigmaWhenTheirMeansDisagree) {
  // Eight pauses of 10 windows each. Within a pause the windows agree to 0.01 deg/s, but
  // each pause's mean is off the bias by its own 0.3 deg/s (sway that leaves the shank
  // turned): the sigma is that of 8 samples, about 0.3 / sqrt(8), not of 80 windows.
  std::vector<std::size_t> rest;
  for (std::size_t p = 0; p < 8; ++p) {
    for (std::size_t w = 0; w < 10; ++w) rest.push_back(100 * p + w);
  }
  Fixture f(800, rest, kBias, 0.01, 0.2, testing::SeedFromTestName());
  std::mt19937_64 rng(testing::SeedFromTestName() + 1);
  std::normal_distribution<double> pause_offset(0.0, 0.3 * kDegToRad);
  for (std::size_t p = 0; p < 8; ++p) {
    const Eigen::Vector3d offset(pause_offset(rng), pause_offset(rng), pause_offset(rng));
    for (std::size_t w = 0; w < 10; ++w) {
      f.classes.features[rest[10 * p + w]].mean_rate_rad_s += offset;
    }
  }
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, options);
  ExpectSigmaNear(estimate, 0.3 / std::sqrt(8.0) * kDegToRad, 0.6);
}

TEST(EstimateBias, TheSplineFollowsABiasThatDriftsThroughTheDaysPauses) {
  // Twelve pauses of 20 s, one an hour, on a bias that drifts by 0.2 deg/s over the
  // 12 h on x: the hourly spline reads each pause's own bias, and its mean is the
  // day's mean bias, within the sigma it reports.
  const std::size_t hours = 12;
  std::vector<std::size_t> rest;
  for (std::size_t h = 0; h < hours; ++h) {
    for (std::size_t w = 0; w < 20; ++w) rest.push_back(3600 * h + 1800 + w);
  }
  Fixture f(3600 * hours, rest, kBias, 0.01, 0.2, testing::SeedFromTestName());
  const double drift_rad_s_per_s = 0.2 / (3600.0 * hours) * kDegToRad;
  const double middle_s = 1800.0 * hours;
  for (std::size_t w : rest) {
    f.classes.features[w].mean_rate_rad_s.x() +=
        drift_rad_s_per_s * (f.segmentation.windows[w].t_center_s() - middle_s);
  }
  const BiasEstimate estimate = EstimateBias(f.segmentation, f.classes, CalibrationOptions{});
  std::vector<int> knots;
  std::vector<double> weights;
  for (std::size_t h = 0; h < hours; ++h) {
    const double t_s = 3600.0 * static_cast<double>(h) + 1810.0;
    estimate.bias.Link(t_s, knots, weights);
    const double expected_x = kBias.x() + drift_rad_s_per_s * (t_s - middle_s);
    EXPECT_NEAR(estimate.bias.At(knots, weights).x(), expected_x, 0.01 * kDegToRad) << h;
  }
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(estimate.source[axis], "rest");
    EXPECT_LT(std::abs(estimate.mean_rad_s[axis] - kBias[axis]), 3.0 * estimate.sigma_rad_s[axis]);
    // 12 pauses of 20 s: their turns give the floor, sqrt(12) deg over 240 s.
    EXPECT_GT(estimate.sigma_rad_s[axis], 0.9 * std::sqrt(12.0) / 240.0 * kDegToRad);
  }
}

}  // namespace
}  // namespace shankcal::internal
