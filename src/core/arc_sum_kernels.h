// The paths of HalfChordSweep::StlRad (src/half_chord_sweep.cc), named so that
// the tests can hold each against the scalar reference on the same steps.
#pragma once

#include <cstddef>

namespace shankcal::internal {

constexpr std::size_t kArcSumLanes = 4;

// kScalar takes any half chord; kSse2 and kAvx (x86-64 only) need every |v|^2
// within the arcsine series' range (arc_series.h).
enum class ArcSumPath { kScalar, kSse2, kAvx };

bool ArcSumPathAvailable(ArcSumPath path);

// The sum of the step arcs at one angle; padded_count is a multiple of
// kArcSumLanes.
double SumStepArcsRad(ArcSumPath path, const double *vx, const double *vz, const double *v_norm2,
                      std::size_t padded_count, double sin_theta, double cos_theta);

}  // namespace shankcal::internal
