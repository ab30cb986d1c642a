#include "tests/support/synthetic_detections.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>

#include "core/geometry.h"
#include "core/marker_geometry.h"

namespace yardstick::testing {

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) { return LookAtPose(eye, target); }

Pose Rolled(const Pose& T_world_camera, double roll_rad) {
  Pose out = T_world_camera;
  out.linear() = T_world_camera.linear() * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return out;
}

std::vector<Pose> OrbitPoses(int count, double radius_m, double altitude_m, double start_deg, double sweep_deg,
                             double look_across_m) {
  std::vector<Pose> poses;
  for (int i = 0; i < count; ++i) {
    const double a = (start_deg + sweep_deg * (count > 1 ? i / double(count - 1) : 0.0)) * std::numbers::pi / 180.0;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    poses.push_back(LookAt(radius_m * dir + Eigen::Vector3d(0, 0, altitude_m), -look_across_m * dir));
  }
  return poses;
}

bool ProjectMarker(const CameraModel& camera, const Pose& T_world_camera, const Pose& T_world_marker, double side_m,
                   CodeDetection& code) {
  const Pose T_camera_marker = T_world_camera.inverse(Eigen::Isometry) * T_world_marker;
  const auto quad = QuadCornersInMarker(side_m);
  const auto datazone = DataZoneInMarker(side_m);
  bool inside = true;
  auto project = [&](const Eigen::Vector3d& p_marker) {
    const Eigen::Vector3d p = T_camera_marker * p_marker;
    if (!(p.z() > 0.05)) {
      inside = false;
      return Eigen::Vector2d(0, 0);
    }
    const Eigen::Vector2d px = camera.Project(p);
    if (px.x() < -0.5 || px.y() < -0.5 || px.x() > camera.width - 0.5 || px.y() > camera.height - 0.5) inside = false;
    return px;
  };
  for (int i = 0; i < 4; ++i) {
    code.quad[i] = project(quad[i]);
    code.datazone[i] = project(datazone[i]);
  }
  code.centre = project(Eigen::Vector3d::Zero());
  return inside;
}

namespace {

// The camera of frame f at f / 30 + dt, between the frame's pose and its neighbour's.
Pose PoseAtTime(const std::vector<Pose>& T_world_camera, size_t f, double dt) {
  const double fps = 30.0;
  const size_t g = dt >= 0.0 ? std::min(f + 1, T_world_camera.size() - 1) : (f > 0 ? f - 1 : 0);
  if (g == f) return T_world_camera[f];
  const double s = std::abs(dt) * fps;  // fraction of the way to frame g
  Pose out = T_world_camera[f];
  out.translation() += s * (T_world_camera[g].translation() - T_world_camera[f].translation());
  const Eigen::Quaterniond a(T_world_camera[f].linear()), b(T_world_camera[g].linear());
  out.linear() = a.slerp(s, b).toRotationMatrix();
  return out;
}

}  // namespace

std::optional<Eigen::Vector2d> ProjectInFrame(const SyntheticScene& scene, size_t f, const Eigen::Vector3d& p_world) {
  const CameraModel& camera = scene.camera;
  Pose at = scene.T_world_camera[f];
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  for (int k = 0; k < (scene.readout_s > 0.0 ? 6 : 1); ++k) {
    const Eigen::Vector3d p = at.inverse(Eigen::Isometry) * p_world;
    if (!(p.z() > 0.05)) return std::nullopt;
    pixel = camera.Project(p);
    at = PoseAtTime(scene.T_world_camera, f, scene.readout_s * (pixel.y() / (camera.height - 1) - 0.5));
  }
  return pixel;
}

void AddPatternPointsInFrame(const SyntheticScene& scene, size_t f, const Pose& T_world_marker, double side_m,
                             double noise_px, std::mt19937_64& rng, CodeDetection& code) {
  std::normal_distribution<double> g(0.0, 1.0);
  code.pattern_points.clear();
  for (const Eigen::Vector2d& m : PatternModules()) {
    const auto pixel = ProjectInFrame(scene, f, T_world_marker * ModuleCentreInMarker(side_m, m.x(), m.y()));
    if (!pixel) continue;
    PatternPoint p;
    p.module = m;
    p.pixel = *pixel + noise_px * Eigen::Vector2d(g(rng), g(rng));
    code.pattern_points.push_back(p);
  }
}

