// What the readers accepted silently before: a YAML key given twice (yaml-cpp kept the first),
// a camera.yaml without distortion_coefficients (read as a pinhole camera).
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <functional>

#include "core/camera.h"
#include "core/error.h"
#include "core/yaml_reader.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

TEST(YamlDuplicateKeyTest, RefusedNamingFileLineAndKey) {
  const std::string message =
      InputErrorMessage([] { LoadYamlText("camera:\n  width: 640\n  height: 480\n  width: 320\n", "scene.yaml"); });
  EXPECT_NE(message.find("scene.yaml:4:3: duplicate key 'width'"), std::string::npos) << message;
  const std::string top =
      InputErrorMessage([] { LoadYamlText("seed: 1\nobjects:\n  - {id: a, id: b}\nseed: 2\n", "s.yaml"); });
  EXPECT_NE(top.find("duplicate key 'id'"), std::string::npos) << top;  // inside a list, found first
}

TEST(YamlDuplicateKeyTest, EqualKeysInDifferentMapsAreFine) {
  const YAML::Node root = LoadYamlText("a: {x: 1}\nb: {x: 2}\nc: [{x: 3}, {x: 4}]\n", "ok.yaml");
  EXPECT_EQ(root["b"]["x"].as<int>(), 2);
}

TEST(YamlDuplicateKeyTest, AnAliasToItsAncestorIsRefusedNotRecursedForever) {
  const std::string message = InputErrorMessage([] { LoadYamlText("a: &x [1, *x]\n", "loop.yaml"); });
  EXPECT_NE(message.find("loop.yaml"), std::string::npos) << message;
}

class CameraDistortionFieldTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& distortion_line) {
    const fs::path path =
        fs::temp_directory_path() / ("yardstick_camera_field_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                           "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                           "  data: [500, 0, 319.5, 0, 500, 239.5, 0, 0, 1]\n"
                        << distortion_line;
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const fs::path& p : paths_) fs::remove(p);
  }
  std::vector<fs::path> paths_;
};

TEST_F(CameraDistortionFieldTest, MissingIsRefusedNamingTheField) {
  const fs::path path = Write("");
  const std::string message = InputErrorMessage([&] { ReadCameraYaml(path); });
  EXPECT_NE(message.find("missing field 'distortion_coefficients'"), std::string::npos) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

TEST_F(CameraDistortionFieldTest, AnEmptyListSaysNoDistortion) {
  const CameraModel camera = ReadCameraYaml(Write("distortion_coefficients: []\n"));
  EXPECT_FALSE(camera.HasDistortion());
  EXPECT_EQ(camera.fx, 500.0);
}

TEST_F(CameraDistortionFieldTest, APlainListAndAMatrixReadAlike) {
  const CameraModel list = ReadCameraYaml(Write("distortion_coefficients: [-0.1, 0.01, 0.001, -0.002, 0.0001]\n"));
  const CameraModel matrix =
      ReadCameraYaml(Write("distortion_coefficients: !!opencv-matrix\n  rows: 1\n  cols: 5\n  dt: d\n"
                           "  data: [-0.1, 0.01, 0.001, -0.002, 0.0001]\n"));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(list.distortion[i], matrix.distortion[i]) << i;
  EXPECT_EQ(list.distortion[0], -0.1);
  EXPECT_NE(InputErrorMessage([&] {
              ReadCameraYaml(Write("distortion_coefficients: [0.1, 0.2, 0.3]\n"));
            }).find("must hold 4 or 5 values, got 3"),
            std::string::npos);
}

TEST_F(CameraDistortionFieldTest, WhatTheWriterWritesReadsBack) {
  CameraModel camera = CameraModel::FromFieldOfView(640, 480, 70.0);
  const fs::path path = Write("");
  WriteCameraYaml(path, camera);  // zeros: no distortion, said outright
  EXPECT_FALSE(ReadCameraYaml(path).HasDistortion());
  camera.distortion = {-0.2, 0.05, 0.001, 0.002, -0.01};
  WriteCameraYaml(path, camera);
  EXPECT_EQ(ReadCameraYaml(path).distortion, camera.distortion);
}

}  // namespace
}  // namespace yardstick
