// The window moments' sample loop (calibration/moment_kernels.h): every path gives the
// scalar reference's digits, on float32 and double rates, for windows of any length and
// start, up to the recording's last sample.
#include "calibration/moment_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// Rates at irregular steps, some along the axis (where |r x u|^2 rounds to about zero),
// stored both ways; the double copy holds the float32 values exactly.
struct KernelSamples {
  std::vector<double> t_s;
  std::vector<float> rates_f32;
  std::vector<double> rates_f64;
};

KernelSamples RandomKernelSamples(std::size_t steps, unsigned seed, const double axis[3]) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> rate(-6.0, 6.0);
  std::uniform_real_distribution<double> step(0.004, 0.02);
  KernelSamples samples;
  double t = 100.0;
  for (std::size_t k = 0; k <= steps; ++k) {
    samples.t_s.push_back(t);
    t += step(rng);
    double g[3] = {rate(rng), rate(rng), rate(rng)};
    if (k % 7 == 3) {
      for (int i = 0; i < 3; ++i) g[i] = 2.5 * axis[i];
    }
    for (double value : g) {
      samples.rates_f32.push_back(static_cast<float>(value));
      samples.rates_f64.push_back(static_cast<double>(static_cast<float>(value)));
    }
  }
  return samples;
}

MomentInputs InputsFor(const KernelSamples& samples, bool float32, std::size_t first,
                       std::size_t end, const double axis[3]) {
  MomentInputs inputs;
  inputs.t_s = samples.t_s.data();
  if (float32) {
    inputs.gyro_f32 = samples.rates_f32.data();
  } else {
    inputs.gyro_f64 = samples.rates_f64.data();
  }
  inputs.first_step = first;
  inputs.end_step = end;
  for (int i = 0; i < 3; ++i) {
    inputs.axis[i] = axis[i];
    inputs.bias_rad_s[i] = 0.01 * (i + 1);
    inputs.pivot_rad_s[i] = samples.rates_f64[3 * first + i];
  }
  inputs.epsilon_rad_s = 1.0 * kDegToRad;
  return inputs;
}

void ExpectSameDigits(const MomentSums& got, const MomentSums& want, const char* what) {
  EXPECT_EQ(got.m0, want.m0) << what;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(got.first[i], want.first[i]) << what << ", first " << i;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(got.second[i], want.second[i]) << what << ", second " << i;
  EXPECT_EQ(got.smoothed_stl_rad, want.smoothed_stl_rad) << what;
}

TEST(MomentKernels, EveryPathGivesTheScalarDigitsForAnyWindowLengthAndStart) {
  const double theta = 23.0 * kDegToRad;
  const double axis[3] = {std::sin(theta), 0.0, std::cos(theta)};
  const std::size_t steps = 300;
  const KernelSamples samples = RandomKernelSamples(steps, 11, axis);
  int paths_checked = 0;
  for (const MomentPath path : {MomentPath::kScalar, MomentPath::kAvx2, MomentPath::kAvx512}) {
    if (!MomentPathAvailable(path)) continue;
    ++paths_checked;
    for (const bool float32 : {true, false}) {
      // Every tail length, unaligned starts, and windows that end at the last sample
      // (the vector loads past a window's end must be masked).
      for (std::size_t length = 0; length <= 41; ++length) {
        for (const std::size_t first : {std::size_t{0}, std::size_t{5}, steps - length}) {
          const MomentInputs inputs = InputsFor(samples, float32, first, first + length, axis);
          ExpectSameDigits(SumWindowMoments(path, inputs),
                           SumWindowMoments(MomentPath::kScalar, inputs),
                           float32 ? "float32 rates" : "double rates");
        }
      }
    }
  }
#if defined(__x86_64__)
  EXPECT_GE(paths_checked, 1);
#endif
  EXPECT_TRUE(MomentPathAvailable(FastestMomentPath()));
}

TEST(MomentKernels, Float32AndDoubleRatesOfTheSameValuesGiveTheSameSums) {
  const double axis[3] = {0.0, 0.0, 1.0};
  const KernelSamples samples = RandomKernelSamples(120, 12, axis);
  for (const MomentPath path : {MomentPath::kScalar, MomentPath::kAvx2, MomentPath::kAvx512}) {
    if (!MomentPathAvailable(path)) continue;
    ExpectSameDigits(SumWindowMoments(path, InputsFor(samples, true, 3, 110, axis)),
                     SumWindowMoments(path, InputsFor(samples, false, 3, 110, axis)),
                     "float32 against double storage");
  }
}

TEST(MomentKernels, SumsAreTheirDefinitionsOverTheSteps) {
  const double theta = -40.0 * kDegToRad;
  const double axis[3] = {std::sin(theta), 0.0, std::cos(theta)};
  const KernelSamples samples = RandomKernelSamples(90, 13, axis);
  const MomentInputs inputs = InputsFor(samples, false, 2, 87, axis);
  double m0 = 0.0, first[3] = {0, 0, 0}, second[6] = {0, 0, 0, 0, 0, 0}, stl = 0.0;
  for (std::size_t k = inputs.first_step; k < inputs.end_step; ++k) {
    const double* g = &samples.rates_f64[3 * k];
    double r[3], c[3];
    for (int i = 0; i < 3; ++i) {
      r[i] = g[i] - inputs.bias_rad_s[i];
      c[i] = g[i] - inputs.pivot_rad_s[i];
    }
    // x as the header defines it (for unit u, |r x u|^2 up to rounding).
    const double along = r[0] * axis[0] + r[1] * axis[1] + r[2] * axis[2];
    const double norm2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double eps = inputs.epsilon_rad_s;
    const double root = std::sqrt(std::max(0.0, norm2 - along * along) + eps * eps);
    const double dt = samples.t_s[k + 1] - samples.t_s[k];
    const double w = dt / (2.0 * root);
    m0 += w;
    stl += dt * (root - eps);
    int s = 0;
    for (int i = 0; i < 3; ++i) {
      first[i] += w * c[i];
      for (int j = i; j < 3; ++j) second[s++] += w * c[i] * c[j];
    }
  }
  const MomentSums sums = SumWindowMoments(FastestMomentPath(), inputs);
  EXPECT_NEAR(sums.m0, m0, 1e-12 * m0);
  EXPECT_NEAR(sums.smoothed_stl_rad, stl, 1e-12 * stl);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sums.first[i], first[i], 1e-11 * m0);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sums.second[i], second[i], 1e-10 * m0);
}

}  // namespace
}  // namespace shankcal::internal
