// The OpenGL backends of FrameRenderer (OSMesa, EGL: gl_context.h): draws a static Scene (ground, meshes, markers) from
// any camera pose into an offscreen framebuffer and reads back colour, instance mask and depth.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/qr_symbol.h"
#include "renderer/frame_renderer.h"
#include "renderer/gl/gl_api.h"
#include "renderer/gl/gl_context.h"
#include "renderer/gl/gl_program.h"
#include "renderer/gl/gl_projection.h"
#include "renderer/gl/gpu_mesh.h"
#include "renderer/gl/ground_texture.h"
#include "renderer/gl/marker_texture.h"
#include "renderer/gl/mesh_loader.h"
#include "renderer/gl/shaders.h"
#include "renderer/gl/shadow_map.h"
#include "renderer/scene.h"
#include "renderer/sensor/ideal_canvas.h"

namespace yardstick {
namespace {

constexpr double kNearM = 0.02;
constexpr int kShadowMapSize = 2048;
// No anisotropic filtering anywhere. On the floor and the meshes it is slow in llvmpipe (8x
// triples the frame time). On the markers Mesa 22.3's llvmpipe draws the module edges on sheet
// grid lines 2, 8 and 20 about one mip texel late when it is on (measured with
// bench/estimate/pattern_points_bench, sensor off: 0.64 px RMS on those lines with 16x,
// 0.07 px with 1x, every other line 0.07 px either way), a geometric bias in every rendered
// code. Geometry matters more to this bench than the slight extra blur of oblique views.
constexpr float kMarkerAnisotropy = 1.0f;
constexpr float kSurfaceAnisotropy = 1.0f;
// Linear-light sky behind everything the floor does not cover (horizon views).
constexpr float kSkyRgb[3] = {0.72f, 0.80f, 0.88f};

bool HasExtension(const char* name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const char* extension = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (extension != nullptr && std::strcmp(extension, name) == 0) return true;
  }
  return false;
}

void SetMatrix4(GLint location, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();
  glUniformMatrix4fv(location, 1, GL_FALSE, f.data());  // Eigen is column-major, as GL expects
}

void SetMatrix3(GLint location, const Eigen::Matrix3d& m) {
  const Eigen::Matrix3f f = m.cast<float>();
  glUniformMatrix3fv(location, 1, GL_FALSE, f.data());
}

// Uniforms every surface program shares (vertex transform, lighting, shadows).
struct SurfaceProgram {
  GLuint program = 0;
  GLint clip_from_model = -1, camera_z_from_model = -1, shadow_from_model = -1, world_normal_from_model = -1;
  GLint uv_scale = -1, to_sun = -1, sun_intensity = -1, ambient = -1, shadows = -1, shadow_bias = -1;
  GLint shadow_map = -1, albedo = -1;

