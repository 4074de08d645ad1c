// The paths of HalfChordSweep::StlRad (src/half_chord_sweep.cc), named so that
// the tests can hold each against the scalar reference on the same steps.
#pragma once

#include <cstddef>

namespace shankcal::internal {

constexpr std::size_t kArcSumLanes = 4;

// kScalar takes any half chord; kSse2, kAvx and kAvx512 (x86-64 only) need every
// |v|^2 within the arcsine series' range (arc_series.h). kAvx512 evaluates two angles
// per pass, one in each half of a 512-bit register, each half in kAvx's lane order.
enum class ArcSumPath { kScalar, kSse2, kAvx, kAvx512 };

bool ArcSumPathAvailable(ArcSumPath path);

// The sum of the step arcs at one angle; padded_count is a multiple of
// kArcSumLanes.
double SumStepArcsRad(ArcSumPath path, const double *vx, const double *vz, const double *v_norm2,
                      std::size_t padded_count, double sin_theta, double cos_theta);

// The same sums at two angles at once: sum_rad[a] is SumStepArcsRad at angle a, bit for
// bit, on every path.
void SumStepArcsPairRad(ArcSumPath path, const double *vx, const double *vz,
                        const double *v_norm2, std::size_t padded_count,
                        const double sin_theta[2], const double cos_theta[2], double sum_rad[2]);

}  // namespace shankcal::internal
