// ScoreReportJson and ScoreTable (eval/score.h): what `eval score` writes and prints.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/json_io.h"
#include "eval/score.h"
#include "tests/eval/truth_marker.h"

namespace yardstick {
namespace {

using testing::Marker;

EstimatedPosition At(const std::string& payload, const std::string& status, const Eigen::Vector3d& p) {
  EstimatedPosition e;
  e.payload = payload;
  e.status = status;
  e.position = p;
  return e;
}

// Three inventory codes: one located 0.3 m off, one unlocated, one missing; and a stray payload.
ScoreReport Report() {
  const std::vector<TruthMarker> truth = {
      Marker("G0", true, "YS1:G:0:+0:+0:+0:0:200", {0, 0, 0}), Marker("I0", false, "YS1:I:A", {1, 2, 0.5}),
      Marker("I1", false, "YS1:I:B", {3, 0, 1}), Marker("I2", false, "YS1:I:C", {0, 4, 1})};
  return ScoreEstimate(truth, {At("YS1:I:A", "ok", {1, 2, 0.8}), At("YS1:I:B", "no_cluster", {9, 9, 9}),
                               At("YS1:I:Z", "ok", {0, 0, 0})});
}

std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

TEST(ScoreReportJsonTest, KeysInOrder) {
  const Json json = ScoreReportJson(Report());
  EXPECT_EQ(Keys(json),
            (std::vector<std::string>{"located", "codes", "error_m", "unknown_payloads", "per_code", "world"}));
  EXPECT_EQ(Keys(json["error_m"]), (std::vector<std::string>{"mean", "sd", "median", "p90", "max"}));
  ASSERT_EQ(json["per_code"].size(), 3u);
  for (const Json& code : json["per_code"]) {
    EXPECT_EQ(Keys(code), (std::vector<std::string>{"marker", "payload", "status", "error_m"}));
  }
}

TEST(ScoreReportJsonTest, ValuesFromTheReport) {
  const ScoreReport report = Report();
  const Json json = ScoreReportJson(report);
  EXPECT_EQ(json["located"], 1);
  EXPECT_EQ(json["codes"], 3);
  EXPECT_EQ(json["unknown_payloads"], 1);
  EXPECT_EQ(json["error_m"]["mean"].get<double>(), report.errors.mean);
  EXPECT_NEAR(json["error_m"]["mean"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(json["error_m"]["max"].get<double>(), report.errors.max);
  const Json& codes = json["per_code"];
  EXPECT_EQ(codes[0]["marker"], "I0");
  EXPECT_EQ(codes[0]["payload"], "YS1:I:A");
  EXPECT_EQ(codes[0]["status"], "ok");
  EXPECT_EQ(codes[0]["error_m"].get<double>(), *report.codes[0].error_m);
  EXPECT_EQ(codes[1]["status"], "no_cluster");
  EXPECT_TRUE(codes[1]["error_m"].is_null());  // unlocated: null, not 0
  EXPECT_EQ(codes[2]["marker"], "I2");
  EXPECT_EQ(codes[2]["status"], "not_seen");
  EXPECT_TRUE(codes[2]["error_m"].is_null());
}

TEST(ScoreTableTest, ALinePerCodeThenTheStatistics) {
  const std::string table = ScoreTable(Report());
  std::vector<std::string> lines;
  for (size_t start = 0; start < table.size();) {
    const size_t end = table.find('\n', start);
    ASSERT_NE(end, std::string::npos) << "the table ends in a newline";
    lines.push_back(table.substr(start, end - start));
    start = end + 1;
  }
  ASSERT_EQ(lines.size(), 7u);  // header, 3 codes, statistics, unknown payloads, world
  EXPECT_EQ(lines[0].rfind("marker", 0), 0u);
  EXPECT_NE(lines[0].find("error (m)"), std::string::npos);
  EXPECT_EQ(lines[1].rfind("I0 ", 0), 0u);
  EXPECT_NE(lines[1].find("YS1:I:A"), std::string::npos);
  EXPECT_NE(lines[1].find(" 0.3000"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("no_cluster"), std::string::npos);
  EXPECT_EQ(lines[2].substr(lines[2].size() - 2), " -");
  EXPECT_NE(lines[3].find("not_seen"), std::string::npos);
  EXPECT_EQ(lines[4].rfind("located 1 of 3 inventory codes: error mean 0.3000 m", 0), 0u) << lines[4];
  EXPECT_EQ(lines[5], "1 estimated payloads match no marker of the run");
  EXPECT_EQ(lines[6].rfind("world: not recorded", 0), 0u) << lines[6];
}

TEST(ScoreTableTest, NamesTheRunsWorld) {
  ScoreReport report = Report();
  report.world = World{.scene = "paper_field", .scene_file = "scenes/paper_field.yaml", .seed = 4, .frames = 300};
  report.world->field_sources = {{"rolling_shutter", "readout 27 ms"}};
  EXPECT_NE(ScoreTable(report).find("\nworld: paper_field (scenes/paper_field.yaml), 300 frames, seed 4: "
                                    "rolling_shutter (readout 27 ms)\n"),
            std::string::npos)
      << ScoreTable(report);
  EXPECT_EQ(ScoreReportJson(report)["world"]["seed"], 4);
  EXPECT_TRUE(ScoreReportJson(Report())["world"].is_null());
}

TEST(ScoreTableTest, NothingLocatedHasNoErrorNotAPerfectOne) {
  const ScoreReport report = ScoreEstimate({Marker("I0", false, "YS1:I:A", {1, 0, 0})}, {});
  EXPECT_NE(ScoreTable(report).find("located 0 of 1 inventory codes: no error to report"), std::string::npos)
      << ScoreTable(report);
  EXPECT_EQ(ScoreTable(report).find("error mean"), std::string::npos);
  EXPECT_TRUE(ScoreReportJson(report)["error_m"].is_null());
}

TEST(ScoreTableTest, NoUnknownPayloadLineWhenThereAreNone) {
  const ScoreReport report =
      ScoreEstimate({Marker("I0", false, "YS1:I:A", {1, 0, 0})}, {At("YS1:I:A", "ok", {1, 0, 0})});
  const std::string table = ScoreTable(report);
  EXPECT_EQ(table.find("match no marker"), std::string::npos) << table;
  EXPECT_NE(table.find("located 1 of 1 inventory codes: error mean 0.0000 m"), std::string::npos) << table;
}

TEST(ScoreTableTest, LongPayloadsAreNotTruncated) {
  const std::string item(120, 'Q');
  const ScoreReport report = ScoreEstimate({Marker("I0", false, "YS1:I:" + item, {1, 0, 0})}, {});
  EXPECT_NE(ScoreTable(report).find("YS1:I:" + item + " "), std::string::npos);
}

}  // namespace
}  // namespace yardstick
