#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace yardstick {

// One material's triangles. Vertices interleave position (3), normal (3) and texture
// coordinates (2) as floats; texture coordinates have v = 0 at the image's top row, so an
// image uploaded top row first needs no flip.
struct MeshPart {
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
  cv::Mat texture_bgr;  // 8UC3 diffuse texture, empty when the material has none
  Eigen::Vector3f diffuse = Eigen::Vector3f::Ones();
};

// An asset in its own frame, z up. OBJ and PLY are taken as z-up (as scenes/assets are
// authored); glTF is y-up by its specification and is turned to z-up here.
struct MeshData {
  std::vector<MeshPart> parts;
  Eigen::AlignedBox3d bounds;  // of every vertex, in the z-up frame
  size_t triangle_count() const;
};

inline constexpr int kMeshFloatsPerVertex = 8;

// Loads OBJ (+MTL), glTF/GLB or PLY through assimp, with diffuse textures resolved relative
// to the asset. Throws InputError naming the file when it cannot be read or holds no triangles.
MeshData LoadMesh(const std::filesystem::path& path);

// Object -> asset-frame scaling that makes the asset's bounding box `size_m` with its base
// centre (x, y centre, lowest z) at the object origin: p_object = S (p_asset - base_centre).
// An axis of zero extent keeps scale 1.
Eigen::Affine3d AssetToObject(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& size_m);

}  // namespace yardstick
