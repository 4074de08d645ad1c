// The window moments' sample loop (src/calibration/moment_kernels.h).
//
// Every path adds the same terms in the same order: eight lanes, lane l taking the steps
// first_step + l (mod 8) in turn, then ((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7)). Each term
// comes from the same IEEE operations on each path: the scalar baseline has no fused
// multiply-add, nor has the AVX2 target (its functions are compiled for "avx2" alone,
// without "fma"), and the AVX-512 path rounds each product, sum, quotient and root on its
// own (the _round_ forms, which the compiler may not fuse). So all three agree bit for
// bit, and a recording calibrates to the same digits on any x86-64 machine.
#include "calibration/moment_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SHANKCAL_MOMENT_X86_SIMD 1
#endif

namespace shankcal::internal {
namespace {

constexpr std::size_t kLanes = kMomentLanes;
// m0, the three first moments, the six second ones, the smoothed STL.
constexpr int kMomentSumCount = 11;

MomentSums ReduceLanes(const double lane[kMomentSumCount][kLanes]) {
  double total[kMomentSumCount];
  for (int s = 0; s < kMomentSumCount; ++s) {
    const double* v = lane[s];
    total[s] = ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
  }
  MomentSums sums;
  sums.m0 = total[0];
  for (int i = 0; i < 3; ++i) sums.first[i] = total[1 + i];
  for (int i = 0; i < 6; ++i) sums.second[i] = total[4 + i];
  sums.smoothed_stl_rad = total[10];
  return sums;
}

// The reference, over rates stored as Rate (float or double), x, y, z interleaved.
template <typename Rate>
MomentSums SumScalar(const MomentInputs& in, const Rate* rates) {
  const double eps2 = in.epsilon_rad_s * in.epsilon_rad_s;
  double lane[kMomentSumCount][kLanes] = {};
  for (std::size_t k = in.first_step; k < in.end_step; ++k) {
    const std::size_t l = (k - in.first_step) % kLanes;
    const double* const bias = in.bias_rad_s;
    const double gx = static_cast<double>(rates[3 * k]);
    const double gy = static_cast<double>(rates[3 * k + 1]);
    const double gz = static_cast<double>(rates[3 * k + 2]);
    const double dt_s = in.t_s[k + 1] - in.t_s[k];
    const double rx = gx - bias[0], ry = gy - bias[1], rz = gz - bias[2];
    const double norm2 = (rx * rx + ry * ry) + rz * rz;
    const double along = (rx * in.axis[0] + ry * in.axis[1]) + rz * in.axis[2];
    const double root = std::sqrt(std::max(0.0, norm2 - along * along) + eps2);
    const double weight = dt_s / (2.0 * root);
    const double cx = gx - in.pivot_rad_s[0];
    const double cy = gy - in.pivot_rad_s[1];
    const double cz = gz - in.pivot_rad_s[2];
    const double wx = weight * cx, wy = weight * cy, wz = weight * cz;
    const double terms[kMomentSumCount] = {
        weight,                              // m0
        wx,      wy,      wz,                // first
        wx * cx, wx * cy, wx * cz,           // second: xx, xy, xz
        wy * cy, wy * cz, wz * cz,           //         yy, yz, zz
        dt_s * (root - in.epsilon_rad_s)};  // smoothed STL
    for (int s = 0; s < kMomentSumCount; ++s) lane[s][l] += terms[s];
  }
  return ReduceLanes(lane);
}

#ifdef SHANKCAL_MOMENT_X86_SIMD

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd, which its own
// -Wmaybe-uninitialized then reports.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#define SHANKCAL_MOMENT_RN (_MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)

struct RateLanes {
  __m512d x, y, z;
};

// Steps k .. k + count - 1 (count <= 8) of float32 rates, x, y, z into lanes 0 .. count - 1.
__attribute__((target("avx512f"))) RateLanes LoadRatesF32(const float* rates, std::size_t count) {
  const unsigned floats = static_cast<unsigned>(3 * count);
  const __mmask16 low =
      floats >= 16 ? __mmask16{0xFFFF} : static_cast<__mmask16>((1u << floats) - 1);
  const __m512 a = _mm512_maskz_loadu_ps(low, rates);
  const __m512 b =
      floats > 16
          ? _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << (floats - 16)) - 1), rates + 16)
          : _mm512_setzero_ps();
  // Element 3 i + c of the 24 floats a:b is component c of step i.
  alignas(64) static const std::int32_t kIndex[3][16] = {
      {0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0},
      {1, 4, 7, 10, 13, 16, 19, 22, 0, 0, 0, 0, 0, 0, 0, 0},
      {2, 5, 8, 11, 14, 17, 20, 23, 0, 0, 0, 0, 0, 0, 0, 0}};
  RateLanes lanes;
  __m512d* out[3] = {&lanes.x, &lanes.y, &lanes.z};
  for (int c = 0; c < 3; ++c) {
    const __m512 picked =
        _mm512_permutex2var_ps(a, _mm512_load_si512(static_cast<const void*>(kIndex[c])), b);
    *out[c] = _mm512_cvtps_pd(_mm512_castps512_ps256(picked));
  }
  return lanes;
}

