// `sweep merge`'s input and table (eval/sweep_results.h): ReadShardRows over the shard files,
// naming the file and line of a bad one, and SweepSummaryTable's rows.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "eval/sweep_results.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

Json Row(int trial, int trials, const Json& params, const std::string& pnp, int located, double mean,
         int with_covariance = -1) {
  Json row = {{"trial", trial},      {"trials_total", trials},  {"cell", trial / 2},
              {"repeat", trial % 2}, {"params", params},        {"seed", 50 + trial},
              {"method", "paper"},   {"keypoints", "datazone"}, {"pnp", pnp},
              {"frames", 4},         {"frames_with_pose", 4},   {"codes", 4},
              {"located", located}};
  if (with_covariance >= 0) {
    row["with_covariance"] = with_covariance;
    row["inside_95"] = with_covariance / 2;
  }
  row.update(Json{{"mean_m", mean}, {"sd_m", 0.0}, {"median_m", mean}, {"max_m", mean}});
  return row;
}

class ShardRowsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_shard_rows_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "shards");
  }
  void TearDown() override { fs::remove_all(root_); }
  void WriteShard(const std::string& name, const std::string& text) {
    std::ofstream(root_ / "shards" / name, std::ios::binary) << text;
  }
  fs::path root_;
};

std::vector<std::string> Sorted(const std::vector<Json>& rows) {
  std::vector<std::string> dumps;
  for (const Json& row : rows) dumps.push_back(row.dump());
  std::sort(dumps.begin(), dumps.end());
  return dumps;
}

TEST_F(ShardRowsTest, ReadsTheRowsOfEveryShardFile) {
  const Json params = {{"sensor.noise_sigma", "1"}};
  const std::vector<Json> rows = {Row(0, 3, params, "ippe", 2, 0.01), Row(2, 3, params, "ippe", 3, 0.02),
                                  Row(1, 3, params, "ippe", 1, 0.03)};
  WriteShard("shard-1-of-2.jsonl", rows[0].dump() + "\n\n" + rows[1].dump() + "\n");  // a blank line is skipped
  WriteShard("shard-2-of-2.jsonl", rows[2].dump());                                   // no final newline
  WriteShard("notes.txt", "not a row\n");                                             // not a shard: ignored
  const std::vector<Json> read = ReadShardRows(root_);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(Sorted(read), Sorted(rows));
  EXPECT_EQ(MergeSweepRows(read).rows.size(), 3u);
}

TEST_F(ShardRowsTest, AnEmptyShardsFolderHasNoRows) { EXPECT_TRUE(ReadShardRows(root_).empty()); }

TEST_F(ShardRowsTest, AMalformedLineNamesTheFileAndLine) {
  const Json params = {{"sensor.noise_sigma", "1"}};
  WriteShard("shard-1-of-1.jsonl", Row(0, 2, params, "ippe", 1, 0.01).dump() + "\n\n{\"trial\": 1, \n");
  try {
    ReadShardRows(root_);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find((root_ / "shards" / "shard-1-of-1.jsonl").string()), std::string::npos) << message;
    EXPECT_NE(message.find("line 3"), std::string::npos) << message;  // blank lines count
  }
}

// A last line cut short without its newline is a killed shard's torn write: skipped, so merge
// reports its trial missing instead of failing on the half row.
TEST_F(ShardRowsTest, ATornLastLineIsSkipped) {
  const Json params = {{"sensor.noise_sigma", "1"}};
  WriteShard("shard-1-of-1.jsonl", Row(0, 2, params, "ippe", 1, 0.01).dump() + "\n{\"trial\": 1, \"tri");
  const std::vector<Json> read = ReadShardRows(root_);
  ASSERT_EQ(read.size(), 1u);
  try {
    MergeSweepRows(read);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of 2 trials are missing: 1 "), std::string::npos) << e.what();
  }
}

