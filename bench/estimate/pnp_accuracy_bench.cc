// How often each PnP solver is more than 1 cm off on exact, noise-free projections of a 0.2 m
// ground code (the issue quotes 28% of quad views and 62% of data-zone views for EPnP).
// Views: camera 0.8-5 m from the code, viewing angle 0-75 degrees off its normal, any azimuth
// and roll, the code anywhere in a 1440 x 1440, 70 degree image with all keypoints inside.
// A second set follows the paper_yard orbit (radius 0.8 m, altitude 1.3 m, looking 1.6 m across).
// Usage: pnp_accuracy_bench [VIEWS] [SEED]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "core/marker_geometry.h"
#include "estimator/pose/pnp.h"
#include "tests/support/synthetic_detections.h"

using namespace yardstick;
using yardstick::testing::LookAt;
using yardstick::testing::ProjectMarker;
using yardstick::testing::Rolled;

namespace {

struct View {
  Pose T_world_camera;
  CodeDetection code;
  double angle_deg;
};

std::vector<View> RandomViews(const CameraModel& camera, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pi = std::numbers::pi;
  std::vector<View> views;
  const Pose T_world_marker = Pose::Identity();
  while (static_cast<int>(views.size()) < count) {
    const double distance = 0.8 + 4.2 * u(rng);
    const double angle = 75.0 * u(rng) * pi / 180.0;
    const double azimuth = 2 * pi * u(rng);
    const Eigen::Vector3d eye = distance * Eigen::Vector3d(std::sin(angle) * std::cos(azimuth),
                                                           std::sin(angle) * std::sin(azimuth), std::cos(angle));
    // Aim near the code so it lands anywhere in the image, then roll about the optical axis.
    const Eigen::Vector3d target(distance * 0.6 * (u(rng) - 0.5), distance * 0.6 * (u(rng) - 0.5), 0.0);
    if ((eye - target).head<2>().norm() < 1e-3) continue;
    View view;
    view.T_world_camera = Rolled(LookAt(eye, target), 2 * pi * u(rng));
    view.angle_deg = angle * 180.0 / pi;
    if (!ProjectMarker(camera, view.T_world_camera, T_world_marker, 0.2, view.code)) continue;
    views.push_back(view);
  }
  return views;
}

std::vector<View> OrbitViews(const CameraModel& camera, int count) {
  std::vector<View> views;
  const auto poses = yardstick::testing::OrbitPoses(count, 0.8, 1.3, 0.0, 360.0, 1.6);
  for (const Pose& pose : poses) {
    View view;
    view.T_world_camera = pose;
    const Eigen::Vector3d eye = pose.translation();
    view.angle_deg = std::acos(eye.normalized().z()) * 180.0 / std::numbers::pi;
    if (ProjectMarker(camera, pose, Pose::Identity(), 0.2, view.code)) views.push_back(view);
  }
  return views;
}

void Measure(const char* name, const CameraModel& camera, const std::vector<View>& views) {
  std::printf("\n%s: %zu views\n", name, views.size());
  std::printf("%-10s %-12s %10s %12s %12s %12s %10s\n", "keypoints", "pnp", ">1cm", "median_m", "p95_m", "max_m",
              "failed");
  for (KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
    for (PnpMethod method :
         {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
      if (keypoints == KeypointSet::kDataZone && method == PnpMethod::kIppeSquare) continue;  // not applicable
      int off = 0, failed = 0;
      std::vector<double> errors;
      int off_by_angle[4] = {0, 0, 0, 0}, n_by_angle[4] = {0, 0, 0, 0};
      for (const View& view : views) {
        const PnpResult r =
            SolveMarkerPose(MarkerKeypoints(keypoints, 0.2), DetectionKeypoints(view.code, keypoints), camera, method);
        const int bucket = std::min(3, static_cast<int>(view.angle_deg / 20.0));
        ++n_by_angle[bucket];
        if (r.status != PnpStatus::kOk) {
          ++failed;
          ++off;
          ++off_by_angle[bucket];
          continue;
        }
        const double e = (CameraPositionInMarker(r.T_camera_marker) - view.T_world_camera.translation()).norm();
        errors.push_back(e);
        if (e > 0.01) {
          ++off;
          ++off_by_angle[bucket];
        }
      }
      std::sort(errors.begin(), errors.end());
      auto q = [&](double f) { return errors.empty() ? 0.0 : errors[static_cast<size_t>(f * (errors.size() - 1))]; };
      std::printf("%-10s %-12s %9.1f%% %12.3g %12.3g %12.3g %10d   by angle 0-20/20-40/40-60/60+: ",
                  std::string(ToString(keypoints)).c_str(), std::string(ToString(method)).c_str(),
                  100.0 * off / views.size(), q(0.5), q(0.95), errors.empty() ? 0.0 : errors.back(), failed);
      for (int b = 0; b < 4; ++b)
        std::printf("%.0f%%%s", n_by_angle[b] ? 100.0 * off_by_angle[b] / n_by_angle[b] : 0.0, b < 3 ? "/" : "\n");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 2000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  std::printf(
      "PnP on exact projections of a 0.2 m code, error = |camera position - truth|, '>1cm' counts failures too\n");
  Measure("random views (0.8-5 m, 0-75 deg)", camera, RandomViews(camera, count, seed));
  Measure("paper_yard orbit (r 0.8 m, h 1.3 m)", camera, OrbitViews(camera, 300));
  return 0;
}