// The same for double rates: 24 doubles in three registers a, b, c.
__attribute__((target("avx512f"))) RateLanes LoadRatesF64(const double* rates, std::size_t count) {
  const unsigned doubles = static_cast<unsigned>(3 * count);
  const auto mask_from = [doubles](unsigned begin) {
    if (doubles <= begin) return __mmask8{0};
    const unsigned n = std::min(8u, doubles - begin);
    return n == 8 ? __mmask8{0xFF} : static_cast<__mmask8>((1u << n) - 1);
  };
  const __m512d a = _mm512_maskz_loadu_pd(mask_from(0), rates);
  const __m512d b =
      doubles > 8 ? _mm512_maskz_loadu_pd(mask_from(8), rates + 8) : _mm512_setzero_pd();
  const __m512d c =
      doubles > 16 ? _mm512_maskz_loadu_pd(mask_from(16), rates + 16) : _mm512_setzero_pd();
  // First the six of a:b (indices 0-15), then the last two from c (8 + j).
  alignas(64) static const std::int64_t kFromAb[3][8] = {
      {0, 3, 6, 9, 12, 15, 0, 0}, {1, 4, 7, 10, 13, 0, 0, 0}, {2, 5, 8, 11, 14, 0, 0, 0}};
  alignas(64) static const std::int64_t kWithC[3][8] = {
      {0, 1, 2, 3, 4, 5, 10, 13}, {0, 1, 2, 3, 4, 8, 11, 14}, {0, 1, 2, 3, 4, 9, 12, 15}};
  RateLanes lanes;
  __m512d* out[3] = {&lanes.x, &lanes.y, &lanes.z};
  for (int k = 0; k < 3; ++k) {
    const __m512d ab =
        _mm512_permutex2var_pd(a, _mm512_load_si512(static_cast<const void*>(kFromAb[k])), b);
    *out[k] = _mm512_permutex2var_pd(ab, _mm512_load_si512(static_cast<const void*>(kWithC[k])), c);
  }
  return lanes;
}