TEST_F(ShardRowsTest, NoShardsFolderIsAnInputError) {
  fs::remove_all(root_ / "shards");
  try {
    ReadShardRows(root_);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((root_ / "shards").string()), std::string::npos) << e.what();
  }
  std::ofstream(root_ / "shards") << "a file, not a folder";
  EXPECT_THROW(ReadShardRows(root_), InputError);
  EXPECT_THROW(ReadShardRows(root_ / "missing"), InputError);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  for (size_t start = 0; start < text.size();) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      ADD_FAILURE() << "the table ends in a newline";
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

TEST(SweepSummaryTableTest, ARowPerCellWithLongParamsWhole) {
  const std::string long_value(70, '7');
  const Json small = {{"sensor.noise_sigma", "1"}, {"trajectory.altitude_m", long_value}};
  const Json large = {{"sensor.noise_sigma", "8"}, {"trajectory.altitude_m", long_value}};
  std::vector<Json> rows;
  for (const std::string pnp : {"epnp", "ippe"}) {
    rows.push_back(Row(0, 4, small, pnp, 2, 0.010, pnp == "ippe" ? 4 : -1));
    rows.push_back(Row(1, 4, small, pnp, 4, 0.020, pnp == "ippe" ? 4 : -1));
    rows.push_back(Row(2, 4, large, pnp, 1, 0.030, pnp == "ippe" ? 0 : -1));
    rows.push_back(Row(3, 4, large, pnp, 3, 0.050, pnp == "ippe" ? 0 : -1));
  }
  const MergedSweep merged = MergeSweepRows(rows);
  const Json& cells = merged.summary.at("cells");
  ASSERT_EQ(cells.size(), 4u);
  const std::vector<std::string> lines = Lines(SweepSummaryTable(merged.summary));
  ASSERT_EQ(lines.size(), 2 + cells.size());  // heading, a row per cell, the world
  EXPECT_EQ(lines[0].rfind("cell", 0), 0u);
  // These rows carry no world (shards from before rows recorded one): the table says so.
  EXPECT_EQ(lines.back(), "world: 2 trial(s): world not recorded (shards written before rows carried one)");
  for (const char* heading : {"params", "method", "keypoints", "pnp", "trials", "located", "mean (m)", "95% CI (m)"}) {
    EXPECT_NE(lines[0].find(heading), std::string::npos) << heading;
  }
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string& line = lines[1 + i];
    const Json& cell = cells[i];
    EXPECT_EQ(line.rfind(std::to_string(cell.at("cell").get<int>()) + " ", 0), 0u) << line;
    // The params' JSON whole, past the column's 40 characters.
    EXPECT_NE(line.find(cell.at("params").dump()), std::string::npos) << line;
    EXPECT_NE(line.find(" " + cell.at("pnp").get<std::string>() + " "), std::string::npos) << line;
    EXPECT_NE(line.find(" paper "), std::string::npos) << line;
    EXPECT_NE(line.find(" datazone "), std::string::npos) << line;
  }
  // Cell 0 epnp: 6 of 8 codes located, mean of means 0.015, no coverage counted.
  const std::string& epnp0 = lines[1];
  ASSERT_EQ(cells[0].at("pnp"), "epnp");
  EXPECT_NE(epnp0.find("75.0%"), std::string::npos) << epnp0;
  EXPECT_NE(epnp0.find("0.0150"), std::string::npos) << epnp0;
  EXPECT_EQ(epnp0.substr(epnp0.size() - 2), " -") << epnp0;
  // Cell 0 ippe: 4 of 8 covariance codes inside: 50%.
  ASSERT_EQ(cells[1].at("pnp"), "ippe");
  EXPECT_EQ(lines[2].substr(lines[2].size() - 4), " 50%") << lines[2];
  // Cell 1 ippe: no covariance at all, coverage null: "-".
  ASSERT_EQ(cells[3].at("pnp"), "ippe");
  EXPECT_TRUE(cells[3].at("coverage_95").is_null());
  EXPECT_EQ(lines[4].substr(lines[4].size() - 2), " -") << lines[4];
}

}  // namespace
}  // namespace yardstick
