// The fuzzers' findings (fuzz/findings/, docs/design/reliability.md), each now bad input with a
// message (exit 2) instead of an escaping std::exception, undefined behaviour or a 48 GB request.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "core/camera.h"
#include "core/error.h"
#include "estimator/estimate_io.h"
#include "estimator/pose/site_map.h"
#include "eval/sweep_config.h"
#include "renderer/scene_yaml.h"

namespace yardstick {
namespace {

const std::filesystem::path kFindings = std::filesystem::path(YARDSTICK_SOURCE_DIR) / "fuzz" / "findings";

// The InputError's message, or a failure when anything else (or nothing) is thrown.
std::string InputErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(FuzzFindingsTest, CameraMatrixWithAnEmptyKeyIsBadInput) {  // F1
  const std::filesystem::path file = kFindings / "F1-camera_empty_key.yaml";
  EXPECT_NE(InputErrorOf([&] { ReadCameraYaml(file); }).find(file.string()), std::string::npos);
}

TEST(FuzzFindingsTest, SweepWithAnOverlongScenePathIsBadInput) {  // F2
  EXPECT_NE(InputErrorOf([] { LoadSweepConfig(kFindings / "F2-sweep_long_scene_path.yaml"); }).find("scene"),
            std::string::npos);
}

TEST(FuzzFindingsTest, ObjectKilometresDeepIsBadInputNotAnOverflow) {  // F3
  // Refused for its size before the cell count is cast to int (it was undefined behaviour).
  EXPECT_NE(InputErrorOf([] {
              LoadSceneFile(kFindings / "F3-scene_huge_depth_range.yaml", std::nullopt);
            }).find("code sheets"),
            std::string::npos);
}

TEST(FuzzFindingsTest, SiteMapWithANumericFormatIsBadInput) {  // F4
  EXPECT_NE(InputErrorOf([] { ReadSiteMap(kFindings / "F4-site_map_numeric_format.json"); }).find("format"),
            std::string::npos);
}

TEST(FuzzFindingsTest, CameraMatrixWithNonNumericColsIsRefusedBeforeAllocating) {  // F5
  EXPECT_NE(InputErrorOf([] { ReadCameraYaml(kFindings / "F5-camera_non_numeric_cols.yaml"); }).find("camera_matrix"),
            std::string::npos);
}

TEST(FuzzFindingsTest, DistortionMatrixWithNonNumericRowsIsRefusedBeforeAllocating) {  // F6
  const std::string message =
      InputErrorOf([] { ReadCameraYaml(kFindings / "F6-camera_distortion_non_numeric_rows.yaml"); });
  EXPECT_NE(message.find("distortion_coefficients.rows = 'x': expected an integer"), std::string::npos) << message;
}

// OpenCV's FileStorage never returned on these 130 bytes (over 5 min in the gcc build): the
// reader now parses with yaml-cpp, and the test would time out as it did.
TEST(FuzzFindingsTest, CameraFileThatHungOpenCvsParserIsBadInput) {  // F8
  const std::filesystem::path file = kFindings / "F8-camera_opencv_parser_hang.yaml";
  EXPECT_NE(InputErrorOf([&] { ReadCameraYaml(file); }).find(file.string()), std::string::npos);
}

TEST(FuzzFindingsTest, EstimateWithANumericFormatIsBadInput) {  // F9
  EXPECT_NE(InputErrorOf([] {
              ReadEstimatedPositions(kFindings / "F9-estimate_numeric_format.json");
            }).find("field 'format' is not"),
            std::string::npos);
}

TEST(FuzzFindingsTest, GroundCodeOverTheWholeRegionIsRefusedInOnePass) {  // F7
  const std::string message =
      InputErrorOf([] { LoadSceneFile(kFindings / "F7-scene_ground_code_over_the_region.yaml"); });
  EXPECT_NE(message.find("too crowded for its region"), std::string::npos) << message;
  EXPECT_NE(message.find("with no other object placed yet"), std::string::npos) << message;
}

}  // namespace
}  // namespace yardstick