__attribute__((target("avx512f"))) MomentSums SumAvx512(const MomentInputs& in) {
  const __m512d bias_x = _mm512_set1_pd(in.bias_rad_s[0]);
  const __m512d bias_y = _mm512_set1_pd(in.bias_rad_s[1]);
  const __m512d bias_z = _mm512_set1_pd(in.bias_rad_s[2]);
  const __m512d axis_x = _mm512_set1_pd(in.axis[0]);
  const __m512d axis_y = _mm512_set1_pd(in.axis[1]);
  const __m512d axis_z = _mm512_set1_pd(in.axis[2]);
  const __m512d pivot_x = _mm512_set1_pd(in.pivot_rad_s[0]);
  const __m512d pivot_y = _mm512_set1_pd(in.pivot_rad_s[1]);
  const __m512d pivot_z = _mm512_set1_pd(in.pivot_rad_s[2]);
  const __m512d eps = _mm512_set1_pd(in.epsilon_rad_s);
  const __m512d eps2 = _mm512_set1_pd(in.epsilon_rad_s * in.epsilon_rad_s);
  const __m512d two = _mm512_set1_pd(2.0);
  const __m512d zero = _mm512_setzero_pd();
  __m512d acc[kMomentSumCount];
  for (__m512d& a : acc) a = _mm512_setzero_pd();
#define SHANKCAL_ADD(a, b) _mm512_add_round_pd(a, b, SHANKCAL_MOMENT_RN)
#define SHANKCAL_SUB(a, b) _mm512_sub_round_pd(a, b, SHANKCAL_MOMENT_RN)
#define SHANKCAL_MUL(a, b) _mm512_mul_round_pd(a, b, SHANKCAL_MOMENT_RN)
  for (std::size_t k = in.first_step; k < in.end_step; k += kLanes) {
    const std::size_t count = std::min(kLanes, in.end_step - k);
    const __mmask8 active =
        count == kLanes ? __mmask8{0xFF} : static_cast<__mmask8>((1u << count) - 1);
    const __m512d t0 = _mm512_maskz_loadu_pd(active, in.t_s + k);
    const __m512d t1 = _mm512_maskz_loadu_pd(active, in.t_s + k + 1);
    const RateLanes g = in.gyro_f32 != nullptr ? LoadRatesF32(in.gyro_f32 + 3 * k, count)
                                               : LoadRatesF64(in.gyro_f64 + 3 * k, count);
    const __m512d dt = SHANKCAL_SUB(t1, t0);
    const __m512d rx = SHANKCAL_SUB(g.x, bias_x);
    const __m512d ry = SHANKCAL_SUB(g.y, bias_y);
    const __m512d rz = SHANKCAL_SUB(g.z, bias_z);
    const __m512d norm2 = SHANKCAL_ADD(SHANKCAL_ADD(SHANKCAL_MUL(rx, rx), SHANKCAL_MUL(ry, ry)),
                                       SHANKCAL_MUL(rz, rz));
    const __m512d along = SHANKCAL_ADD(
        SHANKCAL_ADD(SHANKCAL_MUL(rx, axis_x), SHANKCAL_MUL(ry, axis_y)), SHANKCAL_MUL(rz, axis_z));
    // max(raw, 0) returns raw only when raw > 0, as std::max(0.0, raw) does.
    const __m512d raw = SHANKCAL_SUB(norm2, SHANKCAL_MUL(along, along));
    const __m512d root =
        _mm512_sqrt_round_pd(SHANKCAL_ADD(_mm512_max_pd(raw, zero), eps2), SHANKCAL_MOMENT_RN);
    const __m512d weight = _mm512_div_round_pd(dt, SHANKCAL_MUL(two, root), SHANKCAL_MOMENT_RN);
    const __m512d cx = SHANKCAL_SUB(g.x, pivot_x);
    const __m512d cy = SHANKCAL_SUB(g.y, pivot_y);
    const __m512d cz = SHANKCAL_SUB(g.z, pivot_z);
    const __m512d wx = SHANKCAL_MUL(weight, cx);
    const __m512d wy = SHANKCAL_MUL(weight, cy);
    const __m512d wz = SHANKCAL_MUL(weight, cz);
    // In SumScalar's order.
    const __m512d terms[kMomentSumCount] = {
        weight,
        wx, wy, wz,
        SHANKCAL_MUL(wx, cx), SHANKCAL_MUL(wx, cy), SHANKCAL_MUL(wx, cz),
        SHANKCAL_MUL(wy, cy), SHANKCAL_MUL(wy, cz), SHANKCAL_MUL(wz, cz),
        SHANKCAL_MUL(dt, SHANKCAL_SUB(root, eps))};
    // Lanes past the window's end keep their sums (the scalar path never adds to them).
    for (int s = 0; s < kMomentSumCount; ++s) {
      acc[s] = _mm512_mask_add_round_pd(acc[s], active, acc[s], terms[s], SHANKCAL_MOMENT_RN);
    }
  }
#undef SHANKCAL_ADD
#undef SHANKCAL_SUB
#undef SHANKCAL_MUL
  double lane[kMomentSumCount][kLanes];
  for (int s = 0; s < kMomentSumCount; ++s) _mm512_storeu_pd(lane[s], acc[s]);
  return ReduceLanes(lane);
}

#pragma GCC diagnostic pop

// Values begin .. begin + 3 of the `total` at `values`, zeros past the end (never read).
__attribute__((target("avx2"))) inline __m128 LoadFloatsAvx2(const float* values, int begin,
                                                             int total) {
  const int available = total - begin;
  if (available >= 4) return _mm_loadu_ps(values + begin);
  if (available <= 0) return _mm_setzero_ps();
  return _mm_maskload_ps(values + begin, _mm_cmpgt_epi32(_mm_set1_epi32(available),
                                                         _mm_setr_epi32(0, 1, 2, 3)));
}
__attribute__((target("avx2"))) inline __m256d LoadDoublesAvx2(const double* values,
                                                              long long begin, long long total) {
  const long long available = total - begin;
  if (available >= 4) return _mm256_loadu_pd(values + begin);
  if (available <= 0) return _mm256_setzero_pd();
  return _mm256_maskload_pd(values + begin, _mm256_cmpgt_epi64(_mm256_set1_epi64x(available),
                                                               _mm256_setr_epi64x(0, 1, 2, 3)));
}

