// HalfChordSweep (include/shankcal/stl.h): the grid's inner loop. A 14 h day is
// 5 million steps times several dozen angles, so this sum is where `shankcal
// grid` spends its time.
//
// Every path adds the same terms in the same order: four lanes, lane l taking
// the steps k = l (mod 4) in turn, then (lane 0 + lane 1) + (lane 2 + lane 3).
// Each term is computed with the same IEEE operations in each path (no fused
// multiply-add: neither the SSE2 baseline nor the AVX target has it, and the
// AVX-512 path rounds each product and sum on its own), so the AVX-512, AVX, SSE2
// and scalar sums agree bit for bit.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/arc_series.h"
#include "core/arc_sum_kernels.h"
#include "shankcal/stl.h"
#include "core/half_chord_sweep.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SHANKCAL_X86_SIMD 1
#endif

namespace shankcal {
namespace {

constexpr std::size_t kLanes = internal::kArcSumLanes;

using SumFunction = double (*)(const double *vx, const double *vz, const double *v_norm2,
                               std::size_t padded_count, double sin_theta, double cos_theta);
using PairSumFunction = void (*)(const double *vx, const double *vz, const double *v_norm2,
                                 std::size_t padded_count, const double sin_theta[2],
                                 const double cos_theta[2], double sum_rad[2]);

// The reference order, and the path for windows with a step beyond the series'
// range.
double SumArcsScalar(const double *vx, const double *vz, const double *v_norm2,
                     std::size_t padded_count, double sin_theta, double cos_theta) {
  double lane[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < padded_count; k += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double along = vx[k + l] * sin_theta + vz[k + l] * cos_theta;
      lane[l] += ArcFromHalfChordRad(std::max(0.0, v_norm2[k + l] - along * along));
    }
  }
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

#ifdef SHANKCAL_X86_SIMD

// Two steps' arcs, every half chord within the series' range.
inline __m128d SeriesArcsSse2(__m128d vx, __m128d vz, __m128d v_norm2, __m128d sin_theta,
                              __m128d cos_theta) {
  const __m128d along = _mm_add_pd(_mm_mul_pd(vx, sin_theta), _mm_mul_pd(vz, cos_theta));
  // max(raw, 0) returns raw only when raw > 0, as std::max(0.0, raw) does.
  const __m128d half_chord2 =
      _mm_max_pd(_mm_sub_pd(v_norm2, _mm_mul_pd(along, along)), _mm_setzero_pd());
  __m128d p = _mm_set1_pd(internal::kAsinSeries[0]);
  for (int i = 1; i < internal::kAsinSeriesTerms; ++i) {
    p = _mm_add_pd(_mm_mul_pd(p, half_chord2), _mm_set1_pd(internal::kAsinSeries[i]));
  }
  return _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(2.0), _mm_sqrt_pd(half_chord2)), p);
}

double SumSeriesArcsSse2(const double *vx, const double *vz, const double *v_norm2,
                         std::size_t padded_count, double sin_theta, double cos_theta) {
  const __m128d s = _mm_set1_pd(sin_theta);
  const __m128d c = _mm_set1_pd(cos_theta);
  __m128d lanes01 = _mm_setzero_pd();
  __m128d lanes23 = _mm_setzero_pd();
  for (std::size_t k = 0; k < padded_count; k += kLanes) {
    lanes01 = _mm_add_pd(lanes01, SeriesArcsSse2(_mm_loadu_pd(vx + k), _mm_loadu_pd(vz + k),
                                                 _mm_loadu_pd(v_norm2 + k), s, c));
    lanes23 = _mm_add_pd(lanes23, SeriesArcsSse2(_mm_loadu_pd(vx + k + 2), _mm_loadu_pd(vz + k + 2),
                                                 _mm_loadu_pd(v_norm2 + k + 2), s, c));
  }
  double lane[kLanes];
  _mm_storeu_pd(lane, lanes01);
  _mm_storeu_pd(lane + 2, lanes23);
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

__attribute__((target("avx"))) double SumSeriesArcsAvx(const double *vx, const double *vz,
                                                       const double *v_norm2,
                                                       std::size_t padded_count, double sin_theta,
                                                       double cos_theta) {
  const __m256d s = _mm256_set1_pd(sin_theta);
  const __m256d c = _mm256_set1_pd(cos_theta);
  __m256d lanes = _mm256_setzero_pd();
  for (std::size_t k = 0; k < padded_count; k += kLanes) {
    const __m256d along = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(vx + k), s),
                                        _mm256_mul_pd(_mm256_loadu_pd(vz + k), c));
    const __m256d half_chord2 =
        _mm256_max_pd(_mm256_sub_pd(_mm256_loadu_pd(v_norm2 + k), _mm256_mul_pd(along, along)),
                      _mm256_setzero_pd());
    __m256d p = _mm256_set1_pd(internal::kAsinSeries[0]);
    for (int i = 1; i < internal::kAsinSeriesTerms; ++i) {
      p = _mm256_add_pd(_mm256_mul_pd(p, half_chord2), _mm256_set1_pd(internal::kAsinSeries[i]));
    }
    lanes = _mm256_add_pd(
        lanes, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_sqrt_pd(half_chord2)), p));
  }
  double lane[kLanes];
  _mm256_storeu_pd(lane, lanes);
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}

