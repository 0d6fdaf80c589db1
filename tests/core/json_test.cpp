// core's one JSON writer (draftlab/core/json.hpp).
#include "draftlab/core/json.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace draftlab {
namespace {

TEST(Json, StringsEscapeQuotesBackslashesAndControlCharacters) {
  // RFC 8259 section 7: '"', '\' and U+0000-U+001F must be escaped.
  EXPECT_EQ(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
}

TEST(Json, NumbersReadBackAsTheSameDoubleAndNonFiniteAsNull) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(5), "5");
  EXPECT_EQ(std::stod(json_number(1.0 / 3)), 1.0 / 3);
  EXPECT_EQ(json_number(-0.0), "0");
  EXPECT_EQ(json_number(std::nan("")), "null");
}

TEST(Json, AnObjectWrittenInsideAnotherIsIndentedAtItsDepth) {
  JsonWriter top;
  top.begin_object().key("n").integer(2).key("list").raw("[1, 2]").end_object();
  EXPECT_EQ(top.str(), "{\n  \"n\": 2,\n  \"list\": [1, 2]\n}");
  JsonWriter inner(2);  // fields at 6 spaces, its closing brace at 4
  inner.begin_object().field("width_cm", 5.0).field("kind", std::string("run")).end_object();
  EXPECT_EQ(inner.str(), "{\n      \"width_cm\": 5,\n      \"kind\": \"run\"\n    }");
}

TEST(Json, BooleansAndANumberSeriesOnOneLine) {
  JsonWriter w;
  w.begin_object().field("met", true).field("stand", false).field("depth_mm", std::vector<double>{1.5, 2, 1e300 * 1e10});
  w.field("empty", std::vector<double>{}).field("law", "eepa").end_object();
  // JSON's literals (RFC 8259 sec. 3); a non-finite member is null as in json_number.
  EXPECT_EQ(w.str(),
            "{\n  \"met\": true,\n  \"stand\": false,\n  \"depth_mm\": [1.5, 2, null],\n  \"empty\": [],\n"
            "  \"law\": \"eepa\"\n}");
}

}  // namespace
}  // namespace draftlab
