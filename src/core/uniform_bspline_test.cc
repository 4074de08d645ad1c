#include "shankcal/uniform_bspline.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace shankcal {
namespace {

using Spline1 = UniformCubicBSpline<1>;
using Spline3 = UniformCubicBSpline<3>;

Spline3 RandomSpline(std::uint64_t seed, int knot_count, std::int64_t start_ns,
                     std::int64_t spacing_ns) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> knots;
  for (int j = 0; j < knot_count; ++j) knots.emplace_back(normal(rng), normal(rng), normal(rng));
  return Spline3(start_ns, spacing_ns, knots);
}

TEST(UniformCubicBSpline, WeightsArePositiveAndSumToOne) {
  for (double s = 0.0; s < 1.0; s += 0.01) {
    const Eigen::Vector4d w = Spline1::BlendingWeights(s);
    EXPECT_NEAR(w.sum(), 1.0, 1e-15);
    EXPECT_GE(w.minCoeff(), 0.0);
    EXPECT_NEAR(Spline1::BlendingWeightRates(s).sum(), 0.0, 1e-14);
  }
}

TEST(UniformCubicBSpline, ReproducesConstantsAndLinesExactly) {
  // A cubic B-spline reproduces polynomials up to degree 1 from knots sampled at the knot
  // times: knot j at t = start + (j - 1) * spacing.
  const std::int64_t spacing_ns = 120'000'000'000;  // 2 min
  std::vector<Eigen::Matrix<double, 1, 1>> knots;
  for (int j = 0; j < 10; ++j) knots.push_back(Eigen::Matrix<double, 1, 1>(3.0 + 0.5 * (j - 1)));
  const Spline1 spline(0, spacing_ns, knots);
  for (std::int64_t t_ns = 0; t_ns < spline.end_ns(); t_ns += 7'000'000'001) {
    const double expected = 3.0 + 0.5 * static_cast<double>(t_ns) / static_cast<double>(spacing_ns);
    EXPECT_NEAR(spline.Evaluate(t_ns)[0], expected, 1e-12);
    EXPECT_NEAR(spline.EvaluateRatePerSecond(t_ns)[0], 0.5 / 120.0, 1e-14);
  }
}

TEST(UniformCubicBSpline, IsContinuousInValueAndSlopeAtSegmentBoundaries) {
  const Spline3 spline = RandomSpline(1, 8, 0, 1'000'000'000);
  for (int i = 1; i < 5; ++i) {
    const std::int64_t boundary = i * 1'000'000'000LL;
    EXPECT_LT((spline.Evaluate(boundary) - spline.Evaluate(boundary - 1)).norm(), 1e-8);
    EXPECT_LT((spline.EvaluateRatePerSecond(boundary) -
               spline.EvaluateRatePerSecond(boundary - 1)).norm(), 1e-7);
  }
}

TEST(UniformCubicBSpline, KnotWeightsAreTheJacobianOfTheValue) {
  Spline3 spline = RandomSpline(2, 9, 5'000, 60'000'000'000);
  const double h = 1e-6;
  for (std::int64_t t_ns = 5'000; t_ns < spline.end_ns(); t_ns += 13'000'000'007) {
    const SplineWeights w = spline.Weights(t_ns);
    for (int j = 0; j < spline.knot_count(); ++j) {
      for (int d = 0; d < 3; ++d) {
        Spline3 plus = spline, minus = spline;
        plus.mutable_knots()[j][d] += h;
        minus.mutable_knots()[j][d] -= h;
        const double numeric = (plus.Evaluate(t_ns)[d] - minus.Evaluate(t_ns)[d]) / (2 * h);
        const int local = j - w.first_knot;
        const double analytic = (local >= 0 && local < 4) ? w.weights[local] : 0.0;
        EXPECT_NEAR(numeric, analytic, 1e-9) << "knot " << j << " t " << t_ns;
      }
    }
  }
}

TEST(UniformCubicBSpline, TimeDerivativeMatchesCentralDifferences) {
  const Spline3 spline = RandomSpline(3, 12, 0, 30'000'000'000);
  const std::int64_t h_ns = 1'000'000;  // 1 ms
  for (std::int64_t t_ns = h_ns; t_ns < spline.end_ns() - h_ns; t_ns += 9'000'000'011) {
    const Eigen::Vector3d numeric =
        (spline.Evaluate(t_ns + h_ns) - spline.Evaluate(t_ns - h_ns)) / (2e-9 * h_ns);
    EXPECT_LT((numeric - spline.EvaluateRatePerSecond(t_ns)).norm(), 1e-8);
  }
}

TEST(UniformCubicBSpline, TimeStaysExactOverAWeek) {
  // Seven days at 100 Hz: the last sample's segment fraction is computed in integers.
  const std::int64_t week_ns = 7LL * 24 * 3600 * 1'000'000'000;
  const std::int64_t spacing_ns = 120'000'000'000;
  const int knot_count = Spline1::KnotCountToCover(0, week_ns, spacing_ns);
  std::vector<Eigen::Matrix<double, 1, 1>> knots(knot_count, Eigen::Matrix<double, 1, 1>(0.0));
  knots[knot_count - 3][0] = 6.0;  // basis peaks exactly at the knot time
  const Spline1 spline(0, spacing_ns, knots);
  EXPECT_GT(spline.end_ns(), week_ns);
  const std::int64_t peak_ns = spline.knot_time_ns(knot_count - 3);
  EXPECT_DOUBLE_EQ(spline.Evaluate(peak_ns)[0], 4.0);  // b1(0) = 4/6
  EXPECT_EQ(SecondsToNs(604799.99), 604799990000000LL);
}

TEST(UniformCubicBSpline, RefusesTimesOutsideItsRange) {
  const Spline3 spline = RandomSpline(4, 5, 1000, 1000);
  EXPECT_THROW(spline.Evaluate(999), std::out_of_range);
  EXPECT_THROW(spline.Evaluate(spline.end_ns()), std::out_of_range);
  EXPECT_NO_THROW(spline.Evaluate(spline.end_ns() - 1));
  EXPECT_THROW(Spline3(0, 0, std::vector<Eigen::Vector3d>(4)), std::invalid_argument);
}

}  // namespace
}  // namespace shankcal
