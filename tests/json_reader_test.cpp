// The JSON reader of the programs that read result files back (src/io/json_reader.h) on
// hand-written documents, and the one writer of the disparity metrics
// (src/eval/disparity_metrics_json.h) read back through it.

#include "src/io/json_reader.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/eval/disparity_metrics.h"
#include "src/eval/disparity_metrics_json.h"
#include "src/io/json_writer.h"
#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

TEST(JsonReader, ReadsNestedObjectsNumbersNullsAndStrings) {
  const JsonDocument v = ParseJson(
      R"({"split": "dense", "abs_rel": 0.25, "d1_all": null, "n": -3e2, "images": 50,
          "confidence": {"abs_rel": {"ause": 0.0625}, "steps": [1, 2.5, true]},
          "path": "a\"b\\c\/d\u0041"})",
      "doc");
  EXPECT_TRUE(v.is_object());
  EXPECT_EQ(v.name(), "doc");
  ASSERT_NE(v.Find("split"), nullptr);
  EXPECT_EQ(v.Find("split")->get<std::string>(), "dense");
  EXPECT_DOUBLE_EQ(v.NumberAt("abs_rel"), 0.25);
  EXPECT_DOUBLE_EQ(v.NumberAt("n"), -300.0);
  EXPECT_DOUBLE_EQ(v.NumberAt("images"), 50.0);  // an integer is a number too
  EXPECT_DOUBLE_EQ(v.NumberAt("confidence.abs_rel.ause"), 0.0625);
  EXPECT_TRUE(std::isnan(v.NumberAt("d1_all")));   // null: a non-finite number
  EXPECT_TRUE(std::isnan(v.NumberAt("missing")));
  EXPECT_TRUE(std::isnan(v.NumberAt("split.deeper")));
  EXPECT_TRUE(std::isnan(v.NumberAt("split")));    // a string is not a number
  const nlohmann::json* steps = v.Find("confidence.steps");
  ASSERT_NE(steps, nullptr);
  ASSERT_EQ(steps->size(), 3u);
  EXPECT_DOUBLE_EQ(steps->at(1).get<double>(), 2.5);
  EXPECT_TRUE(steps->at(2).get<bool>());
  ASSERT_NE(v.Find("path"), nullptr);
  EXPECT_EQ(v.Find("path")->get<std::string>(), "a\"b\\c/dA");
  // An absent document (a run not evaluated yet) has no object and no numbers.
  const JsonDocument none;
  EXPECT_FALSE(none.is_object());
  EXPECT_TRUE(std::isnan(none.NumberAt("abs_rel")));
}

TEST(JsonReader, MalformedTextNamesTheDocument) {
  for (const char* bad : {"{\"a\": }", "{\"a\" 1}", "[1, 2", "{\"a\": 1} x", "\"open", "nul", "", "{\"a\": nan}"}) {
    try {
      ParseJson(bad, "metrics.json");
      FAIL() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'metrics.json': malformed JSON"), std::string::npos) << e.what();
    }
  }
  try {
    ReadJsonFile("/nonexistent/metrics.json");
    FAIL() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read '/nonexistent/metrics.json'"), std::string::npos) << e.what();
  }
}

TEST(JsonReader, RequiredValuesNameTheFileAndTheKey) {
  const JsonDocument v = ParseJson(R"({"net": "tiny", "one": {"step_s": "slow", "n": 2}})", "measured.json");
  EXPECT_EQ(v.RequireString("net"), "tiny");
  EXPECT_DOUBLE_EQ(v.RequireNumber("one.n"), 2.0);
  for (const char* path : {"one.step_s", "one.missing", "net.deeper", "one"}) {
    try {
      v.RequireNumber(path);
      FAIL() << "no error for " << path;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'measured.json'"), std::string::npos) << what;
      EXPECT_NE(what.find("'" + std::string(path) + "'"), std::string::npos) << what;
    }
  }
  EXPECT_THROW(v.RequireString("one.n"), InputError);
  EXPECT_THROW(v.RequireString("cpu"), InputError);
}

