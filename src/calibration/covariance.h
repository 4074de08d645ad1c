// The offset's uncertainty (internal): sigma_theta at the knots from the local quadratic
// model of each used window (its exact Hessian in theta, bias held at its estimate) and
// the smoothness prior, inflated for serially correlated window errors.
#pragma once

#include <array>
#include <vector>

#include "calibration/parameter_layout.h"
#include "calibration/reweighting.h"
#include "shankcal/calibration_options.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct KnotCovariance {
  // Per piece, per knot j: cov(knot j, knot j + d), d = 0..3, rad^2. Empty on failure.
  std::vector<std::vector<std::array<double, 4>>> band_rad2;
  double autocorrelation_inflation = 1.0;  // within a bout
  double bout_sigma_rad = 0.0;             // a bout's own offset, 1-sigma
};

// The variance tau^2 of a walking bout's own offset, rad^2, from the triples of
// neighbouring bouts (covariance.cc): delta_k, a bout's mean optimum against the line
// between its neighbours', scaled to carry tau^2 once, with the rest of its variance
// own_k (the bouts' within parts). It maximises the triples' Gaussian log-likelihood, each
// standardised square capped at 9 (3 sigma: a re-seat step among them counts as no more
// than that), plus log tau.
//
// Why the log tau. A 2 h day has 6-8 triples. Their moment estimate (Paule-Mandel, used
// before) was zero on 12 of the 16 two-hour days of benchmarks/README.md (gait models A
// and B, seeds 1-4, with and without a re-seat) and on the 14 h gait A day: no bout term,
// while on gait B seeds 2 and 3 the bouts' own mean optima scattered about the truth by
// 0.062 and 0.071 degrees, and RMS(error / sigma) reached 2.1. A zero variance estimate
// from a handful of groups is the known failure of these estimators; the log tau term (the
// mode under a gamma(2) prior on tau as its rate goes to zero: Chung et al., Psychometrika
// 2013) keeps the estimate off zero where the likelihood cannot rule a bout term out, and
// weighs as one triple against many: without bout offsets, its floor is about a bout's
// own sigma times n^(-1/4). Bouts differ in their information by 30 times (a curve of 15
// windows, a walk of 200), so a plain spread of the triples would be the poor bouts' own.
// Zero for fewer than three: with two, the objective falls only as 1 / tau beyond the
// triples, and where both hold a poor bout their own scale decides (NCSU s004_01: two
// triples with within sigmas of 2.3 and 3.1 degrees gave a bout term of 3 degrees, and the
// offset's sigma went from 0.18 to 1.9 degrees, for a recording whose injected differences
// the benchmark recovers to 0.5 degrees RMS). With poor triples among good ones the log tau
// term still pulls the estimate up: NCSU s002_04's four triples, one of them 3 of its own
// sigmas off, give 1.4 degrees where that triple alone says 0.85.
double BoutVarianceFromTriplesRad2(const std::vector<double>& delta_rad,
                                   const std::vector<double>& own_rad2);

// The knots' covariance of the pieces of `layout`, with the bout variance and the drift.
KnotCovariance ComputeKnotCovariance(const ParameterLayout& layout, const Segmentation& segmentation,
                                     const WindowWeights& weights, const CalibrationOptions& options);

}  // namespace shankcal::internal
