// The offset's uncertainty on synthetic window optima with known bout effects
// (src/calibration/covariance.h).
#include "calibration/covariance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// Two hours: bouts of 90 one-second windows every 4 minutes, all informative. Each window's
// optimum is the true offset (zero) plus its bout's own offset (sigma bout_sigma_deg) plus
// its own noise (sigma 2 degrees, information 1 / (2 deg)^2); the fit sits at zero.
struct BoutDay {
  BoutDay(double bout_sigma_deg, std::mt19937_64& rng) {
    std::normal_distribution<double> bout_noise(0.0, bout_sigma_deg * kDegToRad);
    std::normal_distribution<double> window_noise(0.0, kWindowSigmaDeg * kDegToRad);
    for (double bout_start = 0.0; bout_start + 90.0 < 7200.0; bout_start += 240.0) {
      const double bout_offset = bout_noise(rng);
      for (int i = 0; i < 90; ++i) {
        Window w;
        w.t_start_s = bout_start + i;
        w.t_end_s = w.t_start_s + 1.0;
        segmentation.windows.push_back(w);
        informative.push_back(informative.size());
        weights.theta_star_rad.push_back(bout_offset + window_noise(rng));
        weights.information.push_back(1.0 / std::pow(kWindowSigmaDeg * kDegToRad, 2));
      }
    }
    weights.curvature.assign(informative.size(), 1.0);
    weights.robust_weight.assign(informative.size(), 1.0);
  }
  static constexpr double kWindowSigmaDeg = 2.0;
  Segmentation segmentation;
  std::vector<std::size_t> informative;
  WindowWeights weights;
};

double MeanKnotSigmaDeg(const KnotCovariance& covariance) {
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& band : covariance.band_rad2) {
    for (const auto& row : band) {
      sum += std::sqrt(row[0]) * kRadToDeg;
      ++count;
    }
  }
  return sum / static_cast<double>(count);
}

TEST(ComputeKnotCovariance, FindsTheBoutsOwnOffsetsFromTheBoutsThemselves) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  // 30 bouts of 90 windows: a bout's mean of its own noise has sigma 0.21 degrees.
  BoutDay day(0.6, rng);
  ParameterLayout layout(day.segmentation, day.informative, {}, options);
  const KnotCovariance covariance =
      ComputeKnotCovariance(layout, day.segmentation, day.weights, options);
  EXPECT_NEAR(covariance.bout_sigma_rad * kRadToDeg, 0.6, 0.25);
  EXPECT_NEAR(covariance.autocorrelation_inflation, 1.0, 0.2);
}

TEST(ComputeKnotCovariance, WidensTheOffsetsSigmaByTheBoutsOwnOffsets) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  BoutDay without(0.0, rng), with(0.6, rng);
  ParameterLayout layout_without(without.segmentation, without.informative, {}, options);
  ParameterLayout layout_with(with.segmentation, with.informative, {}, options);
  const KnotCovariance a =
      ComputeKnotCovariance(layout_without, without.segmentation, without.weights, options);
  const KnotCovariance b = ComputeKnotCovariance(layout_with, with.segmentation, with.weights, options);
  ASSERT_FALSE(a.band_rad2.empty());
  ASSERT_FALSE(b.band_rad2.empty());
  // Without bout offsets none is found (at most a trace), and the sigma is the windows'.
  EXPECT_LT(a.bout_sigma_rad * kRadToDeg, 0.15);
  // With them, each bout's mean is off by 0.64 degrees (0.6 and 0.21 together), and a
  // spline with knots 2 minutes apart follows the bouts: its sigma must widen (0.25 to
  // 0.43 degrees here; with one inflation for all, it did not).
  EXPECT_GT(MeanKnotSigmaDeg(b), 1.5 * MeanKnotSigmaDeg(a));
}

