// The parameters of one solve (internal): the offset spline in pieces broken at re-seat
// step times, the bias (a constant or a coarse spline), and how each informative window
// ties into them. Every knot is its own Ceres parameter block, so SuiteSparse sees the
// band structure.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "estimators/window_classification.h"
#include "shankcal/calibration_options.h"
#include "shankcal/grid_result.h"
#include "shankcal/uniform_bspline.h"
#include "shankcal/windows.h"

namespace shankcal::internal {

struct Piece {
  double t_begin_s = 0.0, t_end_s = 0.0;
  UniformCubicBSpline<1> spline;

  // The offset at t, held at the spline's ends outside its span.
  double OffsetRadAt(double t_s) const { return spline.EvaluateClamped(SecondsToNs(t_s))[0]; }
};

// The piece whose span holds t; a time exactly at a step belongs to the later piece.
std::size_t PieceIndexAt(const std::vector<Piece>& pieces, double t_s);

// The jump between consecutive pieces, both evaluated at the step time.
double StepSizeRad(const Piece& before, const Piece& after);

// Bias: one block for a constant, or the knots of a coarse spline.
struct BiasState {
  BiasModel model = BiasModel::kConstant;
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();
  UniformCubicBSpline<3> spline;

  // The blocks and weights that blend into b(t).
  void Link(double t_s, std::vector<int>& knots, std::vector<double>& weights) const;
  double* Block(int knot);
  const double* Block(int knot) const;
  Eigen::Vector3d At(const std::vector<int>& knots, const std::vector<double>& weights) const;
  int BlockCount() const;
};

// The bias model the options ask for, over all windows (its knots zero).
BiasState MakeBiasState(const Segmentation& segmentation, const CalibrationOptions& options);

// An offset drift in deg/h as rad per offset knot interval (the unit of
// ParameterLayout::offset_drift_rad_per_knot), and back.
double DriftRadPerKnot(double drift_deg_per_h, const CalibrationOptions& options);
double DriftDegPerHour(double drift_rad_per_knot, const CalibrationOptions& options);
// The 1-sigma of the offset drift's prior (CalibrationOptions::offset_drift_prior_deg_per_h)
// per knot interval, rad: the scale of ParameterLayout::offset_drift_rad_per_knot.
double DriftPriorRadPerKnot(const CalibrationOptions& options);

// How one informative window ties into the parameters.
struct WindowLink {
  std::size_t window = 0;  // index into the segmentation
  int piece = 0;
  SplineWeights theta;
  std::vector<int> bias_knots;
  std::vector<double> bias_weights;
};

class ParameterLayout {
 public:
  // Pieces from the first to the last informative window's centre, broken at
  // `step_times_s`; the bias spline over all windows; knots zero.
  ParameterLayout(const Segmentation& segmentation, const std::vector<std::size_t>& informative,
                  const std::vector<double>& step_times_s, const CalibrationOptions& options);

  // Offset: a half-turn median of the grid minimisers near each knot (of the windows that
  // swing like walking), unwrapped along the knots so that the spline never jumps by 180
  // degrees. Bias: the rest windows' median
  // mean rate, or zero.
  void InitialiseFromGrid(const Segmentation& segmentation,
                          const std::vector<GridWindowResult>& grid, const WindowClasses& classes);
  // The grid start of piece p alone, from its own windows (so never across a step) that
  // are `trusted` (one flag per link; empty, or none of the piece's: all).
  void InitialisePieceFromGrid(std::size_t p, const Segmentation& segmentation,
                               const std::vector<GridWindowResult>& grid,
                               const std::vector<char>& trusted);
  // From a solve with other pieces (the first fit, for the final one): each knot takes
  // that solve's offset at its time, a far better start than the grid's medians (measured
  // on 2 days: 17 final reweightings from the grid, fewer so). A piece that begins or ends
  // at a step the other solve does not have starts from its trusted windows' grid minimisers
  // instead: the other solve is smeared across the step or ignores the windows beyond it,
  // and a piece started there finds its windows 4-5 degrees off, where the robust weights
  // and the consistency gate hold them out for good (a 4.2-degree re-seat on a gait B day
  // was lost so). The caller trusts the windows the other solve kept and those next to the
  // new steps; not the ones it rejected elsewhere (clipped swings 60 degrees off).
  void InitialiseFrom(const ParameterLayout& other, const Segmentation& segmentation,
                      const std::vector<GridWindowResult>& grid, const std::vector<char>& trusted);
  // The same pieces: take the knots as they are.
  void CopyFrom(const ParameterLayout& other);

  // Offset knots, then bias knots, then the tilt and the offset's drift when estimated,
  // flattened (rad, rad/s).
  std::vector<double> Flatten() const;
  void Assign(const std::vector<double>& values);

  double ThetaAt(const WindowLink& link) const {
    return pieces[link.piece].spline.Blend(link.theta)[0];
  }
  Eigen::Vector3d BiasAt(const WindowLink& link) const {
    return bias.At(link.bias_knots, link.bias_weights);
  }

  std::vector<Piece> pieces;
  BiasState bias;
  std::vector<WindowLink> links;  // parallel to the informative windows
  // The band's tilt about the sensor's x (shankcal/leg_frame.h), rad: a parameter block of
  // its own, shared by every window, when estimated (CalibrationOptions::estimate_tilt);
  // else held at 0. The warm starts carry it over.
  bool estimate_tilt = false;
  double tilt_rad = 0.0;
  // The offset's drift per knot interval, rad: one parameter block shared by every piece
  // (problems::DriftingRandomWalkPrior), when estimated
  // (CalibrationOptions::offset_drift_prior_deg_per_h > 0); else held at 0. The warm starts carry it.
  bool estimate_offset_drift = true;
  double offset_drift_rad_per_knot = 0.0;
};

}  // namespace shankcal::internal
