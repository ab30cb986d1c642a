#include "renderer/gl/mesh_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/error.h"

namespace yardstick {
namespace {

const std::filesystem::path kAssets = YARDSTICK_ASSETS_DIR;

// Parameterised by the file name of a shipped asset.
class MeshLoaderTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshLoaderTest, LoadsWithTexturesAndZUpBounds) {
  const MeshData mesh = LoadMesh(kAssets / GetParam());
  EXPECT_GT(mesh.triangle_count(), 10u);
  for (const MeshPart& part : mesh.parts) {
    EXPECT_FALSE(part.texture_bgr.empty()) << "every shipped asset is textured";
    EXPECT_EQ(part.vertices.size() % kMeshFloatsPerVertex, 0u);
    for (uint32_t index : part.indices) ASSERT_LT(index, part.vertices.size() / kMeshFloatsPerVertex);
  }
  EXPECT_NEAR(mesh.bounds.min().z(), 0.0, 1e-6) << "assets stand on z = 0";
  EXPECT_GT(mesh.bounds.sizes().minCoeff(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Assets, MeshLoaderTest,
                         ::testing::Values("carton.obj", "pallet.obj", "drum.obj", "stacked_load.obj"),
                         [](const auto& info) { return std::filesystem::path(info.param).stem().string(); });

TEST(MeshLoaderTest, StackedLoadHasWoodAndCardboard) {
  EXPECT_EQ(LoadMesh(kAssets / "stacked_load.obj").parts.size(), 2u);
}

TEST(MeshLoaderTest, MissingFileIsInputError) { EXPECT_THROW(LoadMesh(kAssets / "no_such_mesh.obj"), InputError); }

TEST(MeshLoaderTest, AssetToObjectFitsSizeWithBaseCentreAtOrigin) {
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(3, 6, 4));
  const Eigen::Affine3d t = AssetToObject(bounds, Eigen::Vector3d(0.6, 0.4, 0.5));
  const Eigen::Vector3d lo = t * bounds.min(), hi = t * bounds.max();
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(-0.3, -0.2, 0.0)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(0.3, 0.2, 0.5)));
}

}  // namespace
}  // namespace yardstick
