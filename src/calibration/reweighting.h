// One majorizer refresh (internal): at the current parameters, each informative window's
// tangent bound (its rate moments), its own optimum theta*_w and curvature h_w, the
// variance factor s0^2 and the robust weights. Written into the problem's models, so the
// next Ceres solve minimises the new bound (src/calibration/calibration.cc has the
// objective and why). The moments come from the caller (WindowMomentsAt), which computes
// them once per parameter vector: the objective at the same parameters reads them too.
#pragma once

#include <vector>

#include "calibration/calibration_problem.h"
#include "calibration/parameter_layout.h"
#include "calibration/problems/window_moments.h"
#include "shankcal/calibration_options.h"
#include "shankcal/recording.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

// What each reweighting leaves, per informative window (parallel to the layout's links).
// Every informative window's moments at one parameter vector (parallel to the layout's
// links), and that vector (ParameterLayout::Flatten), so that they are computed once
// however many readers want them there.
struct WindowMomentsAt {
  std::vector<double> parameters;
  std::vector<problems::WindowMoments> moments;
};

// The moments at the layout's current parameters: `cache` as it is when it was computed
// at exactly these parameters, else computed afresh (one pass over the windows' samples,
// on options.threads) and kept in it.
const std::vector<problems::WindowMoments>& MomentsAtCurrent(const Recording& recording,
                                                             const Segmentation& segmentation,
                                                             const ParameterLayout& layout,
                                                             const CalibrationOptions& options,
                                                             WindowMomentsAt& cache);

struct WindowWeights {
  std::vector<double> theta_star_rad;  // the window's own optimum, unwrapped near the fit
  std::vector<double> curvature;       // h_w of its bound at that optimum
  std::vector<double> robust_weight;   // rho_w in [0, 1]; 0 = rejected
  // Information of the window's own optimum about theta, rad^-2 (0 when rejected).
  std::vector<double> information;
  double variance_factor = 1.0;        // s0^2
};

class Reweighter {
 public:
  // `consistency_gate`: reject stretches that disagree with the spline as a whole. Off
  // for the first fit, where an undetected re-seat step would look like one.
  Reweighter(const Segmentation& segmentation, const CalibrationOptions& options,
             bool consistency_gate);

  // `moments`: MomentsAtCurrent at the layout's current parameters.
  void Reweight(const ParameterLayout& layout,
                const std::vector<problems::WindowMoments>& moments, CalibrationProblem& problem);
  // The gate starts after this many reweightings (default 0). A solve warm-started from a
  // fit without a newly found step has the piece after it off by up to the step (4-5
  // degrees on a gait B day), beyond the gate, which would hold its windows out for good.
  void StartGateAfter(int reweightings) { gate_start_ = reweightings; }
  const WindowWeights& weights() const { return weights_; }

 private:
  const Segmentation& segmentation_;
  const CalibrationOptions& options_;
  bool consistency_gate_;
  WindowWeights weights_;
  // The consistency gate's decisions, and the reweightings so far.
  std::vector<char> gated_;
  int reweightings_done_ = 0;
  int gate_start_ = 0;
};

}  // namespace shankcal::internal
