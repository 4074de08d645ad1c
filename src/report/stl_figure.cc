// The STL figure (stl_figure.h).
#include "report/stl_figure.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/half_chord_sweep.h"
#include "core/parallel_for.h"
#include "report/style.h"
#include "report/svg.h"
#include "shankcal/angles.h"
#include "shankcal/grid_search.h"

namespace shankcal::report {
namespace {

struct PickedWindow {
  std::size_t index = 0;
  std::string id;  // path id of its curve
  std::string title;
  const char* colour = kUsedColour;
};

// Representative windows: a typical used one (median single-axis score), the most
// informative (deepest STL minimum) and a rejected one (the most moving), or, lacking
// that, the most moving window that is not walking.
std::vector<PickedWindow> PickWindows(const ReportData& d) {
  std::vector<std::size_t> used;
  std::optional<std::size_t> deepest, rejected, moving;
  auto depth = [&](std::size_t w) { return d.grid[w].stl_mean_rad - d.grid[w].stl_min_rad; };
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    const WindowEstimate& e = d.result.windows[w];
    if (e.used()) {
      used.push_back(w);
      if (!deepest || depth(w) > depth(*deepest)) deepest = w;
    } else if (e.role == WindowRole::kInformative) {
      if (!rejected || d.grid[w].stl_mean_rad > d.grid[*rejected].stl_mean_rad) rejected = w;
    } else if (e.role == WindowRole::kUninformative) {
      if (!moving || d.grid[w].stl_mean_rad > d.grid[*moving].stl_mean_rad) moving = w;
    }
  }
  std::vector<PickedWindow> picked;
  if (!used.empty()) {
    std::sort(used.begin(), used.end(), [&](std::size_t a, std::size_t b) {
      return d.grid[a].single_axis_score() < d.grid[b].single_axis_score() ||
             (d.grid[a].single_axis_score() == d.grid[b].single_axis_score() && a < b);
    });
    picked.push_back({used[used.size() / 2], "stl-curve-typical",
                      "typical used walking window (median single-axis score)", kUsedColour});
    picked.push_back({*deepest, "stl-curve-most-informative",
                      "most informative window (deepest minimum)", "#08519c"});
  }
  if (rejected) {
    picked.push_back({*rejected, "stl-curve-rejected",
                      "rejected window (informative, weight 0; most motion)", kRejectedColour});
  } else if (moving) {
    picked.push_back({*moving, "stl-curve-rejected",
                      "not-walking window (no single swing axis; most motion)",
                      kUninformativeColour});
  }
  return picked;
}

Frame PanelFrame(int panel, Range x, Range y) {
  const double left = panel % 2 == 0 ? kPlotLeftPx : 632.0;
  const double top = panel / 2 == 0 ? 76.0 : 386.0;
  return {left, top, 448.0, 200.0, x, y};
}

void AppendPanelTitle(std::string& svg, const Frame& f, const std::string& title,
                      const std::string& subtitle) {
  AppendText(svg, f.left, f.top - 22, title, "font-size=\"12\" font-weight=\"bold\"");
  AppendText(svg, f.left, f.top - 8, subtitle, "font-size=\"11\" fill=\"#444\"");
}

void AppendWindowPanel(std::string& svg, const ReportData& d, const PickedWindow& picked,
                       int panel) {
  const Window& window = d.segmentation.windows[picked.index];
  const WindowEstimate& e = d.result.windows[picked.index];
  GridOptions grid_options;
  if (Observable(d)) grid_options.bias_rad_s = d.result.BiasRadS(e.t_center_s);
  const std::vector<double> curve_rad = WindowStlCurveRad(d.recording, window, grid_options);
  const std::vector<int> angles_deg = SweepAnglesDeg(grid_options.step_deg);
  const double max_rad = *std::max_element(curve_rad.begin(), curve_rad.end());
  const Frame f =
      PanelFrame(panel, {-90.0, 90.0}, NiceRange(0.0, std::max(max_rad, 1e-6) * 1.05, 5));
  const std::size_t best = static_cast<std::size_t>(
      std::min_element(curve_rad.begin(), curve_rad.end()) - curve_rad.begin());

  std::string subtitle = "at " + ClockTextSeconds(e.t_center_s - d.t_begin_s) +
                         " (t = " + Fixed(e.t_center_s, 1) + " s): minimum " +
                         std::to_string(angles_deg[best]) + "\u00b0";
  if (Observable(d)) subtitle += ", spline " + Fixed(WrapHalfTurnDeg(e.offset_deg), 1) + "\u00b0";
  subtitle += ", score " + Fixed(d.grid[picked.index].single_axis_score(), 2) + ", weight " +
              Fixed(e.weight, 2);
  AppendPanelTitle(svg, f, picked.title, subtitle);
  AppendAxes(svg, f,
             {"offset angle \u03b8 (\u00b0)", "STL in the 1 s window (rad)", 6, 5, true, 30.0});
  Points points;
  for (std::size_t i = 0; i < curve_rad.size(); ++i) {
    points.emplace_back(f.X(angles_deg[i]), f.Y(curve_rad[i]));
  }
  svg += "<path id=\"" + picked.id + "\" d=\"" + PolylineData(points) +
         "\" fill=\"none\" stroke=\"" + picked.colour + "\" stroke-width=\"1.8\"/>";
  if (Observable(d)) {
    const double x = f.X(WrapHalfTurnDeg(e.offset_deg));
    AppendLine(svg, x, f.top, x, f.bottom(),
               std::string("stroke=\"") + kSplineColour + "\" stroke-dasharray=\"4 3\"");
  }
  svg += "<circle cx=\"" + Px(f.X(angles_deg[best])) + "\" cy=\"" + Px(f.Y(curve_rad[best])) +
         "\" r=\"4\" fill=\"none\" stroke=\"" + kSplineColour + "\" stroke-width=\"1.5\"/>";
}

// Sum over informative windows of STL(theta(t_w) + shift, b(t_w)) for each shift: the
// calibration's objective (unsmoothed, unweighted) along the direction that moves the
// whole spline. The solution should sit at its bottom.
std::vector<double> ShiftedStlSumsRad(const ReportData& d, const std::vector<double>& shifts_deg,
                                      std::size_t* window_count) {
  std::vector<std::size_t> informative;
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    if (d.result.windows[w].role == WindowRole::kInformative) informative.push_back(w);
  }
  *window_count = informative.size();
  const std::size_t shifts = shifts_deg.size();
  std::vector<double> per_window(informative.size() * shifts, 0.0);
  internal::ParallelForBlocks(
      informative.size(), d.options.threads, [&](std::size_t begin, std::size_t end) {
        HalfChordSweep sweep;
        for (std::size_t i = begin; i < end; ++i) {
          const Window& window = d.segmentation.windows[informative[i]];
          const double t_s = d.result.windows[informative[i]].t_center_s;
          sweep.Assign(d.recording, window, d.result.BiasRadS(t_s));
          const double theta_deg = d.result.OffsetDeg(t_s);
          for (std::size_t s = 0; s < shifts; ++s) {
            const double theta_rad = (theta_deg + shifts_deg[s]) * kDegToRad;
            const double sum_rad = sweep.StlRad(std::sin(theta_rad), std::cos(theta_rad));
            per_window[i * shifts + s] = sum_rad;
          }
        }
      });
  // Summed in window order, so the figure does not depend on the thread count.
  std::vector<double> sums(shifts, 0.0);
  for (std::size_t i = 0; i < informative.size(); ++i) {
    for (std::size_t s = 0; s < shifts; ++s) sums[s] += per_window[i * shifts + s];
  }
  return sums;
}

