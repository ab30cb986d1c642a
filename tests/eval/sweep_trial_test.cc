// The sweep's trial and shard runner (eval/sweep_trial.h) with frames from a fake factory: the
// rows' JSON against the keys `sweep merge` reads, the shard partition, and a trial on blank
// frames (nothing located, a row per setting, no crash).
#include "eval/sweep_trial.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "eval/sweep_results.h"
#include "renderer/memory_frame_source.h"
#include "renderer/scene.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

SweepRow SampleRow() {
  SweepRow row;
  row.trial = 3;
  row.trials_total = 4;
  row.cell = 1;
  row.repeat = 1;
  row.params = {{"sensor.noise_sigma", "6"}, {"trajectory.altitude_m", "1.3"}};
  row.seed = 18446744073709551557ull;  // beyond int64: the seed is unsigned
  row.method = "paper";
  row.keypoints = KeypointSet::kQuad;
  row.pnp = PnpMethod::kEpnp;
  row.frames = 12;
  row.frames_with_pose = 11;
  row.codes = 5;
  row.located = 4;
  row.with_covariance = 3;
  row.inside_95 = 2;
  row.code_views = 40;
  row.decoded_views = 37;
  row.mean_m = 0.0125;
  row.sd_m = 0.003;
  row.median_m = 0.011;
  row.max_m = 0.02;
  return row;
}

TEST(SweepRowJsonTest, ExactKeysInOrder) {
  const Json json = SweepRowJson(SampleRow());
  EXPECT_EQ(Keys(json), (std::vector<std::string>{
                            "trial",   "trials_total",    "cell",      "repeat",     "params",           "seed",
                            "method",  "keypoints",       "pnp",       "frames",     "frames_with_pose", "codes",
                            "located", "with_covariance", "inside_95", "code_views", "decoded_views",    "mean_m",
                            "sd_m",    "median_m",        "max_m"}));
  EXPECT_EQ(Keys(json["params"]), (std::vector<std::string>{"sensor.noise_sigma", "trajectory.altitude_m"}));
}

TEST(SweepRowJsonTest, Values) {
  const SweepRow row = SampleRow();
  const Json json = SweepRowJson(row);
  EXPECT_EQ(json["trial"], 3);
  EXPECT_EQ(json["trials_total"], 4);
  EXPECT_EQ(json["cell"], 1);
  EXPECT_EQ(json["repeat"], 1);
  EXPECT_EQ(json["params"]["sensor.noise_sigma"], "6");
  EXPECT_EQ(json["seed"].get<uint64_t>(), row.seed);
  EXPECT_EQ(json["method"], "paper");
  EXPECT_EQ(json["keypoints"], "quad");
  EXPECT_EQ(json["pnp"], "epnp");
  EXPECT_EQ(json["frames"], 12);
  EXPECT_EQ(json["frames_with_pose"], 11);
  EXPECT_EQ(json["codes"], 5);
  EXPECT_EQ(json["located"], 4);
  EXPECT_EQ(json["with_covariance"], 3);
  EXPECT_EQ(json["inside_95"], 2);
  EXPECT_EQ(json["mean_m"].get<double>(), 0.0125);
  EXPECT_EQ(json["sd_m"].get<double>(), 0.003);
  EXPECT_EQ(json["median_m"].get<double>(), 0.011);
  EXPECT_EQ(json["max_m"].get<double>(), 0.02);
}

