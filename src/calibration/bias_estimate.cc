// The gyro bias from rest and priors (src/calibration/bias_estimate.h).
#include "calibration/bias_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// A rest window's mean rate is not as good as its n samples of white noise suggest:
// postural sway is slow, so its samples are correlated over a fraction of a second (the
// means of real still windows scatter by 0.2-0.7 deg/s on NCSU, several times what their
// white noise predicts). So a window of T seconds counts as T / kRestCorrelationTimeS
// independent samples of the recording's rest noise.
//
// Every rest second weighs the same: the bias is the plain mean rate over the rest.
// Sway rotates the shank back and forth, so over a pause its rates integrate to the net
// turn between the pause's ends, a degree or so, whatever the sway did in between; the
// mean over the pause is the bias to that turn over the pause's length. Weighting the
// windows by their own spread (as this did until stop 26), or Huber weights among them,
// breaks that sum: they favour the windows where the shank turns slowly and steadily
// (small spread, a mean off the bias) over those where it turns back. On the 16 shared
// real recordings with still windows the plain mean came within 0.05 deg/s of their
// still windows' mean on 9, the spread-weighted Huber mean on none
// (benchmarks/README.md, "The bias with rest as the plain mean over the rest").
constexpr double kRestCorrelationTimeS = 0.25;
// The net turn of the shank between a pause's ends, per axis, 1-sigma: the accelerometer's
// gravity direction turns by 0.34 deg (median) and 1.37 deg (RMS, an angle over two axes,
// so about 1 deg on each) between the first and the last second of the 49 still pauses
// of 2 s or more in the shared recordings, NCSU, HuGaDB, gaitmap and RealWorld alike
// (benchmarks/bias_rest_reference.py). A pause of T s then reads the bias to 1 deg / T
// at best: a 2 s pause to 0.5 deg/s, whatever its noise. The quiet pauses that stand in for
// rest without it (standing with sway, 3 s or more) turn by 0.70 deg (median) and 1.42 deg
// (RMS) across the 15 in the shared recordings with their still cells cut out: the same
// 1 deg serves.
constexpr double kPauseTurnDeg = 1.0;
// Median of a chi-square variable with three degrees of freedom.
constexpr double kChi2Median3 = 2.365974;

// Without rest, the windows of the quiet pauses (CalibrationOptions::quiet_axis_spread_max_
// deg_s, quiet_min_pause_s), in time order, with the pause each is in: runs of windows
// that follow each other without a dropout, each neither walking (informative) nor
// saturated, quiet on every axis and turning slower than rest_mean_max_deg_s.
void FindQuietPauses(const Segmentation& segmentation, const WindowClasses& classes,
                     const CalibrationOptions& options, std::vector<std::size_t>& windows_out,
                     std::vector<std::size_t>& pause_out) {
  const auto& windows = segmentation.windows;
  const auto quiet = [&](std::size_t w) {
    return classes.roles[w] == WindowRole::kUninformative &&
           IsQuietFeature(classes.features[w], options);
  };
  std::size_t pauses = 0;
  for (std::size_t w = 0; w < windows.size();) {
    if (!quiet(w)) {
      ++w;
      continue;
    }
    // A window's first sample is the last one's end unless a dropout lies between.
    std::size_t end = w + 1;
    while (end < windows.size() && quiet(end) &&
           windows[end].t_start_s <= windows[end - 1].t_end_s) {
      ++end;
    }
    // Its length in windows: a run of n consecutive windows spans n windows of the grid,
    // while its samples' first and last times fall short of that by up to a step.
    if (static_cast<double>(end - w) * options.windows.length_s >=
        options.quiet_min_pause_s - 1e-9) {
      for (std::size_t k = w; k < end; ++k) {
        windows_out.push_back(k);
        pause_out.push_back(pauses);
      }
      ++pauses;
    }
    w = end;
  }
}

// One window's reading of the bias: a rest window's, or a quiet pause's without rest.
struct BiasReading {
  Eigen::Vector3d mean_rate_rad_s;
  double information = 0.0;  // I_w, (rad/s)^-2
  double duration_s = 0.0;
  std::size_t pause = 0;     // which pause (run of consecutive rest or quiet windows) it is in
  std::vector<int> knots;
  std::vector<double> weights;
};

}  // namespace

