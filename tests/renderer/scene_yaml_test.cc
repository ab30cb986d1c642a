#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <cmath>

#include "core/error.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// A scene folder with its own assets/carton.obj, so these tests need no shipped assets.
class SceneYamlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("yardstick_scene_yaml_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "assets");
    std::ofstream(dir_ / "assets" / "carton.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scene Parse(const std::string& text, std::optional<uint64_t> seed = std::nullopt) {
    return ParseSceneYaml(text, dir_ / "scene.yaml", seed);
  }
  // The InputError message of a bad scene (fails the test when none is thrown).
  std::string ErrorOf(const std::string& text) {
    try {
      Parse(text);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return "";
  }

  fs::path dir_;
};

const char* kMinimal = R"(name: minimal
camera: {width: 320, height: 240, hfov_deg: 60}
ground_codes:
  - position: [0, 0, 0]
objects:
  - asset: carton
    size_m: [0.6, 0.4, 0.5]
    position: [2, 0, 0]
    yaw_deg: 180
    codes:
      - item: "BOX-1"
        face: "+x"
trajectory:
  type: line
  from: [-1, 0, 1.5]
  to: [-1, 1, 1.5]
  duration_s: 1
  look_at: [0, 0, 0]
)";

// `render --scene /dev/zero` read until memory ran out (17 GB): a scene must be a regular file
// under the YAML cap (core/input_file.h).
TEST(SceneFileTest, DeviceIsRefusedBeforeReading) {
  try {
    LoadSceneFile("/dev/zero", std::nullopt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero"), std::string::npos) << e.what();
  }
}

TEST_F(SceneYamlTest, MinimalSceneResolves) {
  const Scene scene = Parse(kMinimal);
  EXPECT_EQ(scene.name, "minimal");
  EXPECT_EQ(scene.camera.width, 320);
  EXPECT_EQ(scene.camera.height, 240);
  EXPECT_NEAR(scene.camera.fx, 160.0 / std::tan(30.0 * M_PI / 180.0), 1e-9);
  ASSERT_EQ(scene.markers.size(), 2u);
  EXPECT_EQ(scene.markers[0].payload, "YS1:G:0:+0:+0:+0:0:200");
  EXPECT_EQ(scene.markers[0].kind, MarkerKind::kGround);
  EXPECT_EQ(scene.markers[0].mask_id, 1);
  EXPECT_EQ(scene.markers[1].payload, "YS1:I:BOX-1");
  EXPECT_EQ(scene.markers[1].mask_id, 2);
  EXPECT_EQ(scene.frame_count, 30);  // 1 s at the default 30 fps
  // The code on the +x face of an object turned by 180 degrees faces -x, towards the origin,
  // at the face centre: x = 2 - 0.3, height 0.25.
  const Pose& T = scene.markers[1].T_world_marker;
  EXPECT_NEAR(T.translation().x(), 1.7, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.25, 1e-12);
  EXPECT_NEAR(T.linear().col(2).x(), -1.0, 1e-12);
  EXPECT_NEAR(T.linear().col(1).z(), 1.0, 1e-12);  // marker y up the sheet = world up
}

TEST_F(SceneYamlTest, GroundPoseIsThePayloads) {
  std::string text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23,
               "  - position: [1.2344, -0.5, 0]\n    yaw_deg: 90.2\n    code_id: A7");
  const Scene scene = Parse(text);
  EXPECT_EQ(scene.markers[0].payload, "YS1:G:A7:+1234:-500:+0:90:200");
  EXPECT_NEAR(scene.markers[0].T_world_marker.translation().x(), 1.234, 1e-12);
  EXPECT_NEAR(scene.markers[0].T_world_marker.linear()(1, 0), 1.0, 1e-12);  // x axis along +y at yaw 90
}

// The trajectory of kMinimal replaced by `trajectory` (a block of its own).
std::string WithTrajectory(const std::string& trajectory) {
  std::string text = kMinimal;
  return text.substr(0, text.find("trajectory:")) + trajectory;
}

TEST_F(SceneYamlTest, ALookAtTheFlightPassesThroughIsBadInputNamingIt) {
  // A line through its look_at, and an orbit about its look_at at its own height.
  for (const char* trajectory :
       {"trajectory:\n  type: line\n  from: [-1, 0, 1]\n  to: [1, 0, 1]\n  duration_s: 1\n  look_at: [-1, 0, 1]\n",
        "trajectory:\n  type: orbit\n  radius_m: 0\n  altitude_m: 1\n  duration_s: 1\n  look_at: [0, 0, 1]\n"}) {
    const std::string message = ErrorOf(WithTrajectory(trajectory));  // InputError: exit 2, not 3
    EXPECT_NE(message.find("trajectory.look_at"), std::string::npos) << message;
    EXPECT_NE(message.find("scene.yaml:"), std::string::npos) << message;
  }
}

