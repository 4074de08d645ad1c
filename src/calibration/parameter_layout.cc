// The parameters of one solve (src/calibration/parameter_layout.h).
#include "calibration/parameter_layout.h"

#include <algorithm>

#include "core/median.h"
#include "shankcal/angles.h"

namespace shankcal::internal {

std::size_t PieceIndexAt(const std::vector<Piece>& pieces, double t_s) {
  std::size_t p = 0;
  while (p + 1 < pieces.size() && t_s >= pieces[p + 1].t_begin_s) ++p;
  return p;
}

double StepSizeRad(const Piece& before, const Piece& after) {
  return after.OffsetRadAt(after.t_begin_s) - before.OffsetRadAt(after.t_begin_s);
}

void BiasState::Link(double t_s, std::vector<int>& knots, std::vector<double>& weights) const {
  knots.clear();
  weights.clear();
  if (model == BiasModel::kConstant) {
    knots.push_back(0);
    weights.push_back(1.0);
    return;
  }
  const SplineWeights w = spline.WeightsClamped(SecondsToNs(t_s));
  for (int i = 0; i < 4; ++i) {
    knots.push_back(w.first_knot + i);
    weights.push_back(w.weights[i]);
  }
}

double* BiasState::Block(int knot) {
  return model == BiasModel::kConstant ? constant.data() : spline.mutable_knots()[knot].data();
}

const double* BiasState::Block(int knot) const {
  return model == BiasModel::kConstant ? constant.data() : spline.knots()[knot].data();
}

Eigen::Vector3d BiasState::At(const std::vector<int>& knots, const std::vector<double>& weights) const {
  if (model == BiasModel::kConstant) return constant;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < knots.size(); ++i) b += weights[i] * spline.knots()[knots[i]];
  return b;
}

int BiasState::BlockCount() const {
  return model == BiasModel::kConstant ? 1 : spline.knot_count();
}

BiasState MakeBiasState(const Segmentation& segmentation, const CalibrationOptions& options) {
  const auto& windows = segmentation.windows;
  BiasState bias;
  bias.model = options.bias_model;
  if (bias.model == BiasModel::kSpline) {
    const double t_begin = windows.front().t_center_s();
    const double t_end = windows.back().t_center_s();
    const auto bias_spacing_ns = SecondsToNs(options.bias_knot_spacing_s);
    const int count = UniformCubicBSpline<3>::KnotCountToCover(
        SecondsToNs(t_begin), SecondsToNs(t_end), bias_spacing_ns);
    bias.spline = UniformCubicBSpline<3>(SecondsToNs(t_begin), bias_spacing_ns,
                                         std::vector<Eigen::Vector3d>(count, Eigen::Vector3d::Zero()));
  }
  return bias;
}

double DriftRadPerKnot(double drift_deg_per_h, const CalibrationOptions& options) {
  return drift_deg_per_h * kDegToRad * options.knot_spacing_s / 3600.0;
}

double DriftDegPerHour(double drift_rad_per_knot, const CalibrationOptions& options) {
  return drift_rad_per_knot * kRadToDeg * 3600.0 / options.knot_spacing_s;
}

double DriftPriorRadPerKnot(const CalibrationOptions& options) {
  return DriftRadPerKnot(options.offset_drift_prior_deg_per_h, options);
}

