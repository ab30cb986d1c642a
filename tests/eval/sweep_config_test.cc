#include "eval/sweep_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "eval/sweep_trial.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class SweepConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_sweep_config_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path Write(const std::string& body) {
    const fs::path path = root_ / "sweep.yaml";
    std::ofstream(path) << "scene: " << YARDSTICK_SOURCE_DIR << "/scenes/test_estimate.yaml\n" << body;
    return path;
  }
  std::string ErrorOf(const std::string& body) {
    const fs::path path = Write(body);
    try {
      LoadSweepConfig(path);
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path.string() + ":", 0), 0u) << message;  // every message starts at the file
      return message;
    }
    ADD_FAILURE() << "expected an InputError for:\n" << body;
    return "";
  }
  fs::path root_;
};

TEST_F(SweepConfigTest, ReadsEveryFieldInFileOrder) {
  const SweepConfig config = LoadSweepConfig(Write(
      "name: tiny\nseed: 4\ntrials_per_cell: 2\nscene_overrides:\n  frames: 6\n  camera.fps: 4.8\n"
      "grid:\n  sensor.noise_sigma: [1, 6]\n  trajectory.altitude_m: 1.3\n"
      "estimator:\n  segmenter: oracle\n  keypoints: [datazone, quad]\n  pnp: epnp\n  methods: [best, paper, best]\n"));
  EXPECT_EQ(config.name, "tiny");
  EXPECT_EQ(config.seed, 4u);
  EXPECT_EQ(config.trials_per_cell, 2);
  ASSERT_EQ(config.scene_overrides.size(), 2u);
  EXPECT_EQ(config.scene_overrides[0], (std::pair<std::string, std::string>{"frames", "6"}));
  EXPECT_EQ(config.scene_overrides[1], (std::pair<std::string, std::string>{"camera.fps", "4.8"}));
  ASSERT_EQ(config.grid.size(), 2u);
  EXPECT_EQ(config.grid[0].path, "sensor.noise_sigma");
  EXPECT_EQ(config.grid[0].values, (std::vector<std::string>{"1", "6"}));
  EXPECT_EQ(config.grid[1].path, "trajectory.altitude_m");
  EXPECT_EQ(config.grid[1].values, std::vector<std::string>{"1.3"});
  EXPECT_EQ(config.segmenter, "oracle");
  EXPECT_EQ(config.keypoints, (std::vector<KeypointSet>{KeypointSet::kDataZone, KeypointSet::kQuad}));
  EXPECT_EQ(config.pnp, std::vector<PnpMethod>{PnpMethod::kEpnp});
  EXPECT_EQ(config.methods, (std::vector<std::string>{"best", "paper"}));  // a repeat counts once
  EXPECT_EQ(config.trials(), 4);
}

TEST_F(SweepConfigTest, DefaultsWhereTheFileIsSilent) {
  const SweepConfig config = LoadSweepConfig(Write("grid:\n  sensor.noise_sigma: 2\n"));
  EXPECT_EQ(config.name, "sweep");
  EXPECT_EQ(config.seed, 0u);
  EXPECT_EQ(config.trials_per_cell, 1);
  EXPECT_TRUE(config.scene_overrides.empty());
  EXPECT_EQ(config.segmenter, "classical");
  EXPECT_EQ(config.keypoints, std::vector<KeypointSet>{KeypointSet::kDataZone});
  EXPECT_EQ(config.pnp, std::vector<PnpMethod>{PnpMethod::kIppe});
  EXPECT_EQ(config.methods, std::vector<std::string>{"paper"});
}

