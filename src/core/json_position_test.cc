#include "core/json_position.h"

#include <gtest/gtest.h>

namespace shankcal::internal {
namespace {

// A calibration-like file as a person would lay it out, one value per line.
constexpr const char* kPretty = R"({
  "options": {
    "knot_spacing_s": "abc",
    "window_s": 1.0
  },
  "offset": {
    "segments": [
      {"start_s": 0.5, "knots_deg": [1, 2, 3]},
      {
        "start_s": 60.5,
        "knots_deg": [4, 5,
                      6]
      }
    ]
  }
})";

TEST(JsonValueLine, NamesTheLineOfANestedKey) {
  EXPECT_EQ(JsonValueLine(kPretty, "options.knot_spacing_s"), 3u);
  EXPECT_EQ(JsonValueLine(kPretty, "options.window_s"), 4u);
  EXPECT_EQ(JsonValueLine(kPretty, "options"), 2u);
}

TEST(JsonValueLine, CountsArrayElements) {
  EXPECT_EQ(JsonValueLine(kPretty, "offset.segments[0].start_s"), 8u);
  EXPECT_EQ(JsonValueLine(kPretty, "offset.segments[1].start_s"), 10u);
  EXPECT_EQ(JsonValueLine(kPretty, "offset.segments[1].knots_deg[2]"), 12u);
  EXPECT_EQ(JsonValueLine(kPretty, "offset.segments[1]"), 9u);
}

TEST(JsonValueLine, AMissingKeyNamesTheObjectThatLacksIt) {
  EXPECT_EQ(JsonValueLine(kPretty, "options.bias_model"), 2u);
  EXPECT_EQ(JsonValueLine(kPretty, "offset.segments[5].start_s"), 7u);  // the array
  EXPECT_EQ(JsonValueLine(kPretty, "steps"), 1u);                        // the root
}

TEST(JsonValueLine, AKeyGivenTwiceCountsWhereItIsLast) {
  EXPECT_EQ(JsonValueLine("{\"a\": 1,\n \"a\": 2}", "a"), 2u);
}

TEST(JsonValueLine, SkipsStringsThatLookLikeStructure) {
  const char* text = "{\"note\": \"} { [ \\\" a\",\n \"a\": {\"b\": [\"]\", 7]}}";
  EXPECT_EQ(JsonValueLine(text, "a.b[1]"), 2u);
}

TEST(JsonValueLine, ASingleLineFileIsLineOne) {
  EXPECT_EQ(JsonValueLine(R"({"options": {"window_s": "x"}})", "options.window_s"), 1u);
}

TEST(JsonValueLine, NoValueIsLineZero) {
  EXPECT_EQ(JsonValueLine("", "a"), 0u);
  EXPECT_EQ(JsonValueLine("   \n", "a"), 0u);
}

TEST(JsonValueLine, TextBrokenBeforeThePathKeepsWhatItReached) {
  // Scanning stops at the break; the deepest value reached is the root.
  EXPECT_EQ(JsonValueLine("{\n\"a\" 1, \"b\": 2}", "b"), 1u);
}

}  // namespace
}  // namespace shankcal::internal
