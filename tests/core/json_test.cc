// gapfill's JSON layout (WriteJson): what the CLI's reports, the mask file and the benchmark results look like.
#include "gapfill/json.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace gapfill {
namespace {

TEST(WriteJson, OneMemberPerLineAndRowArraysOneElementPerLine) {
  const Json doc = {{"file", "walk.c3d"},
                    {"markers", {"A", "B"}},
                    {"rate", 100.0},
                    {"first_frame", -3},
                    {"complete", false},
                    {"gaps", {{{"marker", "A"}, {"first", 1}}, {{"marker", "B"}, {"first", 7}}}},
                    {"notes", Json::array()}};
  EXPECT_EQ(WriteJson(doc, {"gaps"}),
            "{\n"
            "  \"file\": \"walk.c3d\",\n"
            "  \"markers\": [\"A\", \"B\"],\n"
            "  \"rate\": 100,\n"
            "  \"first_frame\": -3,\n"
            "  \"complete\": false,\n"
            "  \"gaps\": [\n"
            "    {\"marker\": \"A\", \"first\": 1},\n"
            "    {\"marker\": \"B\", \"first\": 7}\n"
            "  ],\n"
            "  \"notes\": []\n"
            "}\n");
  EXPECT_EQ(WriteJson({{"gaps", Json::array()}}, {"gaps"}), "{\n  \"gaps\": []\n}\n");
  EXPECT_EQ(WriteJson(Json::object()), "{}\n");
}

TEST(WriteJson, NumbersAreTheShortestTextThatReadsBackAndNonFiniteIsNull) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(WriteJsonLine({0.1, 1.0 / 3.0, 1e-7, 12345678.5, nan, inf, -inf}),
            "[0.1, 0.3333333333333333, 1e-07, 12345678.5, null, null, null]");
  const Json back = Json::parse(WriteJsonLine({1.0 / 3.0}));
  EXPECT_EQ(back[0].get<double>(), 1.0 / 3.0);
}

TEST(WriteJson, StringsAreEscapedAndMadeValidUtf8) {
  EXPECT_EQ(WriteJsonLine({{"label", "a\"b\\c\n\x01"}}), "{\"label\": \"a\\\"b\\\\c\\n\\u0001\"}");
  // Latin-1 bytes (an old export's label) become the characters they stand for: the output parses as UTF-8 JSON.
  const std::string written = WriteJsonLine({{"label", "T\xeate"}});
  EXPECT_EQ(written, "{\"label\": \"T\xc3\xaate\"}");
  EXPECT_EQ(Json::parse(written)["label"], "T\xc3\xaate");
}

}  // namespace
}  // namespace gapfill
