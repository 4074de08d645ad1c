// Re-seat step detection on synthetic evidence with known steps
// (src/estimators/step_detection.h).
#include "estimators/step_detection.h"

#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "shankcal/angles.h"
#include "testing/test_seed.h"

namespace shankcal::internal {
namespace {

// A bout of `windows` walking windows of 1 s back to back, then a pause of `pause_s`.
struct Bout {
  int windows = 0;
  double pause_s = 0.0;
};

// What a single spline fitted through a step makes of it: the offset averaged over +-120 s.
double FirstFitDeg(const std::function<double(double)>& offset_deg, double t) {
  double sum = 0.0;
  for (int k = -120; k <= 120; ++k) sum += offset_deg(t + k);
  return sum / 241.0;
}

// The bouts' windows, each window's own optimum scattering by `scatter_deg` about the
// offset `offset_deg(t)` (t the window's centre, s), the fit smoothing it over +-120 s.
std::vector<StepEvidence> MakeEvidence(const std::vector<Bout>& bouts,
                                       const std::function<double(double)>& offset_deg,
                                       double scatter_deg, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, scatter_deg * kDegToRad);
  std::vector<StepEvidence> evidence;
  double t = 0.0;
  for (const Bout& bout : bouts) {
    for (int i = 0; i < bout.windows; ++i) {
      StepEvidence e;
      e.t_start_s = t;
      e.t_end_s = t + 1.0;
      e.theta_fit_rad = FirstFitDeg(offset_deg, t + 0.5) * kDegToRad;
      e.theta_star_rad = offset_deg(t + 0.5) * kDegToRad + noise(rng);
      evidence.push_back(e);
      t += 1.0;
    }
    t += bout.pause_s;
  }
  return evidence;
}

// The size tests: a smallest step well below 3 degrees, so that it does not cut the
// distribution of the sizes they measure.
StepDetectionOptions SizeOptions() {
  StepDetectionOptions options;
  options.min_step_deg = 1.5;
  return options;
}

// 30 windows, a 12 s pause starting at 30 s, 30 windows: the pause is (30, 42) s.
const std::vector<Bout> kOnePause = {{30, 12.0}, {30, 0.0}};
constexpr double kStepDeg = 3.0;
double StepAfterThePause(double t) { return t > 36.0 ? 10.0 + kStepDeg : 10.0; }

// A step-free day's bouts: 600 windows in bouts of 20-120, pauses of 5-60 s.
std::vector<Bout> RandomBouts(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> length(20, 120);
  std::uniform_real_distribution<double> pause(5.0, 60.0);
  std::vector<Bout> bouts;
  for (int total = 0; total < 600;) {
    bouts.push_back({length(rng), pause(rng)});
    total += bouts.back().windows;
  }
  return bouts;
}

TEST(DetectSteps, FindsAThreeDegreeStepInsideItsPause) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  const auto evidence = MakeEvidence(kOnePause, StepAfterThePause, 2.0, rng);
  const auto steps = DetectSteps(evidence, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_DOUBLE_EQ(steps[0].pause_begin_s, 30.0);
  EXPECT_DOUBLE_EQ(steps[0].pause_end_s, 42.0);
  EXPECT_DOUBLE_EQ(steps[0].t_s, 36.0);
}

TEST(DetectSteps, FindsAThreeDegreeStepMeasuredSixTenthsOfADegreeSmall) {
  // Issue 11 counts a 3 deg re-seat as found when its size is within 0.75 deg, and the
  // recording's own level moves across pauses by about a degree: 2.4 deg must stand.
  // Deterministic evidence, +-0.5 deg about each side's level, alternating.
  std::vector<StepEvidence> evidence;
  for (int i = 0; i < 120; ++i) {
    StepEvidence e;
    e.t_start_s = i < 60 ? i : i + 12.0;
    e.t_end_s = e.t_start_s + 1.0;
    const double level_deg = i < 60 ? 10.0 : 12.4;
    e.theta_star_rad = (level_deg + (i % 2 == 0 ? 0.5 : -0.5)) * kDegToRad;
    e.theta_fit_rad = 11.2 * kDegToRad;
    evidence.push_back(e);
  }
  const auto steps = DetectSteps(evidence, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_DOUBLE_EQ(steps[0].t_s, 66.0);
  EXPECT_NEAR(steps[0].size_rad * kRadToDeg, 2.4, 1e-9);
}

TEST(DetectSteps, EstimatesTheStepSizeWithinThreeQuartersOfADegreeInMostRecords) {
  // The difference of two medians of 30 windows of 2 degrees scatter has a sigma of 0.65
  // degrees: 75 % of records within 0.75 degrees. (The calibration's refit of the pieces
  // then uses every window of each piece.)
  std::mt19937_64 rng(testing::SeedFromTestName());
  int within = 0, found = 0;
  for (int record = 0; record < 200; ++record) {
    const auto evidence = MakeEvidence(kOnePause, StepAfterThePause, 2.0, rng);
    const auto steps = DetectSteps(evidence, SizeOptions());
    if (steps.size() != 1) continue;
    ++found;
    if (std::abs(steps[0].size_rad * kRadToDeg - kStepDeg) <= 0.75) ++within;
  }
  EXPECT_GE(within, 140) << within << " of " << found << " found";
}

TEST(DetectSteps, SigmaCoversTheSizeError) {
  // Over 200 seeded records: RMS(error / sigma) near 1, and no error beyond 4 sigma.
  std::mt19937_64 rng(testing::SeedFromTestName());
  double sum_z2 = 0.0;
  int found = 0;
  for (int record = 0; record < 200; ++record) {
    const auto evidence = MakeEvidence(kOnePause, StepAfterThePause, 2.0, rng);
    const auto steps = DetectSteps(evidence, SizeOptions());
    if (steps.size() != 1) continue;
    ++found;
    const double z = (steps[0].size_rad * kRadToDeg - kStepDeg) / (steps[0].sigma_rad * kRadToDeg);
    EXPECT_LT(std::abs(z), 4.0) << "record " << record;
    sum_z2 += z * z;
  }
  ASSERT_GT(found, 180);
  const double rms_z = std::sqrt(sum_z2 / found);
  EXPECT_GT(rms_z, 0.6);
  EXPECT_LT(rms_z, 1.3);
}

TEST(DetectSteps, FindsAStepInFewerThanTwoPercentOfStepFreeRecords) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  int with_steps = 0;
  for (int record = 0; record < 200; ++record) {
    const auto evidence = MakeEvidence(RandomBouts(rng), [](double) { return -20.0; }, 2.0, rng);
    if (!DetectSteps(evidence, StepDetectionOptions{}).empty()) ++with_steps;
  }
  EXPECT_LT(with_steps, 4) << with_steps << " of 200 step-free records";
}

TEST(DetectSteps, FindsNoStepAtAStairsBoutBetweenTwoPauses) {
  // Level walking, a pause, 40 stairs windows 7 degrees off, a pause, level walking: an
  // excursion next to both pauses, not a re-seat.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{300, 12.0}, {40, 12.0}, {300, 0.0}};
  const auto evidence =
      MakeEvidence(bouts, [](double t) { return t > 312.0 && t < 352.0 ? 7.0 : 0.0; }, 2.0, rng);
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
}

TEST(DetectSteps, FindsNoStepInATwoDegreePerHourRamp) {
  // Two hours of 30-window bouts every 4 minutes while the offset drifts by 4 degrees.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts(30, Bout{30, 210.0});
  for (int record = 0; record < 20; ++record) {
    const auto evidence = MakeEvidence(bouts, [](double t) { return 2.0 * t / 3600.0; }, 2.0, rng);
    EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty()) << "record " << record;
  }
}

