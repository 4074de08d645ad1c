// The bias figure (bias_figure.h).
#include "report/bias_figure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "report/style.h"
#include "report/svg.h"
#include "shankcal/angles.h"

namespace shankcal::report {
namespace {

// Each rest window's mean rate, a direct reading of the bias (the leg is still), averaged
// per bin of `bin_px` columns to keep the dot count small.
std::vector<std::vector<std::pair<double, double>>> RestMeansDegS(const ReportData& d,
                                                                  const Frame& f, double bin_px) {
  std::map<int, std::pair<Eigen::Vector3d, int>> bins;
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    if (d.result.windows[w].role != WindowRole::kRest) continue;
    const Window& window = d.segmentation.windows[w];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = window.first_step; k < window.end_step; ++k)
      sum += d.recording.Gyro(k);
    const Eigen::Vector3d mean_deg_s =
        sum / static_cast<double>(std::max<std::size_t>(1, window.step_count())) * kRadToDeg;
    const int bin = static_cast<int>(
        std::floor((f.X(d.time(d.result.windows[w].t_center_s)) - f.left) / bin_px));
    auto& [bin_sum, count] = bins[bin];
    if (count == 0) bin_sum.setZero();
    bin_sum += mean_deg_s;
    ++count;
  }
  std::vector<std::vector<std::pair<double, double>>> means(3);
  for (const auto& [bin, value] : bins) {
    for (int i = 0; i < 3; ++i) {
      means[i].emplace_back(f.left + (bin + 0.5) * bin_px, value.first[i] / value.second);
    }
  }
  return means;
}

}  // namespace

std::string BiasFigure(const ReportData& d) {
  const Range time_range{0.0, std::max(d.time(d.t_end_s), 1e-9)};
  const int samples = static_cast<int>(kPlotWidthPx / 2.0);
  std::vector<Points> lines(3);
  std::vector<std::vector<double>> values(3);
  // The 1-sigma of the mean bias, drawn as a band about each axis' curve: how well the
  // rest windows (or, without them, only the zero-mean prior) pin it down.
  const Eigen::Vector3d sigma_deg_s = d.result.bias_sigma_rad_s * kRadToDeg;
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= samples; ++i) {
    const double t = d.t_begin_s + (d.t_end_s - d.t_begin_s) * i / samples;
    const Eigen::Vector3d b_deg_s = d.result.BiasRadS(t) * kRadToDeg;
    for (int c = 0; c < 3; ++c) {
      values[c].push_back(b_deg_s[c]);
      lo = std::min(lo, b_deg_s[c] - sigma_deg_s[c]);
      hi = std::max(hi, b_deg_s[c] + sigma_deg_s[c]);
    }
  }
  const double pad = std::max(0.05, 0.25 * (hi - lo));
  const Range bias_range = NiceRange(lo - pad, hi + pad, 6);
  const Frame f{kPlotLeftPx, 46.0, kPlotWidthPx, 230.0, time_range, bias_range};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i <= samples; ++i) {
      const double t = d.t_begin_s + (d.t_end_s - d.t_begin_s) * i / samples;
      lines[c].emplace_back(f.X(d.time(t)), f.Y(values[c][i]));
    }
  }
  const auto rest_means = RestMeansDegS(d, f, 4.0);
  std::size_t rest_outside = 0;
  for (const auto& component : rest_means) {
    for (const auto& point : component) rest_outside += f.HasY(point.second) ? 0 : 1;
  }

  std::string svg =
      "<svg id=\"bias-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1100 330\" "
      "width=\"1100\" height=\"330\" font-family=\"sans-serif\" role=\"img\" "
      "aria-label=\"Gyro bias over time\">";
  svg += "<defs>" + ClipPath("clip-bias", f) + "</defs>";
  const char* names[3] = {"x", "y", "z"};
  std::vector<LegendEntry> legend;
  for (int c = 0; c < 3; ++c) {
    legend.push_back({Swatch::kLine, kAxisColours[c], std::string("b") + names[c] + " \u00b11\u03c3"});
  }
  std::string rest_label = "rest-window mean rate (faint dots)";
  if (rest_outside > 0) rest_label += ", " + std::to_string(rest_outside) + " off the axis";
  legend.push_back({Swatch::kDot, "#999999", rest_label});
  AppendLegend(svg, kPlotLeftPx, 16.0, legend);
  AppendAxes(svg, f,
             {"time since start (" + d.time.unit + ")", "gyro bias (\u00b0/s)", 14, 6, true});
  svg += "<g clip-path=\"url(#clip-bias)\">";
  for (int c = 0; c < 3; ++c) {
    svg += std::string("<g id=\"bias-rest-") + names[c] + "\" fill=\"" + kAxisColours[c] +
           "\" fill-opacity=\"0.3\">";
    for (const auto& point : rest_means[c]) {
      if (!f.HasY(point.second)) continue;
      svg +=
          "<circle cx=\"" + Px(point.first) + "\" cy=\"" + Px(f.Y(point.second)) + "\" r=\"1.5\"/>";
    }
    svg += "</g>";
  }
  for (int c = 0; c < 3; ++c) {
    Points band;
    for (int i = 0; i <= samples; ++i) {
      const double t = d.t_begin_s + (d.t_end_s - d.t_begin_s) * i / samples;
      band.emplace_back(f.X(d.time(t)), f.Y(values[c][i] + sigma_deg_s[c]));
    }
    for (int i = samples; i >= 0; --i) {
      const double t = d.t_begin_s + (d.t_end_s - d.t_begin_s) * i / samples;
      band.emplace_back(f.X(d.time(t)), f.Y(values[c][i] - sigma_deg_s[c]));
    }
    svg += std::string("<path id=\"bias-sigma-band-") + names[c] + "\" d=\"" + PolylineData(band) +
           "Z\" fill=\"" + kAxisColours[c] + "\" fill-opacity=\"0.15\" stroke=\"none\"/>";
  }
  for (int c = 0; c < 3; ++c) {
    svg += std::string("<path id=\"bias-") + names[c] + "\" d=\"" + PolylineData(lines[c]) +
           "\" fill=\"none\" stroke=\"" + kAxisColours[c] + "\" stroke-width=\"1.8\"/>";
  }
  return svg + "</g></svg>";
}

}  // namespace shankcal::report
