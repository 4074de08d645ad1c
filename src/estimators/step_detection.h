// Re-seat step detection (internal): in which pause between walking bouts the windows' own
// optima jump, and by how much.
#pragma once

#include <cstddef>
#include <vector>

#include "estimators/window_classification.h"

namespace shankcal::internal {

// One informative window, in time order: its span, its own optimum theta*_w and the
// fitted offset there (both rad; theta* unwrapped near the fit).
struct StepEvidence {
  double t_start_s = 0.0, t_end_s = 0.0;
  double theta_star_rad = 0.0;
  double theta_fit_rad = 0.0;
  // How hard the leg swings in it: the rms deviation of the rate about its mean
  // (WindowFeature::spread_rad_s()), rad/s.
  double swing_rad_s = 0.0;
};

struct StepDetectionOptions {
  // A candidate: a gap between consecutive informative windows of at least this, s
  // (standing, sitting, rest, a dropout). A band is re-seated when the leg is not swinging.
  double min_pause_s = 5.0;
  // Evidence comes from sustained swinging only: runs of at least this many informative
  // windows, each starting within max_run_gap_s of the last one's end. Fidgeting while
  // seated gives scattered informative windows (runs of 1-3 on gait model B) whose optima
  // sit off the flexion axis yet agree with each other; a block of 23 of them once made a
  // false 23-degree step. The pauses are still those between any informative windows:
  // clipped walking, with every other window saturated, is no pause.
  int min_run_windows = 5;
  double max_run_gap_s = 1.0;
  // ... and whose median swing is at least this fraction of the median over all the
  // informative windows (kWalkingSwingFraction, which has the figures). Fidget runs are
  // as long as 29 windows: on gait model B seed 9 one of 27 (0.22 of the median) made a
  // false +55.6 deg step 57 s before the end of a step-free day. At 0.5, NCSU s002_04's
  // slow walking was lost as evidence.
  double min_run_swing_fraction = kWalkingSwingFraction;
  // Each side's location is the median of up to this many windows next to the pause ...
  int side_windows = 60;
  // ... and at least this many; fewer on either side: the pause is not tested.
  int min_side_windows = 10;
  // ... of those that start (or end) within this of the pause, s: a drift of 1 deg/h moves
  // a side's median by at most 0.17 deg.
  double max_side_span_s = 600.0;
  // A step is accepted when z^2 = (size / sigma)^2 exceeds
  // log(n) + 2 log(candidates) + penalty_margin (n the windows of both sides: a BIC for one
  // more parameter, chosen among the candidates) and |size| >= min_step_deg (the
  // calibration passes CalibrationOptions::min_step_deg, which says why 2.25).
  double penalty_margin = 4.0;
  double min_step_deg = 2.25;
  // After the refit, a step stands when its size between the pieces' edges is at least
  // min_step_deg and at least this many of its own sigma (StepStands): a jump that its
  // sigma does not tell from zero is the two sides' scatter as likely as a re-seat. On the
  // real-gait benchmark the one step found in a pause spliced in without one was +3.0 +-
  // 1.3 deg (2.4 sigma); the injected 3 deg steps found came out at 3.6-7.2 sigma.
  double min_step_sigmas = 3.0;
};

// Whether a step of size_rad (after minus before, between the refitted pieces' data edges)
// with 1-sigma sigma_rad stands (StepDetectionOptions::min_step_sigmas).
bool StepStands(double size_rad, double sigma_rad, const StepDetectionOptions& options);

// A step in a pause: the pieces meet at t_s, the middle of the pause.
struct DetectedStep {
  double t_s = 0.0;
  double pause_begin_s = 0.0, pause_end_s = 0.0;  // end of the last window before, start of
                                                  // the first after
  std::size_t first_after = 0;  // index of the first window after the pause
  double size_rad = 0.0;        // after minus before, from the windows next to the pause
  double sigma_rad = 0.0;
  double z2 = 0.0;              // (size / sigma)^2
  double penalty = 0.0;         // what z2 had to exceed
  int windows_before = 0, windows_after = 0;
  // The span of the near windows on both sides: from the start of the earliest before the
  // pause to the end of the latest after it, s.
  double near_begin_s = 0.0, near_end_s = 0.0;
  double level_before_rad = 0.0, level_after_rad = 0.0;  // the two sides' medians
};

// The steps, in time order (first_after indexes `windows`). Each side's location is the
// median of theta*_w over the sustained windows next to the pause (never across another
// accepted step); sigma^2 = pi/2 s^2 (1/n_before + 1/n_after) / c, s = 1.4826 MAD of the
// windows' deviations from their side's median (both sides pooled) and c = (1 - r) / (1 + r) for r the lag-1 correlation of those
// deviations (clamped to [0, 0.8]): consecutive windows of real gait are not independent.
// A pause is accepted only when the step persists: where a side has a further block of
// windows beyond its near ones (up to 2 x side_windows more, at least min_side_windows),
// that block's median must differ from the other side's near median in the same direction
// by at least half the step, which a stairs bout next to the pause does not. Steps are
// accepted greedily, the largest z2 first, and the others re-tested with blocks that stop
// at the accepted ones.
std::vector<DetectedStep> DetectSteps(const std::vector<StepEvidence>& windows,
                                      const StepDetectionOptions& options);

}  // namespace shankcal::internal