// Steps k .. k + count - 1 (count <= 4) of x, y, z interleaved rates into lanes
// 0 .. count - 1 of g[0], g[1], g[2], nothing read past them. The twelve values
// a = (x0 y0 z0 x1), b = (y1 z1 x2 y2), c = (z2 x3 y3 z3) are sorted by two blends and a
// permutation per component.
__attribute__((target("avx2"))) void LoadRatesF32Avx2(const float* rates, std::size_t count,
                                                      __m256d g[3]) {
  const int floats = static_cast<int>(3 * count);
  const __m128 a = LoadFloatsAvx2(rates, 0, floats);
  const __m128 b = LoadFloatsAvx2(rates, 4, floats);
  const __m128 c = LoadFloatsAvx2(rates, 8, floats);
  const __m128 x = _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b0100), c, 0b0010),
                                  _MM_SHUFFLE(1, 2, 3, 0));
  const __m128 y = _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b1001), c, 0b0100),
                                  _MM_SHUFFLE(2, 3, 0, 1));
  const __m128 z = _mm_permute_ps(_mm_blend_ps(_mm_blend_ps(a, b, 0b0010), c, 0b1001),
                                  _MM_SHUFFLE(3, 0, 1, 2));
  g[0] = _mm256_cvtps_pd(x);
  g[1] = _mm256_cvtps_pd(y);
  g[2] = _mm256_cvtps_pd(z);
}

__attribute__((target("avx2"))) void LoadRatesF64Avx2(const double* rates, std::size_t count,
                                                      __m256d g[3]) {
  const long long doubles = static_cast<long long>(3 * count);
  const __m256d a = LoadDoublesAvx2(rates, 0, doubles);
  const __m256d b = LoadDoublesAvx2(rates, 4, doubles);
  const __m256d c = LoadDoublesAvx2(rates, 8, doubles);
  g[0] = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0100), c, 0b0010),
                               _MM_SHUFFLE(1, 2, 3, 0));
  g[1] = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b1001), c, 0b0100),
                               _MM_SHUFFLE(2, 3, 0, 1));
  g[2] = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0010), c, 0b1001),
                               _MM_SHUFFLE(3, 0, 1, 2));
}