// Rows for every trial of a 4-trial sweep, through the shard line format, merge; the summary
// carries what the rows said.
TEST(SweepRowJsonTest, RowsRoundTripThroughMergeSweepRows) {
  std::vector<Json> rows;
  for (int t = 0; t < 4; ++t) {
    for (const PnpMethod pnp : {PnpMethod::kEpnp, PnpMethod::kIppe}) {
      SweepRow row = SampleRow();
      row.trial = t;
      row.cell = t / 2;
      row.repeat = t % 2;
      row.params = {{"sensor.noise_sigma", t / 2 ? "6" : "1"}};
      row.seed = 1000 + t;
      row.pnp = pnp;
      row.located = 2 + t % 2;
      row.mean_m = 0.01 * (t + 1) * (pnp == PnpMethod::kEpnp ? 2 : 1);
      row.world = World{.scene = "yard", .scene_file = "scenes/yard.yaml", .seed = row.seed, .frames = 12};
      rows.push_back(Json::parse(SweepRowJson(row).dump()));
    }
  }
  const MergedSweep merged = MergeSweepRows(rows);
  ASSERT_EQ(merged.rows.size(), 8u);
  SweepRow first = SampleRow();  // trial 0 with epnp sorts first
  first.trial = 0;
  first.cell = 0;
  first.repeat = 0;
  first.params = {{"sensor.noise_sigma", "1"}};
  first.seed = 1000;
  first.located = 2;
  first.mean_m = 0.02;
  first.world = World{.scene = "yard", .scene_file = "scenes/yard.yaml", .seed = 1000, .frames = 12};
  EXPECT_EQ(merged.rows[0], SweepRowJson(first));
  const Json& cells = merged.summary.at("cells");
  ASSERT_EQ(cells.size(), 4u);  // 2 cells x 2 solvers
  for (const Json& cell : cells) {
    const int c = cell.at("cell").get<int>();
    const double scale = cell.at("pnp") == "epnp" ? 2 : 1;
    EXPECT_EQ(cell.at("method"), "paper");
    EXPECT_EQ(cell.at("keypoints"), "quad");
    EXPECT_EQ(cell.at("trials"), 2);
    EXPECT_EQ(cell.at("params").at("sensor.noise_sigma"), c ? "6" : "1");
    EXPECT_DOUBLE_EQ(cell.at("located_fraction").get<double>(), 5.0 / 10.0);
    EXPECT_NEAR(cell.at("mean_of_mean_error_m").get<double>(), 0.01 * scale * (2 * c + 1.5), 1e-15);
    EXPECT_EQ(cell.at("with_covariance"), 6);
    EXPECT_EQ(cell.at("inside_95"), 4);
    EXPECT_DOUBLE_EQ(cell.at("coverage_95").get<double>(), 4.0 / 6.0);
    // The cell's world: its two trials' seeds on one line.
    ASSERT_EQ(cell.at("world").size(), 1u);
    EXPECT_EQ(cell.at("world")[0], std::string("yard (scenes/yard.yaml), 12 frames, seeds ") +
                                       (c ? "1002, 1003" : "1000, 1001") +
                                       ": no field source on (the paper's world: "
                                       "global shutter, exact calibration, lossless frames, flat codes at their "
                                       "surveyed places)");
  }
  EXPECT_EQ(SweepWorldLines(merged.summary).rfind("world of cell 0: yard", 0), 0u);
}

