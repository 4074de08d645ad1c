// The HTML calibration report (include/shankcal/report.h).
//
// Everything is drawn here as inline SVG: no script, no fonts or styles from the network,
// so the file opens anywhere, today and in ten years, and prints. The page is also
// well-formed XML (every element closed, only XML's own entities), so `xmllint --noout`
// checks it.
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <utility>

#include "core/parallel_for.h"
#include "io/text_format.h"
#include "shankcal/angles.h"
#include "shankcal/output_files.h"
#include "shankcal/grid_search.h"
#include "shankcal/report.h"
#include "shankcal/stl.h"
#include "core/half_chord_sweep.h"

#ifndef SHANKCAL_VERSION
#define SHANKCAL_VERSION "unknown"
#endif

namespace shankcal {
namespace {


// One colour per meaning, the same in every plot, legend and table.
constexpr const char* kUsedColour = "#2171b5";
constexpr const char* kRejectedColour = "#d62728";
constexpr const char* kUninformativeColour = "#a3a3a3";
constexpr const char* kSplineColour = "#111111";
constexpr const char* kBandColour = "#fd8d3c";
constexpr const char* kStepColour = "#7b3294";
constexpr const char* kTraceColour = "#525252";
constexpr const char* kDisagreeColour = "#fdd0a2";
constexpr const char* kUnestimatedColour = "#d9d9d9";
constexpr const char* kAxisColours[3] = {"#1f77b4", "#2ca02c", "#d62728"};

// Figure geometry, SVG pixels (figures are 1100 wide). The plot area is 1008 px wide: one
// rate-trace column per pixel is about 50 s of a 14 h day.
constexpr double kPlotLeftPx = 72.0;
constexpr double kPlotWidthPx = 1008.0;

// Display budgets: a class of grid dots is coarsened until it has at most this many.
constexpr std::size_t kMaxDotsPerClass = 2500;
// A stretch without informative windows this long is listed as not estimated.
constexpr double kUnestimatedMinS = 600.0;

// ------------------------------------------------------------------------- text

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string Fixed(double value, int decimals) {
  std::string text;
  AppendFixed(text, value, decimals);
  return text;
}

std::string Signed(double value, int decimals) {
  return (value > 0.0 ? "+" : "") + Fixed(value, decimals);
}

// SVG coordinates: a tenth of a pixel is finer than any screen or printer shows.
std::string Px(double value) { return Fixed(value, 1); }

// "h:mm" for a duration in seconds.
std::string ClockText(double seconds) {
  const long long minutes = std::llround(seconds / 60.0);
  const long long m = minutes % 60;
  return std::to_string(minutes / 60) + (m < 10 ? ":0" : ":") + std::to_string(m);
}

// "h:mm:ss" for a time since the start, in seconds.
std::string ClockTextSeconds(double seconds) {
  const long long total = std::llround(seconds);
  auto two = [](long long v) { return (v < 10 ? "0" : "") + std::to_string(v); };
  return std::to_string(total / 3600) + ":" + two(total / 60 % 60) + ":" + two(total % 60);
}

// Approximate width of a label in the 11 px sans-serif of the plots (UTF-8 aware).
double TextWidthPx(std::string_view text) {
  std::size_t characters = 0;
  for (char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++characters;
  }
  return 6.2 * static_cast<double>(characters);
}

// ------------------------------------------------------------------------- axes

struct Range {
  double min = 0.0;
  double max = 1.0;
  double span() const { return max - min; }
};

// 1, 2 or 5 times a power of ten: at least `raw_step` (for ranges, which must hold the
// data), or the nearest (for tick spacing, which should come close to the asked count).
double NiceStep(double raw_step, bool round_up = true) {
  if (!(raw_step > 0.0) || !std::isfinite(raw_step)) return 1.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double f = raw_step / magnitude;
  double nice = 10.0;
  if (round_up) {
    nice = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0;
  } else {
    nice = f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0;
  }
  return nice * magnitude;
}

// [lo, hi] widened to whole steps, about `target` of them.
Range NiceRange(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (!(hi > lo)) {
    const double pad = std::max(1e-3, std::abs(lo) * 0.1);
    lo -= pad;
    hi += pad;
  }
  const double step = NiceStep((hi - lo) / target);
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step};
}

struct Ticks {
  std::vector<double> values;
  int decimals = 0;
};

// Ticks every `step` (0: about `target` of them). A tick a hair beyond the range (a 14 h
// day that ends 10 ms short of 14 h) is kept.
Ticks MakeTicks(const Range& range, int target, double step = 0.0) {
  Ticks ticks;
  if (!(step > 0.0)) step = NiceStep(range.span() / target, false);
  const double tolerance = 1e-3 * range.span() / step;
  // Integer multiples, so that ticks do not drift by accumulated rounding.
  const auto first = static_cast<long long>(std::ceil(range.min / step - tolerance));
  const auto last = static_cast<long long>(std::floor(range.max / step + tolerance));
  for (long long i = first; i <= last; ++i) ticks.values.push_back(static_cast<double>(i) * step);
  ticks.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return ticks;
}

// A plot area in SVG pixels and the data ranges it shows.
struct Frame {
  double left = 0.0, top = 0.0, width = 1.0, height = 1.0;
  Range x, y;
  double X(double v) const { return left + (v - x.min) / x.span() * width; }
  double Y(double v) const { return top + (y.max - v) / y.span() * height; }
  double right() const { return left + width; }
  double bottom() const { return top + height; }
  bool HasY(double v) const { return v >= y.min && v <= y.max; }
};

struct AxisText {
  std::string x_label, y_label;
  int x_ticks = 10, y_ticks = 6;  // about this many
  bool x_tick_labels = true;
  double x_step = 0.0;  // tick spacing along x when set, data units
};

void AppendLine(std::string& svg, double x1, double y1, double x2, double y2,
                const std::string& attributes) {
  svg += "<line x1=\"" + Px(x1) + "\" y1=\"" + Px(y1) + "\" x2=\"" + Px(x2) + "\" y2=\"" + Px(y2) +
         "\" " + attributes + "/>";
}

void AppendText(std::string& svg, double x, double y, std::string_view text,
                const std::string& attributes = "") {
  svg += "<text x=\"" + Px(x) + "\" y=\"" + Px(y) + "\"" +
         (attributes.empty() ? "" : " " + attributes) + ">" + Escape(text) + "</text>";
}

// Grid lines, frame, ticks with labels, and the axis titles (with units).
void AppendAxes(std::string& svg, const Frame& f, const AxisText& text) {
  const Ticks x_ticks = MakeTicks(f.x, text.x_ticks, text.x_step);
  const Ticks y_ticks = MakeTicks(f.y, text.y_ticks);
  svg += "<g class=\"axes\" font-size=\"11\" fill=\"#333\">";
  for (double v : x_ticks.values) {
    AppendLine(svg, f.X(v), f.top, f.X(v), f.bottom(), "stroke=\"#e8e8e8\"");
    AppendLine(svg, f.X(v), f.bottom(), f.X(v), f.bottom() + 5, "stroke=\"#333\"");
    if (text.x_tick_labels) {
      AppendText(svg, f.X(v), f.bottom() + 17, Fixed(v, x_ticks.decimals),
                 "text-anchor=\"middle\"");
    }
  }
  for (double v : y_ticks.values) {
    AppendLine(svg, f.left, f.Y(v), f.right(), f.Y(v), "stroke=\"#e8e8e8\"");
    AppendLine(svg, f.left - 5, f.Y(v), f.left, f.Y(v), "stroke=\"#333\"");
    AppendText(svg, f.left - 8, f.Y(v) + 4, Fixed(v, y_ticks.decimals), "text-anchor=\"end\"");
  }
  svg += "<rect x=\"" + Px(f.left) + "\" y=\"" + Px(f.top) + "\" width=\"" + Px(f.width) +
         "\" height=\"" + Px(f.height) + "\" fill=\"none\" stroke=\"#333\"/>";
  if (text.x_tick_labels && !text.x_label.empty()) {
    AppendText(svg, f.left + 0.5 * f.width, f.bottom() + 34, text.x_label,
               "text-anchor=\"middle\" font-size=\"12\"");
  }
  const double y_label_x = f.left - 52;
  const double y_label_y = f.top + 0.5 * f.height;
  svg += "<text transform=\"translate(" + Px(y_label_x) + "," + Px(y_label_y) +
         ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" + Escape(text.y_label) +
         "</text></g>";
}

// Keeps drawing inside a frame (dots, lines and bands that leave the axis range).
std::string ClipPath(const std::string& id, const Frame& f) {
  return "<clipPath id=\"" + id + "\"><rect x=\"" + Px(f.left) + "\" y=\"" + Px(f.top) +
         "\" width=\"" + Px(f.width) + "\" height=\"" + Px(f.height) + "\"/></clipPath>";
}

enum class Swatch { kLine, kDashed, kDot, kRing, kBand, kShade };
struct LegendEntry {
  Swatch swatch;
  std::string colour;
  std::string label;
};

// One row of legend entries starting at (x, y), left to right.
void AppendLegend(std::string& svg, double x, double y, const std::vector<LegendEntry>& entries) {
  svg += "<g class=\"legend\" font-size=\"11\" fill=\"#222\">";
  for (const LegendEntry& e : entries) {
    switch (e.swatch) {
      case Swatch::kLine:
        AppendLine(svg, x, y - 4, x + 20, y - 4, "stroke=\"" + e.colour + "\" stroke-width=\"2\"");
        break;
      case Swatch::kDashed:
        AppendLine(svg, x, y - 4, x + 20, y - 4,
                   "stroke=\"" + e.colour + "\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"");
        break;
      case Swatch::kDot:
        svg += "<circle cx=\"" + Px(x + 10) + "\" cy=\"" + Px(y - 4) + "\" r=\"3\" fill=\"" +
               e.colour + "\"/>";
        break;
      case Swatch::kRing:
        svg += "<circle cx=\"" + Px(x + 10) + "\" cy=\"" + Px(y - 4) +
               "\" r=\"4\" fill=\"none\" stroke=\"" + e.colour + "\" stroke-width=\"1.5\"/>";
        break;
      case Swatch::kBand:
      case Swatch::kShade:
        svg += "<rect x=\"" + Px(x) + "\" y=\"" + Px(y - 10) +
               "\" width=\"20\" height=\"12\" fill=\"" + e.colour + "\"" +
               (e.swatch == Swatch::kBand ? " fill-opacity=\"0.55\"" : "") + "/>";
        break;
    }
    AppendText(svg, x + 25, y, e.label);
    x += 25 + TextWidthPx(e.label) + 16;
  }
  svg += "</g>";
}

using Points = std::vector<std::pair<double, double>>;

// "M x,y x,y ...": SVG repeats the line-to implicitly, which keeps long paths short.
std::string PolylineData(const Points& points) {
  std::string d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    d += i == 0 ? "M" : " ";
    d += Px(points[i].first) + "," + Px(points[i].second);
  }
  return d;
}

// ------------------------------------------------------------------------- data

// Seconds since the recording's start in the unit that suits its length.
struct TimeScale {
  double t0_s = 0.0;
  double unit_s = 3600.0;
  std::string unit = "h";
  double operator()(double t_s) const { return (t_s - t0_s) / unit_s; }
};

TimeScale ChooseTimeScale(double t0_s, double t1_s) {
  const double span_s = t1_s - t0_s;
  if (span_s >= 2.0 * 3600.0) return {t0_s, 3600.0, "h"};
  if (span_s >= 120.0) return {t0_s, 60.0, "min"};
  return {t0_s, 1.0, "s"};
}

// What every section reads.
struct ReportData {
  const Recording& recording;
  const Segmentation& segmentation;
  const std::vector<GridWindowResult>& grid;
  const CalibrationResult& result;
  const CalibrationOptions& options;
  const RunInfo& run;
  double t_begin_s = 0.0, t_end_s = 0.0;
  TimeScale time;
};

bool Observable(const ReportData& d) {
  return d.result.offset_observable && !d.result.offset.empty();
}

struct Stretch {
  double t_begin_s = 0.0, t_end_s = 0.0;
};

// Stretches of at least kUnestimatedMinS without an informative window: there the offset
// comes from the smoothness prior alone (or, before the first and after the last walking,
// is held constant).
std::vector<Stretch> UnestimatedStretches(const ReportData& d) {
  std::vector<Stretch> stretches;
  double previous_s = d.t_begin_s;
  auto close = [&](double t_s) {
    if (t_s - previous_s >= kUnestimatedMinS) stretches.push_back({previous_s, t_s});
  };
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    if (d.result.windows[w].role != WindowRole::kInformative) continue;
    close(d.segmentation.windows[w].t_start_s);
    previous_s = d.segmentation.windows[w].t_end_s;
  }
  close(d.t_end_s);
  return stretches;
}

