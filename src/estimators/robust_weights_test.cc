// The robust weights, as the calibration relies on them (src/estimators/robust_weights.h).
#include "estimators/robust_weights.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

TEST(TukeyWeight, IsOneAtZeroAndZeroFromTheThresholdOn) {
  EXPECT_DOUBLE_EQ(TukeyWeight(0.0, 4.685), 1.0);
  EXPECT_DOUBLE_EQ(TukeyWeight(4.685, 4.685), 0.0);
  EXPECT_DOUBLE_EQ(TukeyWeight(-10.0, 4.685), 0.0);
  EXPECT_DOUBLE_EQ(TukeyWeight(2.0, 4.685), TukeyWeight(-2.0, 4.685));
  EXPECT_NEAR(TukeyWeight(2.0, 4.0), 0.5625, 1e-15);  // (1 - 1/4)^2
  EXPECT_DOUBLE_EQ(TukeyWeight(std::nan(""), 4.685), 0.0);  // a NaN never pulls
}

TEST(HuberWeight, IsOneInsideAndFallsAsOneOverZOutside) {
  EXPECT_DOUBLE_EQ(HuberWeight(1.5, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(HuberWeight(2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(HuberWeight(8.0, 2.0), 0.25);
}

TEST(VarianceFactorFromMedian, IsOneForChiSquareOneResiduals) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> scaled(20001);
  for (double& s : scaled) s = std::pow(normal(rng), 2);
  EXPECT_NEAR(VarianceFactorFromMedian(scaled), 1.0, 0.05);
  // Outliers do not move it much: with a tenth of the residuals 100 times too large the
  // median is the uncontaminated 0.556 quantile (chi-square 0.58, a factor of 1.27),
  // where a mean would say about 11.
  for (std::size_t i = 0; i < scaled.size(); i += 10) scaled[i] *= 100.0;
  EXPECT_NEAR(VarianceFactorFromMedian(scaled), 1.27, 0.06);
}

TEST(VarianceFactorFromMedian, NeverReachesZero) {
  EXPECT_GT(VarianceFactorFromMedian({0.0, 0.0, 0.0}), 0.0);
}

TEST(RollingMedian, TakesTheMedianWithinTheSpanAroundEachTime) {
  const std::vector<double> t = {0, 1, 2, 3, 10};
  const std::vector<double> values = {5, 1, 3, 100, 7};
  const std::vector<double> medians = RollingMedian(values, t, 1.0);
  ASSERT_EQ(medians.size(), values.size());
  EXPECT_DOUBLE_EQ(medians[0], 3.0);    // {5, 1}
  EXPECT_DOUBLE_EQ(medians[1], 3.0);    // {5, 1, 3}
  EXPECT_DOUBLE_EQ(medians[2], 3.0);    // {1, 3, 100}
  EXPECT_DOUBLE_EQ(medians[3], 51.5);   // {3, 100}
  EXPECT_DOUBLE_EQ(medians[4], 7.0);    // alone
  // A zero span is each value itself.
  EXPECT_EQ(RollingMedian(values, t, 0.0), values);
}

TEST(RollingMedian, GivesTheSameMediansOnAnyNumberOfThreads) {
  std::vector<double> t, values;
  for (int i = 0; i < 1001; ++i) {
    t.push_back(0.7 * i + (i % 5 == 0 ? 0.3 : 0.0));  // uneven spacing
    values.push_back(std::sin(0.37 * i) + 0.01 * (i % 13));
  }
  const std::vector<double> one_thread = RollingMedian(values, t, 10.0, 1);
  for (int threads : {2, 3, 8}) EXPECT_EQ(RollingMedian(values, t, 10.0, threads), one_thread);
  // Not a constant: the span's median moves with the values.
  EXPECT_NE(one_thread.front(), one_thread[500]);
}

}  // namespace
}  // namespace shankcal::internal
