// Ground truth must land on the rendered pixels: corners measured from the instance mask (by
// fitting lines to its edges, a path independent of the renderer's geometry code) against
// CameraModel::Project of the marker corners; masks against the projected polygon; depth
// against the camera-frame z; the symbol's modules against the QR matrix.

#include <array>
#include <cmath>
#include <ostream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/marker_geometry.h"
#include "core/qr_symbol.h"
#include "renderer/frame_renderer.h"
#include "renderer/scene.h"
#include "renderer/sensor/ideal_canvas.h"
#include "renderer/sensor/sensor_model.h"
#include "tests/renderer_gl/test_scene.h"

namespace yardstick {
namespace {

using testing::LookAt;
using testing::OneMarkerScene;

std::array<Eigen::Vector2d, 4> ProjectedQuad(const Scene& scene, const MarkerSpec& marker, const Pose& T_world_camera) {
  std::array<Eigen::Vector2d, 4> quad;
  const auto corners = QuadCornersInMarker(marker.side_m);
  for (int i = 0; i < 4; ++i) {
    quad[i] = scene.camera.Project(T_world_camera.inverse() * (marker.T_world_marker * corners[i]));
  }
  return quad;
}

// Pixels whose centre lies inside the convex polygon (the ideal point-sampled mask).
cv::Mat PolygonMask(const std::array<Eigen::Vector2d, 4>& quad, cv::Size size) {
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  double orientation = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = quad[i], b = quad[(i + 1) % 4];
    orientation += a.x() * b.y() - a.y() * b.x();
  }
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      bool inside = true;
      for (int i = 0; i < 4 && inside; ++i) {
        const Eigen::Vector2d a = quad[i], b = quad[(i + 1) % 4];
        const double cross = (b.x() - a.x()) * (v - a.y()) - (b.y() - a.y()) * (u - a.x());
        inside = cross * orientation >= 0;
      }
      if (inside) mask.at<uint8_t>(v, u) = 1;
    }
  }
  return mask;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either > 0 ? both / either : 1.0;
}

// Corners of the mask's quadrilateral: edge points are midpoints between 4-neighbour pixel
// pairs that straddle the boundary (unbiased for the true edge), grouped by the side of a rough
// polygon they lie nearest, fitted with lines, and adjacent lines intersected.
std::array<Eigen::Vector2d, 4> MeasureCornersFromMask(const cv::Mat& binary,
                                                      const std::array<Eigen::Vector2d, 4>& rough) {
  std::array<std::vector<cv::Point2f>, 4> side_points;
  const auto add = [&](double x, double y) {
    int best = -1;
    double best_distance = 1e9;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = rough[i], b = rough[(i + 1) % 4];
      const Eigen::Vector2d d = (b - a).normalized();
      const Eigen::Vector2d p(x, y);
      const double t = (p - a).dot(d);
      // Keep clear of the corners, where two sides meet.
      if (t < 3.0 || t > (b - a).norm() - 3.0) continue;
      const double distance = std::abs(d.x() * (p - a).y() - d.y() * (p - a).x());
      if (distance < best_distance) best_distance = distance, best = i;
    }
    if (best >= 0 && best_distance < 2.0) side_points[best].emplace_back(static_cast<float>(x), static_cast<float>(y));
  };
  for (int v = 0; v < binary.rows; ++v) {
    for (int u = 0; u < binary.cols; ++u) {
      const bool in = binary.at<uint8_t>(v, u) != 0;
      if (u + 1 < binary.cols && in != (binary.at<uint8_t>(v, u + 1) != 0)) add(u + 0.5, v);
      if (v + 1 < binary.rows && in != (binary.at<uint8_t>(v + 1, u) != 0)) add(u, v + 0.5);
    }
  }
  std::array<Eigen::Vector3d, 4> lines;  // homogeneous a x + b y + c = 0
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(side_points[i].size(), 12u);
    cv::Vec4f line;
    cv::fitLine(side_points[i], line, cv::DIST_L2, 0, 1e-6, 1e-6);
    const Eigen::Vector2d d(line[0], line[1]), p(line[2], line[3]);
    lines[i] = Eigen::Vector3d(-d.y(), d.x(), d.y() * p.x() - d.x() * p.y());
  }
  std::array<Eigen::Vector2d, 4> corners;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d x = lines[(i + 3) % 4].cross(lines[i]);  // side i-1 and side i meet at corner i
    corners[i] = x.head<2>() / x.z();
  }
  return corners;
}

struct Case {
  const char* name;
  Eigen::Vector3d eye;
  Eigen::Vector3d target;
};
// gtest prints a parameter in test listings and failures; without this, as raw bytes.
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class RenderGroundTruthTest : public ::testing::TestWithParam<Case> {};

