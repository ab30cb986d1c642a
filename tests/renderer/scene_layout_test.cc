#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/payload.h"
#include "renderer/ground_truth.h"
#include "renderer/scene_layout.h"

namespace yardstick {
namespace {

LayoutSpec Yard() {
  LayoutSpec spec;
  spec.count = 10;
  spec.codes = 50;
  spec.assets = {"/a/stacked_load.obj", "/a/carton.obj"};
  spec.region.shape = RegionShape::kAnnulus;
  spec.region.radius_range_m = {1.9, 2.5};
  spec.width_range_m = {0.5, 0.7};
  spec.depth_range_m = {0.7, 0.85};
  spec.height_range_m = {1.0, 1.45};
  spec.yaw_range_deg = {-12, 12};
  spec.face_towards = Eigen::Vector2d(0, 0);
  spec.face = Face::kPlusX;
  spec.item_prefix = "YARD-";
  return spec;
}

TEST(SceneLayoutTest, FaceMarkerPosesAreRightHandedAndOnTheFace) {
  const Eigen::Vector3d size(0.6, 0.4, 0.8);
  for (Face face : {Face::kPlusX, Face::kMinusX, Face::kPlusY, Face::kMinusY, Face::kTop}) {
    const Pose pose = FaceMarkerPose(size, face, {0, 0});
    EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12) << FaceName(face);
    const Eigen::Vector3d n = pose.linear().col(2);
    // The face centre lies on the bounding box, the normal points out of it.
    const Eigen::Vector3d centre = pose.translation();
    const Eigen::Vector3d box_centre(0, 0, size.z() / 2);
    EXPECT_GT((centre - box_centre).dot(n), 0.0) << FaceName(face);
    EXPECT_NEAR(std::abs((centre - box_centre).dot(n)),
                (size.cwiseProduct(n.cwiseAbs())).norm() / (face == Face::kTop ? 2.0 : 2.0), 1e-12);
    if (face != Face::kTop) EXPECT_NEAR(pose.linear().col(1).z(), 1.0, 1e-12) << "marker y is up on side faces";
    EXPECT_EQ(ParseFace(FaceName(face)), face);
  }
  EXPECT_FALSE(ParseFace("front"));
  EXPECT_TRUE(CodeFitsOnFace(size, Face::kPlusX, {0, 0}, 0.2));
  EXPECT_FALSE(CodeFitsOnFace(size, Face::kPlusX, {0.1, 0}, 0.2));  // 0.255 m sheet on a 0.4 m face
}

TEST(SceneLayoutTest, SameSeedSameYardOtherSeedOtherYard) {
  const auto a = GenerateLayout(Yard(), 3, {}, {}), b = GenerateLayout(Yard(), 3, {}, {}),
             c = GenerateLayout(Yard(), 4, {}, {});
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), 10u);
  double differs = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].object.T_world_object.matrix(), b[i].object.T_world_object.matrix());
    EXPECT_EQ(a[i].object.size_m, b[i].object.size_m);
    ASSERT_EQ(a[i].codes.size(), b[i].codes.size());
    for (size_t k = 0; k < a[i].codes.size(); ++k) EXPECT_EQ(a[i].codes[k].offset_m, b[i].codes[k].offset_m);
    differs += (a[i].object.T_world_object.translation() - c[i].object.T_world_object.translation()).norm();
  }
  EXPECT_GT(differs, 0.1);
}

