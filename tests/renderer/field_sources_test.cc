// renderer/field_sources.h: the world a run names (manifest.json "world") from the scene as loaded.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "renderer/field_sources.h"
#include "renderer/scene_yaml.h"

namespace yardstick {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(YARDSTICK_SOURCE_DIR) / "scenes";

std::vector<std::string> Names(const std::vector<FieldSource>& sources) {
  std::vector<std::string> names;
  for (const FieldSource& s : sources) names.push_back(s.name);
  return names;
}

std::string SettingOf(const std::vector<FieldSource>& sources, const std::string& name) {
  for (const FieldSource& s : sources) {
    if (s.name == name) return s.setting;
  }
  return "";
}

TEST(FieldSourcesTest, PaperFieldNamesEverySourceWithTheSettingsOfItsFile) {
  const Scene field = LoadSceneFile(kScenes / "paper_field.yaml", 2);
  const std::vector<FieldSource> sources = FieldSources(field);
  EXPECT_EQ(Names(sources), (std::vector<std::string>{"calibration", "rolling_shutter", "compression", "reference_code",
                                                      "inventory_survey", "code_curl", "glare", "auto_exposure",
                                                      "defocus", "vibration", "hand_flown", "sensor_noise"}));
  // The file's settings (the SDs drawn from), not one flight's draw: five flights share them.
  EXPECT_EQ(SettingOf(sources, "calibration"),
            "drawn per flight, SD: focal 2 %, aspect 0.5 %, principal point 8 px, k1 0.01, k2 0.005");
  EXPECT_EQ(SettingOf(sources, "rolling_shutter"), "readout 27 ms");
  EXPECT_EQ(SettingOf(sources, "compression").rfind("h264 at 16 Mbit/s, keyframe every 30 frames", 0), 0u);
  EXPECT_NE(SettingOf(sources, "reference_code").find("print scale 1 %"), std::string::npos);
  EXPECT_EQ(SettingOf(sources, "code_curl"), "bend 4 deg, SD 2 deg, per code");
  EXPECT_EQ(SettingOf(sources, "hand_flown"), "speed SD 20 %, altitude SD 0.1 m");
  const World other_flight = MakeWorld(LoadSceneFile(kScenes / "paper_field.yaml", 5), 300);
  ASSERT_EQ(other_flight.field_sources.size(), sources.size());
  for (size_t i = 0; i < sources.size(); ++i) EXPECT_EQ(other_flight.field_sources[i].setting, sources[i].setting);
  EXPECT_EQ(other_flight.seed, 5u);
  EXPECT_EQ(other_flight.scene, "paper_field");
}

TEST(FieldSourcesTest, PaperYardIsThePapersWorld) {
  const World world = MakeWorld(LoadSceneFile(kScenes / "paper_yard.yaml", 3), 300);
  EXPECT_TRUE(world.field_sources.empty());
  EXPECT_TRUE(world.sensor);
  EXPECT_EQ(world.frames, 300);
}

TEST(FieldSourcesTest, SensorOffDropsTheSensorsSourcesAndKeepsTheSetupsAndOptics) {
  Scene field = LoadSceneFile(kScenes / "paper_field.yaml", 2);
  field.sensor.enabled = false;  // render --sensor off
  const std::vector<std::string> names = Names(FieldSources(field));
  EXPECT_EQ(names, (std::vector<std::string>{"calibration", "rolling_shutter", "reference_code", "inventory_survey",
                                             "code_curl", "glare", "vibration", "hand_flown"}));
  EXPECT_FALSE(MakeWorld(field, 10).sensor);
}

TEST(FieldSourcesTest, AResolvedSceneSaysItsDrawsAreGiven) {
  const Scene field = LoadSceneFile(kScenes / "paper_field.yaml", 2);
  const Scene resolved = ParseSceneYaml(ResolvedSceneYaml(field), kScenes / "paper_field.yaml", 2);
  const std::vector<FieldSource> sources = FieldSources(resolved);
  EXPECT_EQ(SettingOf(sources, "calibration"), "camera.yaml given (camera.calibrated)");
  EXPECT_EQ(SettingOf(sources, "code_curl"), "bends given per code (markers[].bend_deg)");
  EXPECT_EQ(SettingOf(sources, "inventory_survey"), "surveyed positions given (markers[].surveyed_position)");
  EXPECT_EQ(SettingOf(sources, "rolling_shutter"), "readout 27 ms");
  EXPECT_NE(SettingOf(sources, "vibration").find("components given"), std::string::npos);
}

}  // namespace
}  // namespace yardstick