// Each key `sweep merge` needs is one SweepRowJson writes: without it, the merge refuses the row by
// that key's name.
TEST(SweepRowJsonTest, EveryKeyTheMergeNeedsIsWritten) {
  const Json row = SweepRowJson([] {
    SweepRow r = SampleRow();
    r.trial = 0;
    r.trials_total = 1;
    return r;
  }());
  ASSERT_NO_THROW(MergeSweepRows({row}));
  for (const char* key :
       {"trial", "trials_total", "cell", "codes", "located", "keypoints", "pnp", "params", "mean_m"}) {
    ASSERT_TRUE(row.contains(key)) << key;
    Json without = row;
    without.erase(key);
    try {
      MergeSweepRows({without});
      ADD_FAILURE() << "the merge took a row without " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + key + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(ShardFileNameTest, NamesTheShard) {
  EXPECT_EQ(ShardFileName(1, 1), "shard-1-of-1.jsonl");
  EXPECT_EQ(ShardFileName(3, 12), "shard-3-of-12.jsonl");
  EXPECT_NE(ShardFileName(1, 12), ShardFileName(11, 2));
}

class SweepTrialTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_sweep_trial_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  SweepConfig Config(const std::string& body) {
    const fs::path path = root_ / "sweep.yaml";
    std::ofstream(path) << "scene: " << YARDSTICK_SOURCE_DIR << "/scenes/test_estimate.yaml\n" << body;
    return LoadSweepConfig(path);
  }
  fs::path root_;
};

// Blank frames of the scene's camera: the front half finds nothing, so nothing is located.
struct BlankFrames {
  int frames = 3;
  std::vector<std::string>* scene_names = nullptr;
  std::unique_ptr<FrameSource> operator()(const Scene& scene) const {
    if (scene_names) scene_names->push_back(scene.name);
    std::vector<Frame> list;
    for (int i = 0; i < frames; ++i) {
      Frame frame;
      frame.index = i;
      frame.timestamp_s = i / 30.0;
      frame.image = cv::Mat(scene.camera.height, scene.camera.width, CV_8UC3, cv::Scalar(90, 90, 90));
      list.push_back(frame);
    }
    return std::make_unique<MemoryFrameSource>(scene.camera, std::move(list), "memory");
  }
};

TEST_F(SweepTrialTest, ShardTrialsPartitionTheTrials) {
  const SweepConfig config = Config("trials_per_cell: 3\ngrid:\n  sensor.noise_sigma: [1, 4, 9]\n");
  ASSERT_EQ(config.trials(), 9);
  for (const int n : {1, 2, 3, 4, 9, 12}) {
    std::vector<int> count(config.trials(), 0);
    for (int k = 1; k <= n; ++k) {
      const std::vector<int> mine = ShardTrials(config, k, n);
      EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end())) << k << "/" << n;
      for (const int t : mine) {
        ASSERT_GE(t, 0);
        ASSERT_LT(t, config.trials());
        EXPECT_EQ(t % n, k - 1) << k << "/" << n;
        ++count[t];
      }
    }
    for (int t = 0; t < config.trials(); ++t) EXPECT_EQ(count[t], 1) << "trial " << t << " with n = " << n;
  }
  EXPECT_EQ(ShardTrials(config, 2, 4), (std::vector<int>{1, 5}));
  EXPECT_TRUE(ShardTrials(config, 11, 12).empty());
}

TEST_F(SweepTrialTest, ARowPerSettingOnBlankFrames) {
  const SweepConfig config = Config(
      "scene_overrides:\n  frames: 3\ngrid:\n  sensor.noise_sigma: [1, 6]\n"
      "estimator:\n  keypoints: [datazone, quad]\n  pnp: [epnp, ippe]\n  methods: [paper, best]\n");
  const TrialSpec trial = MakeTrial(config, 1);
  std::vector<std::string> scene_names;
  const std::vector<SweepRow> rows = RunSweepTrial(config, trial, BlankFrames{3, &scene_names}, /*jobs=*/2);
  ASSERT_EQ(scene_names.size(), 1u);  // one render of the trial's scene
  const Scene scene = ParseSceneYaml(TrialSceneYaml(config, trial), config.scene, trial.seed);
  EXPECT_EQ(scene_names[0], scene.name);
  const int inventory =
      static_cast<int>(std::count_if(scene.markers.begin(), scene.markers.end(),
                                     [](const MarkerSpec& m) { return m.kind == MarkerKind::kInventory; }));
  ASSERT_GT(inventory, 0);
  // paper: 2 keypoint sets x 2 solvers, in that order; then best once.
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::pair<KeypointSet, PnpMethod>> paper = {{KeypointSet::kDataZone, PnpMethod::kEpnp},
                                                                {KeypointSet::kDataZone, PnpMethod::kIppe},
                                                                {KeypointSet::kQuad, PnpMethod::kEpnp},
                                                                {KeypointSet::kQuad, PnpMethod::kIppe}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].method, "paper");
    EXPECT_EQ(rows[i].keypoints, paper[i].first) << i;
    EXPECT_EQ(rows[i].pnp, paper[i].second) << i;
  }
  EXPECT_EQ(rows[4].method, "best");
  for (const SweepRow& row : rows) {
    EXPECT_EQ(row.trial, 1);
    EXPECT_EQ(row.trials_total, 2);
    EXPECT_EQ(row.cell, trial.cell);
    EXPECT_EQ(row.repeat, trial.repeat);
    EXPECT_EQ(row.params, trial.assignment);
    EXPECT_EQ(row.seed, trial.seed);
    EXPECT_EQ(row.frames, 3);
    EXPECT_EQ(row.frames_with_pose, 0);
    EXPECT_EQ(row.codes, inventory);
    EXPECT_EQ(row.located, 0);
    EXPECT_EQ(row.with_covariance, 0);
    EXPECT_EQ(row.inside_95, 0);
    EXPECT_GT(row.code_views, 0);  // the scene's codes were in view, and none decoded
    EXPECT_EQ(row.decoded_views, 0);
    ASSERT_TRUE(row.world.has_value());  // the trial's world, as a run folder's manifest names it
    EXPECT_EQ(row.world->scene, scene.name);
    EXPECT_EQ(row.world->seed, trial.seed);
    EXPECT_EQ(row.world->frames, 3);
  }
}

