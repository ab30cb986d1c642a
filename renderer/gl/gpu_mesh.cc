#include "renderer/gl/gpu_mesh.h"

#include "renderer/gl/gl_api.h"

#include <algorithm>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace yardstick {

GLuint UploadTexture(const cv::Mat& image, float max_anisotropy, bool repeat, MipFilter filter) {
  CV_Assert(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3));
  const cv::Mat packed = image.isContinuous() ? image : image.clone();
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(packed.cols, packed.rows))));
  const bool grey = packed.channels() == 1;
  glTexStorage2D(GL_TEXTURE_2D, levels, grey ? GL_R8 : GL_RGBA8, packed.cols, packed.rows);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Mip levels by area averaging on the CPU: glGenerateMipmap is a slow path in llvmpipe
  // (measured: most of a renderer's set-up time with 50 marker textures).
  cv::Mat level = packed;
  for (int i = 0; i < levels; ++i) {
    glTexSubImage2D(GL_TEXTURE_2D, i, 0, 0, level.cols, level.rows, grey ? GL_RED : GL_BGR, GL_UNSIGNED_BYTE,
                    level.data);
    if (i + 1 < levels) {
      cv::Mat next;
      cv::resize(level, next, cv::Size(std::max(1, level.cols / 2), std::max(1, level.rows / 2)), 0, 0, cv::INTER_AREA);
      level = next;
    }
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  filter == MipFilter::kTrilinear ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  if (max_anisotropy > 1.0f) glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, max_anisotropy);
  return texture;
}

GpuMeshPart UploadMeshPart(const std::vector<float>& vertices, const std::vector<uint32_t>& indices) {
  GpuMeshPart part;
  glGenVertexArrays(1, &part.vertex_array);
  glBindVertexArray(part.vertex_array);
  glGenBuffers(1, &part.vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, part.vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &part.index_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, part.index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  constexpr GLsizei stride = kMeshFloatsPerVertex * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
  part.index_count = static_cast<GLsizei>(indices.size());
  return part;
}

GpuMesh UploadMesh(const MeshData& mesh, float max_anisotropy, MipFilter filter) {
  GpuMesh gpu;
  gpu.bounds = mesh.bounds;
  for (const MeshPart& part : mesh.parts) {
    GpuMeshPart uploaded = UploadMeshPart(part.vertices, part.indices);
    uploaded.diffuse = part.diffuse;
    if (!part.texture_bgr.empty()) uploaded.texture = UploadTexture(part.texture_bgr, max_anisotropy, true, filter);
    gpu.parts.push_back(uploaded);
  }
  return gpu;
}

void DestroyGpuMesh(GpuMesh* mesh) {
  for (GpuMeshPart& part : mesh->parts) {
    glDeleteVertexArrays(1, &part.vertex_array);
    glDeleteBuffers(1, &part.vertex_buffer);
    glDeleteBuffers(1, &part.index_buffer);
    if (part.texture != 0) glDeleteTextures(1, &part.texture);
  }
  mesh->parts.clear();
}

}  // namespace yardstick