// Two angles, one in each 256-bit half (lanes 0-3: sin_theta[0], lanes 4-7:
// sin_theta[1]), each half the AVX path's four lanes. GCC would fuse a plain
// multiply and add into an FMA here (AVX-512F has it, and GCC contracts by
// default), which rounds once instead of twice: every product, sum and root is
// therefore taken with explicit round-to-nearest, which is never fused.
#define SHANKCAL_RN (_MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd, which its own
// -Wuninitialized flags once inlined (seen with GCC 12.2): not this code's.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f"))) void SumSeriesArcsPairAvx512(
    const double *vx, const double *vz, const double *v_norm2, std::size_t padded_count,
    const double sin_theta[2], const double cos_theta[2], double sum_rad[2]) {
  const __m512d s = _mm512_insertf64x4(_mm512_set1_pd(sin_theta[0]),
                                       _mm256_set1_pd(sin_theta[1]), 1);
  const __m512d c = _mm512_insertf64x4(_mm512_set1_pd(cos_theta[0]),
                                       _mm256_set1_pd(cos_theta[1]), 1);
  const __m512d two = _mm512_set1_pd(2.0);
  __m512d lanes = _mm512_setzero_pd();
  for (std::size_t k = 0; k < padded_count; k += kLanes) {
    const __m512d x = _mm512_broadcast_f64x4(_mm256_loadu_pd(vx + k));
    const __m512d z = _mm512_broadcast_f64x4(_mm256_loadu_pd(vz + k));
    const __m512d n2 = _mm512_broadcast_f64x4(_mm256_loadu_pd(v_norm2 + k));
    const __m512d along = _mm512_add_round_pd(_mm512_mul_round_pd(x, s, SHANKCAL_RN),
                                              _mm512_mul_round_pd(z, c, SHANKCAL_RN), SHANKCAL_RN);
    const __m512d half_chord2 = _mm512_max_pd(
        _mm512_sub_round_pd(n2, _mm512_mul_round_pd(along, along, SHANKCAL_RN), SHANKCAL_RN),
        _mm512_setzero_pd());
    __m512d p = _mm512_set1_pd(internal::kAsinSeries[0]);
    for (int i = 1; i < internal::kAsinSeriesTerms; ++i) {
      p = _mm512_add_round_pd(_mm512_mul_round_pd(p, half_chord2, SHANKCAL_RN),
                              _mm512_set1_pd(internal::kAsinSeries[i]), SHANKCAL_RN);
    }
    const __m512d root = _mm512_sqrt_round_pd(half_chord2, SHANKCAL_RN);
    lanes = _mm512_add_round_pd(
        lanes, _mm512_mul_round_pd(_mm512_mul_round_pd(two, root, SHANKCAL_RN), p, SHANKCAL_RN),
        SHANKCAL_RN);
  }
  double lane[2 * kLanes];
  _mm512_storeu_pd(lane, lanes);
  sum_rad[0] = (lane[0] + lane[1]) + (lane[2] + lane[3]);
  sum_rad[1] = (lane[4] + lane[5]) + (lane[6] + lane[7]);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#undef SHANKCAL_RN

SumFunction ChooseSeriesSum() {
  return __builtin_cpu_supports("avx") ? SumSeriesArcsAvx : SumSeriesArcsSse2;
}

#else

SumFunction ChooseSeriesSum() { return SumArcsScalar; }

#endif

// Two angles by the single-angle path `sum`, one after the other.
void SumPairWith(SumFunction sum, const double *vx, const double *vz, const double *v_norm2,
                 std::size_t padded_count, const double sin_theta[2], const double cos_theta[2],
                 double sum_rad[2]) {
  for (int a = 0; a < 2; ++a) {
    sum_rad[a] = sum(vx, vz, v_norm2, padded_count, sin_theta[a], cos_theta[a]);
  }
}

template <SumFunction sum>
void SumPairBySingles(const double *vx, const double *vz, const double *v_norm2,
                      std::size_t padded_count, const double sin_theta[2],
                      const double cos_theta[2], double sum_rad[2]) {
  SumPairWith(sum, vx, vz, v_norm2, padded_count, sin_theta, cos_theta, sum_rad);
}

void SumSeriesPairBySingles(const double *vx, const double *vz, const double *v_norm2,
                            std::size_t padded_count, const double sin_theta[2],
                            const double cos_theta[2], double sum_rad[2]) {
  static const SumFunction series_sum = ChooseSeriesSum();
  SumPairWith(series_sum, vx, vz, v_norm2, padded_count, sin_theta, cos_theta, sum_rad);
}

PairSumFunction ChooseSeriesPairSum() {
#ifdef SHANKCAL_X86_SIMD
  if (__builtin_cpu_supports("avx512f")) return SumSeriesArcsPairAvx512;
#endif
  return SumSeriesPairBySingles;
}

}  // namespace