CodeDetection CodeWithPayload(const std::string& payload) {
  CodeDetection code;
  code.payload = payload;
  return code;
}

// The decode rate's counts: views of whole, facing codes, and those whose payload a frame's
// detections hold (an unknown payload counts for nothing).
TEST_F(SweepTrialTest, DecodedViewsCountThePayloadsOfCodesInView) {
  const SweepConfig config = Config("scene_overrides:\n  frames: 3\ngrid:\n  sensor.noise_sigma: 1\n");
  const Scene scene = ParseSceneYaml(TrialSceneYaml(config, MakeTrial(config, 0)), config.scene, 1);
  std::vector<FrameDetections> frames(3);
  for (int i = 0; i < 3; ++i) frames[i].timestamp_s = i / scene.fps;
  const auto [views, none] = CountDecodedViews(scene, frames);
  EXPECT_GE(views, 3);  // the ground code at least, in each frame
  EXPECT_EQ(none, 0);
  for (FrameDetections& frame : frames) {
    for (const MarkerSpec& m : scene.markers) frame.codes.push_back(CodeWithPayload(m.payload));
  }
  EXPECT_EQ(CountDecodedViews(scene, frames), std::make_pair(views, views));
  frames[1].codes.clear();
  frames[1].codes.push_back(CodeWithPayload("YS1:I:NOT-IN-THE-SCENE"));
  const auto [views_again, decoded] = CountDecodedViews(scene, frames);
  EXPECT_EQ(views_again, views);
  EXPECT_LT(decoded, views);
  EXPECT_GT(decoded, 0);
}

TEST_F(SweepTrialTest, OnlyTheClassicalSegmenter) {
  const SweepConfig config = Config("grid:\n  sensor.noise_sigma: 1\nestimator:\n  segmenter: oracle\n");
  try {
    RunSweepTrial(config, MakeTrial(config, 0), BlankFrames{}, 1);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("classical"), std::string::npos) << e.what();
  }
}

// A shard runs its trials in index order and writes a row per line, each the row's JSON.
TEST_F(SweepTrialTest, RunSweepShardWritesItsTrialsRows) {
  const SweepConfig config = Config(
      "trials_per_cell: 2\nscene_overrides:\n  frames: 2\ngrid:\n  sensor.noise_sigma: [1, 6]\n"
      "estimator:\n  pnp: [epnp, ippe]\n");
  ASSERT_EQ(config.trials(), 4);
  const SweepShard shard = RunSweepShard(config, 2, 3, BlankFrames{2}, 1, /*quiet=*/true);
  EXPECT_EQ(shard.trials, (std::vector<int>{1}));
  EXPECT_GE(shard.seconds, 0.0);
  const SweepShard first = RunSweepShard(config, 1, 3, BlankFrames{2}, 1, /*quiet=*/true);
  EXPECT_EQ(first.trials, (std::vector<int>{0, 3}));
  std::vector<Json> lines;
  for (size_t start = 0; start < first.lines.size();) {
    const size_t end = first.lines.find('\n', start);
    ASSERT_NE(end, std::string::npos);
    lines.push_back(Json::parse(first.lines.substr(start, end - start)));
    start = end + 1;
  }
  ASSERT_EQ(lines.size(), 4u);  // 2 trials x 2 solvers
  std::vector<Json> expected;
  for (const int t : {0, 3}) {
    for (const SweepRow& row : RunSweepTrial(config, MakeTrial(config, t), BlankFrames{2}, 1)) {
      expected.push_back(SweepRowJson(row));
    }
  }
  EXPECT_EQ(lines, expected);
}

}  // namespace
}  // namespace yardstick
