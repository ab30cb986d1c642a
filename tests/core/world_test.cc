// core/world.h: the world a report names, read back from manifest.json and put in words.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/world.h"

namespace yardstick {
namespace {

World FieldWorld(uint64_t seed) {
  World world;
  world.scene = "paper_field";
  world.scene_file = "scenes/paper_field.yaml";
  world.seed = seed;
  world.frames = 300;
  world.field_sources = {{"calibration", "drawn per flight"}, {"rolling_shutter", "readout 27 ms"}};
  return world;
}

TEST(WorldTest, JsonRoundTripKeepsEveryField) {
  World world = FieldWorld(7);
  world.sensor = false;
  const World back = WorldFromJson(WorldToJson(world), "w.");
  EXPECT_EQ(back.scene, "paper_field");
  EXPECT_EQ(back.scene_file, "scenes/paper_field.yaml");
  EXPECT_EQ(back.seed, 7u);
  EXPECT_EQ(back.frames, 300);
  EXPECT_FALSE(back.sensor);
  ASSERT_EQ(back.field_sources.size(), 2u);
  EXPECT_EQ(back.field_sources[1].name, "rolling_shutter");
  EXPECT_EQ(back.field_sources[1].setting, "readout 27 ms");
}

TEST(WorldTest, MalformedWorldNamesTheField) {
  Json json = WorldToJson(FieldWorld(1));
  json["field_sources"][1].erase("setting");
  try {
    WorldFromJson(json, "'run/manifest.json': world.");
    FAIL() << "accepted a source without a setting";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("world.field_sources[1].setting"), std::string::npos) << e.what();
  }
  json = WorldToJson(FieldWorld(1));
  json["seed"] = -3;
  EXPECT_THROW(WorldFromJson(json, "w."), InputError);
}

TEST(WorldTest, RunsOfOneWorldShareALineWithTheirSeeds) {
  const std::vector<std::string> lines =
      DescribeWorlds({FieldWorld(3), FieldWorld(1), FieldWorld(2), FieldWorld(5), FieldWorld(4)});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "paper_field (scenes/paper_field.yaml), 300 frames, seeds 1-5: calibration (drawn per flight); "
            "rolling_shutter (readout 27 ms)");
  EXPECT_NE(DescribeWorlds({FieldWorld(1), FieldWorld(3)})[0].find("300 frames, seeds 1, 3: "), std::string::npos);
}

TEST(WorldTest, DifferentSettingsAndUnrecordedRunsGetTheirOwnLines) {
  World ideal = FieldWorld(1);
  ideal.scene = "paper_yard";
  ideal.scene_file = "scenes/paper_yard.yaml";
  ideal.field_sources.clear();
  World off = FieldWorld(2);
  off.field_sources.pop_back();  // same scene, one source fewer: another world
  const std::vector<std::string> lines = DescribeWorlds({ideal, std::nullopt, FieldWorld(1), off});
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("paper_yard (scenes/paper_yard.yaml), 300 frames, seed 1: no field source on"),
            std::string::npos);
  EXPECT_NE(lines[1].find("rolling_shutter"), std::string::npos);
  EXPECT_EQ(lines[2].find("rolling_shutter"), std::string::npos);
  EXPECT_EQ(lines[3].rfind("run 2: world not recorded", 0), 0u) << lines[3];
}

}  // namespace
}  // namespace yardstick