TEST_P(RenderGroundTruthTest, MaskCornersMatchProjection) {
  const Scene scene = OneMarkerScene();
  auto renderer = MakeOsmesaRenderer(scene);
  const Pose T_world_camera = LookAt(GetParam().eye, GetParam().target);
  const RenderedView view = renderer->Render(T_world_camera, true);
  ASSERT_EQ(view.image.type(), CV_8UC3);
  ASSERT_EQ(view.instance_mask.type(), CV_16UC1);
  ASSERT_EQ(view.depth.type(), CV_32FC1);
  ASSERT_EQ(view.image.size(), cv::Size(scene.camera.width, scene.camera.height));

  const cv::Mat binary = view.instance_mask == 7;
  const auto projected = ProjectedQuad(scene, scene.markers[0], T_world_camera);
  const auto measured = MeasureCornersFromMask(binary, projected);
  double mean_error = 0;
  for (int i = 0; i < 4; ++i) mean_error += (measured[i] - projected[i]).norm() / 4;
  RecordProperty("mean_corner_error_px", std::to_string(mean_error));
  std::printf("[%s] mean corner error %.4f px\n", GetParam().name, mean_error);
  EXPECT_LT(mean_error, 0.25);

  const cv::Mat reference = PolygonMask(projected, binary.size());
  EXPECT_GT(IoU(binary / 255, reference), 0.99);
  EXPECT_EQ(cv::countNonZero((view.instance_mask != 0) & (view.instance_mask != 7)), 0);
}

INSTANTIATE_TEST_SUITE_P(Poses, RenderGroundTruthTest,
                         ::testing::Values(Case{"overhead", {0.02, -0.03, 0.75}, {0.0, 0.0, 0.0}},
                                           Case{"oblique", {0.35, -0.55, 0.6}, {0.02, 0.01, 0.0}},
                                           Case{"grazing", {0.25, -1.0, 0.33}, {0.0, 0.0, 0.0}}),
                         [](const auto& info) { return std::string(info.param.name); });

// Depth along the optical axis at pixels on the marker: the ray through the pixel centre meets
// the marker plane at that camera-frame z.
TEST(RenderGroundTruthTest, DepthIsCameraZ) {
  const Scene scene = OneMarkerScene();
  auto renderer = MakeOsmesaRenderer(scene);
  const Pose T_world_camera = LookAt({0.3, -0.5, 0.8}, {0, 0, 0});
  const RenderedView view = renderer->Render(T_world_camera, true);
  const Eigen::Vector2d centre = scene.camera.Project(T_world_camera.inverse() * Eigen::Vector3d::Zero());
  const Pose T_camera_world = T_world_camera.inverse();
  const Eigen::Vector3d normal = T_camera_world.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d origin = T_camera_world.translation();
  for (const Eigen::Vector2i& pixel : {Eigen::Vector2i(std::lround(centre.x()), std::lround(centre.y())),
                                       Eigen::Vector2i(std::lround(centre.x()) + 9, std::lround(centre.y()) - 6)}) {
    const Eigen::Vector3d ray = scene.camera.PixelToRay(pixel.cast<double>());
    const double z = normal.dot(origin) / normal.dot(ray);  // ray (x, y, 1) scaled to the plane
    EXPECT_NEAR(view.depth.at<float>(pixel.y(), pixel.x()), z, 1e-4 * z);
  }
  EXPECT_TRUE(std::isinf(view.depth.at<float>(0, 0)) || view.depth.at<float>(0, 0) > 0.0f);
  EXPECT_TRUE(renderer->Render(T_world_camera, false).depth.empty());
}

// The printed symbol is the QR matrix, not its mirror image: the colour at each module's
// projected centre is dark exactly where the symbol is dark.
TEST(RenderGroundTruthTest, ModulesMatchSymbol) {
  const Scene scene = OneMarkerScene();
  auto renderer = MakeOsmesaRenderer(scene);
  const Pose T_world_camera = LookAt({0.05, -0.12, 0.45}, {0, 0, 0});
  const RenderedView view = renderer->Render(T_world_camera, false);
  cv::Mat grey;
  cv::cvtColor(view.image, grey, cv::COLOR_BGR2GRAY);
  const QrSymbol symbol = EncodeQrSymbol(scene.markers[0].payload);
  int wrong = 0;
  for (int r = -1; r <= kQrModules; ++r) {
    for (int c = -1; c <= kQrModules; ++c) {
      const Eigen::Vector3d p = scene.markers[0].T_world_marker * ModuleCentreInMarker(0.2, c, r);
      const Eigen::Vector2d pixel = scene.camera.Project(T_world_camera.inverse() * p);
      const bool dark = grey.at<uint8_t>(std::lround(pixel.y()), std::lround(pixel.x())) < 128;
      const bool expected = r >= 0 && c >= 0 && r < kQrModules && c < kQrModules && symbol.IsDark(c, r);
      wrong += dark != expected;
    }
  }
  EXPECT_EQ(wrong, 0);
}