  void Init(const std::string& name, const std::string& fragment_source,
            const std::string& vertex_source = SurfaceVertexShader()) {
    program = LinkProgram(name, vertex_source, fragment_source);
    clip_from_model = UniformLocation(program, "u_clip_from_model");
    camera_z_from_model = UniformLocation(program, "u_camera_z_from_model");
    shadow_from_model = UniformLocation(program, "u_shadow_from_model");
    world_normal_from_model = UniformLocation(program, "u_world_normal_from_model");
    uv_scale = UniformLocation(program, "u_uv_scale");
    to_sun = UniformLocation(program, "u_to_sun_world");
    sun_intensity = UniformLocation(program, "u_sun_intensity");
    ambient = UniformLocation(program, "u_ambient");
    shadows = UniformLocation(program, "u_shadows");
    shadow_bias = UniformLocation(program, "u_shadow_bias");
    shadow_map = UniformLocation(program, "u_shadow_map");
    albedo = UniformLocation(program, "u_albedo");
  }
};

// An instance of a GPU mesh in the world.
struct BoundingSphere {
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct ObjectInstance {
  int mesh = 0;
  Eigen::Matrix4d world_from_model;
  Eigen::Vector3f colour;
  BoundingSphere bounds;
};

struct MarkerInstance {
  GLuint texture = 0;
  Eigen::Matrix4d world_from_model;  // marker pose with the side as a uniform scale
  GLuint mask_id = 0;
  BoundingSphere bounds;
  // Its own mesh when the sheet is bent or not of 29 modules (vertex_array 0: the shared
  // flat version-3 sheet).
  GpuMeshPart own_sheet;
  int symbol_modules = kQrModules;
};

// The view volume of image rows [first_row, last_row) as inward half-spaces n . p >= 0 in the
// camera frame (the four edges through the optical centre) plus the near plane. Culling what
// lies outside saves llvmpipe the per-triangle set-up of everything behind or beside the camera
// (and, for a rolling-shutter band, above and below its rows).
class ViewFrustum {
 public:
  ViewFrustum(const CameraModel& camera, const Pose& T_camera_world, double near_m, int first_row, int last_row)
      : T_camera_world_(T_camera_world), near_m_(near_m) {
    // u >= -0.5: fx x + (cx + 0.5) z >= 0, and likewise for the other edges.
    const double left = camera.cx + 0.5, right = camera.width - 0.5 - camera.cx;
    const double top = camera.cy - first_row + 0.5, bottom = last_row - 0.5 - camera.cy;
    planes_[0] = Eigen::Vector3d(camera.fx, 0, left).normalized();
    planes_[1] = Eigen::Vector3d(-camera.fx, 0, right).normalized();
    planes_[2] = Eigen::Vector3d(0, camera.fy, top).normalized();
    planes_[3] = Eigen::Vector3d(0, -camera.fy, bottom).normalized();
  }
  bool MayShow(const BoundingSphere& sphere) const {
    const Eigen::Vector3d c = T_camera_world_ * sphere.centre_world;
    if (c.z() < near_m_ - sphere.radius) return false;
    for (const Eigen::Vector3d& n : planes_) {
      if (n.dot(c) < -sphere.radius) return false;
    }
    return true;
  }

 private:
  Pose T_camera_world_;
  double near_m_;
  std::array<Eigen::Vector3d, 4> planes_;
};

BoundingSphere SphereAround(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  BoundingSphere sphere;
  sphere.centre_world = box.center();
  for (const Eigen::Vector3d& p : points) sphere.radius = std::max(sphere.radius, (p - sphere.centre_world).norm());
  sphere.radius += 1e-6;
  return sphere;
}

class GlRenderer final : public FrameRenderer {
 public:
  GlRenderer(const Scene& scene, std::unique_ptr<GlContext> context);
  ~GlRenderer() override;
  RenderedView Render(const Pose& T_world_camera, bool with_depth) override;
  RenderedView RenderRows(const Pose& T_world_camera, bool with_depth, int first_row, int last_row) override;

 private:
  RenderedView Draw(const Pose& T_world_camera, bool with_depth, int first_row, int last_row);
  void CreateFramebuffer();
  void LoadScene(const Scene& scene);
  void DrawShadowMap();
  void SetCommonUniforms(const SurfaceProgram& p) const;
  void SetTransformUniforms(const SurfaceProgram& p, const Eigen::Matrix4d& clip_from_world,
                            const Eigen::Matrix4d& camera_from_world, const Eigen::Matrix4d& world_from_model) const;

  CameraModel camera_;  // what is drawn: the scene camera's ideal (pinhole) canvas
  LightingSpec lighting_;
  std::unique_ptr<GlContext> context_;
  float anisotropy_ = 1.0f;
  std::vector<int> draw_order_;

  SurfaceProgram ground_program_, object_program_, marker_program_;
  GLint object_textured_ = -1, object_colour_ = -1;
  GLint marker_mask_id_ = -1, marker_sheet_modules_ = -1, marker_quiet_modules_ = -1, marker_symbol_modules_ = -1;
  bool laminated_ = false;  // code sheets under a glossy film (lighting.code_specular > 0)
  GLint marker_world_from_model_ = -1, marker_camera_world_ = -1, marker_specular_ = -1, marker_roughness_ = -1;
  GLuint shadow_program_ = 0;
  GLint shadow_clip_from_model_ = -1;

  GLuint framebuffer_ = 0, colour_buffer_ = 0, mask_buffer_ = 0, depth_colour_buffer_ = 0, depth_buffer_ = 0;

