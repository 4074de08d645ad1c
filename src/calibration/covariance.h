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

// `layout` is only read: its knots serve as the covariance problem's parameter blocks.
KnotCovariance ComputeKnotCovariance(ParameterLayout& layout, const Segmentation& segmentation,
                                     const WindowWeights& weights, const CalibrationOptions& options);

}  // namespace shankcal::internal
