// Re-seat step detection (src/estimators/step_detection.h).
//
// For a pause between windows j - 1 and j, with L the windows next to it before and R
// after (up to side_windows each, within max_side_span_s, never across an accepted step):
//
//   size   = median(theta*_R) - median(theta*_L)
//   s      = 1.4826 median |theta*_w - median(theta*_side(w))|      (both sides pooled)
//   sigma^2 = pi/2 s^2 (1/n_L + 1/n_R) (1 + r) / (1 - r)
//
// (the variance of a median is pi/2 times the mean's; r the lag-1 correlation of the
// deviations). The step is one more parameter, at one of C candidate pauses, so it is
// accepted when z^2 = (size / sigma)^2 > log(n_L + n_R) + 2 log C + margin, the BIC's
// price for it.
#include "estimators/step_detection.h"

#include <algorithm>
#include <cmath>

#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// Windows [begin, end) of one side, nearest the pause first in `near`, then the block
// beyond (`far`). The near block ends at side_windows or at max_side_span_s from the pause,
// whichever comes first; the far block follows it either way, so that a short bout
// isolated between long pauses (a stairs flight and a curve, 40 windows, between two
// rests of 6 and 3 minutes) is checked against the walking beyond it, not taken for a
// level of its own (it once made a +14.6 and a -11.6 degree false step).
struct Side {
  std::vector<std::size_t> near, far;
};

// Fills a Side from windows offered nearest first: near until it holds side_windows or a
// window lies beyond max_side_span_s, far (up to 2 x side_windows) after that.
class SideBuilder {
 public:
  explicit SideBuilder(const StepDetectionOptions& options)
      : options_(options), n_(static_cast<std::size_t>(options.side_windows)) {}
  // Window k, `distance_s` from the pause edge; false once the side is full.
  bool Add(std::size_t k, double distance_s) {
    near_closed_ = near_closed_ || side.near.size() >= n_ || distance_s > options_.max_side_span_s;
    if (!near_closed_) {
      side.near.push_back(k);
      return true;
    }
    if (side.far.size() >= 2 * n_) return false;
    side.far.push_back(k);
    return true;
  }
  Side side;

 private:
  const StepDetectionOptions& options_;
  std::size_t n_;
  bool near_closed_ = false;
};

// Before the pause: windows first_after - 1, first_after - 2, ... down to `floor`.
Side SideBefore(const std::vector<StepEvidence>& w, std::size_t first_after, std::size_t floor,
                const StepDetectionOptions& options) {
  SideBuilder builder(options);
  const double edge_s = w[first_after - 1].t_end_s;
  for (std::size_t k = first_after; k-- > floor;) {
    if (!builder.Add(k, edge_s - w[k].t_start_s)) break;
  }
  return builder.side;
}

// After the pause: windows first_after, first_after + 1, ... up to `ceiling` (exclusive).
Side SideAfter(const std::vector<StepEvidence>& w, std::size_t first_after, std::size_t ceiling,
               const StepDetectionOptions& options) {
  SideBuilder builder(options);
  const double edge_s = w[first_after].t_start_s;
  for (std::size_t k = first_after; k < ceiling; ++k) {
    if (!builder.Add(k, w[k].t_end_s - edge_s)) break;
  }
  return builder.side;
}

double MedianOf(const std::vector<StepEvidence>& w, const std::vector<std::size_t>& indices) {
  std::vector<double> x;
  x.reserve(indices.size());
  for (std::size_t k : indices) x.push_back(w[k].theta_star_rad);
  return Median(std::move(x));
}

// The deviations of a side's windows from its median, in time order of `indices`.
void AppendDeviations(const std::vector<StepEvidence>& w, const std::vector<std::size_t>& indices,
                      double median, std::vector<double>& deviations, double& lag_sum,
                      double& square_sum) {
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const double d = w[indices[i]].theta_star_rad - median;
    deviations.push_back(std::abs(d));
    square_sum += d * d;
    if (i > 0) lag_sum += d * (w[indices[i - 1]].theta_star_rad - median);
  }
}