// ------------------------------------------------------------------------- offset figure

enum DotClass { kDotUsed = 0, kDotRejected = 1, kDotUninformative = 2 };

std::optional<DotClass> DotClassOf(const WindowEstimate& e) {
  if (e.role == WindowRole::kRest || !e.grid_deg) return std::nullopt;
  if (e.used()) return kDotUsed;
  if (e.role == WindowRole::kInformative) return kDotRejected;
  return kDotUninformative;
}

// Grid minimisers of one class, binned by pixel column and whole degree; the count per
// bin sets the dot's opacity, so density survives the decimation.
struct DotLayer {
  std::map<std::pair<int, int>, int> bins;  // (column, degree) -> windows
  double bin_px = 2.0;
  std::size_t windows = 0, outside = 0;
};

struct DotPoint {
  double x_px;
  int value_deg;
};

DotLayer BinDots(const std::vector<DotPoint>& points, const Frame& f, std::size_t outside) {
  DotLayer layer;
  layer.windows = points.size() + outside;
  layer.outside = outside;
  for (double bin_px = 2.0; bin_px <= 64.0; bin_px *= 2.0) {
    layer.bin_px = bin_px;
    layer.bins.clear();
    for (const DotPoint& p : points) {
      ++layer.bins[{static_cast<int>(std::floor((p.x_px - f.left) / bin_px)), p.value_deg}];
    }
    if (layer.bins.size() <= kMaxDotsPerClass) break;
  }
  return layer;
}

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
  for (int c = 0; c < 3; ++c) layers.push_back(BinDots(points[c], f, outside[c]));
  return layers;
}