// AVX2: lanes 0-3 and 4-7 of each block of eight steps in two registers (the rates
// loaded under a mask past the window's end, so nothing beyond it is read).
__attribute__((target("avx2"))) MomentSums SumAvx2(const MomentInputs& in) {
  const __m256d bias_x = _mm256_set1_pd(in.bias_rad_s[0]);
  const __m256d bias_y = _mm256_set1_pd(in.bias_rad_s[1]);
  const __m256d bias_z = _mm256_set1_pd(in.bias_rad_s[2]);
  const __m256d axis_x = _mm256_set1_pd(in.axis[0]);
  const __m256d axis_y = _mm256_set1_pd(in.axis[1]);
  const __m256d axis_z = _mm256_set1_pd(in.axis[2]);
  const __m256d pivot_x = _mm256_set1_pd(in.pivot_rad_s[0]);
  const __m256d pivot_y = _mm256_set1_pd(in.pivot_rad_s[1]);
  const __m256d pivot_z = _mm256_set1_pd(in.pivot_rad_s[2]);
  const __m256d eps = _mm256_set1_pd(in.epsilon_rad_s);
  const __m256d eps2 = _mm256_set1_pd(in.epsilon_rad_s * in.epsilon_rad_s);
  const __m256d two = _mm256_set1_pd(2.0);
  const __m256d zero = _mm256_setzero_pd();
  __m256d acc[2][kMomentSumCount];
  for (auto& half : acc) {
    for (__m256d& a : half) a = _mm256_setzero_pd();
  }
  for (std::size_t k = in.first_step; k < in.end_step; k += kLanes) {
    for (std::size_t h = 0; h < 2; ++h) {
      const std::size_t k0 = k + 4 * h;
      if (k0 >= in.end_step) break;
      const std::size_t count = std::min<std::size_t>(4, in.end_step - k0);
      const __m256i active64 = _mm256_cmpgt_epi64(
          _mm256_set1_epi64x(static_cast<long long>(count)), _mm256_setr_epi64x(0, 1, 2, 3));
      const __m256d active = _mm256_castsi256_pd(active64);
      const __m256d t0 = _mm256_maskload_pd(in.t_s + k0, active64);
      const __m256d t1 = _mm256_maskload_pd(in.t_s + k0 + 1, active64);
      __m256d g[3];
      if (in.gyro_f32 != nullptr) {
        LoadRatesF32Avx2(in.gyro_f32 + 3 * k0, count, g);
      } else {
        LoadRatesF64Avx2(in.gyro_f64 + 3 * k0, count, g);
      }
      const __m256d dt = _mm256_sub_pd(t1, t0);
      const __m256d rx = _mm256_sub_pd(g[0], bias_x);
      const __m256d ry = _mm256_sub_pd(g[1], bias_y);
      const __m256d rz = _mm256_sub_pd(g[2], bias_z);
      const __m256d norm2 = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)), _mm256_mul_pd(rz, rz));
      const __m256d along =
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(rx, axis_x), _mm256_mul_pd(ry, axis_y)),
                        _mm256_mul_pd(rz, axis_z));
      // max(raw, 0) returns raw only when raw > 0, as std::max(0.0, raw) does.
      const __m256d raw = _mm256_sub_pd(norm2, _mm256_mul_pd(along, along));
      const __m256d root = _mm256_sqrt_pd(_mm256_add_pd(_mm256_max_pd(raw, zero), eps2));
      const __m256d weight = _mm256_div_pd(dt, _mm256_mul_pd(two, root));
      const __m256d cx = _mm256_sub_pd(g[0], pivot_x);
      const __m256d cy = _mm256_sub_pd(g[1], pivot_y);
      const __m256d cz = _mm256_sub_pd(g[2], pivot_z);
      const __m256d wx = _mm256_mul_pd(weight, cx);
      const __m256d wy = _mm256_mul_pd(weight, cy);
      const __m256d wz = _mm256_mul_pd(weight, cz);
      // In SumScalar's order.
      const __m256d terms[kMomentSumCount] = {
          weight,
          wx, wy, wz,
          _mm256_mul_pd(wx, cx), _mm256_mul_pd(wx, cy), _mm256_mul_pd(wx, cz),
          _mm256_mul_pd(wy, cy), _mm256_mul_pd(wy, cz), _mm256_mul_pd(wz, cz),
          _mm256_mul_pd(dt, _mm256_sub_pd(root, eps))};
      // Lanes past the window's end keep their sums (the scalar path never adds to them).
      for (int s = 0; s < kMomentSumCount; ++s) {
        acc[h][s] = _mm256_blendv_pd(acc[h][s], _mm256_add_pd(acc[h][s], terms[s]), active);
      }
    }
  }
  double lane[kMomentSumCount][kLanes];
  for (int s = 0; s < kMomentSumCount; ++s) {
    _mm256_storeu_pd(lane[s], acc[0][s]);
    _mm256_storeu_pd(lane[s] + 4, acc[1][s]);
  }
  return ReduceLanes(lane);
}

#endif  // SHANKCAL_MOMENT_X86_SIMD

}  // namespace

bool MomentPathAvailable(MomentPath path) {
  switch (path) {
    case MomentPath::kScalar:
      return true;
#ifdef SHANKCAL_MOMENT_X86_SIMD
    case MomentPath::kAvx2:
      return __builtin_cpu_supports("avx2");
    case MomentPath::kAvx512:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

MomentPath FastestMomentPath() {
  static const MomentPath path = MomentPathAvailable(MomentPath::kAvx512) ? MomentPath::kAvx512
                                 : MomentPathAvailable(MomentPath::kAvx2) ? MomentPath::kAvx2
                                                                          : MomentPath::kScalar;
  return path;
}

MomentSums SumWindowMoments(MomentPath path, const MomentInputs& inputs) {
#ifdef SHANKCAL_MOMENT_X86_SIMD
  if (path == MomentPath::kAvx512) return SumAvx512(inputs);
  if (path == MomentPath::kAvx2) return SumAvx2(inputs);
#else
  (void)path;
#endif
  return inputs.gyro_f32 != nullptr ? SumScalar(inputs, inputs.gyro_f32)
                                    : SumScalar(inputs, inputs.gyro_f64);
}

}  // namespace shankcal::internal