// The test of the pause before sustained window j, bounded by accepted steps at window
// indices floor and ceiling; `step` comes with its pause and gets the rest.
// Returns false when the pause cannot be tested or the step does not persist.
bool TestPause(const std::vector<StepEvidence>& w, std::size_t j, std::size_t floor,
               std::size_t ceiling, double candidates, const StepDetectionOptions& options,
               DetectedStep& step) {
  const Side before = SideBefore(w, j, floor, options);
  const Side after = SideAfter(w, j, ceiling, options);
  const auto min_n = static_cast<std::size_t>(options.min_side_windows);
  if (before.near.size() < min_n || after.near.size() < min_n) return false;
  const double m_before = MedianOf(w, before.near);
  const double m_after = MedianOf(w, after.near);
  std::vector<double> deviations;
  double lag_sum = 0.0, square_sum = 0.0;
  AppendDeviations(w, before.near, m_before, deviations, lag_sum, square_sum);
  AppendDeviations(w, after.near, m_after, deviations, lag_sum, square_sum);
  const double scale = 1.4826 * Median(deviations);
  const double r = square_sum > 0.0 ? std::clamp(lag_sum / square_sum, 0.0, 0.8) : 0.0;
  const double n_b = static_cast<double>(before.near.size());
  const double n_a = static_cast<double>(after.near.size());
  step.level_before_rad = m_before;
  step.level_after_rad = m_after;
  step.size_rad = m_after - m_before;
  step.sigma_rad = std::sqrt(0.5 * kPi * scale * scale * (1.0 / n_b + 1.0 / n_a) *
                             (1.0 + r) / (1.0 - r));
  step.near_begin_s = w[before.near.back()].t_start_s;
  step.near_end_s = w[after.near.back()].t_end_s;
  step.windows_before = static_cast<int>(before.near.size());
  step.windows_after = static_cast<int>(after.near.size());
  step.z2 = step.sigma_rad > 0.0 ? std::pow(step.size_rad / step.sigma_rad, 2)
                                 : (step.size_rad != 0.0 ? HUGE_VAL : 0.0);
  step.penalty = std::log(n_b + n_a) + 2.0 * std::log(std::max(1.0, candidates)) +
                 options.penalty_margin;
  // Persistence: the block beyond the near windows, where there is one, must still differ
  // from the other side by half the step, in its direction.
  const auto persists = [&](const std::vector<std::size_t>& far, double other, double sign) {
    if (far.size() < min_n) return true;
    return sign * (MedianOf(w, far) - other) >= 0.5 * std::abs(step.size_rad);
  };
  const double sign = step.size_rad >= 0.0 ? 1.0 : -1.0;
  // Stability, where a side has no block beyond its near windows to test persistence
  // on (the recording's edge, or another step): its near windows hold one level. Their
  // nearer and farther halves, where both have min_side_windows, must not differ by half
  // the step or more and by 3 sigmas of that difference or more (the step's sigma, for
  // the halves' counts); a side that mixes a stairs flight with level walking does.
  const auto stable = [&](const Side& side) {
    if (side.far.size() >= min_n) return true;
    const std::size_t half = side.near.size() / 2;
    if (half < min_n) return true;
    const std::vector<std::size_t> nearer(side.near.begin(), side.near.begin() + half);
    const std::vector<std::size_t> farther(side.near.begin() + half, side.near.end());
    const double difference = std::abs(MedianOf(w, nearer) - MedianOf(w, farther));
    const double sigma = step.sigma_rad *
                         std::sqrt((1.0 / static_cast<double>(nearer.size()) +
                                    1.0 / static_cast<double>(farther.size())) /
                                   (1.0 / n_b + 1.0 / n_a));
    return difference < 0.5 * std::abs(step.size_rad) || difference < 3.0 * sigma;
  };
  if (!stable(before) || !stable(after)) return false;
  return persists(after.far, m_before, sign) && persists(before.far, m_after, -sign);
}

double MedianSwing(const std::vector<StepEvidence>& w, std::size_t begin, std::size_t end) {
  std::vector<double> swing;
  swing.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) swing.push_back(w[k].swing_rad_s);
  return Median(std::move(swing));
}

// The windows in runs of at least min_run_windows that swing like the recording's
// walking, and each one's index in `all`.
std::vector<StepEvidence> SustainedWindows(const std::vector<StepEvidence>& all,
                                           const StepDetectionOptions& options,
                                           std::vector<std::size_t>& index_in_all) {
  std::vector<StepEvidence> kept;
  index_in_all.clear();
  if (all.empty()) return kept;
  const double min_swing_rad_s =
      options.min_run_swing_fraction * MedianSwing(all, 0, all.size());
  std::size_t run_begin = 0;
  for (std::size_t k = 1; k <= all.size(); ++k) {
    const bool run_ends =
        k == all.size() || all[k].t_start_s - all[k - 1].t_end_s > options.max_run_gap_s;
    if (!run_ends) continue;
    if (k - run_begin >= static_cast<std::size_t>(options.min_run_windows) &&
        MedianSwing(all, run_begin, k) >= min_swing_rad_s) {
      for (std::size_t i = run_begin; i < k; ++i) {
        kept.push_back(all[i]);
        index_in_all.push_back(i);
      }
    }
    run_begin = k;
  }
  return kept;
}