TEST(SceneLayoutTest, YardHonoursItsSpec) {
  const LayoutSpec spec = Yard();
  MarkerSpec ground;
  ground.side_m = 0.2;
  const auto objects = GenerateLayout(spec, 11, {}, {ground});
  int codes = 0;
  std::vector<std::string> payloads;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& o = objects[i].object;
    const double r = o.T_world_object.translation().head<2>().norm();
    EXPECT_GE(r, 1.9 - 1e-9);
    EXPECT_LE(r, 2.5 + 1e-9);
    EXPECT_GE(o.size_m.z(), 1.0);
    EXPECT_LE(o.size_m.z(), 1.45);
    EXPECT_EQ(objects[i].codes.size(), 5u);
    for (const ObjectCode& code : objects[i].codes) {
      ++codes;
      payloads.push_back(code.payload);
      EXPECT_TRUE(CodeFitsOnFace(o.size_m, code.face, code.offset_m, code.side_m));
      EXPECT_TRUE(ParsePayload(code.payload).payload.has_value()) << code.payload;
      // The coded face turns towards the origin within the yaw range.
      const MarkerSpec marker = InventoryMarker(objects[i], code);
      const Eigen::Vector2d to_origin = -marker.T_world_marker.translation().head<2>().normalized();
      EXPECT_GT(marker.T_world_marker.linear().col(2).head<2>().dot(to_origin), std::cos(20.0 * M_PI / 180.0));
    }
    // Footprints do not overlap: centres at least the smaller half-extent sum apart.
    for (size_t j = 0; j < i; ++j) {
      const double d = (o.T_world_object.translation() - objects[j].object.T_world_object.translation()).norm();
      EXPECT_GT(d, (o.size_m.head<2>().minCoeff() + objects[j].object.size_m.head<2>().minCoeff()) / 2);
    }
  }
  EXPECT_EQ(codes, 50);
  std::sort(payloads.begin(), payloads.end());
  EXPECT_EQ(std::unique(payloads.begin(), payloads.end()), payloads.end());
  EXPECT_EQ(payloads.front(), "YS1:I:YARD-001");
  EXPECT_EQ(payloads.back(), "YS1:I:YARD-050");
}

TEST(SceneLayoutTest, RefusesWhatCannotBeBuilt) {
  LayoutSpec spec = Yard();
  spec.count = 200;
  EXPECT_THROW(GenerateLayout(spec, 1, {}, {}), InputError);
  spec = Yard();
  spec.codes = 200;  // 20 per face cannot fit
  EXPECT_THROW(GenerateLayout(spec, 1, {}, {}), InputError);
  spec = Yard();
  spec.height_range_m = {-1, 1};
  EXPECT_THROW(GenerateLayout(spec, 1, {}, {}), InputError);
  spec = Yard();
  spec.item_prefix = "AN-ITEM-PREFIX-FAR-TOO-LONG-";
  EXPECT_THROW(GenerateLayout(spec, 1, {}, {}), InputError);
}

TEST(SceneLayoutTest, ATooCrowdedRegionFailsAfterItsRestartsSayingSo) {
  LayoutSpec spec = Yard();
  spec.count = 200;  // 200 objects of 0.5 m or more on a ring 0.6 m wide and 16 m round
  spec.codes = -1;
  spec.max_attempts = 2000;
  try {
    GenerateLayout(spec, 1, {}, {});
    FAIL() << "200 objects fit the ring";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too crowded for its region"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(kLayoutRestarts + 1) + " whole layouts"), std::string::npos)
        << e.what();
  }
}

// Fuzz finding F7: with no room for even the first object (a ground code 50 m wide over the
// whole ring), no restart can help; the layout says so after one pass instead of 33.
TEST(SceneLayoutTest, NoRoomForTheFirstObjectFailsWithoutRestarting) {
  MarkerSpec ground;
  ground.kind = MarkerKind::kGround;
  ground.side_m = 50.0;
  try {
    GenerateLayout(Yard(), 1, {}, {ground});
    FAIL() << "objects were placed under the ground code";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object 1 of count"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("with no other object placed yet"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("whole layouts"), std::string::npos) << e.what();
  }
}

TEST(SceneLayoutTest, RestartsOnlyWhereThePassFromTheLayoutSeedFails) {
  EXPECT_EQ(LayoutRestartSeed(3, 0), 3u);
  EXPECT_NE(LayoutRestartSeed(3, 1), 3u);
  EXPECT_NE(LayoutRestartSeed(3, 1), LayoutRestartSeed(3, 2));
  EXPECT_EQ(LayoutRestartSeed(3, 2), LayoutRestartSeed(3, 2));
}

}  // namespace
}  // namespace yardstick