TEST_F(SceneYamlTest, AFlightTooLargeToSampleIsRefusedWithAMessage) {
  // +-1e6 m with 1 mm lanes: two billion lanes.
  std::string message = ErrorOf(WithTrajectory(
      "trajectory:\n  type: lawnmower\n  x_range: [-1e6, 1e6]\n  y_range: [-1e6, 1e6]\n  lane_spacing_m: 0.001\n"
      "  altitude_m: 10\n  speed_mps: 5\n"));
  EXPECT_NE(message.find("trajectory.lane_spacing_m = 0.001"), std::string::npos) << message;
  EXPECT_NE(message.find("10000 lanes"), std::string::npos) << message;
  // Few lanes, but a flight of 4e6 s at 10 keyframes a second.
  message = ErrorOf(
      WithTrajectory("trajectory:\n  type: lawnmower\n  x_range: [-1e6, 1e6]\n  y_range: [0, 1]\n  lane_spacing_m: 1\n"
                     "  altitude_m: 10\n  speed_mps: 1\n"));
  EXPECT_NE(message.find("keyframes"), std::string::npos) << message;
  EXPECT_NE(message.find("1000000"), std::string::npos) << message;
  // Keyframes that fit, frames that do not: 200,000 s at 30 fps.
  message =
      ErrorOf(WithTrajectory("trajectory:\n  type: line\n  from: [-1, 0, 1]\n  to: [1, 0, 1]\n  duration_s: 200000\n"
                             "  keyframe_rate_hz: 1\n  look_at: [0, 5, 0]\n"));
  EXPECT_NE(message.find("frames"), std::string::npos) << message;
  std::string text = kMinimal;
  text.insert(text.find("trajectory:"), "frames: 2000000\n");
  message = ErrorOf(text);
  EXPECT_NE(message.find("frames = 2000000: must be at most 1000000"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, AGroundCodeOutsideItsPayloadsRangeNamesTheField) {
  std::string text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    side_m: 1e12");
  std::string message = ErrorOf(text);
  EXPECT_NE(message.find("ground_codes[0].side_m = 1000000000000"), std::string::npos) << message;
  text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [1e20, 0, 0]");
  message = ErrorOf(text);
  EXPECT_NE(message.find("ground_codes[0].position[0] = 1e+20"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, DuplicateMarkerIdsAreRefusedNamingTheId) {
  std::string text = kMinimal;
  text.replace(text.find("      - item: \"BOX-1\""), 21, "      - item: \"BOX-1\"\n        id: G0");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("id = 'G0': marker ids must be unique"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, AFolderIsNotASceneFile) {
  try {
    LoadSceneFile(dir_);
    FAIL() << "a folder loaded as a scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

TEST_F(SceneYamlTest, YamlSyntaxErrorNamesLine) {
  const std::string message = ErrorOf("name: x\ncamera: {width: 320\ntrajectory: [\n");
  EXPECT_NE(message.find("scene.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("YAML syntax error"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, MissingFieldNamesLineAndField) {
  std::string text = kMinimal;
  text.replace(text.find("    size_m: [0.6, 0.4, 0.5]\n"), 28, "");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:6:"), std::string::npos) << message;
  EXPECT_NE(message.find("objects[0].size_m"), std::string::npos) << message;
  EXPECT_NE(message.find("missing field"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, MissingTrajectoryIsNamed) {
  std::string text = kMinimal;
  text = text.substr(0, text.find("trajectory:"));
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("trajectory"), std::string::npos) << message;
  EXPECT_NE(message.find("missing field"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, UnknownKeyNamesLineAndField) {
  std::string text = kMinimal;
  text.replace(text.find("    yaw_deg: 180\n"), 17, "    yaw_deg: 180\n    colour_rgb: [1, 0, 0]\n");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:10:5"), std::string::npos) << message;
  EXPECT_NE(message.find("objects[0].colour_rgb"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, WrongTypeNamesLineFieldAndValue) {
  std::string text = kMinimal;
  text.replace(text.find("width: 320"), 10, "width: wide");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:2:"), std::string::npos) << message;
  EXPECT_NE(message.find("camera.width = 'wide'"), std::string::npos) << message;
  EXPECT_NE(message.find("expected an integer"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, NegativeSizeNamesLineFieldAndValue) {
  std::string text = kMinimal;
  text.replace(text.find("[0.6, 0.4, 0.5]"), 15, "[0.6, -0.4, 0.5]");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:7:"), std::string::npos) << message;
  EXPECT_NE(message.find("objects[0].size_m[1] = -0.4:"), std::string::npos) << message;
  EXPECT_NE(message.find("positive"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, AssetNotFoundNamesLineFieldAndValue) {
  std::string text = kMinimal;
  text.replace(text.find("asset: carton"), 13, "asset: crate");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:6:"), std::string::npos) << message;
  EXPECT_NE(message.find("objects[0].asset = 'crate'"), std::string::npos) << message;
  EXPECT_NE(message.find("asset not found"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, PayloadTooLongNamesLineFieldAndValue) {
  std::string text = kMinimal;
  text.replace(text.find("\"BOX-1\""), 7, "\"A-VERY-LONG-INVENTORY-ITEM-NAME-2024\"");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("scene.yaml:11:"), std::string::npos) << message;
  EXPECT_NE(message.find("objects[0].codes[0].item = 'A-VERY-LONG-INVENTORY-ITEM-NAME-2024'"), std::string::npos)
      << message;
}

TEST_F(SceneYamlTest, GroundIdTooLongIsNamed) {
  std::string text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    code_id: ABCDEFG");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("ground_codes[0].code_id = 'ABCDEFG'"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, CodeLargerThanFaceIsRefused) {
  std::string text = kMinimal;
  text.replace(text.find("        face: \"+x\""), 18, "        face: \"+x\"\n        side_m: 0.5");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("objects[0].codes[0].side_m = 0.5"), std::string::npos) << message;
  EXPECT_NE(message.find("does not fit"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, DuplicatePayloadIsRefused) {
  std::string text = kMinimal;
  text.replace(text.find("        face: \"+x\""), 18,
               "        face: \"+x\"\n      - item: \"BOX-1\"\n        face: \"-x\"");
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("same payload"), std::string::npos) << message;
}

// Codes printed at other versions and levels: per code, per generated layout, kept by the
// resolved scene; the paper's 3-H is the default and stays implicit in the resolved text.
TEST_F(SceneYamlTest, CodesTakeTheirVersionAndLevel) {
  std::string text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    version: 4\n    ec_level: M");
  text.replace(text.find("        face: \"+x\""), 18, "        face: \"+x\"\n        version: 6\n        ec_level: q");
  text += R"(inventory:
  count: 1
  codes: 2
  assets: [carton]
  region: {shape: rect, x: [2, 3], y: [2, 3]}
  version: 2
)";
  const Scene scene = Parse(text, 3);
  ASSERT_EQ(scene.markers.size(), 4u);
  EXPECT_EQ(scene.markers[0].qr, (QrSpec{4, QrEcLevel::kM}));
  EXPECT_EQ(scene.markers[1].qr, (QrSpec{6, QrEcLevel::kQ}));
  EXPECT_EQ(scene.markers[2].qr, (QrSpec{2, QrEcLevel::kH}));
  EXPECT_EQ(scene.markers[3].qr, (QrSpec{2, QrEcLevel::kH}));
  const std::string resolved = ResolvedSceneYaml(scene);
  const Scene again = Parse(resolved);
  for (size_t i = 0; i < scene.markers.size(); ++i) EXPECT_EQ(again.markers[i].qr, scene.markers[i].qr) << i;
  EXPECT_EQ(ResolvedSceneYaml(Parse(ResolvedSceneYaml(Parse(kMinimal)))).find("version:"), std::string::npos);
}

// A ground payload too long for its version is bad input naming the version and the payload.
TEST_F(SceneYamlTest, APayloadThatDoesNotFitItsVersionNamesBoth) {
  std::string text = kMinimal;
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    version: 2");
  const std::string message = ErrorOf(text);  // 22 characters; 2-H holds 20
  EXPECT_NE(message.find("scene.yaml:5:"), std::string::npos) << message;
  EXPECT_NE(message.find("ground_codes[0].version = 2"), std::string::npos) << message;
  EXPECT_NE(message.find("'YS1:G:0:+0:+0:+0:0:200' (22 characters) does not fit version 2-H"), std::string::npos)
      << message;
  std::string fits = kMinimal;  // 2-Q holds 29
  fits.replace(fits.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    version: 2\n    ec_level: Q");
  EXPECT_EQ(Parse(fits).markers[0].qr, (QrSpec{2, QrEcLevel::kQ}));
  std::string layout = kMinimal;
  layout +=
      "inventory:\n  count: 1\n  assets: [carton]\n  region: {shape: rect, x: [2, 3], y: [2, 3]}\n"
      "  item_prefix: LONG-ITEM-NAME-\n  version: 1\n";
  const std::string generated = ErrorOf(layout);
  EXPECT_NE(generated.find("inventory.version = 1"), std::string::npos) << generated;
  EXPECT_NE(generated.find("does not fit version 1-H"), std::string::npos) << generated;
  std::string level = kMinimal;
  level.replace(level.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    ec_level: X");
  EXPECT_NE(ErrorOf(level).find("ground_codes[0].ec_level = 'X'"), std::string::npos);
  std::string version = kMinimal;
  version.replace(version.find("  - position: [0, 0, 0]"), 23, "  - position: [0, 0, 0]\n    version: 41");
  EXPECT_NE(ErrorOf(version).find("ground_codes[0].version = 41"), std::string::npos);
}

TEST_F(SceneYamlTest, ResolvedSceneLoadsIntoTheSameScene) {
  std::string text = kMinimal;
  text += "  jitter: {hover_wobble_m: 0.05, yaw_noise_deg: 2}\n";
  text += R"(inventory:
  count: 3
  codes: 5
  assets: [carton]
  region: {shape: annulus, radius_m: [2.5, 4]}
  height_range_m: [0.8, 1.2]
  depth_range_m: [0.6, 0.7]
  face_towards: [0, 0]
)";
  const Scene scene = Parse(text, 11);
  ASSERT_EQ(scene.markers.size(), 7u);
  const std::string resolved = ResolvedSceneYaml(scene);
  const Scene again = Parse(resolved);
  EXPECT_EQ(ResolvedSceneYaml(again), resolved);
  ASSERT_EQ(again.markers.size(), scene.markers.size());
  for (size_t i = 0; i < scene.markers.size(); ++i) {
    EXPECT_EQ(again.markers[i].payload, scene.markers[i].payload);
    EXPECT_EQ(again.markers[i].mask_id, scene.markers[i].mask_id);
    EXPECT_EQ((again.markers[i].T_world_marker.matrix() - scene.markers[i].T_world_marker.matrix()).norm(), 0.0);
  }
  ASSERT_EQ(again.trajectory.size(), scene.trajectory.size());
  for (size_t i = 0; i < scene.trajectory.size(); ++i) {
    EXPECT_EQ(again.trajectory[i].time_s, scene.trajectory[i].time_s);
    EXPECT_EQ((again.trajectory[i].T_world_camera.matrix() - scene.trajectory[i].T_world_camera.matrix()).norm(), 0.0);
  }
  EXPECT_EQ(again.seed, 11u);
  EXPECT_EQ(again.layout_seed, 11u);
  EXPECT_TRUE(again.layout_seed_fixed);
  EXPECT_EQ(again.camera.fx, scene.camera.fx);
  EXPECT_EQ(again.frame_count, scene.frame_count);
}

TEST_F(SceneYamlTest, SeedDrivesLayoutUnlessTheSceneFixesIt) {
  std::string text = kMinimal;
  text += R"(inventory:
  count: 4
  assets: [carton]
  region: {shape: rect, x: [3, 6], y: [-3, 3]}
)";
  const Scene a = Parse(text, 1), b = Parse(text, 1), c = Parse(text, 2);
  EXPECT_EQ(ResolvedSceneYaml(a), ResolvedSceneYaml(b));
  EXPECT_NE(a.objects[1].T_world_object.translation(), c.objects[1].T_world_object.translation());
  const Scene fixed1 = Parse("layout_seed: 9\n" + text, 1), fixed2 = Parse("layout_seed: 9\n" + text, 2);
  EXPECT_EQ(fixed1.objects[1].T_world_object.matrix(), fixed2.objects[1].T_world_object.matrix());
  EXPECT_EQ(fixed1.seed, 1u);
  EXPECT_EQ(fixed2.seed, 2u);
}

TEST_F(SceneYamlTest, OverfullRegionIsBadInput) {
  std::string text = kMinimal;
  text += R"(inventory:
  count: 40
  assets: [carton]
  region: {shape: rect, x: [3, 4], y: [0, 1]}
)";
  const std::string message = ErrorOf(text);
  EXPECT_NE(message.find("too crowded for its region"), std::string::npos) << message;
  EXPECT_NE(message.find("scene.yaml:"), std::string::npos) << message;
}

TEST_F(SceneYamlTest, ShippedScenesLoad) {
  for (const char* name : {"paper_yard.yaml", "test_small.yaml"}) {
    const fs::path path = fs::path(YARDSTICK_SOURCE_DIR) / "scenes" / name;
    Scene scene;
    ASSERT_NO_THROW(scene = LoadSceneFile(path, 3)) << name;
    EXPECT_GT(scene.frame_count, 0);
    EXPECT_FALSE(scene.trajectory.empty());
  }
}

}  // namespace
}  // namespace yardstick