void AppendDotLayer(std::string& svg, const DotLayer& layer, const Frame& f, const char* id,
                    const char* colour, double radius_px) {
  svg += std::string("<g id=\"") + id + "\" fill=\"" + colour + "\" data-windows=\"" +
         std::to_string(layer.windows) + "\">";
  // Three opacity levels: 1 window, 2-4, 5 or more in the bin.
  const char* opacity[3] = {"0.35", "0.65", "1"};
  for (int level = 0; level < 3; ++level) {
    svg += std::string("<g fill-opacity=\"") + opacity[level] + "\">";
    for (const auto& [key, count] : layer.bins) {
      const int level_of_bin = count >= 5 ? 2 : count >= 2 ? 1 : 0;
      if (level_of_bin != level) continue;
      const double x = f.left + (key.first + 0.5) * layer.bin_px;
      svg += "<circle cx=\"" + Px(x) + "\" cy=\"" + Px(f.Y(key.second)) + "\" r=\"" +
             Fixed(radius_px, 1) + "\"/>";
    }
    svg += "</g>";
  }
  svg += "</g>";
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

// The rate about the estimated flexion axis, (g - b(t)) . u(theta(t)), as a min/max
// envelope per pixel column: every spike stays visible at any decimation.
struct Envelope {
  std::vector<double> min_deg_s, max_deg_s;
  std::vector<char> has_samples;
};

Envelope RateEnvelope(const ReportData& d, int columns) {
  Envelope envelope;
  envelope.min_deg_s.assign(columns, 0.0);
  envelope.max_deg_s.assign(columns, 0.0);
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
            double rate_rad_s = d.recording.gyro_rad_s[k].z();
            if (observable) {
              rate_rad_s = (d.recording.gyro_rad_s[k] - d.result.BiasRadS(t[k]))
                               .dot(FlexionAxis(d.result.OffsetDeg(t[k]) * kDegToRad));
            }
            lo = std::min(lo, rate_rad_s * kRadToDeg);
            hi = std::max(hi, rate_rad_s * kRadToDeg);
          }
          if (hi >= lo) {
            envelope.min_deg_s[c] = lo;
            envelope.max_deg_s[c] = hi;
            envelope.has_samples[c] = 1;
          }
        }
      });
  return envelope;
}