// Triples of neighbouring bouts, each delta_k ~ N(0, tau^2 + own_k): own_k drawn between
// (0.02 deg)^2 and (0.05 deg)^2, as on 2 h gait days.
struct Triples {
  Triples(std::size_t count, double tau_deg, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> own_sigma_deg(0.02, 0.05);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (std::size_t k = 0; k < count; ++k) {
      const double own_deg = own_sigma_deg(rng);
      own_rad2.push_back(std::pow(own_deg * kDegToRad, 2));
      delta_rad.push_back(std::hypot(tau_deg, own_deg) * kDegToRad * unit(rng));
    }
  }
  std::vector<double> delta_rad, own_rad2;
};

double TauDeg(const Triples& triples) {
  return std::sqrt(BoutVarianceFromTriplesRad2(triples.delta_rad, triples.own_rad2)) * kRadToDeg;
}

TEST(BoutVarianceFromTriples, AHandfulOfTriplesNeverGivesZeroWhereTheBoutsDiffer) {
  // A 2 h day's 6 triples, bouts with their own offsets of 0.06 degrees, 400 days.
  std::mt19937_64 rng(testing::SeedFromTestName());
  std::vector<double> tau_deg;
  for (int day = 0; day < 400; ++day) tau_deg.push_back(TauDeg(Triples(6, 0.06, rng)));
  std::sort(tau_deg.begin(), tau_deg.end());
  // Not one day without a bout term (the moment estimate, Paule-Mandel, had none on 12 of
  // 400 such days drawn with another seed, and on 12 of the 16 two-hour gait days).
  EXPECT_GT(tau_deg.front(), 0.002);
  // The median day within a factor of 1.5 of the truth.
  EXPECT_GT(tau_deg[200], 0.04);
  EXPECT_LT(tau_deg[200], 0.09);
}

TEST(BoutVarianceFromTriples, ManyTriplesFindTheBoutsOwnOffset) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  EXPECT_NEAR(TauDeg(Triples(2000, 0.06, rng)), 0.06, 0.006);
  EXPECT_NEAR(TauDeg(Triples(2000, 0.2, rng)), 0.2, 0.02);
}

TEST(BoutVarianceFromTriples, WithoutBoutOffsetsManyTriplesLeaveOnlyATrace) {
  // The log tau term's floor: about own^(1/2) n^(-1/4), a fifth of a bout's own sigma.
  std::mt19937_64 rng(testing::SeedFromTestName());
  EXPECT_LT(TauDeg(Triples(400, 0.0, rng)), 0.015);
}

TEST(BoutVarianceFromTriples, AStepAmongTheTriplesCountsAsNoMoreThanThreeSigma) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  Triples triples(40, 0.06, rng);
  const double without_deg = TauDeg(triples);
  triples.delta_rad[20] = 4.0 * kDegToRad;  // a 4 degree re-seat between two bouts
  EXPECT_LT(TauDeg(triples), 1.5 * without_deg);
}

TEST(BoutVarianceFromTriples, FewerThanThreeTriplesGiveZeroAndThreeAnEstimate) {
  EXPECT_EQ(BoutVarianceFromTriplesRad2({}, {}), 0.0);
  EXPECT_EQ(BoutVarianceFromTriplesRad2({0.001}, {1e-6}), 0.0);
  EXPECT_EQ(BoutVarianceFromTriplesRad2({0.002, -0.002}, {1e-6, 1e-6}), 0.0);
  // Three triples, each 2 sigma of its own from zero (delta^2 = 4 own, own = 1e-6): with
  // x = tau^2 / own the objective's derivative vanishes at -2 x^2 + 11 x + 1 = 0, so
  // x = (11 + sqrt(129)) / 4 = 5.589 (the plain likelihood's maximum: x = 3).
  const double tau2 = BoutVarianceFromTriplesRad2({0.002, -0.002, 0.002}, {1e-6, 1e-6, 1e-6});
  EXPECT_NEAR(tau2, (11.0 + std::sqrt(129.0)) / 4.0 * 1e-6, 1e-9);
}

}  // namespace
}  // namespace shankcal::internal
