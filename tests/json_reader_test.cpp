// The JSON reader of the study's report (src/io/json_reader.h) on hand-written documents.

#include "src/io/json_reader.h"

#include <cmath>

#include <gtest/gtest.h>

#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

TEST(JsonReader, ReadsNestedObjectsNumbersNullsAndStrings) {
  const JsonValue v = ParseJson(
      R"({"split": "dense", "abs_rel": 0.25, "d1_all": null, "n": -3e2,
          "confidence": {"abs_rel": {"ause": 0.0625}, "steps": [1, 2.5, true]},
          "path": "a\"b\\c\/d\u0041"})",
      "doc");
  EXPECT_EQ(v.Find("split")->text, "dense");
  EXPECT_DOUBLE_EQ(v.NumberAt("abs_rel"), 0.25);
  EXPECT_DOUBLE_EQ(v.NumberAt("n"), -300.0);
  EXPECT_DOUBLE_EQ(v.NumberAt("confidence.abs_rel.ause"), 0.0625);
  EXPECT_TRUE(std::isnan(v.NumberAt("d1_all")));   // null: a non-finite number
  EXPECT_TRUE(std::isnan(v.NumberAt("missing")));
  EXPECT_TRUE(std::isnan(v.NumberAt("split.deeper")));
  const JsonValue* steps = v.Find("confidence.steps");
  ASSERT_NE(steps, nullptr);
  ASSERT_EQ(steps->items.size(), 3u);
  EXPECT_DOUBLE_EQ(steps->items[1].number, 2.5);
  EXPECT_TRUE(steps->items[2].boolean);
  EXPECT_EQ(v.Find("path")->text, "a\"b\\c/dA");
}

TEST(JsonReader, MalformedTextNamesTheDocument) {
  for (const char* bad : {"{\"a\": }", "{\"a\" 1}", "[1, 2", "{\"a\": 1} x", "\"open", "nul"}) {
    try {
      ParseJson(bad, "metrics.json");
      FAIL() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("metrics.json"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadJsonFile("/nonexistent/metrics.json"), InputError);
}

}  // namespace
}  // namespace zdepth
