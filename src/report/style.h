// The report's visual constants (internal): one colour per meaning, the same in every
// plot, legend and table, and the figures' shared horizontal geometry.
//
// Why a header of its own: the offset, STL and bias figures are drawn in three files,
// but a reader compares them by colour and by time column; the constants that make them
// agree live in one place.
#pragma once

namespace shankcal::report {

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

}  // namespace shankcal::report
