// The offset figure (offset_figure.h).
#include "report/offset_figure.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/parallel_for.h"
#include "report/style.h"
#include "report/svg.h"
#include "shankcal/angles.h"
#include "shankcal/stl.h"

namespace shankcal::report {
namespace {

// Display budget: a class of grid dots is coarsened until it has at most this many.
constexpr std::size_t kMaxDotsPerClass = 2500;

enum DotClass { kDotUsed = 0, kDotRejected = 1, kDotUninformative = 2 };

std::optional<DotClass> DotClassOf(const WindowEstimate& e) {
  if (e.role == WindowRole::kRest || !e.grid_deg) return std::nullopt;
  if (e.used()) return kDotUsed;
  if (e.role == WindowRole::kInformative) return kDotRejected;
  return kDotUninformative;
}

// Each class's grid minimisers in the offset frame, binned (svg.h).
std::vector<DotLayer> MakeDotLayers(const ReportData& d, const Frame& f) {
  std::vector<std::vector<DotPoint>> points(3);
  std::vector<std::size_t> outside(3, 0);
  for (const WindowEstimate& e : d.result.windows) {
    const std::optional<DotClass> dot_class = DotClassOf(e);
    if (!dot_class) continue;
    // Unwrapped next to the spline (theta is defined modulo 180 degrees), so a window that
    // agrees is drawn on the line even where the spline has drifted past +-90.
    int value_deg = *e.grid_deg;
    if (Observable(d)) {
      value_deg += static_cast<int>(
          std::lround((e.offset_deg + WrapHalfTurnDeg(*e.grid_deg - e.offset_deg) - *e.grid_deg) /
                      180.0) *
          180);
    }
    if (!f.HasY(value_deg)) {
      ++outside[*dot_class];
      continue;
    }
    points[*dot_class].push_back({f.X(d.time(e.t_center_s)), value_deg});
  }
  std::vector<DotLayer> layers;
  for (int c = 0; c < 3; ++c) layers.push_back(BinDots(points[c], f, outside[c], kMaxDotsPerClass));
  return layers;
}

Range OffsetAxisRange(const ReportData& d) {
  if (!Observable(d)) return {-90.0, 90.0};
  double lo = 1e300, hi = -1e300;
  for (const WindowEstimate& e : d.result.windows) {
    lo = std::min(lo, e.offset_deg - e.sigma_deg);
    hi = std::max(hi, e.offset_deg + e.sigma_deg);
  }
  // Room for the grid's scatter (a few degrees) and for stairs-like outliers.
  return NiceRange(lo - 15.0, hi + 15.0, 8);
}

// Sample times of each segment's drawn span: one per pixel column and both ends.
std::vector<std::vector<double>> SegmentSampleTimes(const ReportData& d, int columns) {
  const auto& offset = d.result.offset;
  std::vector<std::vector<double>> times(offset.size());
  const double column_s = (d.t_end_s - d.t_begin_s) / columns;
  for (std::size_t p = 0; p < offset.size(); ++p) {
    const double a = p == 0 ? d.t_begin_s : offset[p].t_begin_s;
    const double b = p + 1 < offset.size() ? offset[p + 1].t_begin_s : d.t_end_s;
    times[p].push_back(a);
    for (int c = 0; c <= columns; ++c) {
      const double t = d.t_begin_s + c * column_s;
      if (t > a && t < b) times[p].push_back(t);
    }
    times[p].push_back(b);
  }
  return times;
}

void AppendSplineAndBand(std::string& svg, const ReportData& d, const Frame& f) {
  const auto times = SegmentSampleTimes(d, static_cast<int>(f.width / 2.0));
  std::string band, line;
  for (std::size_t p = 0; p < times.size(); ++p) {
    const OffsetSegment& segment = d.result.offset[p];
    Points upper, lower, centre;
    for (double t : times[p]) {
      const double x = f.X(d.time(t));
      const double value = segment.OffsetDeg(t);
      const double sigma = segment.SigmaDeg(t);
      centre.emplace_back(x, f.Y(value));
      upper.emplace_back(x, f.Y(value + sigma));
      lower.emplace_back(x, f.Y(value - sigma));
    }
    std::reverse(lower.begin(), lower.end());
    upper.insert(upper.end(), lower.begin(), lower.end());
    band += PolylineData(upper) + "Z";
    line += PolylineData(centre);
  }
  svg += "<path id=\"offset-sigma-band\" d=\"" + band + "\" fill=\"" + kBandColour +
         "\" fill-opacity=\"0.55\" stroke=\"" + kBandColour + "\" stroke-width=\"0.6\"/>";
  svg += "<path id=\"offset-spline\" d=\"" + line + "\" fill=\"none\" stroke=\"" + kSplineColour +
         "\" stroke-width=\"1.4\"/>";
}

void AppendShading(std::string& svg, const ReportData& d, const Frame& f,
                   const std::vector<Stretch>& unestimated) {
  auto rect = [&](double t0, double t1, const char* colour) {
    const double x0 = f.X(d.time(t0));
    const double x1 = std::max(f.X(d.time(t1)), x0 + 1.0);
    svg += "<rect x=\"" + Px(x0) + "\" y=\"" + Px(f.top) + "\" width=\"" + Px(x1 - x0) +
           "\" height=\"" + Px(f.height) + "\" fill=\"" + colour + "\" fill-opacity=\"0.5\"/>";
  };
  svg += "<g id=\"unestimated-stretches\">";
  for (const Stretch& s : unestimated) rect(s.t_begin_s, s.t_end_s, kUnestimatedColour);
  svg += "</g><g id=\"disagreeing-spans\">";
  for (const auto& span : d.result.cross_check.disagreeing_spans) {
    rect(span.t_begin_s, span.t_end_s, kDisagreeColour);
  }
  svg += "</g>";
}

void AppendSteps(std::string& svg, const ReportData& d, const Frame& top, const Frame& bottom) {
  svg += std::string("<g id=\"reseat-steps\" stroke=\"") + kStepColour + "\" fill=\"" +
         kStepColour + "\" font-size=\"11\">";
  for (const ReseatStep& step : d.result.steps) {
    const double x = top.X(d.time(step.t_s));
    AppendLine(svg, x, top.top, x, bottom.bottom(),
               "stroke-width=\"1.2\" stroke-dasharray=\"5 3\"");
    AppendText(svg, x + 3, top.top + 12, "step " + Signed(step.size_deg, 1) + "\u00b0",
               "stroke=\"none\"");
  }
  svg += "</g>";
}

// The rate about the estimated flexion axis, (g - b(t)) . u(theta(t)), in deg/s, as a
// min/max envelope per pixel column; the sensor's raw z rate when there is no offset.
Envelope RateEnvelope(const ReportData& d, int columns) {
  Envelope envelope;
  envelope.min.assign(columns, 0.0);
  envelope.max.assign(columns, 0.0);
  envelope.has_samples.assign(columns, 0);
  const auto& t = d.recording.t_s;
  const double column_s = (d.t_end_s - d.t_begin_s) / columns;
  const bool observable = Observable(d);
  internal::ParallelForBlocks(
      static_cast<std::size_t>(columns), d.options.threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) {
          const double t0 = d.t_begin_s + static_cast<double>(c) * column_s;
          const double t1 =
              c + 1 == static_cast<std::size_t>(columns) ? d.t_end_s + 1.0 : t0 + column_s;
          auto k = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
          double lo = 1e300, hi = -1e300;
          for (; k < t.size() && t[k] < t1; ++k) {
            double rate_rad_s = d.recording.Gyro(k).z();
            if (observable) {
              rate_rad_s = (d.recording.Gyro(k) - d.result.BiasRadS(t[k]))
                               .dot(FlexionAxis(d.result.OffsetDeg(t[k]) * kDegToRad));
            }
            lo = std::min(lo, rate_rad_s * kRadToDeg);
            hi = std::max(hi, rate_rad_s * kRadToDeg);
          }
          if (hi >= lo) {
            envelope.min[c] = lo;
            envelope.max[c] = hi;
            envelope.has_samples[c] = 1;
          }
        }
      });
  return envelope;
}

