// A small SVG toolkit for the report's figures (internal): escaping and number text, nice
// axis ranges and ticks, a plot frame that maps data to pixels, axes, legends, polylines,
// and the decimation that keeps a 14 h day's figures small (binned dots, min/max
// envelopes).
//
// Why a toolkit of its own: every figure needs the same axes, legends and number text,
// and none of it knows about calibration. Kept apart, the figures hold only what they
// draw, and a change of tick rule or pixel precision is made once for all of them.
//
// Everything written here is well-formed XML (every element closed, only XML's own
// entities), so the page that embeds it passes `xmllint --noout`.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shankcal::report {

// ------------------------------------------------------------------------- text

// `text` with &, <, > and " replaced by XML's entities (for text and attribute values).
std::string Escape(std::string_view text);

// `value` with `decimals` digits after the point, without locale.
std::string Fixed(double value, int decimals);

// Fixed() with a "+" in front of positive values.
std::string Signed(double value, int decimals);

// SVG coordinates: a tenth of a pixel is finer than any screen or printer shows.
std::string Px(double value);

// "h:mm" for a duration in seconds.
std::string ClockText(double seconds);

// "h:mm:ss" for a time since the start, in seconds.
std::string ClockTextSeconds(double seconds);

// Approximate width of a label in the 11 px sans-serif of the plots (UTF-8 aware).
double TextWidthPx(std::string_view text);

// ------------------------------------------------------------------------- axes

struct Range {
  double min = 0.0;
  double max = 1.0;
  double span() const { return max - min; }
};

// 1, 2 or 5 times a power of ten: at least `raw_step` (for ranges, which must hold the
// data), or the nearest (for tick spacing, which should come close to the asked count).
double NiceStep(double raw_step, bool round_up = true);

// [lo, hi] widened to whole steps, about `target` of them.
Range NiceRange(double lo, double hi, int target);

struct Ticks {
  std::vector<double> values;
  int decimals = 0;
};

// Ticks every `step` (0: about `target` of them). A tick a hair beyond the range (a 14 h
// day that ends 10 ms short of 14 h) is kept.
Ticks MakeTicks(const Range& range, int target, double step = 0.0);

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

// <line .../> from (x1, y1) to (x2, y2); `attributes` are written as given.
void AppendLine(std::string& svg, double x1, double y1, double x2, double y2,
                const std::string& attributes);

// <text> at (x, y) with `text` escaped.
void AppendText(std::string& svg, double x, double y, std::string_view text,
                const std::string& attributes = "");

// Grid lines, frame, ticks with labels, and the axis titles (with units).
void AppendAxes(std::string& svg, const Frame& f, const AxisText& text);

// Keeps drawing inside a frame (dots, lines and bands that leave the axis range).
std::string ClipPath(const std::string& id, const Frame& f);

// ------------------------------------------------------------------------- legend

enum class Swatch { kLine, kDashed, kDot, kRing, kBand, kShade };
struct LegendEntry {
  Swatch swatch;
  std::string colour;
  std::string label;
};

// One row of legend entries starting at (x, y), left to right.
void AppendLegend(std::string& svg, double x, double y, const std::vector<LegendEntry>& entries);

// ------------------------------------------------------------------------- paths

using Points = std::vector<std::pair<double, double>>;

// "M x,y x,y ...": SVG repeats the line-to implicitly, which keeps long paths short.
std::string PolylineData(const Points& points);

// ------------------------------------------------------------------------- decimation

// Dots binned by pixel column and whole data unit; the count per bin sets the dot's
// opacity, so density survives the decimation.
struct DotLayer {
  std::map<std::pair<int, int>, int> bins;  // (column, value) -> dots
  double bin_px = 2.0;
  std::size_t windows = 0, outside = 0;  // all dots, and those off the axis (not binned)
};

struct DotPoint {
  double x_px;
  int value;
};

// Bins `points` in columns of 2, 4, ... 64 px, the finest that gives at most `max_bins`.
// `outside` dots off the axis are counted, not drawn.
DotLayer BinDots(const std::vector<DotPoint>& points, const Frame& f, std::size_t outside,
                 std::size_t max_bins);

// The layer as <g id=...> of circles in three opacity levels (1 dot, 2-4, 5 or more).
void AppendDotLayer(std::string& svg, const DotLayer& layer, const Frame& f, const char* id,
                    const char* colour, double radius_px);

// A series' minimum and maximum per pixel column: every spike stays visible at any
// decimation. Columns without samples are gaps.
struct Envelope {
  std::vector<double> min, max;
  std::vector<char> has_samples;
};

// A nice range holding zero and every column's extremes, about `target` steps.
Range EnvelopeRange(const Envelope& envelope, int target);

// One closed area per run of columns with samples (column i at f.left + i + 0.5): the
// upper edge left to right, then the lower edge back. Dropouts leave gaps.
std::string EnvelopePathData(const Envelope& envelope, const Frame& f);

}  // namespace shankcal::report