Pose InventoryMarkerPose(const Eigen::Vector3d& position) {
  Eigen::Vector3d z(-position.x(), -position.y(), 0.0);
  z = z.norm() > 1e-9 ? z.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ();
  Pose T = Pose::Identity();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

DetectionsHeader SyntheticHeader(const SyntheticScene& scene) {
  DetectionsHeader header;
  header.camera = scene.camera;
  header.source = "memory";
  header.segmenter = "synthetic";
  return header;
}

std::vector<FrameDetections> SyntheticDetections(const SyntheticScene& scene) {
  std::mt19937_64 rng(scene.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto jitter = [&](Eigen::Vector2d& p) {
    if (scene.pixel_noise > 0) p += scene.pixel_noise * Eigen::Vector2d(noise(rng), noise(rng));
  };
  const Pose T_world_ground = GroundMarkerPose(scene.ground);
  // With a rolling shutter, every point again at its own row's time.
  auto at_row_times = [&](size_t f, const Pose& T_world_marker, double side_m, CodeDetection& code) {
    if (!(scene.readout_s > 0.0)) return;
    auto project = [&](const Eigen::Vector3d& p_marker, Eigen::Vector2d& pixel) {
      if (const auto p = ProjectInFrame(scene, f, T_world_marker * p_marker)) pixel = *p;
    };
    const auto quad = QuadCornersInMarker(side_m);
    const auto datazone = DataZoneInMarker(side_m);
    for (int i = 0; i < 4; ++i) {
      project(quad[i], code.quad[i]);
      project(datazone[i], code.datazone[i]);
    }
    project(Eigen::Vector3d::Zero(), code.centre);
  };
  std::vector<FrameDetections> frames;
  for (size_t f = 0; f < scene.T_world_camera.size(); ++f) {
    const Pose& T_world_camera = scene.T_world_camera[f];
    FrameDetections frame;
    frame.frame_index = static_cast<int>(f);
    frame.timestamp_s = f / 30.0;
    if (scene.include_ground) {
      CodeDetection ground;
      ground.payload = FormatGroundPayload(scene.ground);
      if (ProjectMarker(scene.camera, T_world_camera, T_world_ground, scene.ground.side_mm / 1000.0, ground)) {
        at_row_times(f, T_world_ground, scene.ground.side_mm / 1000.0, ground);
        for (auto& p : ground.quad) jitter(p);
        for (auto& p : ground.datazone) jitter(p);
        jitter(ground.centre);
        frame.codes.push_back(ground);
      }
    }
    const Pose T_camera_world = T_world_camera.inverse(Eigen::Isometry);
    for (const SyntheticInventory& item : scene.inventory) {
      // A 0.2 m code at the item's position, upright, its face turned towards the world's z axis
      // (where the flights are), so that its data zone is consistent with its centre.
      const Pose T_world_marker = InventoryMarkerPose(item.position);
      const Pose T_camera_marker = T_camera_world * T_world_marker;
      CodeDetection code;
      code.payload = item.payload;
      bool in_front = true;
      const auto project = [&](const Eigen::Vector3d& p_marker) {
        const Eigen::Vector3d p = T_camera_marker * p_marker;
        in_front = in_front && p.z() > 0.05;
        return in_front ? scene.camera.Project(p) : Eigen::Vector2d(0, 0);
      };
      const auto quad = QuadCornersInMarker(kInventorySideM);
      const auto datazone = DataZoneInMarker(kInventorySideM);
      for (int i = 0; i < 4; ++i) {
        code.quad[i] = project(quad[i]);
        code.datazone[i] = project(datazone[i]);
      }
      code.centre = project(Eigen::Vector3d::Zero());
      if (!in_front) continue;
      at_row_times(f, T_world_marker, kInventorySideM, code);
      for (auto& p : code.datazone) jitter(p);
      jitter(code.centre);
      frame.codes.push_back(code);
    }
    for (const std::string& payload : scene.extra_payloads) {
      CodeDetection code;
      code.payload = payload;
      code.quad = {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(10, 10), Eigen::Vector2d(0, 10)};
      code.datazone = code.quad;
      code.centre = Eigen::Vector2d(5, 5);
      frame.codes.push_back(code);
    }
    frame.candidates = static_cast<int>(frame.codes.size());
    frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<Eigen::Vector2d> PatternModules() {
  std::vector<Eigen::Vector2d> m;
  for (const auto& [c, r] : std::vector<std::pair<double, double>>{{3, 3}, {25, 3}, {3, 25}}) {
    for (int dc = -3; dc <= 3; dc += 3) {
      for (int dr = -3; dr <= 3; dr += 3) m.emplace_back(c + dc, r + dr);
    }
  }
  for (int k = 8; k <= 20; k += 2) {
    m.emplace_back(k, 6);
    m.emplace_back(6, k);
  }
  return m;
}

void AddPatternPoints(const CameraModel& camera, const Pose& T_camera_marker, double side_m, double noise_px,
                      std::mt19937_64& rng, CodeDetection& code) {
  std::normal_distribution<double> g(0.0, 1.0);
  code.pattern_points.clear();
  for (const Eigen::Vector2d& m : PatternModules()) {
    PatternPoint p;
    p.module = m;
    p.pixel = camera.Project(T_camera_marker * ModuleCentreInMarker(side_m, m.x(), m.y())) +
              noise_px * Eigen::Vector2d(g(rng), g(rng));
    code.pattern_points.push_back(p);
  }
}

}  // namespace yardstick::testing
