// The SVG toolkit: text is escaped and formatted without locale, ranges hold the data on
// whole steps, ticks land on exact multiples, and the decimation keeps its budget and
// its gaps.
#include "report/svg.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>
#include <vector>

namespace shankcal::report {
namespace {

TEST(SvgText, EscapesXmlSpecialCharactersOnly) {
  EXPECT_EQ(Escape("a<b & \"c\" > d 'e' \u00b0"),
            "a&lt;b &amp; &quot;c&quot; &gt; d 'e' \u00b0");
}

TEST(SvgText, FormatsNumbersAndClocks) {
  EXPECT_EQ(Fixed(1.26, 1), "1.3");
  EXPECT_EQ(Signed(2.0, 1), "+2.0");
  EXPECT_EQ(Signed(-2.0, 1), "-2.0");
  EXPECT_EQ(Signed(0.0, 0), "0");
  EXPECT_EQ(Px(12.345), "12.3");
  EXPECT_EQ(ClockText(3600.0 + 5 * 60.0), "1:05");
  EXPECT_EQ(ClockTextSeconds(3600.0 + 62.0), "1:01:02");
  EXPECT_DOUBLE_EQ(TextWidthPx("\u00b1\u03c3"), 2 * 6.2);  // characters, not bytes
}

TEST(SvgAxes, NiceRangeHoldsTheDataOnWholeSteps) {
  const Range r = NiceRange(-3.2, 17.9, 5);
  EXPECT_LE(r.min, -3.2);
  EXPECT_GE(r.max, 17.9);
  EXPECT_DOUBLE_EQ(r.min, -5.0);
  EXPECT_DOUBLE_EQ(r.max, 20.0);
  const Range flat = NiceRange(4.0, 4.0, 5);  // an empty span is widened
  EXPECT_LT(flat.min, 4.0);
  EXPECT_GT(flat.max, 4.0);
}

TEST(SvgAxes, TicksAreExactMultiplesAndKeepAnEndAHairShort) {
  const Ticks ticks = MakeTicks({0.0, 14.0 - 1e-8}, 14, 1.0);
  ASSERT_EQ(ticks.values.size(), 15u);
  EXPECT_EQ(ticks.values.back(), 14.0);
  EXPECT_EQ(ticks.decimals, 0);
  const Ticks fine = MakeTicks({0.0, 1.0}, 10);
  ASSERT_EQ(fine.values.size(), 11u);
  EXPECT_EQ(fine.values[3], 3 * 0.1);
  EXPECT_EQ(fine.decimals, 1);
}

TEST(SvgPaths, PolylineRepeatsLineToImplicitly) {
  EXPECT_EQ(PolylineData({{0.0, 1.0}, {2.5, 3.24}}), "M0.0,1.0 2.5,3.2");
}

TEST(SvgDecimation, BinsCoarsenUntilTheBudgetIsMet) {
  const Frame f{0.0, 0.0, 1000.0, 100.0, {0.0, 1.0}, {0.0, 100.0}};
  std::vector<DotPoint> points;
  for (int i = 0; i < 1000; ++i) points.push_back({static_cast<double>(i), 7});
  const DotLayer layer = BinDots(points, f, 3, 100);
  EXPECT_LE(layer.bins.size(), 100u);
  EXPECT_EQ(layer.bin_px, 16.0);  // 2, 4 and 8 px give 500, 250 and 125 bins
  EXPECT_EQ(layer.windows, 1003u);
  EXPECT_EQ(layer.outside, 3u);
}

TEST(SvgDecimation, EnvelopeLeavesGapsAndItsRangeHoldsZero) {
  Envelope envelope;
  envelope.min = {1.0, 0.0, 2.0, 3.0};
  envelope.max = {2.0, 0.0, 4.0, 5.0};
  envelope.has_samples = {1, 0, 1, 1};
  const Frame f{0.0, 0.0, 4.0, 10.0, {0.0, 4.0}, {0.0, 10.0}};
  const std::string d = EnvelopePathData(envelope, f);
  EXPECT_EQ(d, "M0.5,8.0 0.5,9.0Z" "M2.5,6.0 3.5,5.0 3.5,7.0 2.5,8.0Z");
  const Range r = EnvelopeRange(envelope, 4);
  EXPECT_LE(r.min, 0.0);
  EXPECT_GE(r.max, 5.0);
}

}  // namespace
}  // namespace shankcal::report