  GpuMeshPart ground_;
  GLuint ground_texture_ = 0;
  GLuint ground_variation_ = 0;
  GLint ground_variation_unit_ = -1;
  double ground_tile_m_ = 2.0;
  GpuMeshPart marker_sheet_;  // unit side; scaled per marker
  std::vector<GpuMesh> meshes_;
  std::vector<ObjectInstance> objects_;
  std::vector<MarkerInstance> markers_;

  bool shadows_ = false;
  ShadowMapTarget shadow_map_;
  Eigen::Matrix4d shadow_from_world_ = Eigen::Matrix4d::Identity();
  float shadow_bias_ = 0.0f;
};

// With lens distortion the backend draws the larger ideal canvas (renderer/sensor/ideal_canvas.h),
// so the sensor model's distortion finds a source for every camera pixel.
GlRenderer::GlRenderer(const Scene& scene, std::unique_ptr<GlContext> context)
    : camera_(IdealCanvas(scene.camera)), lighting_(scene.lighting), context_(std::move(context)) {
  scene.camera.Check();
  const CurrentForCall current(*context_);
  if (HasExtension("GL_ARB_texture_filter_anisotropic") || HasExtension("GL_EXT_texture_filter_anisotropic")) {
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &anisotropy_);
  }

  ground_program_.Init("ground", GroundFragmentShader());
  object_program_.Init("object", ObjectFragmentShader());
  object_textured_ = UniformLocation(object_program_.program, "u_textured");
  object_colour_ = UniformLocation(object_program_.program, "u_colour");
  ground_variation_unit_ = UniformLocation(ground_program_.program, "u_variation");
  laminated_ = scene.lighting.code_specular > 0.0;
  if (laminated_) {
    marker_program_.Init("laminated marker", MarkerFragmentShader(true), LaminatedMarkerVertexShader());
    marker_world_from_model_ = UniformLocation(marker_program_.program, "u_world_from_model");
    marker_camera_world_ = UniformLocation(marker_program_.program, "u_camera_world");
    marker_specular_ = UniformLocation(marker_program_.program, "u_code_specular");
    marker_roughness_ = UniformLocation(marker_program_.program, "u_code_roughness");
  } else {
    marker_program_.Init("marker", MarkerFragmentShader());
  }
  marker_mask_id_ = UniformLocation(marker_program_.program, "u_mask_id");
  marker_sheet_modules_ = UniformLocation(marker_program_.program, "u_sheet_modules");
  marker_quiet_modules_ = UniformLocation(marker_program_.program, "u_quiet_modules");
  marker_symbol_modules_ = UniformLocation(marker_program_.program, "u_symbol_modules");
  shadow_program_ = LinkProgram("shadow", ShadowVertexShader(), ShadowFragmentShader());
  shadow_clip_from_model_ = UniformLocation(shadow_program_, "u_clip_from_model");