std::string DotLegendLabel(const char* name, const DotLayer& layer) {
  std::string label = std::string(name) + " (" + std::to_string(layer.windows);
  if (layer.outside > 0) label += ", " + std::to_string(layer.outside) + " off the axis";
  return label + ")";
}

}  // namespace

std::string OffsetFigure(const ReportData& d, const std::vector<Stretch>& unestimated) {
  const Range time_range{0.0, std::max(d.time(d.t_end_s), 1e-9)};
  const Frame offset_frame{kPlotLeftPx, 46.0, kPlotWidthPx, 330.0, time_range, OffsetAxisRange(d)};
  const int columns = static_cast<int>(kPlotWidthPx);
  const Envelope envelope = RateEnvelope(d, columns);
  const Range rate_range = EnvelopeRange(envelope, 4);
  const Frame rate_frame{kPlotLeftPx, 400.0, kPlotWidthPx, 170.0, time_range, rate_range};
  const bool observable = Observable(d);
  const std::vector<DotLayer> dots = MakeDotLayers(d, offset_frame);

  std::string svg =
      "<svg id=\"offset-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1100 620\" "
      "width=\"1100\" height=\"620\" font-family=\"sans-serif\" role=\"img\" "
      "aria-label=\"Mounting offset over time, and the flexion-axis rate\">";
  svg += "<defs>" + ClipPath("clip-offset", offset_frame) + ClipPath("clip-rate", rate_frame) +
         "</defs>";
  std::vector<LegendEntry> legend = {
      {Swatch::kDot, kUsedColour, DotLegendLabel("grid, used", dots[kDotUsed])},
      {Swatch::kDot, kRejectedColour, DotLegendLabel("grid, rejected", dots[kDotRejected])},
      {Swatch::kDot, kUninformativeColour,
       DotLegendLabel("grid, not walking", dots[kDotUninformative])}};
  if (observable) {
    legend.push_back({Swatch::kLine, kSplineColour, "Ceres spline"});
    legend.push_back({Swatch::kBand, kBandColour, "\u00b11\u03c3"});
  }
  AppendLegend(svg, kPlotLeftPx, 16.0, legend);
  std::vector<LegendEntry> legend2 = {
      {Swatch::kShade, kUnestimatedColour, "no walking \u2265 10 min"}};
  if (observable) {
    legend2.push_back({Swatch::kShade, kDisagreeColour, "grid and spline disagree"});
    legend2.push_back({Swatch::kDashed, kStepColour, "re-seat step"});
  }
  AppendLegend(svg, kPlotLeftPx, 34.0, legend2);

  AppendAxes(svg, offset_frame, {"", "mounting offset \u03b8 (\u00b0)", 14, 8, false});
  svg += "<g clip-path=\"url(#clip-offset)\">";
  AppendShading(svg, d, offset_frame, unestimated);
  AppendDotLayer(svg, dots[kDotUninformative], offset_frame, "grid-dots-uninformative",
                 kUninformativeColour, 1.3);
  AppendDotLayer(svg, dots[kDotRejected], offset_frame, "grid-dots-rejected", kRejectedColour, 1.6);
  AppendDotLayer(svg, dots[kDotUsed], offset_frame, "grid-dots-used", kUsedColour, 1.6);
  if (observable) AppendSplineAndBand(svg, d, offset_frame);
  svg += "</g>";

  AppendAxes(svg, rate_frame,
             {"time since start (" + d.time.unit + ")",
              observable ? "flexion rate (\u00b0/s)" : "sensor z rate (\u00b0/s)", 14, 4, true});
  svg += "<g clip-path=\"url(#clip-rate)\">";
  svg += "<path id=\"flexion-rate-trace\" d=\"" + EnvelopePathData(envelope, rate_frame) +
         "\" fill=\"" + kTraceColour + "\" stroke=\"" + kTraceColour + "\" stroke-width=\"0.5\"/>";
  svg += "</g>";
  if (observable) AppendSteps(svg, d, offset_frame, rate_frame);
  return svg + "</svg>";
}

}  // namespace shankcal::report
