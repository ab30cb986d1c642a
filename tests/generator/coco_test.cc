#include "generator/coco.h"

#include <gtest/gtest.h>

namespace yardstick {
namespace {

TEST(CocoTest, InstancesCarryPolygonBboxAreaAndExtras) {
  CocoImage image;
  image.file_name = "000000.png";
  image.width = 640;
  image.height = 480;
  CodeAnnotation code;
  code.payload = "YS1:I:BOX 1";
  code.corners = {cv::Point2d(10, 20), cv::Point2d(110, 20), cv::Point2d(110, 70), cv::Point2d(10, 70)};
  image.codes = {code, code};
  const Json coco = MakeCocoAnnotations({image, image}, "test");
  ASSERT_EQ(coco["images"].size(), 2u);
  ASSERT_EQ(coco["annotations"].size(), 4u);
  ASSERT_EQ(coco["categories"].size(), 1u);
  EXPECT_EQ(coco["categories"][0]["name"], "qr_code");
  const Json& a = coco["annotations"][3];
  EXPECT_EQ(a["id"], 4);
  EXPECT_EQ(a["image_id"], 2);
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
}

}  // namespace
}  // namespace yardstick