  CreateFramebuffer();
  LoadScene(scene);
  if (shadows_) DrawShadowMap();
  if (glGetError() != GL_NO_ERROR)
    throw std::runtime_error(std::string(context_->backend()) + ": GL error while setting up the scene");
}

GlRenderer::~GlRenderer() {
  try {
    context_->MakeCurrent();
  } catch (...) {
    return;  // the context is destroyed with everything in it anyway
  }
  for (GpuMesh& mesh : meshes_) DestroyGpuMesh(&mesh);
  for (const MarkerInstance& marker : markers_) glDeleteTextures(1, &marker.texture);
  GpuMesh own_sheets;
  for (const MarkerInstance& marker : markers_) {
    if (marker.own_sheet.vertex_array != 0) own_sheets.parts.push_back(marker.own_sheet);
  }
  DestroyGpuMesh(&own_sheets);
  glDeleteTextures(1, &ground_variation_);
  GpuMesh singles;
  singles.parts = {ground_, marker_sheet_};
  singles.parts[0].texture = ground_texture_;
  DestroyGpuMesh(&singles);
  DestroyShadowMapTarget(&shadow_map_);
  const GLuint renderbuffers[] = {colour_buffer_, mask_buffer_, depth_colour_buffer_, depth_buffer_};
  glDeleteRenderbuffers(4, renderbuffers);
  glDeleteFramebuffers(1, &framebuffer_);
  for (GLuint program : {ground_program_.program, object_program_.program, marker_program_.program, shadow_program_}) {
    glDeleteProgram(program);
  }
}

void GlRenderer::CreateFramebuffer() {
  const int w = camera_.width, h = camera_.height;
  const auto make = [&](GLenum format) {
    GLuint buffer = 0;
    glGenRenderbuffers(1, &buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    return buffer;
  };
  colour_buffer_ = make(GL_RGBA8);
  mask_buffer_ = make(GL_R16UI);
  depth_colour_buffer_ = make(GL_R32F);
  depth_buffer_ = make(GL_DEPTH_COMPONENT32F);
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_buffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, mask_buffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_RENDERBUFFER, depth_colour_buffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error(std::string(context_->backend()) + ": render framebuffer incomplete");
  }
}

void GlRenderer::LoadScene(const Scene& scene) {
  // Ground: one quad; texture coordinates in tiles, scaled in the shader by u_uv_scale.
  const float e = static_cast<float>(scene.ground.half_extent_m);
  const std::vector<float> ground_vertices = {-e, -e, 0, 0, 0, 1, -e, -e, e,  -e, 0, 0, 0, 1, e,  -e,
                                              e,  e,  0, 0, 0, 1, e,  e,  -e, e,  0, 0, 0, 1, -e, e};
  ground_ = UploadMeshPart(ground_vertices, {0, 1, 2, 0, 2, 3});
  ground_texture_ = UploadTexture(MakeGroundTexture(scene.ground), std::min(anisotropy_, kSurfaceAnisotropy), true,
                                  MipFilter::kNearestLevel);
  {
    ground_variation_ = UploadTexture(MakeGroundVariation(), 1.0f, true, MipFilter::kNearestLevel);
    glBindTexture(GL_TEXTURE_2D, ground_variation_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  }
  ground_tile_m_ = scene.ground.texture_tile_m > 0.0 ? scene.ground.texture_tile_m : 2.0;

  const std::vector<float> sheet = MarkerSheetVertices(1.0);
  marker_sheet_ =
      UploadMeshPart(sheet, std::vector<uint32_t>(std::begin(kMarkerSheetIndices), std::end(kMarkerSheetIndices)));

  std::map<std::filesystem::path, int> mesh_of_asset;
  std::vector<Eigen::Vector3d> caster_points;
  for (const ObjectSpec& object : scene.objects) {
    const std::filesystem::path key = std::filesystem::weakly_canonical(object.asset);
    auto found = mesh_of_asset.find(key);
    if (found == mesh_of_asset.end()) {
      meshes_.push_back(
          UploadMesh(LoadMesh(object.asset), std::min(anisotropy_, kSurfaceAnisotropy), MipFilter::kNearestLevel));
      found = mesh_of_asset.emplace(key, static_cast<int>(meshes_.size()) - 1).first;
    }
    const GpuMesh& mesh = meshes_[found->second];
    ObjectInstance instance;
    instance.mesh = found->second;
    instance.world_from_model = (object.T_world_object * AssetToObject(mesh.bounds, object.size_m)).matrix();
    instance.colour = object.colour_rgb.cast<float>();
    std::vector<Eigen::Vector3d> corners;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p = mesh.bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
      corners.push_back((instance.world_from_model * p.homogeneous()).head<3>());
    }
    instance.bounds = SphereAround(corners);
    caster_points.insert(caster_points.end(), corners.begin(), corners.end());
    objects_.push_back(instance);
  }

  for (const MarkerSpec& marker : scene.markers) {
    MarkerInstance instance;
    const int modules = marker.qr.modules();
    instance.symbol_modules = modules;
    instance.texture = UploadTexture(MarkerSheetImage(marker.payload, marker.qr),
                                     std::min(anisotropy_, kMarkerAnisotropy), false, MipFilter::kTrilinear);
    instance.world_from_model = (marker.T_world_marker * Eigen::Scaling(marker.side_m)).matrix();
    instance.mask_id = static_cast<GLuint>(marker.mask_id);
    std::vector<Eigen::Vector3d> corners;
    if (marker.bend_deg != 0.0) {
      // Unit side like the flat sheet: bending scales with the sheet, so world_from_model's
      // scaling makes it the marker's own curl.
      const SheetMesh bent = BentMarkerSheetMesh(1.0, marker.bend_deg, modules);
      instance.own_sheet = UploadMeshPart(bent.vertices, bent.indices);
      for (size_t k = 0; k < bent.vertices.size(); k += kMeshFloatsPerVertex) {
        const Eigen::Vector3d p(bent.vertices[k], bent.vertices[k + 1], bent.vertices[k + 2]);
        corners.push_back((instance.world_from_model * p.homogeneous()).head<3>());
      }
    }
    const std::vector<float> flat = modules == kQrModules ? sheet : MarkerSheetVertices(1.0, modules);
    if (marker.bend_deg == 0.0 && modules != kQrModules) {
      instance.own_sheet =
          UploadMeshPart(flat, std::vector<uint32_t>(std::begin(kMarkerSheetIndices), std::end(kMarkerSheetIndices)));
    }
    for (int k = 0; k < 4 && marker.bend_deg == 0.0; ++k) {
      const Eigen::Vector3d p(flat[k * kMeshFloatsPerVertex], flat[k * kMeshFloatsPerVertex + 1], 0.0);
      corners.push_back((instance.world_from_model * p.homogeneous()).head<3>());
    }
    instance.bounds = SphereAround(corners);
    markers_.push_back(instance);
  }

  shadows_ = scene.lighting.shadows && !caster_points.empty() && scene.lighting.sun_intensity > 0.0 &&
             scene.lighting.sun_direction_world.norm() > 0.0;
  if (shadows_) {
    shadow_from_world_ = FitSunShadowMatrix(caster_points, scene.lighting.sun_direction_world);
    // A few millimetres along the sun, in map depth units: keeps lit faces from shadowing
    // themselves without detaching shadows from their casters.
    shadow_bias_ = static_cast<float>(0.004 * shadow_from_world_.block<1, 3>(2, 0).norm());
    shadow_map_ = CreateShadowMapTarget(kShadowMapSize);
  }
}

void GlRenderer::DrawShadowMap() {
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_map_.framebuffer);
  glViewport(0, 0, shadow_map_.size, shadow_map_.size);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);
  glUseProgram(shadow_program_);
  // Map coordinates [0,1]^2 to clip [-1,1]^2; depth stays in [0,1] (ZERO_TO_ONE).
  Eigen::Matrix4d clip_from_map = Eigen::Matrix4d::Identity();
  clip_from_map(0, 0) = clip_from_map(1, 1) = 2.0;
  clip_from_map(0, 3) = clip_from_map(1, 3) = -1.0;
  for (const ObjectInstance& object : objects_) {
    SetMatrix4(shadow_clip_from_model_, clip_from_map * shadow_from_world_ * object.world_from_model);
    for (const GpuMeshPart& part : meshes_[object.mesh].parts) {
      glBindVertexArray(part.vertex_array);
      glDrawElements(GL_TRIANGLES, part.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glFinish();
}

void GlRenderer::SetCommonUniforms(const SurfaceProgram& p) const {
  glUseProgram(p.program);
  const Eigen::Vector3f to_sun = (-lighting_.sun_direction_world.normalized()).cast<float>();
  glUniform3f(p.to_sun, to_sun.x(), to_sun.y(), to_sun.z());
  glUniform1f(p.sun_intensity, static_cast<float>(lighting_.sun_intensity));
  glUniform1f(p.ambient, static_cast<float>(lighting_.ambient));
  glUniform1i(p.shadows, shadows_ ? 1 : 0);
  glUniform1f(p.shadow_bias, shadow_bias_);
  glUniform1i(p.albedo, 0);
  glUniform1i(p.shadow_map, 1);
  glUniform2f(p.uv_scale, 1.0f, 1.0f);
}

void GlRenderer::SetTransformUniforms(const SurfaceProgram& p, const Eigen::Matrix4d& clip_from_world,
                                      const Eigen::Matrix4d& camera_from_world,
                                      const Eigen::Matrix4d& world_from_model) const {
  // Products in double: only the final, camera-relative matrices meet float precision.
  SetMatrix4(p.clip_from_model, clip_from_world * world_from_model);
  const Eigen::Vector4f z_row = (camera_from_world * world_from_model).row(2).transpose().cast<float>();
  glUniform4f(p.camera_z_from_model, z_row[0], z_row[1], z_row[2], z_row[3]);
  SetMatrix4(p.shadow_from_model, shadow_from_world_ * world_from_model);
  SetMatrix3(p.world_normal_from_model, world_from_model.topLeftCorner<3, 3>().inverse().transpose());
}

RenderedView GlRenderer::Render(const Pose& T_world_camera, bool with_depth) {
  return Draw(T_world_camera, with_depth, 0, camera_.height);
}

RenderedView GlRenderer::RenderRows(const Pose& T_world_camera, bool with_depth, int first_row, int last_row) {
  if (first_row < 0 || last_row > camera_.height || first_row >= last_row) {
    throw std::invalid_argument("GlRenderer::RenderRows: rows [" + std::to_string(first_row) + ", " +
                                std::to_string(last_row) + ") outside the image");
  }
  return Draw(T_world_camera, with_depth, first_row, last_row);
}

// Window row j is image row j (gl_projection.h), so a row range is a scissor box; clears and
// fragments outside it are skipped, those inside come out as in the full image.
RenderedView GlRenderer::Draw(const Pose& T_world_camera, bool with_depth, int first_row, int last_row) {
  const CurrentForCall current(*context_);
  const int w = camera_.width, h = last_row - first_row;
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, w, camera_.height);
  const bool banded = first_row > 0 || last_row < camera_.height;
  if (banded) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, first_row, w, h);
  }
  const GLenum all_targets[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  const GLenum no_depth[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_NONE};
  glDrawBuffers(3, with_depth ? all_targets : no_depth);

  const float sky_bgra[4] = {kSkyRgb[2], kSkyRgb[1], kSkyRgb[0], 1.0f};
  const GLuint no_marker[4] = {0, 0, 0, 0};
  const float far[4] = {std::numeric_limits<float>::infinity(), 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, sky_bgra);
  glClearBufferuiv(GL_COLOR, 1, no_marker);
  if (with_depth) glClearBufferfv(GL_COLOR, 2, far);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);  // reversed Z
  glDepthMask(GL_TRUE);
  const float zero = 0.0f;
  glClearBufferfv(GL_DEPTH, 0, &zero);
  glFrontFace(GL_CW);  // the projection mirrors y (see gl_projection.h)

  const Pose T_camera_world = T_world_camera.inverse();
  const Eigen::Matrix4d camera_from_world = T_camera_world.matrix();
  const ViewFrustum frustum(camera_, T_camera_world, kNearM, first_row, last_row);
  const Eigen::Matrix4d clip_from_world = GlProjectionFromCamera(camera_, kNearM) * camera_from_world;
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, shadows_ ? shadow_map_.texture : 0);
  glActiveTexture(GL_TEXTURE0);

  // Occluders first, the floor last: early depth testing then skips most floor fragments.
  glDisable(GL_CULL_FACE);
  SetCommonUniforms(object_program_);
  // Nearest first, so early depth testing spares the shading of what they hide.
  draw_order_.clear();
  std::vector<double> distance(objects_.size());
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (!frustum.MayShow(objects_[i].bounds)) continue;
    distance[i] = (T_camera_world * objects_[i].bounds.centre_world).norm() - objects_[i].bounds.radius;
    draw_order_.push_back(static_cast<int>(i));
  }
  std::stable_sort(draw_order_.begin(), draw_order_.end(), [&](int a, int b) { return distance[a] < distance[b]; });
  for (const int index : draw_order_) {
    const ObjectInstance& object = objects_[index];
    SetTransformUniforms(object_program_, clip_from_world, camera_from_world, object.world_from_model);
    for (const GpuMeshPart& part : meshes_[object.mesh].parts) {
      const Eigen::Vector3f colour = part.texture != 0 ? part.diffuse : object.colour;
      glUniform3f(object_colour_, colour.x(), colour.y(), colour.z());
      glUniform1i(object_textured_, part.texture != 0 ? 1 : 0);
      glBindTexture(GL_TEXTURE_2D, part.texture);
      glBindVertexArray(part.vertex_array);
      glDrawElements(GL_TRIANGLES, part.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }

  // Markers lie on floors and faces: bias their depth towards the camera (reversed Z: a
  // positive offset is nearer) rather than move them, so the geometry stays exact.
  glEnable(GL_CULL_FACE);  // printed on one side only
  glCullFace(GL_BACK);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 8.0f);
  SetCommonUniforms(marker_program_);
  glUniform1f(marker_quiet_modules_, static_cast<float>(kQuietZoneModules));
  if (laminated_) {
    const Eigen::Vector3f eye = T_world_camera.translation().cast<float>();
    glUniform3f(marker_camera_world_, eye.x(), eye.y(), eye.z());
    glUniform1f(marker_specular_, static_cast<float>(lighting_.code_specular));
    glUniform1f(marker_roughness_, static_cast<float>(lighting_.code_roughness));
  }
  glBindVertexArray(marker_sheet_.vertex_array);
  for (const MarkerInstance& marker : markers_) {
    if (!frustum.MayShow(marker.bounds)) continue;
    SetTransformUniforms(marker_program_, clip_from_world, camera_from_world, marker.world_from_model);
    if (laminated_) SetMatrix4(marker_world_from_model_, marker.world_from_model);
    glUniform1ui(marker_mask_id_, marker.mask_id);
    glUniform1f(marker_sheet_modules_, static_cast<float>(marker.symbol_modules + 2 * kQuietZoneModules));
    glUniform1f(marker_symbol_modules_, static_cast<float>(marker.symbol_modules));
    glBindTexture(GL_TEXTURE_2D, marker.texture);
    const bool own = marker.own_sheet.vertex_array != 0;
    const GpuMeshPart& sheet = own ? marker.own_sheet : marker_sheet_;
    if (own) glBindVertexArray(sheet.vertex_array);
    glDrawElements(GL_TRIANGLES, sheet.index_count, GL_UNSIGNED_INT, nullptr);
    if (own) glBindVertexArray(marker_sheet_.vertex_array);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_CULL_FACE);

  SetCommonUniforms(ground_program_);
  const float uv_scale = static_cast<float>(1.0 / ground_tile_m_);
  glUniform2f(ground_program_.uv_scale, uv_scale, uv_scale);
  glUniform1i(ground_variation_unit_, 2);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, ground_variation_);
  glActiveTexture(GL_TEXTURE0);
  SetTransformUniforms(ground_program_, clip_from_world, camera_from_world, Eigen::Matrix4d::Identity());
  glBindTexture(GL_TEXTURE_2D, ground_texture_);
  glBindVertexArray(ground_.vertex_array);
  glDrawElements(GL_TRIANGLES, ground_.index_count, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);

  // Window row j is image row j (gl_projection.h), so the read-back buffers are top-down.
  RenderedView view;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  cv::Mat bgra(h, w, CV_8UC4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, first_row, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bgra.data);
  cv::cvtColor(bgra, view.image, cv::COLOR_BGRA2BGR);
  view.instance_mask.create(h, w, CV_16UC1);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, first_row, w, h, GL_RED_INTEGER, GL_UNSIGNED_SHORT, view.instance_mask.data);
  if (with_depth) {
    view.depth.create(h, w, CV_32FC1);
    glReadBuffer(GL_COLOR_ATTACHMENT2);
    glReadPixels(0, first_row, w, h, GL_RED, GL_FLOAT, view.depth.data);
  }
  if (banded) glDisable(GL_SCISSOR_TEST);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    throw std::runtime_error(std::string(context_->backend()) + ": GL error " + std::to_string(error) +
                             " while rendering");
  }
  return view;
}

}  // namespace

std::unique_ptr<FrameRenderer> MakeGlRenderer(const Scene& scene, RenderBackend backend) {
  return std::make_unique<GlRenderer>(scene, backend == RenderBackend::kEgl ? MakeEglContext() : MakeOsmesaContext());
}

std::unique_ptr<FrameRenderer> MakeOsmesaRenderer(const Scene& scene) {
  return MakeGlRenderer(scene, RenderBackend::kOsmesa);
}

}  // namespace yardstick