TEST(DetectSteps, TakesTheSizeFromTheWindowsNextToALongGap) {
  // Walking drifts at 20 deg/h before and after a 2 h gap; the band was re-seated by 3
  // degrees in it. Extrapolating either side's trend to the middle of the gap would add 20
  // degrees; the windows next to the gap differ by the step (and 20 s of drift).
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{60, 7200.0}, {60, 0.0}};
  const auto evidence = MakeEvidence(
      bouts, [](double t) { return 20.0 * (t < 60.0 ? t : t - 7200.0) / 3600.0 + (t > 60.0 ? kStepDeg : 0.0); },
      1.0, rng);
  const auto steps = DetectSteps(evidence, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(steps[0].size_rad * kRadToDeg, kStepDeg, 0.75);
  EXPECT_DOUBLE_EQ(steps[0].pause_begin_s, 60.0);
  EXPECT_DOUBLE_EQ(steps[0].pause_end_s, 7260.0);
}

TEST(DetectSteps, TakesNoEvidenceFromScatteredFidgetWindows) {
  // Walking, then seated to the end of the recording with 40 fidget windows in runs of
  // two, 3 s apart, whose optima agree with each other 20 degrees off the axis: no step.
  std::mt19937_64 rng(testing::SeedFromTestName());
  std::vector<Bout> bouts = {{300, 600.0}};
  for (int i = 0; i < 20; ++i) bouts.push_back({2, 3.0});
  const auto fidget = [](double t) { return t > 300.0 ? -20.0 : 0.0; };
  const auto evidence = MakeEvidence(bouts, fidget, 1.0, rng);
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
  // Were the fidget windows evidence, there would be one.
  StepDetectionOptions short_runs;
  short_runs.min_run_windows = 1;
  short_runs.max_run_gap_s = 5.0;
  EXPECT_EQ(DetectSteps(evidence, short_runs).size(), 1u);
}

