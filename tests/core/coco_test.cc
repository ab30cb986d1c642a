#include "core/coco.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <functional>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

CocoCode Code(const std::string& payload, double x, double y, bool occluded = false) {
  CocoCode code;
  code.payload = payload;
  code.corners = {cv::Point2d(x, y), cv::Point2d(x + 100, y), cv::Point2d(x + 100, y + 50), cv::Point2d(x, y + 50)};
  code.occluded = occluded;
  return code;
}

std::vector<CocoImage> TwoImages() {
  CocoImage a;
  a.file_name = "000000.png";
  a.width = 640;
  a.height = 480;
  a.codes = {Code("YS1:I:BOX 1", 10, 20), Code("YS1:I:BOX 2", 200.25, 1.0 / 3.0, true)};
  CocoImage b = a;
  b.file_name = "000001.png";
  b.codes = {Code("YS1:I:BOX 3", 0.5, 7.125)};
  CocoImage empty = a;
  empty.file_name = "000002.png";
  empty.codes.clear();
  return {a, b, empty};
}

TEST(CocoTest, InstancesCarryPolygonBboxAreaAndExtras) {
  const Json coco = MakeCocoAnnotations(TwoImages(), "test");
  ASSERT_EQ(coco["images"].size(), 3u);
  ASSERT_EQ(coco["annotations"].size(), 3u);
  ASSERT_EQ(coco["categories"].size(), 1u);
  EXPECT_EQ(coco["categories"][0]["name"], "qr_code");
  EXPECT_EQ(coco["images"][1]["id"], 2);
  EXPECT_EQ(coco["images"][1]["file_name"], "000001.png");
  const Json& a = coco["annotations"][0];
  EXPECT_EQ(a["id"], 1);
  EXPECT_EQ(a["image_id"], 1);
  EXPECT_EQ(a["category_id"], 1);
  EXPECT_EQ(a["iscrowd"], 0);
  EXPECT_DOUBLE_EQ(a["area"].get<double>(), 5000.0);
  EXPECT_EQ(a["bbox"], Json::array({10.0, 20.0, 100.0, 50.0}));
  EXPECT_EQ(a["segmentation"][0].size(), 8u);
  EXPECT_EQ(a["segmentation"][0][2], 110.0);
  EXPECT_EQ(a["corners"][2], Json::array({110.0, 70.0}));
  EXPECT_EQ(a["payload"], "YS1:I:BOX 1");
  EXPECT_EQ(a["version"], 3);
  EXPECT_EQ(a["ec_level"], "H");
  EXPECT_FALSE(a.contains("occluded"));
  EXPECT_EQ(coco["annotations"][1]["occluded"], true);
  EXPECT_EQ(coco["annotations"][2]["id"], 3);
  EXPECT_EQ(coco["annotations"][2]["image_id"], 2);
}

TEST(CocoTest, WhatIsWrittenReadsBackExactly) {
  const fs::path path = fs::temp_directory_path() / ("yardstick_coco_test_" + std::to_string(::getpid()) + ".json");
  const std::vector<CocoImage> written = TwoImages();
  WriteJsonAtomic(path, MakeCocoAnnotations(written, "test"), 1);  // as the generator writes it
  const std::vector<CocoImage> read = ReadCocoAnnotations(path);
  fs::remove(path);
  ASSERT_EQ(read.size(), written.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].file_name, written[i].file_name);
    EXPECT_EQ(read[i].width, written[i].width);
    EXPECT_EQ(read[i].height, written[i].height);
    ASSERT_EQ(read[i].codes.size(), written[i].codes.size());
    for (size_t k = 0; k < read[i].codes.size(); ++k) {
      EXPECT_EQ(read[i].codes[k].payload, written[i].codes[k].payload);
      EXPECT_EQ(read[i].codes[k].corners, written[i].codes[k].corners);
      EXPECT_EQ(read[i].codes[k].occluded, written[i].codes[k].occluded);
      EXPECT_EQ(read[i].codes[k].spec, written[i].codes[k].spec);
    }
  }
}