// Each window's optimum on the half-turn branch nearest the median of the (up to 5)
// windows before it, the first window's as given: theta and theta + pi are the same
// axis, and a caller's branch (next to a first fit) flips where that fit turns through
// half a turn. A simulated week's first fit once did, across a pause of fidget windows
// (ParameterLayout::InitialiseFromGrid says why it no longer does), and the medians on
// either side differed by -179.65 degrees for a 0.35 degree change: a step proposed,
// refitted and dropped again, 12 reweightings.
std::vector<StepEvidence> OnOneBranch(std::vector<StepEvidence> windows) {
  constexpr std::size_t kReferenceWindows = 5;
  for (std::size_t k = 1; k < windows.size(); ++k) {
    const std::size_t begin = k > kReferenceWindows ? k - kReferenceWindows : 0;
    std::vector<double> previous;
    for (std::size_t i = begin; i < k; ++i) previous.push_back(windows[i].theta_star_rad);
    const double reference_rad = Median(std::move(previous));
    windows[k].theta_star_rad =
        reference_rad + WrapHalfTurnRad(windows[k].theta_star_rad - reference_rad);
  }
  return windows;
}

}  // namespace

std::vector<DetectedStep> DetectSteps(const std::vector<StepEvidence>& all_windows,
                                      const StepDetectionOptions& options) {
  std::vector<std::size_t> index_in_all;
  // On one branch among the sustained windows only: fidget windows sit off the axis, up
  // to 90 degrees, and would carry the reference with them.
  const std::vector<StepEvidence> windows =
      OnOneBranch(SustainedWindows(all_windows, options, index_in_all));
  // The candidates are the pauses between any informative windows (a fidget window is not
  // evidence, but it does show the leg was not still); each is tested between the sustained
  // windows around it. Pauses with no sustained window between them are one candidate, in
  // the longest of them.
  struct Candidate {
    std::size_t position = 0;  // first sustained window after it
    std::size_t first_after_all = 0;
    double begin_s = 0.0, end_s = 0.0;
  };
  std::vector<Candidate> pauses;
  for (std::size_t j = 1; j < all_windows.size(); ++j) {
    const double begin_s = all_windows[j - 1].t_end_s, end_s = all_windows[j].t_start_s;
    if (end_s - begin_s < options.min_pause_s) continue;
    const auto position = static_cast<std::size_t>(
        std::lower_bound(index_in_all.begin(), index_in_all.end(), j) - index_in_all.begin());
    if (position == 0 || position == windows.size()) continue;
    if (!pauses.empty() && pauses.back().position == position) {
      if (end_s - begin_s <= pauses.back().end_s - pauses.back().begin_s) continue;
      pauses.pop_back();
    }
    pauses.push_back({position, j, begin_s, end_s});
  }
  const auto candidates = static_cast<double>(pauses.size());
  std::vector<DetectedStep> accepted;
  std::vector<std::size_t> bounds;  // positions of the accepted steps, sorted
  while (true) {
    DetectedStep best;
    bool found = false;
    for (const Candidate& pause : pauses) {
      const std::size_t j = pause.position;
      if (std::binary_search(bounds.begin(), bounds.end(), j)) continue;
      const auto above = std::upper_bound(bounds.begin(), bounds.end(), j);
      const std::size_t floor = above == bounds.begin() ? 0 : *(above - 1);
      const std::size_t ceiling = above == bounds.end() ? windows.size() : *above;
      DetectedStep step;
      step.first_after = pause.first_after_all;
      step.pause_begin_s = pause.begin_s;
      step.pause_end_s = pause.end_s;
      step.t_s = 0.5 * (pause.begin_s + pause.end_s);
      if (!TestPause(windows, j, floor, ceiling, candidates, options, step)) continue;
      if (step.z2 <= step.penalty) continue;
      if (std::abs(step.size_rad) < options.min_step_deg * kDegToRad) continue;
      if (!found || step.z2 > best.z2) {
        best = step;
        found = true;
      }
    }
    if (!found) break;
    accepted.push_back(best);
    const std::size_t position = static_cast<std::size_t>(
        std::lower_bound(index_in_all.begin(), index_in_all.end(), best.first_after) -
        index_in_all.begin());
    bounds.insert(std::upper_bound(bounds.begin(), bounds.end(), position), position);
  }
  std::sort(accepted.begin(), accepted.end(),
            [](const DetectedStep& a, const DetectedStep& b) { return a.t_s < b.t_s; });
  return accepted;
}

bool StepStands(double size_rad, double sigma_rad, const StepDetectionOptions& options) {
  return std::abs(size_rad) >= options.min_step_deg * kDegToRad &&
         std::abs(size_rad) >= options.min_step_sigmas * sigma_rad;
}

}  // namespace shankcal::internal