// Evidence whose windows swing at `swing_rad_s(t)` (t the window's centre, s).
void SetSwing(std::vector<StepEvidence>& evidence, const std::function<double(double)>& swing_rad_s) {
  for (StepEvidence& e : evidence) e.swing_rad_s = swing_rad_s(0.5 * (e.t_start_s + e.t_end_s));
}

TEST(DetectSteps, TakesNoEvidenceFromASustainedRunThatSwingsLikeFidgeting) {
  // Walking (2.7 rad/s of swing), then a pause and, to the end of the recording, a run of
  // 27 windows swinging at a fifth of that, whose optima agree 55 degrees off the axis
  // (gait model B seed 9's seated fidgeting): no step.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{300, 10.0}, {27, 0.0}};
  const auto fidget = [](double t) { return t > 305.0 ? 55.0 : 0.0; };
  auto evidence = MakeEvidence(bouts, fidget, 1.0, rng);
  SetSwing(evidence, [](double t) { return t > 305.0 ? 0.55 : 2.7; });
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
  // Swinging at 0.40 of the median, as the slowest walking on the shared real
  // recordings does, the run is evidence: the step is found.
  SetSwing(evidence, [](double t) { return t > 305.0 ? 1.08 : 2.7; });
  EXPECT_EQ(DetectSteps(evidence, StepDetectionOptions{}).size(), 1u);
}

TEST(DetectSteps, FindsNoStepWhereTheSideAtTheStartMixesStairsWithLevelWalking) {
  // Gait model B seed 12: the recording starts with 25 stairs windows 14 degrees off and
  // 15 of level walking, then a minute's pause and level walking to the end. The first
  // side's median is the stairs', and it has no block beyond it to test persistence on:
  // its two halves disagree, so it holds no level.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{40, 60.0}, {300, 0.0}};
  const auto stairs_first = [](double t) { return t < 25.0 ? 20.0 : 6.0; };
  const auto evidence = MakeEvidence(bouts, stairs_first, 1.0, rng);
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
}

TEST(DetectSteps, FindsAThreeDegreeStepBetweenTheRecordsEdgesInNineteenOfTwentyRecords) {
  // 60 windows, a pause, 60 windows: neither side has a block beyond its near windows, so
  // both halves of each are tested for one level. Their medians of 30 windows of 2
  // degrees scatter differ by about 0.7 degrees (1 sigma): rarely by both half the step
  // and 3 sigmas (200 of 200 found with this seed). The size tests' smallest step, so
  // that --min-step cuts no record.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{60, 12.0}, {60, 0.0}};
  int found = 0;
  for (int record = 0; record < 200; ++record) {
    const auto evidence =
        MakeEvidence(bouts, [](double t) { return t > 66.0 ? 13.0 : 10.0; }, 2.0, rng);
    found += DetectSteps(evidence, SizeOptions()).size() == 1 ? 1 : 0;
  }
  EXPECT_GE(found, 190) << found << " of 200";
}