Range EnvelopeRange(const Envelope& envelope) {
  double lo = 0.0, hi = 0.0;
  for (std::size_t c = 0; c < envelope.has_samples.size(); ++c) {
    if (!envelope.has_samples[c]) continue;
    lo = std::min(lo, envelope.min_deg_s[c]);
    hi = std::max(hi, envelope.max_deg_s[c]);
  }
  return NiceRange(lo, hi, 4);
}

// One closed area per run of columns with samples: the upper edge left to right, then
// the lower edge back. Dropouts leave gaps.
std::string EnvelopePathData(const Envelope& envelope, const Frame& f) {
  std::string d;
  const std::size_t columns = envelope.has_samples.size();
  std::size_t c = 0;
  while (c < columns) {
    if (!envelope.has_samples[c]) {
      ++c;
      continue;
    }
    std::size_t end = c;
    while (end < columns && envelope.has_samples[end]) ++end;
    Points outline;
    for (std::size_t i = c; i < end; ++i) {
      outline.emplace_back(f.left + static_cast<double>(i) + 0.5, f.Y(envelope.max_deg_s[i]));
    }
    for (std::size_t i = end; i-- > c;) {
      outline.emplace_back(f.left + static_cast<double>(i) + 0.5, f.Y(envelope.min_deg_s[i]));
    }
    d += PolylineData(outline) + "Z";
    c = end;
  }
  return d;
}

std::string DotLegendLabel(const char* name, const DotLayer& layer) {
  std::string label = std::string(name) + " (" + std::to_string(layer.windows);
  if (layer.outside > 0) label += ", " + std::to_string(layer.outside) + " off the axis";
  return label + ")";
}