ParameterLayout::ParameterLayout(const Segmentation& segmentation,
                                 const std::vector<std::size_t>& informative,
                                 const std::vector<double>& step_times_s,
                                 const CalibrationOptions& options)
    : estimate_tilt(options.estimate_tilt),
      estimate_offset_drift(options.offset_drift_prior_deg_per_h > 0.0) {
  const auto& windows = segmentation.windows;
  const double t_first = windows[informative.front()].t_center_s();
  const double t_last = windows[informative.back()].t_center_s();
  std::vector<double> bounds = {t_first};
  for (double t : step_times_s) bounds.push_back(t);
  bounds.push_back(t_last);
  const auto spacing_ns = SecondsToNs(options.knot_spacing_s);
  for (std::size_t p = 0; p + 1 < bounds.size(); ++p) {
    Piece piece;
    piece.t_begin_s = bounds[p];
    piece.t_end_s = bounds[p + 1];
    const std::int64_t begin_ns = SecondsToNs(piece.t_begin_s);
    const int knot_count = UniformCubicBSpline<1>::KnotCountToCover(
        begin_ns, SecondsToNs(piece.t_end_s), spacing_ns);
    piece.spline = UniformCubicBSpline<1>(
        begin_ns, spacing_ns,
        std::vector<Eigen::Matrix<double, 1, 1>>(knot_count, Eigen::Matrix<double, 1, 1>::Zero()));
    pieces.push_back(std::move(piece));
  }

  bias = MakeBiasState(segmentation, options);

  links.reserve(informative.size());  // grown by doubling, a week's links held 1.5x their size
  for (std::size_t w : informative) {
    WindowLink link;
    link.window = w;
    const double t = windows[w].t_center_s();
    const std::size_t p = PieceIndexAt(pieces, t);
    link.piece = static_cast<int>(p);
    link.theta = pieces[p].spline.WeightsClamped(SecondsToNs(t));
    bias.Link(t, link.bias_knots, link.bias_weights);
    links.push_back(std::move(link));
  }
}

// A knot's grid start is the median of at least this many windows near it, else the last
// knot's value: each median is unwrapped near the last, and one window 89 degrees off
// (a turn, a transition) once moved that reference by 89 degrees and the next walking
// onto the other half-turn branch, which a simulated week's first fit then turned
// through 180 degrees to reach. Ten windows: ten seconds of walking.
constexpr std::size_t kMinKnotStartWindows = 10;

void ParameterLayout::InitialisePieceFromGrid(std::size_t p, const Segmentation& segmentation,
                                              const std::vector<GridWindowResult>& grid,
                                              const std::vector<char>& trusted) {
  const auto& windows = segmentation.windows;
  auto& spline = pieces[p].spline;
  const double half_span_s = 1.5 * NsToSeconds(spline.spacing_ns());
  // The piece's (trusted) windows, in time order (links are), with their grid angles; all
  // of its windows when none is trusted.
  std::vector<double> t_s, angles_rad;
  for (const bool only_trusted : {!trusted.empty(), false}) {
    for (std::size_t i = 0; i < links.size(); ++i) {
      const WindowLink& link = links[i];
      if (link.piece != static_cast<int>(p) || (only_trusted && trusted[i] == 0)) continue;
      t_s.push_back(windows[link.window].t_center_s());
      angles_rad.push_back(grid[link.window].grid_deg * kDegToRad);
    }
    if (!t_s.empty() || !only_trusted) break;
  }
  double previous = HalfTurnMedianRad(angles_rad, HalfTurnMeanRad(angles_rad));
  // Knot times increase, so the windows within +-half_span of each form a sliding range.
  std::size_t first = 0, last = 0;
  for (int j = 0; j < spline.knot_count(); ++j) {
    const double knot_t = NsToSeconds(spline.knot_time_ns(j));
    while (first < t_s.size() && t_s[first] < knot_t - half_span_s) ++first;
    last = std::max(last, first);
    while (last < t_s.size() && t_s[last] <= knot_t + half_span_s) ++last;
    if (last - first >= kMinKnotStartWindows) {
      previous = HalfTurnMedianRad(
          std::vector<double>(angles_rad.begin() + static_cast<std::ptrdiff_t>(first),
                              angles_rad.begin() + static_cast<std::ptrdiff_t>(last)),
          previous);
    }
    spline.mutable_knots()[j][0] = previous;
  }
}

