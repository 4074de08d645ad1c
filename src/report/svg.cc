// The SVG toolkit (svg.h): text, axes, legends, paths and decimation for the figures.
#include "report/svg.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "io/text_format.h"

namespace shankcal::report {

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

double NiceStep(double raw_step, bool round_up) {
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

Ticks MakeTicks(const Range& range, int target, double step) {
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

void AppendLine(std::string& svg, double x1, double y1, double x2, double y2,
                const std::string& attributes) {
  svg += "<line x1=\"" + Px(x1) + "\" y1=\"" + Px(y1) + "\" x2=\"" + Px(x2) + "\" y2=\"" + Px(y2) +
         "\" " + attributes + "/>";
}

void AppendText(std::string& svg, double x, double y, std::string_view text,
                const std::string& attributes) {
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

// ------------------------------------------------------------------------- legend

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

// ------------------------------------------------------------------------- paths

std::string PolylineData(const Points& points) {
  std::string d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    d += i == 0 ? "M" : " ";
    d += Px(points[i].first) + "," + Px(points[i].second);
  }
  return d;
}

// ------------------------------------------------------------------------- decimation

DotLayer BinDots(const std::vector<DotPoint>& points, const Frame& f, std::size_t outside,
                 std::size_t max_bins) {
  DotLayer layer;
  layer.windows = points.size() + outside;
  layer.outside = outside;
  for (double bin_px = 2.0; bin_px <= 64.0; bin_px *= 2.0) {
    layer.bin_px = bin_px;
    layer.bins.clear();
    for (const DotPoint& p : points) {
      ++layer.bins[{static_cast<int>(std::floor((p.x_px - f.left) / bin_px)), p.value}];
    }
    if (layer.bins.size() <= max_bins) break;
  }
  return layer;
}

void AppendDotLayer(std::string& svg, const DotLayer& layer, const Frame& f, const char* id,
                    const char* colour, double radius_px) {
  svg += std::string("<g id=\"") + id + "\" fill=\"" + colour + "\" data-windows=\"" +
         std::to_string(layer.windows) + "\">";
  // Three opacity levels: 1 dot, 2-4, 5 or more in the bin.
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

Range EnvelopeRange(const Envelope& envelope, int target) {
  double lo = 0.0, hi = 0.0;
  for (std::size_t c = 0; c < envelope.has_samples.size(); ++c) {
    if (!envelope.has_samples[c]) continue;
    lo = std::min(lo, envelope.min[c]);
    hi = std::max(hi, envelope.max[c]);
  }
  return NiceRange(lo, hi, target);
}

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
      outline.emplace_back(f.left + static_cast<double>(i) + 0.5, f.Y(envelope.max[i]));
    }
    for (std::size_t i = end; i-- > c;) {
      outline.emplace_back(f.left + static_cast<double>(i) + 0.5, f.Y(envelope.min[i]));
    }
    d += PolylineData(outline) + "Z";
    c = end;
  }
  return d;
}

}  // namespace shankcal::report