std::string OffsetFigure(const ReportData& d, const std::vector<Stretch>& unestimated) {
  const Range time_range{0.0, std::max(d.time(d.t_end_s), 1e-9)};
  const Frame offset_frame{kPlotLeftPx, 46.0, kPlotWidthPx, 330.0, time_range, OffsetAxisRange(d)};
  const int columns = static_cast<int>(kPlotWidthPx);
  const Envelope envelope = RateEnvelope(d, columns);
  const Range rate_range = EnvelopeRange(envelope);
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

// ------------------------------------------------------------------------- STL figure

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

// ------------------------------------------------------------------------- bias figure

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
      sum += d.recording.gyro_rad_s[k];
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

std::string BiasFigure(const ReportData& d) {
  const Range time_range{0.0, std::max(d.time(d.t_end_s), 1e-9)};
  const int samples = static_cast<int>(kPlotWidthPx / 2.0);
  std::vector<Points> lines(3);
  std::vector<std::vector<double>> values(3);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i <= samples; ++i) {
    const double t = d.t_begin_s + (d.t_end_s - d.t_begin_s) * i / samples;
    const Eigen::Vector3d b_deg_s = d.result.BiasRadS(t) * kRadToDeg;
    for (int c = 0; c < 3; ++c) {
      values[c].push_back(b_deg_s[c]);
      lo = std::min(lo, b_deg_s[c]);
      hi = std::max(hi, b_deg_s[c]);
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
    legend.push_back({Swatch::kLine, kAxisColours[c], std::string("b") + names[c]});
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
    svg += std::string("<path id=\"bias-") + names[c] + "\" d=\"" + PolylineData(lines[c]) +
           "\" fill=\"none\" stroke=\"" + kAxisColours[c] + "\" stroke-width=\"1.8\"/>";
  }
  return svg + "</g></svg>";
}

// ------------------------------------------------------------------------- hourly table

struct HourRow {
  double t_begin_s = 0.0, t_end_s = 0.0;
  std::size_t windows = 0, informative = 0, used = 0, rest = 0, compared = 0, agreeing = 0;
  double informative_s = 0.0, rest_s = 0.0, offset_sum_deg = 0.0, sigma_sum_deg = 0.0;
  std::vector<ReseatStep> steps;
};

std::vector<HourRow> HourRows(const ReportData& d) {
  const double span_s = d.t_end_s - d.t_begin_s;
  const auto hours = static_cast<std::size_t>(std::max(1.0, std::ceil(span_s / 3600.0 - 1e-9)));
  std::vector<HourRow> rows(hours);
  for (std::size_t h = 0; h < hours; ++h) {
    rows[h].t_begin_s = d.t_begin_s + 3600.0 * static_cast<double>(h);
    rows[h].t_end_s = std::min(d.t_end_s, rows[h].t_begin_s + 3600.0);
  }
  auto row_of = [&](double t_s) -> HourRow& {
    const auto h =
        static_cast<std::size_t>(std::max(0.0, std::floor((t_s - d.t_begin_s) / 3600.0)));
    return rows[std::min(h, hours - 1)];
  };
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    const WindowEstimate& e = d.result.windows[w];
    const Window& window = d.segmentation.windows[w];
    HourRow& row = row_of(e.t_center_s);
    ++row.windows;
    row.offset_sum_deg += e.offset_deg;
    row.sigma_sum_deg += e.sigma_deg;
    if (e.role == WindowRole::kRest) {
      ++row.rest;
      row.rest_s += window.t_end_s - window.t_start_s;
    }
    if (e.role != WindowRole::kInformative) continue;
    ++row.informative;
    row.informative_s += window.t_end_s - window.t_start_s;
    if (e.used()) ++row.used;
    if (e.grid_deg && Observable(d)) {
      ++row.compared;
      if (std::abs(WrapHalfTurnDeg(*e.grid_deg - e.offset_deg)) <= 5.0) ++row.agreeing;
    }
  }
  for (const ReseatStep& step : d.result.steps) row_of(step.t_s).steps.push_back(step);
  return rows;
}

std::string HourNote(const HourRow& row, bool observable) {
  std::string note;
  auto add = [&](const std::string& text) { note += (note.empty() ? "" : "; ") + text; };
  if (row.informative == 0) {
    add(observable ? "not estimated: no walking (the spline is bridged by its smoothness prior)"
                   : "no walking");
  } else if (row.compared > 0 &&
             static_cast<double>(row.agreeing) < 0.7 * static_cast<double>(row.compared)) {
    add("grid and spline disagree");
  }
  for (const ReseatStep& step : row.steps)
    add("re-seat step " + Signed(step.size_deg, 1) + "\u00b0");
  return note;
}

std::string HourlyTable(const ReportData& d) {
  const bool observable = Observable(d);
  std::string html =
      "<table id=\"hourly-table\"><thead><tr><th>hour</th><th>from\u2013to (h:mm)</th>"
      "<th>windows</th><th>walking (informative), min</th><th>used windows</th>"
      "<th>rejected windows</th><th>rest, min</th><th>grid within 5\u00b0 of spline</th>"
      "<th>mean offset (\u00b0)</th><th>mean \u03c3 (\u00b0)</th><th "
      "class=\"text\">note</th></tr></thead><tbody>";
  HourRow total;
  std::size_t h = 0;
  for (const HourRow& row : HourRows(d)) {
    const bool unestimated = row.informative == 0;
    html +=
        std::string("<tr") + (unestimated ? " class=\"unestimated\"" : "") + "><td>" +
        std::to_string(h++) + "</td><td>" + ClockText(row.t_begin_s - d.t_begin_s) + "\u2013" +
        ClockText(row.t_end_s - d.t_begin_s) + "</td><td>" + std::to_string(row.windows) +
        "</td><td>" + Fixed(row.informative_s / 60.0, 1) + "</td><td>" + std::to_string(row.used) +
        "</td><td>" + std::to_string(row.informative - row.used) + "</td><td>" +
        Fixed(row.rest_s / 60.0, 1) + "</td><td>" +
        (row.compared > 0
             ? Fixed(100.0 * static_cast<double>(row.agreeing) / static_cast<double>(row.compared),
                     1) +
                   "%"
             : "\u2013") +
        "</td><td>" +
        (observable && row.windows > 0
             ? Fixed(row.offset_sum_deg / static_cast<double>(row.windows), 1)
             : "\u2013") +
        "</td><td>" +
        (observable && row.windows > 0
             ? Fixed(row.sigma_sum_deg / static_cast<double>(row.windows), 2)
             : "\u2013") +
        "</td><td class=\"text\">" + Escape(HourNote(row, observable)) + "</td></tr>";
    total.windows += row.windows;
    total.informative += row.informative;
    total.informative_s += row.informative_s;
    total.used += row.used;
    total.rest_s += row.rest_s;
    total.compared += row.compared;
    total.agreeing += row.agreeing;
  }
  html += "</tbody><tfoot><tr><th>all</th><th>" + ClockText(d.t_end_s - d.t_begin_s) + "</th><th>" +
          std::to_string(total.windows) + "</th><th>" + Fixed(total.informative_s / 60.0, 1) +
          "</th><th>" + std::to_string(total.used) + "</th><th>" +
          std::to_string(total.informative - total.used) + "</th><th>" +
          Fixed(total.rest_s / 60.0, 1) + "</th><th>" +
          (total.compared > 0 ? Fixed(100.0 * static_cast<double>(total.agreeing) /
                                          static_cast<double>(total.compared),
                                      1) +
                                    "%"
                              : "\u2013") +
          "</th><th></th><th></th><th></th></tr></tfoot></table>";
  return html;
}