void HalfChordSweep::Assign(const Recording &recording, const Window &window,
                            const Eigen::Vector3d &bias_rad_s) {
  step_count_ = window.end_step - window.first_step;
  const std::size_t padded = (step_count_ + kLanes - 1) / kLanes * kLanes;
  vx_.assign(padded, 0.0);
  vz_.assign(padded, 0.0);
  v_norm2_.assign(padded, 0.0);
  slope_bound_ = 0.0;
  series_exact_ = true;
  for (std::size_t i = 0; i < step_count_; ++i) {
    const std::size_t k = window.first_step + i;
    const StepHalfChord step = MakeStepHalfChord(recording.Gyro(k) - bias_rad_s,
                                                 recording.t_s[k + 1] - recording.t_s[k]);
    vx_[i] = step.vx;
    vz_[i] = step.vz;
    v_norm2_[i] = step.v_norm2;
    const double rho = std::sqrt(step.vx * step.vx + step.vz * step.vz);
    slope_bound_ += 2.0 * rho / std::sqrt(std::max(1e-12, 1.0 - step.v_norm2));
    series_exact_ = series_exact_ && step.v_norm2 <= internal::kSeriesMaxHalfChord2;
  }
}

double HalfChordSweep::StlRad(double sin_theta, double cos_theta) const {
  static const SumFunction series_sum = ChooseSeriesSum();
  const SumFunction sum = series_exact_ ? series_sum : SumArcsScalar;
  return sum(vx_.data(), vz_.data(), v_norm2_.data(), vx_.size(), sin_theta, cos_theta);
}

void HalfChordSweep::StlRadPair(const double sin_theta[2], const double cos_theta[2],
                                double stl_rad[2]) const {
  static const PairSumFunction series_pair_sum = ChooseSeriesPairSum();
  const PairSumFunction sum = series_exact_ ? series_pair_sum : SumPairBySingles<SumArcsScalar>;
  sum(vx_.data(), vz_.data(), v_norm2_.data(), vx_.size(), sin_theta, cos_theta, stl_rad);
}

namespace internal {

bool ArcSumPathAvailable(ArcSumPath path) {
  switch (path) {
    case ArcSumPath::kScalar:
      return true;
#ifdef SHANKCAL_X86_SIMD
    case ArcSumPath::kSse2:
      return true;
    case ArcSumPath::kAvx:
      return __builtin_cpu_supports("avx");
    case ArcSumPath::kAvx512:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

double SumStepArcsRad(ArcSumPath path, const double *vx, const double *vz, const double *v_norm2,
                      std::size_t padded_count, double sin_theta, double cos_theta) {
  switch (path) {
#ifdef SHANKCAL_X86_SIMD
    case ArcSumPath::kSse2:
      return SumSeriesArcsSse2(vx, vz, v_norm2, padded_count, sin_theta, cos_theta);
    case ArcSumPath::kAvx:
      return SumSeriesArcsAvx(vx, vz, v_norm2, padded_count, sin_theta, cos_theta);
    case ArcSumPath::kAvx512: {
      // The angle in both halves.
      const double s[2] = {sin_theta, sin_theta}, c[2] = {cos_theta, cos_theta};
      double sum_rad[2];
      SumSeriesArcsPairAvx512(vx, vz, v_norm2, padded_count, s, c, sum_rad);
      return sum_rad[0];
    }
#endif
    default:
      return SumArcsScalar(vx, vz, v_norm2, padded_count, sin_theta, cos_theta);
  }
}

void SumStepArcsPairRad(ArcSumPath path, const double *vx, const double *vz,
                        const double *v_norm2, std::size_t padded_count,
                        const double sin_theta[2], const double cos_theta[2], double sum_rad[2]) {
#ifdef SHANKCAL_X86_SIMD
  if (path == ArcSumPath::kAvx512) {
    SumSeriesArcsPairAvx512(vx, vz, v_norm2, padded_count, sin_theta, cos_theta, sum_rad);
    return;
  }
#endif
  for (int a = 0; a < 2; ++a) {
    sum_rad[a] = SumStepArcsRad(path, vx, vz, v_norm2, padded_count, sin_theta[a], cos_theta[a]);
  }
}

}  // namespace internal
}  // namespace shankcal