// An object between camera and marker hides part of the mask (depth-tested), and a marker
// seen from behind is not drawn (printed on one side).
TEST(RenderGroundTruthTest, OcclusionAndBackFace) {
  Scene scene = OneMarkerScene();
  auto open = MakeOsmesaRenderer(scene);
  const Pose T_world_camera = LookAt({0.0, -0.4, 0.8}, {0, 0, 0});
  const int full = cv::countNonZero(open->Render(T_world_camera, false).instance_mask);
  ObjectSpec box;
  box.id = "box";
  box.asset = std::filesystem::path(YARDSTICK_ASSETS_DIR) / "carton.obj";
  box.size_m = Eigen::Vector3d(0.1, 0.1, 0.1);
  box.T_world_object = Pose(Eigen::Translation3d(0.06, 0.0, 0.15));  // hovering over one side
  scene.objects.push_back(box);
  auto occluded = MakeOsmesaRenderer(scene);
  const int partial = cv::countNonZero(occluded->Render(T_world_camera, false).instance_mask);
  EXPECT_GT(partial, 0);
  EXPECT_LT(partial, full * 0.9);

  const Pose below = LookAt({0.0, -0.3, -0.8}, {0, 0, 0});
  EXPECT_EQ(cv::countNonZero(open->Render(below, false).instance_mask), 0);
}

// With lens distortion the backend draws the ideal canvas and the sensor model distorts it: the
// distorted mask must agree with the exact reference, where the ray of each pixel (through
// CameraModel's undistortion) meets the symbol.
TEST(RenderGroundTruthTest, DistortedMaskMatchesRays) {
  Scene scene = OneMarkerScene();
  scene.camera.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  const Pose T_world_camera = LookAt({0.22, -0.3, 0.42}, {0.08, 0.05, 0.0});  // marker near a corner
  const RenderedView view = MakeOsmesaRenderer(scene)->Render(T_world_camera, false);
  const CameraModel canvas = IdealCanvas(scene.camera);
  ASSERT_EQ(view.instance_mask.size(), cv::Size(canvas.width, canvas.height));
  const cv::Mat mask = SensorModel(scene.sensor, scene.camera, 0).DistortLabels(view.instance_mask);
  ASSERT_EQ(mask.size(), cv::Size(scene.camera.width, scene.camera.height));
  cv::Mat reference(mask.size(), CV_8UC1, cv::Scalar(0));
  const Pose T_marker_camera = scene.markers[0].T_world_marker.inverse() * T_world_camera;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      const Eigen::Vector3d ray = T_marker_camera.linear() * scene.camera.PixelToRay(Eigen::Vector2d(u, v));
      const Eigen::Vector3d origin = T_marker_camera.translation();
      if (ray.z() >= 0) continue;
      const Eigen::Vector3d hit = origin - origin.z() / ray.z() * ray;
      if (std::abs(hit.x()) < 0.1 && std::abs(hit.y()) < 0.1) reference.at<uint8_t>(v, u) = 1;
    }
  }
  const cv::Mat binary = (mask == 7) / 255;
  EXPECT_GT(cv::countNonZero(binary), 2000);
  EXPECT_GT(IoU(binary, reference), 0.97);
}

TEST(RenderGroundTruthTest, Deterministic) {
  Scene scene = OneMarkerScene();
  ObjectSpec load;
  load.asset = std::filesystem::path(YARDSTICK_ASSETS_DIR) / "stacked_load.obj";
  load.size_m = Eigen::Vector3d(0.6, 0.4, 0.4);
  load.T_world_object = Pose(Eigen::Translation3d(0.5, 0.3, 0.0));
  scene.objects.push_back(load);
  const Pose T_world_camera = LookAt({0.9, -0.9, 1.2}, {0.2, 0.1, 0.0});
  const RenderedView a = MakeOsmesaRenderer(scene)->Render(T_world_camera, true);
  auto renderer = MakeOsmesaRenderer(scene);
  renderer->Render(LookAt({0.1, 0.2, 2.0}, {0, 0, 0}), true);  // state from another frame must not leak
  const RenderedView b = renderer->Render(T_world_camera, true);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.instance_mask, b.instance_mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(a.depth != b.depth), 0);
}

}  // namespace
}  // namespace yardstick