std::string UnestimatedList(const ReportData& d, const std::vector<Stretch>& stretches) {
  if (stretches.empty()) {
    return "<p id=\"unestimated-list\">Every stretch of the recording has walking within 10 "
           "minutes.</p>";
  }
  std::string html =
      "<p>Stretches of 10 minutes or more without an informative (walking) window, "
      "where the offset could not be estimated from data:</p><ul id=\"unestimated-list\" "
      "class=\"columns\">";
  for (const Stretch& s : stretches) {
    html += "<li>" + ClockText(s.t_begin_s - d.t_begin_s) + "\u2013" +
            ClockText(s.t_end_s - d.t_begin_s) + " (" + Fixed((s.t_end_s - s.t_begin_s) / 60.0, 0) +
            " min)";
    if (Observable(d)) {
      double sigma_max = 0.0;
      for (int i = 0; i <= 20; ++i) {
        sigma_max = std::max(
            sigma_max, d.result.OffsetSigmaDeg(s.t_begin_s + (s.t_end_s - s.t_begin_s) * i / 20.0));
      }
      html += ": spline \u03c3 up to " + Fixed(sigma_max, 2) + "\u00b0";
    }
    html += "</li>";
  }
  return html + "</ul>";
}

// ------------------------------------------------------------------------- run info

// The scalar members of one JSON object as a two-column table; nested values are
// summarised (the whole JSON follows the tables).
std::string KeyValueTable(const nlohmann::json& object, const std::string& caption) {
  std::string html = "<table class=\"keyvalue\"><caption>" + Escape(caption) + "</caption><tbody>";
  for (const auto& item : object.items()) {
    const nlohmann::json& value = item.value();
    std::string text;
    if (value.is_string()) {
      text = value.get<std::string>();
    } else if (value.is_array()) {
      text = "[" + std::to_string(value.size()) + " entries]";
    } else if (value.is_object()) {
      text = "{" + std::to_string(value.size()) + " fields}";
    } else {
      text = value.dump();
    }
    html +=
        "<tr><th>" + Escape(item.key()) + "</th><td class=\"text\">" + Escape(text) + "</td></tr>";
  }
  return html + "</tbody></table>";
}

std::string RunInfoSection(const std::string& json_text) {
  const nlohmann::json json = nlohmann::json::parse(json_text);
  std::string html =
      "<section id=\"run-info\"><h2>5. Inputs, options, solver and version</h2>"
      "<p>Everything needed to reproduce this report: the same input read the same "
      "way, with these options, gives the same result (apart from the solver time).</p>"
      "<div class=\"tables\">";
  html +=
      KeyValueTable(nlohmann::json{{"shankcal_version", json.value("shankcal_version", "")},
                                   {"offset_observable", json.value("offset_observable", false)}},
                    "version");
  for (const char* key : {"input", "options", "solver", "windows", "cross_check"}) {
    if (json.contains(key) && json[key].is_object()) html += KeyValueTable(json[key], key);
  }
  html += "</div><details><summary>The calibration JSON (as written by --out)</summary><pre>" +
          Escape(json_text) + "</pre></details></section>";
  return html;
}

// ------------------------------------------------------------------------- page