TEST(CocoTest, EachCodeKeepsItsVersionAndLevel) {
  std::vector<CocoImage> images = TwoImages();
  images[0].codes[1].spec = QrSpec{7, QrEcLevel::kL};
  const Json coco = MakeCocoAnnotations(images, "test");
  EXPECT_EQ(coco["annotations"][0]["version"], 3);
  EXPECT_EQ(coco["annotations"][1]["version"], 7);
  EXPECT_EQ(coco["annotations"][1]["ec_level"], "L");
  const std::vector<CocoImage> read = CocoImagesFromJson(coco, "a.json");
  EXPECT_EQ(read[0].codes[1].spec, (QrSpec{7, QrEcLevel::kL}));
  EXPECT_EQ(read[0].codes[0].spec, QrSpec{});
  // A file without the two fields (written before them) reads as the paper's 3-H.
  Json old = coco;
  old["annotations"][1].erase("version");
  old["annotations"][1].erase("ec_level");
  EXPECT_EQ(CocoImagesFromJson(old, "a.json")[0].codes[1].spec, QrSpec{});
}

// Annotations attach to their image by image_id, wherever they stand in the list.
TEST(CocoTest, AnnotationsJoinTheirImageById) {
  Json coco = MakeCocoAnnotations(TwoImages(), "test");
  coco["images"][0]["id"] = 17;
  for (Json& annotation : coco["annotations"]) {
    if (annotation["image_id"] == 1) annotation["image_id"] = 17;
  }
  std::swap(coco["annotations"][0], coco["annotations"][2]);
  const std::vector<CocoImage> read = CocoImagesFromJson(coco, "a.json");
  ASSERT_EQ(read[0].codes.size(), 2u);
  EXPECT_EQ(read[0].codes[0].payload, "YS1:I:BOX 2");
  EXPECT_EQ(read[0].codes[1].payload, "YS1:I:BOX 1");
  ASSERT_EQ(read[1].codes.size(), 1u);
  EXPECT_EQ(read[1].codes[0].payload, "YS1:I:BOX 3");
}

TEST(CocoTest, MalformedInputNamesFileFieldAndValue) {
  struct Case {
    std::function<void(Json&)> breaks;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j.erase("annotations"); }, "'split/annotations.json': annotations is missing"},
      {[](Json& j) { j["images"] = "all"; }, "'split/annotations.json': images = \"all\": expected a list"},
      {[](Json& j) { j["images"][1]["id"] = 1; }, "images[1].id = 1: expected an id no other image has"},
      {[](Json& j) { j["images"][0]["id"] = "one"; }, "images[0].id = \"one\": expected an integer"},
      {[](Json& j) { j["images"][2].erase("file_name"); }, "images[2].file_name is missing"},
      {[](Json& j) { j["images"][0]["width"] = 0; }, "images[0].width = 0: expected 1 to"},
      {[](Json& j) { j["annotations"][1]["image_id"] = 9; },
       "annotations[1].image_id = 9: expected the id of an image"},
      {[](Json& j) { j["annotations"][2]["payload"] = 5; }, "annotations[2].payload = 5: expected a string"},
      {[](Json& j) {
         j["annotations"][0]["corners"][3] = Json::array({1, "y"});
       },
       "annotations[0].corners[3] = [1,\"y\"]: expected [x, y] of finite numbers"},
      {[](Json& j) { j["annotations"][1]["occluded"] = "yes"; }, "annotations[1].occluded = \"yes\": expected true"},
      {[](Json& j) { j["annotations"][0]["version"] = 41; },
       "annotations[0].version = 41: expected a QR version in 1-40"},
      {[](Json& j) { j["annotations"][2]["ec_level"] = "h"; }, "annotations[2].ec_level = \"h\": expected one of L, M"},
  };
  for (const Case& c : cases) {
    Json coco = MakeCocoAnnotations(TwoImages(), "test");
    c.breaks(coco);
    try {
      CocoImagesFromJson(coco, "split/annotations.json");
      ADD_FAILURE() << "no InputError; expected: " << c.expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos)
          << e.what() << "\n  expected: " << c.expected;
    }
  }
  EXPECT_THROW(ReadCocoAnnotations("/nonexistent/annotations.json"), InputError);
}

}  // namespace
}  // namespace yardstick