// The keys of the disparity metrics, written out here independently of the writer.
const std::vector<std::string> kDisparityMetricKeys = {"bad0.5", "bad1",    "bad2",   "bad4",
                                                       "avgerr", "rms",     "a90",    "density",
                                                       "pixels", "pixels_with_value"};

TEST(DisparityMetricsJson, WrittenMetricsReadBackWithTheSameKeysAndValues) {
  DisparityMetrics m;
  m.bad05 = 41.2345678901;
  m.bad1 = 22.7235;
  m.bad2 = 9.3294;
  m.bad4 = 3.4702;
  m.avgerr = 0.81123456789;
  m.rms = 1.5093;
  m.a90 = 1.8949;
  m.density = 0.99921875;
  m.evaluated = 123456;
  m.with_value = 123359;
  DisparityEvaluation e;
  e.all = m;  // e.nonocc evaluated no pixel: written as null

  const std::string path = ::testing::TempDir() + "json_reader_test_metrics.json";
  WriteJsonFile(path, nlohmann::ordered_json(e));
  const JsonDocument doc = ReadJsonFile(path);
  std::remove(path.c_str());
  EXPECT_EQ(doc.name(), path);
  ASSERT_TRUE(doc.is_object());
  ASSERT_TRUE(doc.value().contains("all"));
  ASSERT_TRUE(doc.value().contains("nonocc"));
  EXPECT_TRUE(doc.value().at("nonocc").is_null());

  // Exactly these keys, in this order.
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(JsonText(nlohmann::ordered_json(e.all)));
  std::vector<std::string> keys;
  for (auto it = ordered.begin(); it != ordered.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, kDisparityMetricKeys);

  // The same values: doubles round-trip exactly, the counts stay integers.
  const nlohmann::json& all = doc.value().at("all");
  EXPECT_EQ(all.size(), kDisparityMetricKeys.size());
  EXPECT_EQ(all.at("bad0.5").get<double>(), m.bad05);
  EXPECT_EQ(doc.NumberAt("all.bad1"), m.bad1);
  EXPECT_EQ(doc.NumberAt("all.bad2"), m.bad2);
  EXPECT_EQ(doc.NumberAt("all.bad4"), m.bad4);
  EXPECT_EQ(doc.NumberAt("all.avgerr"), m.avgerr);
  EXPECT_EQ(doc.NumberAt("all.rms"), m.rms);
  EXPECT_EQ(doc.NumberAt("all.a90"), m.a90);
  EXPECT_EQ(doc.NumberAt("all.density"), m.density);
  ASSERT_TRUE(all.at("pixels").is_number_integer());
  ASSERT_TRUE(all.at("pixels_with_value").is_number_integer());
  EXPECT_EQ(all.at("pixels").get<std::size_t>(), m.evaluated);
  EXPECT_EQ(all.at("pixels_with_value").get<std::size_t>(), m.with_value);
}

TEST(DisparityMetricsJson, NonFiniteFiguresAreNullAndReadBackAsNaN) {
  DisparityMetrics m;  // no pixel with a value: avgerr, rms and a90 are NaN
  m.bad05 = m.bad1 = m.bad2 = m.bad4 = 100.0;
  m.avgerr = m.rms = m.a90 = std::numeric_limits<double>::quiet_NaN();
  m.evaluated = 8;
  DisparityEvaluation e;
  e.all = m;
  e.nonocc = m;
  e.nonocc.a90 = std::numeric_limits<double>::infinity();
  const std::string text = JsonText(nlohmann::ordered_json(e));
  EXPECT_NE(text.find("\"avgerr\": null"), std::string::npos) << text;
  const JsonDocument doc = ParseJson(text, "metrics.json");
  EXPECT_TRUE(std::isnan(doc.NumberAt("all.avgerr")));
  EXPECT_TRUE(std::isnan(doc.NumberAt("all.rms")));
  EXPECT_TRUE(std::isnan(doc.NumberAt("nonocc.a90")));
  EXPECT_DOUBLE_EQ(doc.NumberAt("nonocc.bad4"), 100.0);
  EXPECT_DOUBLE_EQ(doc.NumberAt("all.density"), 0.0);
}

}  // namespace
}  // namespace zdepth
