// The per-sample loop of ReweightedMoments (problems/window_moments.h), the calibration's
// hot path: every reweighting passes once over each used window's samples. Named paths,
// so that the tests can hold the AVX-512 one against the scalar reference bit for bit.
#pragma once

#include <cstddef>

namespace shankcal::internal {

// Lane l sums the steps first_step + l, first_step + l + 8, ... in turn; the lanes are
// then added as ((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7)), on every path.
constexpr std::size_t kMomentLanes = 8;

// kAvx2 holds the eight lanes in two 256-bit registers.
enum class MomentPath { kScalar, kAvx2, kAvx512 };

bool MomentPathAvailable(MomentPath path);
// The widest the CPU has (kAvx512, kAvx2, else kScalar); decided once.
MomentPath FastestMomentPath();

// One window's steps k in [first_step, end_step): dt_k = t_s[k + 1] - t_s[k], the rate g_k
// from exactly one of gyro_f32 / gyro_f64 (x, y, z interleaved, sample k at 3 k).
struct MomentInputs {
  const double* t_s = nullptr;
  const float* gyro_f32 = nullptr;
  const double* gyro_f64 = nullptr;
  std::size_t first_step = 0, end_step = 0;
  double axis[3] = {0.0, 0.0, 1.0};   // u, unit
  double bias_rad_s[3] = {0.0, 0.0, 0.0};
  double pivot_rad_s[3] = {0.0, 0.0, 0.0};  // the moments are taken about it
  double epsilon_rad_s = 0.0;
};

// With r = g - bias, x = |r|^2 - (r . u)^2, root = sqrt(max(x, 0) + eps^2),
// w = dt / (2 root) and c = g - pivot:
struct MomentSums {
  double m0 = 0.0;                       // sum w
  double first[3] = {0.0, 0.0, 0.0};     // sum w c
  double second[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // sum w c c^T: xx, xy, xz, yy, yz, zz
  double smoothed_stl_rad = 0.0;         // sum dt (root - eps)
};

MomentSums SumWindowMoments(MomentPath path, const MomentInputs& inputs);

}  // namespace shankcal::internal