BiasEstimate EstimateBias(const Segmentation& segmentation, const WindowClasses& classes,
                          const CalibrationOptions& options) {
  BiasEstimate estimate;
  estimate.bias = MakeBiasState(segmentation, options);
  BiasState& bias = estimate.bias;
  const int knot_count = bias.BlockCount();
  const Eigen::Index n = 3 * knot_count;
  const auto& windows = segmentation.windows;

  // The mean over the windows is linear in the knots: mean = sum_j c_j b_j.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(knot_count);
  std::vector<int> knots;
  std::vector<double> weights;
  for (const Window& window : windows) {
    bias.Link(window.t_center_s(), knots, weights);
    for (std::size_t i = 0; i < knots.size(); ++i) c[knots[i]] += weights[i];
  }
  if (!windows.empty()) c /= static_cast<double>(windows.size());

  // The windows that measure the bias: the rest, or without any, the quiet pauses.
  std::vector<std::size_t> measured = classes.rest, pause_of;
  for (std::size_t r = 0; r < measured.size(); ++r) {
    const bool new_pause = r == 0 || measured[r - 1] + 1 != measured[r];
    pause_of.push_back(r == 0 ? 0 : pause_of.back() + (new_pause ? 1 : 0));
  }
  const bool from_quiet = measured.empty();
  if (from_quiet) FindQuietPauses(segmentation, classes, options, measured, pause_of);
  // Per axis already (PerAxisNoiseRadS): this divided it by sqrt(3) a second time until
  // stop 29, counting each rest window as three times the information it holds. Quiet
  // pauses: their own windows' noise, found as the rest's is.
  const double noise_rad_s =
      from_quiet ? PerAxisNoiseRadS(classes.features, measured)
                 : std::max(classes.rest_noise_rad_s, 1e-4 * kDegToRad);
  std::vector<BiasReading> readings;  // one per measuring window (rest or quiet)
  const std::size_t pause_count = pause_of.empty() ? 0 : pause_of.back() + 1;
  for (std::size_t r = 0; r < measured.size(); ++r) {
    const std::size_t w = measured[r];
    BiasReading m;
    m.pause = pause_of[r];
    m.mean_rate_rad_s = classes.features[w].mean_rate_rad_s;
    m.duration_s = windows[w].t_end_s - windows[w].t_start_s;
    const double independent = std::min(static_cast<double>(classes.features[w].steps),
                                        m.duration_s / kRestCorrelationTimeS);
    m.information = independent / (noise_rad_s * noise_rad_s);
    bias.Link(windows[w].t_center_s(), m.knots, m.weights);
    readings.push_back(std::move(m));
  }

  // The priors: the random walk between bias knots and, without rest or quiet pauses (the
  // measurements below), the zero mean. With rest the zero-mean prior is left out: it is
  // there for what nothing observes, and where rest observes the bias it only pulls the
  // rest's mean towards zero (by 9 % with a single 1 s rest window at the default
  // 1 deg/s: 0.10 deg/s on HuGaDB various_01_10_LS, whose bias is 1.2 deg/s). The random
  // walk ties every knot to the rest's, so the information stays positive definite with a
  // single rest window.
  // Every term is a scalar times the 3x3 identity (the axes are independent and alike),
  // so the information is kron(S, I3): S is accumulated, knot by knot, and expanded once,
  // to the same digits as accumulating the 3x3 blocks.
  Eigen::MatrixXd prior_scalar = Eigen::MatrixXd::Zero(knot_count, knot_count);
  if (readings.empty()) {
    const double prior_rad_s = options.bias_prior_deg_s * kDegToRad;
    for (int a = 0; a < knot_count; ++a) {
      for (int b = 0; b < knot_count; ++b) {
        prior_scalar(a, b) += c[a] * c[b] / (prior_rad_s * prior_rad_s);
      }
    }
  }
  if (bias.model == BiasModel::kSpline) {
    const double step_rad_s = options.bias_random_walk_deg_s_sqrt_h *
                              std::sqrt(options.bias_knot_spacing_s / 3600.0) * kDegToRad;
    const double step_information = 1.0 / (step_rad_s * step_rad_s);
    for (int j = 0; j + 1 < knot_count; ++j) {
      for (int a : {j, j + 1}) {
        for (int b : {j, j + 1}) {
          prior_scalar(a, b) += (a == b ? 1.0 : -1.0) * step_information;
        }
      }
    }
  }
  const auto expand = [&](const Eigen::MatrixXd& scalar) {
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(n, n);
    for (int a = 0; a < knot_count; ++a) {
      for (int b = 0; b < knot_count; ++b) {
        for (int d = 0; d < 3; ++d) full(3 * a + d, 3 * b + d) = scalar(a, b);
      }
    }
    return full;
  };
  auto bias_at = [&](const Eigen::VectorXd& x, const BiasReading& m) {
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m.knots.size(); ++i) {
      b += m.weights[i] * x.segment<3>(3 * m.knots[i]);
    }
    return b;
  };
  Eigen::MatrixXd scalar = prior_scalar;
  Eigen::VectorXd moment = Eigen::VectorXd::Zero(n);
  for (const BiasReading& m : readings) {
    for (std::size_t a = 0; a < m.knots.size(); ++a) {
      moment.segment<3>(3 * m.knots[a]) += m.information * m.weights[a] * m.mean_rate_rad_s;
      for (std::size_t b = 0; b < m.knots.size(); ++b) {
        scalar(m.knots[a], m.knots[b]) += m.information * m.weights[a] * m.weights[b];
      }
    }
  }
  const Eigen::MatrixXd information = expand(scalar);
  const Eigen::LDLT<Eigen::MatrixXd> factor = information.ldlt();
  const Eigen::VectorXd x = factor.solve(moment);

  // The sigma, three ways, and the largest of them:
  //  - the model's, scaled by the windows' own scatter (the a-posteriori variance factor,
  //    a median so that one swaying window does not set it, and at least 1);
  //  - a sandwich over the pauses: neighbouring rest windows share their sway, so a
  //    pause, not a window, is the independent unit. With 3 or more pauses only: fewer
  //    cannot estimate a spread;
  //  - each pause's net turn (kPauseTurnDeg), which no count of windows averages away
  //    within a pause: the floor for one or two short pauses.
  // Each pause's score touches only its own few knots, a contiguous run of them.
  struct PauseScore {
    int first_knot = std::numeric_limits<int>::max();
    int last_knot = -1;
    Eigen::VectorXd score;   // 3 per knot from first_knot on
    Eigen::VectorXd design;  // per knot from first_knot on: d mean / d turn, per axis
    double duration_s = 0.0;
  };
  std::vector<PauseScore> pause_scores(pause_count);
  for (const BiasReading& m : readings) {
    PauseScore& p = pause_scores[m.pause];
    for (int k : m.knots) {
      p.first_knot = std::min(p.first_knot, k);
      p.last_knot = std::max(p.last_knot, k);
    }
  }
  for (PauseScore& p : pause_scores) {
    const Eigen::Index knots_in_pause = p.last_knot - p.first_knot + 1;
    p.score = Eigen::VectorXd::Zero(3 * knots_in_pause);
    p.design = Eigen::VectorXd::Zero(knots_in_pause);
  }
  std::vector<double> z2(readings.size());
  for (std::size_t r = 0; r < readings.size(); ++r) {
    const BiasReading& m = readings[r];
    const Eigen::Vector3d misfit = m.mean_rate_rad_s - bias_at(x, m);
    z2[r] = misfit.squaredNorm() * m.information;
    PauseScore& p = pause_scores[m.pause];
    for (std::size_t a = 0; a < m.knots.size(); ++a) {
      const Eigen::Index at = m.knots[a] - p.first_knot;
      p.score.segment<3>(3 * at) += m.information * m.weights[a] * misfit;
      p.design[at] += m.information * m.weights[a];
    }
    p.duration_s += m.duration_s;
  }
  const double variance_factor =
      readings.size() >= 5 ? std::max(1.0, Median(z2) / kChi2Median3) : 1.0;
  const double pauses = static_cast<double>(pause_count);
  const double small_sample = pause_count >= 3 ? pauses / (pauses - 1.0) : 0.0;
  const double turn_rad = kPauseTurnDeg * kDegToRad;

  for (int j = 0; j < knot_count; ++j) {
    double* block = bias.Block(j);
    for (int d = 0; d < 3; ++d) block[d] = x[3 * j + d];
  }
  // Only the mean's variances are wanted: each is a quadratic form in the information's
  // inverse applied to its selector (v = H^-1 c), so no inverse is formed.
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd selector = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < knot_count; ++j) selector[3 * j + axis] = c[j];
    estimate.mean_rad_s[axis] = selector.dot(x);
    const Eigen::VectorXd v = factor.solve(selector);
    const double model_variance = variance_factor * selector.dot(v);
    double pause_variance = 0.0, turn_variance = 0.0;
    for (const PauseScore& p : pause_scores) {
      const double score = v.segment(3 * p.first_knot, p.score.size()).dot(p.score);
      pause_variance += small_sample * score * score;
      double turn = 0.0;
      for (Eigen::Index k = 0; k < p.design.size(); ++k) {
        turn += v[3 * (p.first_knot + k) + axis] * p.design[k];
      }
      turn *= turn_rad / p.duration_s;
      turn_variance += turn * turn;
    }
    const double variance = std::max({model_variance, pause_variance, turn_variance});
    estimate.sigma_rad_s[axis] = std::sqrt(std::max(0.0, variance));
    // With rest (or quiet pauses), they alone decide (the prior is left out above); the
    // sigma says how well.
    if (!readings.empty()) estimate.source[axis] = from_quiet ? "quiet" : "rest";
  }
  if (from_quiet) {
    estimate.quiet_windows = readings.size();
    estimate.quiet_pauses = pause_count;
  }
  return estimate;
}

}  // namespace shankcal::internal