TEST_F(SweepConfigTest, BadFilesNameTheLineFieldAndValue) {
  EXPECT_NE(ErrorOf("grid:\n  a: [1]\nbogus: 1\n").find(":4:1: bogus: unknown key"), std::string::npos);
  EXPECT_NE(
      ErrorOf("grid:\n  a: [1]\nestimator:\n  pnp: [ippe]\n  solver: x\n").find(":6:3: estimator.solver: unknown key"),
      std::string::npos);
  EXPECT_NE(ErrorOf("grid: {}\n").find("grid = {}: must map at least one scene parameter"), std::string::npos);
  EXPECT_NE(ErrorOf("seed: 1\n").find("grid: missing field (required in 'sweep')"), std::string::npos);
  EXPECT_NE(ErrorOf("grid:\n  a: []\n").find(":3:6: grid.a = []: expected at least one value"), std::string::npos);
  EXPECT_NE(ErrorOf("trials_per_cell: 0\ngrid:\n  a: [1]\n").find(":2:18: trials_per_cell = 0: must be at least 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("trials_per_cell: many\ngrid:\n  a: [1]\n").find("trials_per_cell = 'many': expected an integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf("grid:\n  a: [1]\nestimator:\n  pnp: [ippe, p3p]\n").find(":5:15: estimator.pnp[1] = 'p3p':"),
            std::string::npos);
  EXPECT_NE(ErrorOf("grid:\n  a: [1]\nestimator:\n  methods: fast\n")
                .find("estimator.methods = 'fast': expected paper or best"),
            std::string::npos);
  EXPECT_NE(ErrorOf("scene_overrides:\n  frames: [6, 7]\ngrid:\n  a: [1]\n")
                .find("scene_overrides.frames = (a list): expected one plain value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("grid: [1\n").find("YAML syntax error"), std::string::npos);
}

TEST_F(SweepConfigTest, AMissingSceneIsNamed) {
  const fs::path path = root_ / "noscene.yaml";
  std::ofstream(path) << "scene: no/such/scene.yaml\ngrid:\n  a: [1]\n";
  try {
    LoadSweepConfig(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1:8: scene = 'no/such/scene.yaml': does not exist"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadSweepConfig(root_ / "absent.yaml"), InputError);
}

// A grid value the scene refuses is reported at its place in the sweep file, not at a line of
// the scene text the sweep made (which no file has).
TEST_F(SweepConfigTest, AValueTheSceneRefusesIsNamedInTheSweepFile) {
  const fs::path path = Write("grid:\n  camera.fps: [30, fast]\n");
  const SweepConfig config = LoadSweepConfig(path);
  try {
    CheckSweepScene(config);
    FAIL() << "camera.fps = fast was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ":3:20: grid.camera.fps[1] = 'fast': the scene '", 0), 0u) << message;
    EXPECT_NE(message.find("camera.fps = 'fast'"), std::string::npos) << message;
  }
  // A scene that fails by itself keeps its own file and line.
  const fs::path scene = root_ / "bad_scene.yaml";
  std::ofstream(scene) << "name: x\nbogus: 1\n";
  std::ofstream(path) << "scene: " << scene.string() << "\ngrid:\n  camera.fps: [30]\n";
  try {
    CheckSweepScene(LoadSweepConfig(path));
    FAIL() << "a bad scene was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(scene.string() + ":", 0), 0u) << e.what();
  }
  // Values the scene takes pass.
  std::ofstream(path) << "scene: " << YARDSTICK_SOURCE_DIR
                      << "/scenes/test_estimate.yaml\ngrid:\n  camera.fps: [30, 15]\n";
  EXPECT_NO_THROW(CheckSweepScene(LoadSweepConfig(path)));
}

// Cases are one more axis, the first (slowest); a trial's case sets its scene values.
TEST_F(SweepConfigTest, CasesAreTheFirstAxisAndSetTheirValues) {
  const SweepConfig config = LoadSweepConfig(
      Write("cases:\n  - name: clean\n  - name: noisy\n    set: {sensor.noise_sigma: 9, camera.fps: 15}\n"
            "grid:\n  trajectory.altitude_m: [1.3, 1.9]\n"));
  ASSERT_EQ(config.cases.size(), 2u);
  ASSERT_EQ(config.grid.size(), 2u);
  EXPECT_EQ(config.grid[0].path, kSweepCaseAxis);
  EXPECT_EQ(config.grid[0].values, (std::vector<std::string>{"clean", "noisy"}));
  EXPECT_EQ(config.trials(), 4);
  const TrialSpec third = MakeTrial(config, 2);
  ASSERT_EQ(third.assignment.size(), 2u);
  EXPECT_EQ(third.assignment[0], (std::pair<std::string, std::string>{"case", "noisy"}));
  EXPECT_EQ(third.assignment[1], (std::pair<std::string, std::string>{"trajectory.altitude_m", "1.3"}));
  const std::string noisy = TrialSceneYaml(config, third);
  EXPECT_NE(noisy.find("noise_sigma: 9"), std::string::npos) << noisy;
  EXPECT_NE(noisy.find("fps: 15"), std::string::npos) << noisy;
  EXPECT_EQ(noisy.find("case"), std::string::npos) << noisy;  // not a scene field
  const std::string clean = TrialSceneYaml(config, MakeTrial(config, 0));
  EXPECT_EQ(clean.find("noise_sigma: 9"), std::string::npos) << clean;
  // Cases alone need no grid.
  EXPECT_EQ(LoadSweepConfig(Write("cases:\n  - name: a\n  - name: b\n")).trials(), 2);
}

// A number after a list names one of its items (ground_codes.0.version); one past the end, or
// a path ending at the list, is refused naming the path.
TEST_F(SweepConfigTest, AListItemIsNamedByItsIndex) {
  const SweepConfig config =
      LoadSweepConfig(Write("grid:\n  ground_codes.0.version: [2, 4]\n  objects.1.codes.0.side_m: 0.15\n"));
  const std::string scene = TrialSceneYaml(config, MakeTrial(config, 1));
  const YAML::Node root = YAML::Load(scene);
  EXPECT_EQ(root["ground_codes"][0]["version"].as<int>(), 4);
  EXPECT_EQ(root["ground_codes"][0]["side_m"].as<double>(), 0.2);  // the item keeps its other fields
  EXPECT_EQ(root["objects"][1]["codes"][0]["side_m"].as<double>(), 0.15);
  EXPECT_EQ(root["objects"][0]["codes"][0]["side_m"].as<double>(), 0.2);
  // Several paths joined by commas: one axis setting each of them.
  const SweepConfig joined =
      LoadSweepConfig(Write("grid:\n  \"ground_codes.0.ec_level, inventory.ec_level\": [M, Q]\n"));
  const YAML::Node both = YAML::Load(TrialSceneYaml(joined, MakeTrial(joined, 1)));
  EXPECT_EQ(both["ground_codes"][0]["ec_level"].as<std::string>(), "Q");
  EXPECT_EQ(both["inventory"]["ec_level"].as<std::string>(), "Q");
  for (const std::string& path : {"ground_codes.1.version", "ground_codes.x.version", "ground_codes"}) {
    const SweepConfig bad = LoadSweepConfig(Write("grid:\n  " + path + ": 4\n"));
    try {
      TrialSceneYaml(bad, MakeTrial(bad, 0));
      ADD_FAILURE() << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + path + "'"), std::string::npos) << e.what();
    }
  }
}

TEST_F(SweepConfigTest, AnErrorBudgetMakesAllOnAllOffOnlyAndWithoutCases) {
  const SweepConfig config = LoadSweepConfig(
      Write("error_budget:\n  noise: {sensor.noise_sigma: 0}\n  blur: {sensor.motion_blur_subframes: 1, "
            "sensor.exposure_s: 0}\n"));
  std::vector<std::string> names;
  for (const SweepCase& c : config.cases) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"all_on", "all_off", "only:noise", "only:blur", "without:noise",
                                             "without:blur"}));
  using Set = std::vector<std::pair<std::string, std::string>>;
  EXPECT_TRUE(config.cases[0].set.empty());
  EXPECT_EQ(config.cases[1].set,
            (Set{{"sensor.noise_sigma", "0"}, {"sensor.motion_blur_subframes", "1"}, {"sensor.exposure_s", "0"}}));
  EXPECT_EQ(config.cases[2].set, (Set{{"sensor.motion_blur_subframes", "1"}, {"sensor.exposure_s", "0"}}));
  EXPECT_EQ(config.cases[3].set, (Set{{"sensor.noise_sigma", "0"}}));
  EXPECT_EQ(config.cases[4].set, (Set{{"sensor.noise_sigma", "0"}}));
  EXPECT_EQ(config.cases[5].set, (Set{{"sensor.motion_blur_subframes", "1"}, {"sensor.exposure_s", "0"}}));
  EXPECT_EQ(config.trials(), 6);
}

TEST_F(SweepConfigTest, BadCasesAreNamed) {
  EXPECT_NE(ErrorOf("cases:\n  - name: a\n  - name: a\n").find("cases[1].name = 'a': named twice"), std::string::npos);
  EXPECT_NE(ErrorOf("cases: []\n").find("cases = []: must list at least one case"), std::string::npos);
  EXPECT_NE(ErrorOf("cases:\n  - name: a\n    set: {frames: [1, 2]}\n").find("cases[0].set.frames = (a list)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("cases:\n  - name: a\n    sets: {}\n").find("cases[0].sets: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("cases:\n  - name: a\nerror_budget:\n  x: {frames: 1}\n").find("give either cases or error_budget"),
            std::string::npos);
  EXPECT_NE(ErrorOf("error_budget:\n  x: {}\n").find("error_budget.x = {}: must name the scene values"),
            std::string::npos);
  EXPECT_NE(ErrorOf("cases:\n  - name: a\ngrid:\n  case: [1]\n").find("grid.case"), std::string::npos);
}

TEST_F(SweepConfigTest, ACaseTheSceneRefusesIsNamedAtTheCase) {
  const fs::path path = Write("cases:\n  - name: ok\n  - name: broken\n    set: {camera.fps: fast}\n");
  try {
    CheckSweepScene(LoadSweepConfig(path));
    FAIL() << "camera.fps = fast was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ":5:23: case 'broken': the scene '", 0), 0u) << message;
  }
}

// Every shipped sweep file loads and its scene takes every value it sets (the error budgets'
// cases included), so `sweep --config sweeps/X.yaml` never fails on the file itself.
TEST(ShippedSweepsTest, EveryShippedSweepFileLoadsAndItsSceneTakesItsValues) {
  const fs::path sweeps = fs::path(YARDSTICK_SOURCE_DIR) / "sweeps";
  const fs::path cwd = fs::current_path();
  fs::current_path(YARDSTICK_SOURCE_DIR);  // scene paths are relative to the project root
  int files = 0;
  for (const auto& entry : fs::directory_iterator(sweeps)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const SweepConfig config = LoadSweepConfig(entry.path());
    EXPECT_GE(config.trials(), 1);
    EXPECT_NO_THROW(CheckSweepScene(config));
  }
  fs::current_path(cwd);
  EXPECT_GE(files, 4);
}

}  // namespace
}  // namespace yardstick