void AppendObjectivePanel(std::string& svg, const ReportData& d, int panel) {
  std::vector<double> shifts_deg;
  for (int s = -20; s <= 20; ++s) shifts_deg.push_back(s);
  std::size_t window_count = 0;
  const std::vector<double> sums = ShiftedStlSumsRad(d, shifts_deg, &window_count);
  const auto [lo, hi] = std::minmax_element(sums.begin(), sums.end());
  const Frame f = PanelFrame(panel, {-20.0, 20.0}, NiceRange(*lo, *hi, 5));
  const std::size_t best = static_cast<std::size_t>(lo - sums.begin());
  AppendPanelTitle(svg, f, "summed STL as the whole spline is shifted",
                   std::to_string(window_count) + " informative windows, bias removed; lowest at " +
                       Signed(shifts_deg[best], 0) + "\u00b0, +" +
                       Fixed(100.0 * (*hi / *lo - 1.0), 0) + "% at the ends");
  AppendAxes(svg, f, {"shift of the spline (\u00b0)", "\u03a3 STL (rad)", 8, 5, true, 5.0});
  Points points;
  for (std::size_t s = 0; s < sums.size(); ++s)
    points.emplace_back(f.X(shifts_deg[s]), f.Y(sums[s]));
  svg += "<path id=\"stl-objective-shift\" d=\"" + PolylineData(points) +
         "\" fill=\"none\" stroke=\"" + std::string(kSplineColour) + "\" stroke-width=\"1.8\"/>";
  AppendLine(svg, f.X(0.0), f.top, f.X(0.0), f.bottom(),
             std::string("stroke=\"") + kSplineColour + "\" stroke-dasharray=\"4 3\"");
  svg += "<circle cx=\"" + Px(f.X(shifts_deg[best])) + "\" cy=\"" + Px(f.Y(sums[best])) +
         "\" r=\"4\" fill=\"none\" stroke=\"" + kSplineColour + "\" stroke-width=\"1.5\"/>";
}

}  // namespace

std::string StlFigure(const ReportData& d) {
  const std::vector<PickedWindow> picked = PickWindows(d);
  const bool observable = Observable(d);
  const int panels = static_cast<int>(picked.size()) + (observable ? 1 : 0);
  if (panels == 0) return "<p>No window with motion: there is no STL curve to show.</p>";
  const double height_px = panels > 2 ? 640.0 : 330.0;
  std::string svg =
      "<svg id=\"stl-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1100 " +
      Px(height_px) + "\" width=\"1100\" height=\"" + Px(height_px) +
      "\" font-family=\"sans-serif\" role=\"img\" aria-label=\"STL against the offset angle\">";
  std::vector<LegendEntry> legend = {
      {Swatch::kLine, kUsedColour, "STL of the window (its bias removed)"},
      {Swatch::kRing, kSplineColour, "minimum"}};
  if (observable)
    legend.push_back({Swatch::kDashed, kSplineColour, "Ceres spline at that time / the solution"});
  AppendLegend(svg, kPlotLeftPx, 16.0, legend);
  int panel = 0;
  for (const PickedWindow& p : picked) AppendWindowPanel(svg, d, p, panel++);
  if (observable) AppendObjectivePanel(svg, d, panel++);
  return svg + "</svg>";
}

}  // namespace shankcal::report
