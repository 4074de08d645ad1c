// Re-seat step detection on synthetic evidence with known steps
// (src/estimators/step_detection.h).
#include "estimators/step_detection.h"

#include <random>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// `count` walking windows of 1 s back to back, each window's own optimum scattering by
// `scatter_deg` about the offset `offset_deg(i)`; a pause of `pause_s` before window
// `pause_before`.
template <typename Offset>
std::vector<StepEvidence> MakeEvidence(std::size_t count, Offset offset_deg, double scatter_deg,
                                       std::size_t pause_before, double pause_s,
                                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, scatter_deg * kDegToRad);
  std::vector<StepEvidence> evidence(count);
  double t = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (i == pause_before) t += pause_s;
    evidence[i].t_start_s = t;
    evidence[i].t_end_s = t + 1.0;
    evidence[i].theta_fit_rad = offset_deg(i) * kDegToRad;
    evidence[i].theta_star_rad = evidence[i].theta_fit_rad + noise(rng);
    t += 1.0;
  }
  return evidence;
}

TEST(DetectStepTimes, FindsAFiveDegreeStepInsideThePauseWhereItHappened) {
  const auto evidence = MakeEvidence(
      800, [](std::size_t i) { return i < 400 ? 10.0 : 15.0; }, 2.0, 400, 12.0,
      testing::SeedFromTestName());
  const std::vector<double> steps = DetectStepTimes(evidence, 120, 2.5);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_GT(steps[0], evidence[399].t_end_s);
  EXPECT_LT(steps[0], evidence[400].t_start_s);
}

TEST(DetectStepTimes, FindsNoStepInAStepFreeRecording) {
  const auto evidence = MakeEvidence(
      1000, [](std::size_t) { return -20.0; }, 2.0, 500, 30.0, testing::SeedFromTestName());
  EXPECT_TRUE(DetectStepTimes(evidence, 120, 2.5).empty());
}

TEST(DetectStepTimes, IgnoresAStairsBoutBetweenTwoStretchesOfLevelWalking) {
  // 40 windows at +7 degrees, then level again: an excursion, not a re-seat.
  const auto evidence = MakeEvidence(
      800, [](std::size_t i) { return i >= 380 && i < 420 ? 7.0 : 0.0; }, 2.0, 0, 0.0,
      testing::SeedFromTestName());
  EXPECT_TRUE(DetectStepTimes(evidence, 120, 2.5).empty());
}

TEST(DetectStepTimes, NeedsMoreThanTheSideWindowsOnEachSide) {
  const auto evidence = MakeEvidence(
      200, [](std::size_t i) { return i < 100 ? 0.0 : 10.0; }, 1.0, 100, 12.0,
      testing::SeedFromTestName());
  EXPECT_TRUE(DetectStepTimes(evidence, 120, 2.5).empty());
}

}  // namespace
}  // namespace shankcal::internal
