// The embedded default scene must give the estimator what the paper had: every inventory code
// readable in the same frame as the ground code, in enough frames. Pure geometry (occlusion is
// not modelled here; the objects stand outside the orbit, facing it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "renderer/ground_truth.h"
#include "renderer/scene_yaml.h"
#include "renderer/trajectory.h"

namespace yardstick {
namespace {

constexpr double kReadableSidePx = 60.0;  // 2 px per module of a 29-module symbol
constexpr double kMaxViewingAngleDeg = 60.0;

bool Readable(const MarkerView& view) {
  return view.in_front && view.facing && view.in_image && view.min_side_px >= kReadableSidePx &&
         view.viewing_angle_deg <= kMaxViewingAngleDeg;
}

TEST(PaperYardTest, EveryInventoryCodeIsCoVisibleWithTheGroundCode) {
  for (uint64_t seed : {0, 3}) {
    const Scene scene = LoadSceneFile(std::filesystem::path(YARDSTICK_SOURCE_DIR) / "scenes" / "paper_yard.yaml", seed);
    EXPECT_EQ(scene.camera.width, 1440);
    EXPECT_EQ(scene.frame_count, 300);
    int inventory = 0;
    for (const MarkerSpec& m : scene.markers) inventory += m.kind == MarkerKind::kInventory ? 1 : 0;
    EXPECT_EQ(inventory, 50);
    ASSERT_EQ(scene.markers[0].payload, "YS1:G:0:+0:+0:+0:0:200");
    const Trajectory trajectory(scene.trajectory);
    std::vector<int> together(scene.markers.size(), 0);
    int ground_frames = 0;
    for (int i = 0; i < scene.frame_count; ++i) {
      const Pose pose = trajectory.PoseAt(i / scene.fps);
      if (!Readable(ProjectMarker(scene.markers[0], pose, scene.camera))) continue;
      ++ground_frames;
      for (size_t m = 1; m < scene.markers.size(); ++m) together[m] += Readable(ProjectMarker(scene.markers[m], pose, scene.camera)) ? 1 : 0;
    }
    EXPECT_GE(ground_frames, 250) << "seed " << seed;
    const int fewest = *std::min_element(together.begin() + 1, together.end());
    EXPECT_GE(fewest, 10) << "seed " << seed << ": some inventory code is readable with the ground code in too few frames";
    std::printf("paper_yard seed %llu: ground code readable in %d/300 frames; inventory codes co-visible in %d to %d frames\n",
                static_cast<unsigned long long>(seed), ground_frames, fewest,
                *std::max_element(together.begin() + 1, together.end()));
  }
}

}  // namespace
}  // namespace yardstick
