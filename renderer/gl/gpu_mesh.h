#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include "renderer/gl/gl_api.h"

#include "renderer/gl/mesh_loader.h"

namespace yardstick {

// How a texture is minified. Trilinear for markers, whose sharpness is the point; nearest
// mip level (bilinear within it) for floor and meshes, a fifth cheaper on llvmpipe.
enum class MipFilter { kTrilinear, kNearestLevel };

// A mipmapped 2D texture from an 8UC1 or 8UC3 (BGR) image uploaded top row first, with
// anisotropic filtering up to `max_anisotropy` (1 = off). Colour is stored as RGBA8, the
// layout llvmpipe samples fastest.
GLuint UploadTexture(const cv::Mat& image, float max_anisotropy, bool repeat, MipFilter filter);

// One material's triangles in GL buffers.
struct GpuMeshPart {
  GLuint vertex_array = 0;
  GLuint vertex_buffer = 0;
  GLuint index_buffer = 0;
  GLsizei index_count = 0;
  GLuint texture = 0;  // 0 when untextured
  Eigen::Vector3f diffuse = Eigen::Vector3f::Ones();
};

struct GpuMesh {
  std::vector<GpuMeshPart> parts;
  Eigen::AlignedBox3d bounds;
};

// Vertices in the MeshPart layout (position, normal, texture coordinates).
GpuMeshPart UploadMeshPart(const std::vector<float>& vertices, const std::vector<uint32_t>& indices);
GpuMesh UploadMesh(const MeshData& mesh, float max_anisotropy, MipFilter filter);
void DestroyGpuMesh(GpuMesh* mesh);

}  // namespace yardstick