constexpr const char* kStyle = R"(
body{font-family:"DejaVu Sans",Arial,Helvetica,sans-serif;color:#222;line-height:1.4;max-width:1120px;margin:20px auto;padding:0 14px}
h1{font-size:1.55em;margin:0 0 .2em}
h2{font-size:1.2em;margin:1.5em 0 .4em;padding-bottom:.15em;border-bottom:1px solid #bbb}
p.meta{color:#555;margin:.2em 0 .8em}
ul.summary{margin:.3em 0;padding-left:1.2em}
.warning{background:#fff3cd;border:1px solid #d9b44a;padding:6px 10px;margin:.6em 0}
figure{margin:0}
figcaption{font-size:.88em;color:#444;margin:.2em 0 .6em}
svg{display:block;width:100%;height:auto;max-width:1100px}
table{border-collapse:collapse;font-size:.84em;margin:.4em 0}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:right;vertical-align:top}
thead th,tfoot th{background:#f0f0f0}
.text{text-align:left}
tr.unestimated td{background:#f3f3f3;color:#777}
table.keyvalue{display:inline-table;margin:0 14px 10px 0}
table.keyvalue caption{font-weight:bold;text-align:left}
table.keyvalue th{background:#f7f7f7;text-align:left;font-weight:normal}
pre{font-size:.72em;background:#f7f7f7;padding:8px;overflow:auto;max-height:36em}
footer{margin-top:2em;font-size:.8em;color:#666}
ul.columns{columns:3;font-size:.9em}
@page{size:A4;margin:12mm}
@media print{
body{max-width:none;margin:0;padding:0;font-size:9pt}
section,figure,table{break-inside:avoid}
h2{break-after:avoid}
pre{max-height:none;white-space:pre-wrap}
}
)";

std::string SummaryList(const ReportData& d) {
  const CalibrationResult& r = d.result;
  std::string html = "<ul class=\"summary\">";
  if (Observable(d)) {
    std::vector<double> sigmas;
    for (const WindowEstimate& e : r.windows) sigmas.push_back(e.sigma_deg);
    std::nth_element(sigmas.begin(),
                     sigmas.begin() + static_cast<std::ptrdiff_t>(sigmas.size() / 2), sigmas.end());
    html += "<li><b>Offset</b> " + Fixed(r.OffsetDeg(d.t_begin_s), 2) + "\u00b0 at the start, " +
            Fixed(r.OffsetDeg(d.t_end_s), 2) + "\u00b0 at the end; median 1\u03c3 " +
            Fixed(sigmas[sigmas.size() / 2], 2) + "\u00b0; " + std::to_string(r.steps.size()) +
            " re-seat step" + (r.steps.size() == 1 ? "" : "s");
    for (const ReseatStep& step : r.steps) {
      html += ", " + Signed(step.size_deg, 2) + "\u00b0 at " + ClockText(step.t_s - d.t_begin_s);
    }
    html += ".</li>";
    const Eigen::Vector3d b = r.bias_mean_rad_s * kRadToDeg;
    html += "<li><b>Gyro bias</b> (mean over the recording) (" + Fixed(b.x(), 4) + ", " +
            Fixed(b.y(), 4) + ", " + Fixed(b.z(), 4) + ") \u00b0/s, " +
            (r.bias_model == BiasModel::kSpline ? "a spline" : "constant") +
            "; its part along the flexion axis comes from " +
            (r.bias_axis_from_rest ? "rest windows"
                                   : "the zero-mean prior (the recording has no rest)") +
            ".</li>";
  }
  html += "<li><b>Windows</b> " + std::to_string(r.windows.size()) + ": " +
          std::to_string(r.informative_windows) + " informative (walking), " +
          std::to_string(r.used_windows) + " used, " +
          std::to_string(r.informative_windows - r.used_windows) + " rejected, " +
          std::to_string(r.rest_windows) + " rest; " + std::to_string(r.gap_count) +
          " dropouts.</li>";
  if (Observable(d)) {
    html += "<li><b>Grid cross-check</b> " + Fixed(100.0 * r.cross_check.within_5deg_fraction, 1) +
            "% of informative windows within 5\u00b0 of the spline, median difference " +
            Signed(r.cross_check.median_difference_deg, 2) + "\u00b0.</li>";
    html += "<li><b>Solver</b> " + Escape(r.solver.termination) +
            (r.solver.converged ? "" : " (not converged)") + " after " +
            std::to_string(r.solver.reweightings) + " reweightings and " +
            std::to_string(r.solver.ceres_iterations) + " Ceres iterations, " +
            Fixed(r.solver.time_s, 2) + " s.</li>";
  }
  html += "</ul>";
  if (!r.cross_check.warning.empty()) {
    html += "<p class=\"warning\">Warning: " + Escape(r.cross_check.warning) + "</p>";
  }
  return html;
}

std::string Header(const ReportData& d) {
  const double span_s = d.t_end_s - d.t_begin_s;
  std::string html =
      "<header><h1>Mounting offset and gyro bias: calibration report</h1><p class=\"meta\">" +
      Escape(d.run.input_path.empty() ? d.recording.source : d.run.input_path) + " \u00b7 " +
      Fixed(span_s / 3600.0, 2) + " h, " + std::to_string(d.recording.size()) + " samples (" +
      Fixed(d.segmentation.median_dt_s > 0.0 ? 1.0 / d.segmentation.median_dt_s : 0.0, 0) +
      " Hz) \u00b7 --gyro-unit " + Escape(d.run.gyro_unit) + " --axes=" + Escape(d.run.axes) +
      " \u00b7 shankcal " + SHANKCAL_VERSION + "</p>";
  if (!Observable(d)) {
    html += "<p id=\"unobservable\" class=\"warning\"><b>No offset estimate.</b> " +
            Escape(d.result.unobservable_reason) +
            ". The plots show the raw data; there is no calibration to apply to the recording.</p>";
  }
  return html + SummaryList(d) + "</header>";
}

std::string OffsetSection(const ReportData& d, const std::vector<Stretch>& unestimated) {
  std::string html = "<section id=\"offset\"><h2>1. The offset over the day</h2><figure>" +
                     OffsetFigure(d, unestimated);
  html +=
      "<figcaption>Top: each 1 s window's own STL minimiser (the paper's 1\u00b0 grid search) as a "
      "dot, "
      "coloured by its part in the fit: used (robust weight &gt; 0), rejected (walking-like but "
      "down-weighted to 0, e.g. stairs) and not walking (rest windows are not drawn). Dots are "
      "binned per pixel column and degree; darker dots stand for more windows. ";
  if (Observable(d)) {
    html +=
        "The line is the Ceres spline \u03b8(t), the band its \u00b11\u03c3 (covariance of the "
        "knots, "
        "inflated for serially correlated windows). Before the first and after the last walking "
        "window the spline is held constant. ";
  }
  html +=
      Observable(d)
          ? "Bottom: the angular rate about the estimated flexion axis, (g \u2212 "
            "b(t))\u00b7u(\u03b8(t)), "
            "as its minimum\u2013maximum per pixel column (the paper's Fig. 3, lower panel)."
          : "Bottom: the sensor's raw z rate (there is no estimated axis to project on), as its "
            "minimum\u2013maximum per pixel column.";
  html += "</figcaption></figure></section>";
  return html;
}

std::string StlSection(const ReportData& d) {
  return "<section id=\"stl\"><h2>2. STL against the offset angle</h2><figure>" + StlFigure(d) +
         "<figcaption>The spherical trace length of the corrected z axis over one 1 s window, "
         "for every candidate offset (1\u00b0 steps), as in the paper's Fig. 2. Walking gives one "
         "clear "
         "minimum; a rejected or non-walking window gives a shallow or misplaced one. The last "
         "panel "
         "sums the STL over all informative windows while the whole spline is shifted: the "
         "solution "
         "(shift 0) should sit at its bottom.</figcaption></figure></section>";
}

std::string BiasSection(const ReportData& d) {
  std::string html = "<section id=\"bias\"><h2>3. Gyro bias over time</h2>";
  if (!Observable(d)) {
    return html +
           "<p>No bias estimate: the calibration stops before solving when the offset is "
           "unobservable.</p></section>";
  }
  html +=
      "<figure>" + BiasFigure(d) + "<figcaption>The estimated bias b(t) per sensor axis (" +
      std::string(d.result.bias_model == BiasModel::kSpline ? "a coarse spline" : "a constant") +
      "). The calibration reports no uncertainty for the bias, so none is drawn. The faint dots "
      "are "
      "the mean rates of rest windows (binned), which read the bias directly while the leg is "
      "still; "
      "the STL itself sees only the part across the flexion axis.</figcaption></figure></section>";
  return html;
}

std::string HourlySection(const ReportData& d, const std::vector<Stretch>& unestimated) {
  return "<section id=\"hourly\"><h2>4. Hour by hour</h2>" + HourlyTable(d) +
         UnestimatedList(d, unestimated) +
         "<p>Walking minutes count informative windows (swinging about one axis); the grid column "
         "is the "
         "share of them whose own minimiser lies within 5\u00b0 of the spline.</p></section>";
}

}  // namespace

std::string CalibrationReportHtml(const Recording& recording, const Segmentation& segmentation,
                                  const std::vector<GridWindowResult>& grid,
                                  const CalibrationResult& result,
                                  const CalibrationOptions& options, const RunInfo& run) {
  if (recording.size() < 2 || segmentation.windows.empty() ||
      grid.size() != segmentation.windows.size() ||
      result.windows.size() != segmentation.windows.size()) {
    throw std::invalid_argument(
        "report: the recording, segmentation, grid and result do not match");
  }
  ReportData d{recording,
               segmentation,
               grid,
               result,
               options,
               run,
               recording.t_s.front(),
               recording.t_s.back(),
               {}};
  d.time = ChooseTimeScale(d.t_begin_s, d.t_end_s);
  const std::vector<Stretch> unestimated = UnestimatedStretches(d);
  const std::string json_text = CalibrationJson(result, options, run);

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>"
      "<meta name=\"generator\" content=\"shankcal " SHANKCAL_VERSION
      "\"/><title>shankcal report: " +
      Escape(run.input_path.empty() ? recording.source : run.input_path) + "</title><style>" +
      kStyle + "</style></head><body>\n";
  html += Header(d) + "\n";
  html += OffsetSection(d, unestimated) + "\n";
  html += StlSection(d) + "\n";
  html += BiasSection(d) + "\n";
  html += HourlySection(d, unestimated) + "\n";
  html += RunInfoSection(json_text) + "\n";
  html += "<footer>Written by shankcal " SHANKCAL_VERSION ": " + Escape(run.command_line) +
          "</footer></body></html>\n";
  return html;
}

void WriteCalibrationReport(const std::string& path, const Recording& recording,
                            const Segmentation& segmentation,
                            const std::vector<GridWindowResult>& grid,
                            const CalibrationResult& result, const CalibrationOptions& options,
                            const RunInfo& run) {
  const std::string html =
      CalibrationReportHtml(recording, segmentation, grid, result, options, run);
  AtomicFileWriter file(path);
  file.Write(html);
  file.Commit();
}

}  // namespace shankcal
