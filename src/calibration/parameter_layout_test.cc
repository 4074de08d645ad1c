// The parameters of one solve (src/calibration/parameter_layout.h).
#include "calibration/parameter_layout.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "shankcal/angles.h"

namespace shankcal::internal {
namespace {

// One-second windows over [0, duration_s), all informative; more with Add.
struct OneSecondWindows {
  explicit OneSecondWindows(double duration_s = 0.0) {
    for (double t = 0.0; t + 1.0 <= duration_s; t += 1.0) Add(t);
  }
  void Add(double t_start_s) {
    Window w;
    w.t_start_s = t_start_s;
    w.t_end_s = t_start_s + 1.0;
    segmentation.windows.push_back(w);
    informative.push_back(informative.size());
  }
  Segmentation segmentation;
  std::vector<std::size_t> informative;
};

TEST(ParameterLayout, BreaksTheOffsetIntoPiecesAtTheStepTimes) {
  const OneSecondWindows f(1200.0);
  CalibrationOptions options;
  const ParameterLayout layout(f.segmentation, f.informative, {400.0, 800.0}, options);
  ASSERT_EQ(layout.pieces.size(), 3u);
  EXPECT_DOUBLE_EQ(layout.pieces[0].t_begin_s, 0.5);
  EXPECT_DOUBLE_EQ(layout.pieces[1].t_begin_s, 400.0);
  EXPECT_DOUBLE_EQ(layout.pieces[2].t_end_s, 1199.5);
  // A time exactly at a step belongs to the later piece.
  EXPECT_EQ(PieceIndexAt(layout.pieces, 399.999), 0u);
  EXPECT_EQ(PieceIndexAt(layout.pieces, 400.0), 1u);
  EXPECT_EQ(PieceIndexAt(layout.pieces, 5000.0), 2u);
  // Each window is linked to its piece, with weights that sum to one.
  for (const WindowLink& link : layout.links) {
    const double t = f.segmentation.windows[link.window].t_center_s();
    EXPECT_EQ(static_cast<std::size_t>(link.piece), PieceIndexAt(layout.pieces, t));
    EXPECT_NEAR(link.theta.weights.sum(), 1.0, 1e-12);
    EXPECT_NEAR(std::accumulate(link.bias_weights.begin(), link.bias_weights.end(), 0.0), 1.0, 1e-12);
  }
}

TEST(ParameterLayout, FlattenAndAssignRoundTripEveryKnot) {
  const OneSecondWindows f(7300.0);
  CalibrationOptions options;
  ParameterLayout layout(f.segmentation, f.informative, {3000.0}, options);
  std::vector<double> values = layout.Flatten();
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.001 * static_cast<double>(i);
  layout.Assign(values);
  EXPECT_EQ(layout.Flatten(), values);
  // Offset knots come first: the first piece's first knot; then the bias, its last
  // component just before the drift (estimated by default), which is last.
  EXPECT_DOUBLE_EQ(layout.pieces[0].spline.knots()[0][0], 0.0);
  EXPECT_DOUBLE_EQ(layout.bias.spline.knots().back().z(), values[values.size() - 2]);
  EXPECT_DOUBLE_EQ(layout.offset_drift_rad_per_knot, values.back());

  options.offset_drift_prior_deg_per_h = 0.0;  // held at zero: not a parameter
  const ParameterLayout without_drift(f.segmentation, f.informative, {3000.0}, options);
  EXPECT_EQ(without_drift.Flatten().size(), values.size() - 1);
}

TEST(ParameterLayout, AStepIsTheJumpBetweenThePiecesAtItsTime) {
  const OneSecondWindows f(1200.0);
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  ParameterLayout layout(f.segmentation, f.informative, {600.0}, options);
  for (auto& knot : layout.pieces[0].spline.mutable_knots()) knot[0] = 0.10;
  for (auto& knot : layout.pieces[1].spline.mutable_knots()) knot[0] = 0.15;
  EXPECT_NEAR(StepSizeRad(layout.pieces[0], layout.pieces[1]), 0.05, 1e-15);
  // A later layout without the step starts from it: the offset at each knot's time.
  ParameterLayout merged(f.segmentation, f.informative, {}, options);
  merged.InitialiseFrom(layout, f.segmentation, {}, {});
  EXPECT_NEAR(merged.pieces[0].OffsetRadAt(100.0), 0.10, 1e-12);
  EXPECT_NEAR(merged.pieces[0].OffsetRadAt(1100.0), 0.15, 1e-12);
  EXPECT_EQ(merged.bias.BlockCount(), 1);
}

TEST(ParameterLayout, PiecesAtANewStepStartFromTheirTrustedGridWindowsNotTheSmearedFit) {
  const OneSecondWindows f(1200.0);
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  // The grid sees 10 degrees before t = 600 and 15 after, except for windows 700-720, 70
  // degrees off, which the first fit rejected; that fit, with no step, smeared the rest
  // into 12.5 everywhere.
  std::vector<GridWindowResult> grid(f.segmentation.windows.size());
  std::vector<char> trusted(f.informative.size(), 1);
  for (std::size_t w = 0; w < grid.size(); ++w) {
    const double t = f.segmentation.windows[w].t_center_s();
    grid[w].grid_deg = t < 600.0 ? 10.0 : 15.0;
    if (t > 700.0 && t < 720.0) {
      grid[w].grid_deg = 85.0;
      trusted[w] = 0;
    }
  }
  ParameterLayout first_fit(f.segmentation, f.informative, {}, options);
  for (auto& knot : first_fit.pieces[0].spline.mutable_knots()) knot[0] = 12.5 * kDegToRad;
  ParameterLayout refit(f.segmentation, f.informative, {600.0}, options);
  refit.InitialiseFrom(first_fit, f.segmentation, grid, trusted);
  EXPECT_NEAR(refit.pieces[0].OffsetRadAt(590.0), 10.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(refit.pieces[1].OffsetRadAt(610.0), 15.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(refit.pieces[1].OffsetRadAt(710.0), 15.0 * kDegToRad, 1e-12);
  // A piece with no trusted window starts from all of its own, not from nothing.
  ParameterLayout untrusted(f.segmentation, f.informative, {600.0}, options);
  untrusted.InitialiseFrom(first_fit, f.segmentation, grid,
                           std::vector<char>(f.informative.size(), 0));
  EXPECT_NEAR(untrusted.pieces[0].OffsetRadAt(590.0), 10.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(untrusted.pieces[1].OffsetRadAt(610.0), 15.0 * kDegToRad, 1e-12);
}

TEST(ParameterLayout, TheGridStartStaysOnItsHalfTurnBranchThroughAPauseOfFidgetWindows) {
  // Walking at 17 degrees, then 10 minutes of seated fidgeting whose grid minimisers move
  // from 77 to 97 degrees off (-60 to -80), then walking at 17 again: a simulated week's
  // pause. Unwrapped knot by knot through the fidget windows, the start went
  // 17 -> -61 -> -74 -> -78 -> -163 (17 on the other branch), and the first fit turned
  // through 180 degrees to follow it. The windows that swing like walking keep it at 17.
  const OneSecondWindows f(3600.0);
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  std::vector<GridWindowResult> grid(f.segmentation.windows.size());
  WindowClasses classes;
  classes.features.resize(f.segmentation.windows.size());
  for (std::size_t w = 0; w < grid.size(); ++w) {
    const double t = f.segmentation.windows[w].t_center_s();
    const bool fidget = t > 1500.0 && t < 2100.0;
    grid[w].grid_deg = fidget ? -60.0 - 20.0 * (t - 1500.0) / 600.0 : 17.0;
    classes.features[w].axis_spread_rad_s =
        Eigen::Vector3d::Constant((fidget ? 40.0 : 150.0) / std::sqrt(3.0) * kDegToRad);
  }
  ParameterLayout layout(f.segmentation, f.informative, {}, options);
  layout.InitialiseFromGrid(f.segmentation, grid, classes);
  for (const auto& knot : layout.pieces[0].spline.knots()) {
    EXPECT_NEAR(knot[0], 17.0 * kDegToRad, 1e-12);
  }
  // Without the windows' swing (no features), every window counts, and the fidget ones
  // carry the knots off: what the swing rule is for.
  ParameterLayout unweighted(f.segmentation, f.informative, {}, options);
  unweighted.InitialiseFromGrid(f.segmentation, grid, WindowClasses{});
  EXPECT_NEAR(unweighted.pieces[0].OffsetRadAt(3000.0), -163.0 * kDegToRad, 1e-12);
}

TEST(ParameterLayout, AKnotWithFewerThanTenWindowsNearItKeepsTheLastKnotsStart) {
  // Walking at 17 degrees, a pause with one window at -74 (91 degrees off, 89 on the
  // other branch), then walking at 12, as on a simulated week. Knot by knot, each median
  // unwrapped near the last, the one window took its knot to 106 and the walking after
  // it went to 192 (12 on the other branch): a start 180 degrees off. With fewer than 10
  // windows near it, a knot keeps the last one's start.
  OneSecondWindows f;
  std::vector<GridWindowResult> grid;
  const auto add = [&](double t_start_s, double grid_deg) {
    f.Add(t_start_s);
    grid.emplace_back().grid_deg = grid_deg;
  };
  for (int k = 0; k < 1500; ++k) add(k, 17.0);
  add(1800.0, -74.0);
  for (int k = 2100; k < 3600; ++k) add(k, 12.0);
  CalibrationOptions options;
  options.bias_model = BiasModel::kConstant;
  ParameterLayout layout(f.segmentation, f.informative, {}, options);
  layout.InitialiseFromGrid(f.segmentation, grid, WindowClasses{});
  for (const auto& knot : layout.pieces[0].spline.knots()) {
    EXPECT_GT(knot[0], 11.9 * kDegToRad);
    EXPECT_LT(knot[0], 17.1 * kDegToRad);
  }
  EXPECT_NEAR(layout.pieces[0].OffsetRadAt(3000.0), 12.0 * kDegToRad, 1e-12);
}

}  // namespace
}  // namespace shankcal::internal