void ParameterLayout::InitialiseFromGrid(const Segmentation& segmentation,
                                         const std::vector<GridWindowResult>& grid,
                                         const WindowClasses& classes) {
  // From the windows that swing like walking (kWalkingSwingFraction): the knots are
  // unwrapped along the spline, each near the last, and a pause of fidget windows 90
  // degrees off the axis once carried them onto the other half-turn branch (a simulated
  // week's first fit then turned through 180 degrees across 40 minutes of walking).
  std::vector<char> swinging(links.size(), 1);
  if (!classes.features.empty() && !links.empty()) {
    std::vector<double> spread;
    spread.reserve(links.size());
    for (const WindowLink& link : links) spread.push_back(classes.features[link.window].spread_rad_s());
    const double min_spread_rad_s = kWalkingSwingFraction * Median(spread);
    for (std::size_t i = 0; i < links.size(); ++i) {
      swinging[i] = classes.features[links[i].window].spread_rad_s() >= min_spread_rad_s ? 1 : 0;
    }
  }
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    InitialisePieceFromGrid(p, segmentation, grid, swinging);
  }
  Eigen::Vector3d rest_mean = Eigen::Vector3d::Zero();
  if (!classes.rest.empty()) {
    std::vector<double> x, y, z;
    for (std::size_t w : classes.rest) {
      x.push_back(classes.features[w].mean_rate_rad_s.x());
      y.push_back(classes.features[w].mean_rate_rad_s.y());
      z.push_back(classes.features[w].mean_rate_rad_s.z());
    }
    rest_mean = Eigen::Vector3d(Median(x), Median(y), Median(z));
  }
  bias.constant = rest_mean;
  for (auto& knot : bias.spline.mutable_knots()) knot = rest_mean;
}

void ParameterLayout::InitialiseFrom(const ParameterLayout& other, const Segmentation& segmentation,
                                     const std::vector<GridWindowResult>& grid,
                                     const std::vector<char>& trusted) {
  const auto has_bound = [&other](double t_s) {
    for (const Piece& piece : other.pieces) {
      if (piece.t_begin_s == t_s || piece.t_end_s == t_s) return true;
    }
    return false;
  };
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    Piece& piece = pieces[p];
    if (!has_bound(piece.t_begin_s) || !has_bound(piece.t_end_s)) {
      InitialisePieceFromGrid(p, segmentation, grid, trusted);
      continue;
    }
    auto& spline = piece.spline;
    for (int j = 0; j < spline.knot_count(); ++j) {
      const double knot_t = std::clamp(NsToSeconds(spline.knot_time_ns(j)), piece.t_begin_s,
                                       piece.t_end_s);
      const Piece& source = other.pieces[PieceIndexAt(other.pieces, knot_t)];
      spline.mutable_knots()[j][0] = source.OffsetRadAt(knot_t);
    }
  }
  bias.constant = other.bias.constant;
  bias.spline = other.bias.spline;
  tilt_rad = other.tilt_rad;
  offset_drift_rad_per_knot = other.offset_drift_rad_per_knot;
}

void ParameterLayout::CopyFrom(const ParameterLayout& other) {
  for (std::size_t p = 0; p < pieces.size(); ++p) pieces[p].spline = other.pieces[p].spline;
  bias.constant = other.bias.constant;
  bias.spline = other.bias.spline;
  tilt_rad = other.tilt_rad;
  offset_drift_rad_per_knot = other.offset_drift_rad_per_knot;
}

std::vector<double> ParameterLayout::Flatten() const {
  std::vector<double> values;
  for (const Piece& piece : pieces) {
    for (const auto& knot : piece.spline.knots()) values.push_back(knot[0]);
  }
  for (int j = 0; j < bias.BlockCount(); ++j) {
    const double* block = bias.Block(j);
    values.insert(values.end(), block, block + 3);
  }
  if (estimate_tilt) values.push_back(tilt_rad);
  if (estimate_offset_drift) values.push_back(offset_drift_rad_per_knot);
  return values;
}

void ParameterLayout::Assign(const std::vector<double>& values) {
  std::size_t i = 0;
  for (Piece& piece : pieces) {
    for (auto& knot : piece.spline.mutable_knots()) knot[0] = values[i++];
  }
  for (int j = 0; j < bias.BlockCount(); ++j) {
    double* block = bias.Block(j);
    for (int d = 0; d < 3; ++d) block[d] = values[i++];
  }
  if (estimate_tilt) tilt_rad = values[i++];
  if (estimate_offset_drift) offset_drift_rad_per_knot = values[i++];
}

}  // namespace shankcal::internal
