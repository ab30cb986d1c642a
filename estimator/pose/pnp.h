#pragma once

// Pose of a planar marker from its 4 keypoints (docs/design/contract.md §3): cv::solvePnP on undistorted
// pixels. The math lives here, free of images, so it is tested on synthetic projections.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/pose.h"
#include "core/qr_symbol.h"
#include "estimator/detection.h"

namespace yardstick {

// `--keypoints`: which 4 points of a code feed PnP.
enum class KeypointSet {
  kQuad,      // outer symbol corners TL, TR, BR, BL (cyclic)
  kDataZone,  // TL, TR, BL finder centres and the alignment centre (not cyclic)
  // The code's pattern_points (finders, timing, alignment: dozens of sub-pixel points) plus
  // the data zone; the data zone alone when pattern_points is empty. The quad corners stay out
  // (with them the error doubled on a 1080 px flight: docs/design/best-estimator.md).
  kPatterns,
};

// `--pnp`: the cv::solvePnP flag.
enum class PnpMethod { kEpnp, kIppe, kIppeSquare, kSqpnp, kIterative };

std::string_view ToString(KeypointSet keypoints);
std::string_view ToString(PnpMethod method);
// Throw InputError naming the flag and the accepted values.
KeypointSet ParseKeypointSet(std::string_view text);
PnpMethod ParsePnpMethod(std::string_view text);
// "epnp,ippe": a comma-separated list, at least one (InputError otherwise).
std::vector<PnpMethod> ParsePnpMethodList(std::string_view text);

// IPPE_SQUARE needs the square's corners in OpenCV's order (-s/2, s/2), (s/2, s/2), (s/2, -s/2),
// (-s/2, -s/2), which is exactly our quad order TL, TR, BR, BL in the marker frame. The data-zone
// points are no such square, so there the generic IPPE (any >= 4 coplanar points) stands in.
PnpMethod EffectivePnpMethod(PnpMethod requested, KeypointSet keypoints);

// Marker-frame object points of the keypoints of a `modules`-module symbol; side_m is the
// symbol side without quiet zone. kPatterns has no fixed four: it gives the data zone here
// (see KeypointCorrespondences).
std::array<Eigen::Vector3d, 4> MarkerKeypoints(KeypointSet keypoints, double side_m, int modules = kQrModules);
// The matching image points of a detection (raw, distorted pixels).
const std::array<Eigen::Vector2d, 4>& DetectionKeypoints(const CodeDetection& code, KeypointSet keypoints);

// Every correspondence a keypoint set gives for one code: marker-frame points and raw pixels.
struct Correspondences {
  std::vector<Eigen::Vector3d> object;
  std::vector<Eigen::Vector2d> image;
};
// The symbol's geometry is that of the detection's own version.
Correspondences KeypointCorrespondences(const CodeDetection& code, KeypointSet keypoints, double side_m);

enum class PnpStatus {
  kOk,
  kInvalidInput,  // non-finite image points or a non-positive side
  kSolverFailed,  // solvePnP returned false or threw
  kNonFinite,     // the solver returned NaN or inf
  kBehindCamera,  // a keypoint ends up at depth <= 0: not a physical pose
};
std::string_view ToString(PnpStatus status);

struct PnpResult {
  PnpStatus status = PnpStatus::kSolverFailed;
  Pose T_camera_marker = Pose::Identity();  // valid when status == kOk
  double rms_reprojection_px = 0.0;         // in undistorted pixels, valid when kOk
};

// Solves T_camera_marker from 4 object points (marker frame, metres) and their raw image
// pixels. Distortion is undone on the points with CameraModel::Undistort and the solver sees
// undistorted pixels with the camera matrix and zero distortion, so every method works at its
// usual pixel scale. Never throws and never returns a non-finite pose.
PnpResult SolveMarkerPose(const std::array<Eigen::Vector3d, 4>& object_points,
                          const std::array<Eigen::Vector2d, 4>& image_pixels, const CameraModel& camera,
                          PnpMethod method);

// Any number (>= 4) of coplanar or general object points; same contract as above.
PnpResult SolveMarkerPose(const std::vector<Eigen::Vector3d>& object_points,
                          const std::vector<Eigen::Vector2d>& image_pixels, const CameraModel& camera,
                          PnpMethod method);

// Both solutions of a planar target (IPPE's two, or one for the other solvers), best RMS first.
// A second solution is only listed when it is a distinct pose (rotation > 1e-6 rad apart).
struct PnpCandidates {
  PnpStatus status = PnpStatus::kSolverFailed;  // of the best; kOk when at least one solution
  std::vector<PnpResult> solutions;             // each kOk, at most 2
};
PnpCandidates SolveMarkerPoseCandidates(const std::vector<Eigen::Vector3d>& object_points,
                                        const std::vector<Eigen::Vector2d>& image_pixels, const CameraModel& camera,
                                        PnpMethod method);

// Angle of the rotation between two rotation matrices, radians.
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// The camera (drone) position in the marker frame: -R^T t.
Eigen::Vector3d CameraPositionInMarker(const Pose& T_camera_marker);

}  // namespace yardstick
