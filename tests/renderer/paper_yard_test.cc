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
      for (size_t m = 1; m < scene.markers.size(); ++m)
        together[m] += Readable(ProjectMarker(scene.markers[m], pose, scene.camera)) ? 1 : 0;
    }
    EXPECT_GE(ground_frames, 250) << "seed " << seed;
    const int fewest = *std::min_element(together.begin() + 1, together.end());
    EXPECT_GE(fewest, 10) << "seed " << seed
                          << ": some inventory code is readable with the ground code in too few frames";
    std::printf(
        "paper_yard seed %llu: ground code readable in %d/300 frames; inventory codes co-visible in %d to %d frames\n",
        static_cast<unsigned long long>(seed), ground_frames, fewest,
        *std::max_element(together.begin() + 1, together.end()));
  }
}

// scenes/paper_yard_references.yaml: four floor references and one upright, each readable in a
// useful share of the flight (docs/design/best-estimator.md measures --all-references on it).
// A Monte Carlo user sweeps seeds: the default yard lays out for every one (no rendering).
TEST(PaperYardTest, LaysOutForSeeds0To99) {
  const std::filesystem::path scene_file = std::filesystem::path(YARDSTICK_SOURCE_DIR) / "scenes" / "paper_yard.yaml";
  for (uint64_t seed = 0; seed < 100; ++seed) {
    try {
      const Scene scene = LoadSceneFile(scene_file, seed);
      EXPECT_EQ(scene.objects.size(), 10u) << "seed " << seed;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "seed " << seed << ": " << e.what();
    }
  }
}

TEST(PaperYardTest, ReferencesSceneShowsEveryReference) {
  const Scene scene =
      LoadSceneFile(std::filesystem::path(YARDSTICK_SOURCE_DIR) / "scenes" / "paper_yard_references.yaml", 3);
  const Trajectory trajectory(scene.trajectory);
  std::vector<const MarkerSpec*> references;
  int inventory = 0;
  for (const MarkerSpec& m : scene.markers) {
    if (m.kind == MarkerKind::kGround) references.push_back(&m);
    inventory += m.kind == MarkerKind::kInventory ? 1 : 0;
  }
  EXPECT_EQ(inventory, 50);
  ASSERT_EQ(references.size(), 5u);
  EXPECT_EQ(references.back()->payload, "YS1:G:R1:+1300:+0:+500:0:200");
  EXPECT_NEAR(references.back()->T_world_marker.linear()(2, 1), 1.0, 1e-12);  // upright: marker y is world z
  std::vector<int> readable(references.size(), 0);
  int two_or_more = 0;
  for (int i = 0; i < scene.frame_count; ++i) {
    const Pose pose = trajectory.PoseAt(i / scene.fps);
    int in_frame = 0;
    for (size_t r = 0; r < references.size(); ++r) {
      const bool ok = Readable(ProjectMarker(*references[r], pose, scene.camera));
      readable[r] += ok;
      in_frame += ok;
    }
    two_or_more += in_frame >= 2;
  }
  std::printf("paper_yard_references: readable frames per reference");
  for (int n : readable) std::printf(" %d", n);
  std::printf("; %d frames with two or more\n", two_or_more);
  for (size_t r = 0; r + 1 < references.size(); ++r) EXPECT_GE(readable[r], 150) << references[r]->payload;
  EXPECT_GE(readable.back(), 20) << "the upright reference";
  EXPECT_GE(two_or_more, 200);
}

}  // namespace
}  // namespace yardstick
