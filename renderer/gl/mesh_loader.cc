#include "renderer/gl/mesh_loader.h"

#include <algorithm>
#include <string>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_io.h"

namespace yardstick {
namespace {

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// The diffuse texture of a material: a file next to the asset, or embedded ("*0") in glTF/GLB.
cv::Mat LoadDiffuseTexture(const aiScene& scene, const aiMaterial& material, const std::filesystem::path& asset) {
  aiString name;
  if (material.GetTextureCount(aiTextureType_DIFFUSE) == 0 && material.GetTextureCount(aiTextureType_BASE_COLOR) == 0) {
    return {};
  }
  if (material.GetTexture(aiTextureType_DIFFUSE, 0, &name) != AI_SUCCESS &&
      material.GetTexture(aiTextureType_BASE_COLOR, 0, &name) != AI_SUCCESS) {
    return {};
  }
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(name.C_Str())) {
    if (embedded->mHeight == 0) {  // compressed (PNG/JPEG bytes)
      const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8UC1, embedded->pcData);
      cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
      if (bgr.empty()) throw InputError("mesh '" + asset.string() + "': embedded texture cannot be decoded");
      return bgr;
    }
    cv::Mat bgra(static_cast<int>(embedded->mHeight), static_cast<int>(embedded->mWidth), CV_8UC4, embedded->pcData);
    cv::Mat bgr;
    cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);  // aiTexel is b, g, r, a
    return bgr;
  }
  const std::filesystem::path file = asset.parent_path() / std::filesystem::path(name.C_Str());
  try {
    return ReadImageBgr8(file);
  } catch (const InputError& e) {
    throw InputError("mesh '" + asset.string() + "': texture: " + e.what());
  }
}

}  // namespace

size_t MeshData::triangle_count() const {
  size_t n = 0;
  for (const MeshPart& part : parts) n += part.indices.size() / 3;
  return n;
}

MeshData LoadMesh(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("mesh '" + path.string() + "' not found");
  Assimp::Importer importer;
  // PreTransformVertices bakes the node hierarchy into one frame; FlipUVs makes v = 0 the
  // top image row; JoinIdenticalVertices lets GenSmoothNormals share normals only where an
  // asset's vertices are shared (hard box edges keep their own vertices, hence flat normals).
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                         aiProcess_PreTransformVertices | aiProcess_FlipUVs | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError("mesh '" + path.string() + "' cannot be read: " + importer.GetErrorString());
  }
  const std::string extension = Lower(path.extension().string());
  const bool y_up = extension == ".gltf" || extension == ".glb";

  MeshData mesh;
  std::vector<int> part_of_material(scene->mNumMaterials, -1);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& in = *scene->mMeshes[m];
    if (!(in.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // points and lines draw nothing
    int& part_index = part_of_material[in.mMaterialIndex];
    if (part_index < 0) {
      part_index = static_cast<int>(mesh.parts.size());
      MeshPart part;
      const aiMaterial& material = *scene->mMaterials[in.mMaterialIndex];
      aiColor4D colour;
      if (material.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) part.diffuse = {colour.r, colour.g, colour.b};
      part.texture_bgr = LoadDiffuseTexture(*scene, material, path);
      mesh.parts.push_back(std::move(part));
    }
    MeshPart& part = mesh.parts[part_index];
    const uint32_t base = static_cast<uint32_t>(part.vertices.size() / kMeshFloatsPerVertex);
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      Eigen::Vector3d p(in.mVertices[v].x, in.mVertices[v].y, in.mVertices[v].z);
      Eigen::Vector3d n = in.HasNormals() ? Eigen::Vector3d(in.mNormals[v].x, in.mNormals[v].y, in.mNormals[v].z)
                                          : Eigen::Vector3d::UnitZ();
      if (y_up) {  // (x, y, z)_yup -> (x, -z, y)_zup: +90 degrees about x
        p = Eigen::Vector3d(p.x(), -p.z(), p.y());
        n = Eigen::Vector3d(n.x(), -n.z(), n.y());
      }
      const bool has_uv = in.HasTextureCoords(0);
      const float uv[2] = {has_uv ? in.mTextureCoords[0][v].x : 0.0f, has_uv ? in.mTextureCoords[0][v].y : 0.0f};
      mesh.bounds.extend(p);
      part.vertices.insert(part.vertices.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                 static_cast<float>(p.z()), static_cast<float>(n.x()),
                                                 static_cast<float>(n.y()), static_cast<float>(n.z()), uv[0], uv[1]});
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) part.indices.push_back(base + face.mIndices[k]);
    }
  }
  std::erase_if(mesh.parts, [](const MeshPart& part) { return part.indices.empty(); });
  if (mesh.parts.empty()) throw InputError("mesh '" + path.string() + "' holds no triangles");
  return mesh;
}

Eigen::Affine3d AssetToObject(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& size_m) {
  const Eigen::Vector3d extent = bounds.sizes();
  Eigen::Vector3d scale;
  for (int i = 0; i < 3; ++i) scale[i] = extent[i] > 1e-12 ? size_m[i] / extent[i] : 1.0;
  const Eigen::Vector3d base_centre(bounds.center().x(), bounds.center().y(), bounds.min().z());
  return Eigen::Scaling(scale) * Eigen::Translation3d(-base_centre);
}

}  // namespace yardstick