TEST(DetectSteps, ReadsTheOptimaOnOneHalfTurnBranch) {
  // theta and theta + 180 degrees are the same axis. The windows after the pause come
  // on the other branch (a first fit that turned through half a turn in the pause): a
  // 3 degree step is found as +3, and a branch change alone is no step.
  std::mt19937_64 rng(testing::SeedFromTestName());
  auto with_step = MakeEvidence(kOnePause, StepAfterThePause, 0.5, rng);
  auto branch_only = MakeEvidence(kOnePause, [](double) { return 10.0; }, 0.5, rng);
  for (auto* evidence : {&with_step, &branch_only}) {
    for (StepEvidence& e : *evidence) {
      if (e.t_start_s > 36.0) e.theta_star_rad -= kPi;
    }
  }
  const auto steps = DetectSteps(with_step, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(steps[0].size_rad * kRadToDeg, kStepDeg, 0.75);
  EXPECT_TRUE(DetectSteps(branch_only, StepDetectionOptions{}).empty());
}

TEST(DetectSteps, ChecksAShortIsolatedBoutAgainstTheWalkingBeyondIt) {
  // A 40-window bout 12 degrees off (a stairs flight), 10 minutes of rest on either side
  // of it, level walking beyond: the near windows of the pauses reach no further than the
  // bout (max_side_span_s), but the walking beyond shows that the level did not change.
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{300, 600.0}, {40, 600.0}, {300, 0.0}};
  const auto evidence = MakeEvidence(
      bouts, [](double t) { return t > 900.0 && t < 940.0 ? 12.0 : 0.0; }, 2.0, rng);
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
}

TEST(DetectSteps, IndexesTheFirstWindowAfterAStepInTheWholeEvidence) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  // Two scattered windows before the walking: not evidence, but still counted in the index.
  const auto evidence = MakeEvidence({{1, 3.0}, {1, 3.0}, {100, 20.0}, {100, 0.0}},
                                     [](double t) { return t < 120.0 ? 0.0 : 5.0; }, 1.0, rng);
  const auto steps = DetectSteps(evidence, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].first_after, 102u);
}

TEST(DetectSteps, NeedsTenWindowsOnEachSide) {
  std::mt19937_64 rng(testing::SeedFromTestName());
  const auto evidence = MakeEvidence({{9, 12.0}, {200, 0.0}},
                                     [](double t) { return t < 15.0 ? 0.0 : 10.0; }, 1.0, rng);
  EXPECT_TRUE(DetectSteps(evidence, StepDetectionOptions{}).empty());
}

TEST(DetectSteps, FindsTwoStepsInTwoPauses) {
  // Five minutes apart: each far block (up to 120 windows beyond the near 60) sees the
  // same level as its near one. (Two steps back and forth within a few minutes look like
  // an excursion, and are not found.)
  std::mt19937_64 rng(testing::SeedFromTestName());
  const std::vector<Bout> bouts = {{300, 20.0}, {300, 20.0}, {300, 0.0}};
  const auto evidence = MakeEvidence(
      bouts, [](double t) { return t < 310.0 ? 0.0 : (t < 630.0 ? 4.0 : 1.0); }, 2.0, rng);
  const auto steps = DetectSteps(evidence, StepDetectionOptions{});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_DOUBLE_EQ(steps[0].t_s, 310.0);
  EXPECT_DOUBLE_EQ(steps[1].t_s, 630.0);
  EXPECT_NEAR(steps[0].size_rad * kRadToDeg, 4.0, 0.75);
  EXPECT_NEAR(steps[1].size_rad * kRadToDeg, -3.0, 0.75);
}

TEST(StepStands, NeedsTheMinimumSizeAndThreeOfItsSigmas) {
  const StepDetectionOptions options;  // 2.25 deg, 3 sigmas
  // The refitted jump that a spliced pause without a re-seat once gave on a real foot
  // recording: +3.0 +- 1.3 deg is 2.4 sigmas, no step.
  EXPECT_FALSE(StepStands(3.0 * kDegToRad, 1.3 * kDegToRad, options));
  EXPECT_TRUE(StepStands(3.0 * kDegToRad, 0.9 * kDegToRad, options));
  EXPECT_TRUE(StepStands(-3.0 * kDegToRad, 0.9 * kDegToRad, options));  // either way
  // However sure, a jump below --min-step is no re-seat.
  EXPECT_FALSE(StepStands(2.2 * kDegToRad, 0.01 * kDegToRad, options));
  EXPECT_TRUE(StepStands(2.25 * kDegToRad, 0.5 * kDegToRad, options));  // both bounds count
  // A 3 deg re-seat measured 0.7 deg small is within the size error that issue 11 allows
  // (0.75 deg), so it stands: a real one on NCSU s003_02 came out at 2.45 +- 0.49.
  EXPECT_TRUE(StepStands(2.3 * kDegToRad, 0.5 * kDegToRad, options));
  EXPECT_TRUE(StepStands(-2.3 * kDegToRad, 0.5 * kDegToRad, options));
}

}  // namespace
}  // namespace shankcal::internal
