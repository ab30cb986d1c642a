#include "estimator/pnp.h"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/error.h"
#include "core/marker_geometry.h"

namespace yardstick {

std::string_view ToString(KeypointSet keypoints) {
  switch (keypoints) {
    case KeypointSet::kQuad: return "quad";
    case KeypointSet::kDataZone: return "datazone";
  }
  return "?";
}

std::string_view ToString(PnpMethod method) {
  switch (method) {
    case PnpMethod::kEpnp: return "epnp";
    case PnpMethod::kIppe: return "ippe";
    case PnpMethod::kIppeSquare: return "ippe_square";
    case PnpMethod::kSqpnp: return "sqpnp";
    case PnpMethod::kIterative: return "iterative";
  }
  return "?";
}

std::string_view ToString(PnpStatus status) {
  switch (status) {
    case PnpStatus::kOk: return "ok";
    case PnpStatus::kInvalidInput: return "invalid_input";
    case PnpStatus::kSolverFailed: return "solver_failed";
    case PnpStatus::kNonFinite: return "non_finite";
    case PnpStatus::kBehindCamera: return "behind_camera";
  }
  return "?";
}

KeypointSet ParseKeypointSet(std::string_view text) {
  if (text == "quad") return KeypointSet::kQuad;
  if (text == "datazone") return KeypointSet::kDataZone;
  throw InputError("--keypoints: '" + std::string(text) + "' is not one of quad, datazone");
}

PnpMethod ParsePnpMethod(std::string_view text) {
  for (PnpMethod m : {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp,
                      PnpMethod::kIterative}) {
    if (text == ToString(m)) return m;
  }
  throw InputError("--pnp: '" + std::string(text) + "' is not one of epnp, ippe, ippe_square, sqpnp, iterative");
}

PnpMethod EffectivePnpMethod(PnpMethod requested, KeypointSet keypoints) {
  if (requested == PnpMethod::kIppeSquare && keypoints != KeypointSet::kQuad) return PnpMethod::kIppe;
  return requested;
}

std::array<Eigen::Vector3d, 4> MarkerKeypoints(KeypointSet keypoints, double side_m) {
  return keypoints == KeypointSet::kQuad ? QuadCornersInMarker(side_m) : DataZoneInMarker(side_m);
}

const std::array<Eigen::Vector2d, 4>& DetectionKeypoints(const CodeDetection& code, KeypointSet keypoints) {
  return keypoints == KeypointSet::kQuad ? code.quad : code.datazone;
}

namespace {

int OpenCvFlag(PnpMethod method) {
  switch (method) {
    case PnpMethod::kEpnp: return cv::SOLVEPNP_EPNP;
    case PnpMethod::kIppe: return cv::SOLVEPNP_IPPE;
    case PnpMethod::kIppeSquare: return cv::SOLVEPNP_IPPE_SQUARE;
    case PnpMethod::kSqpnp: return cv::SOLVEPNP_SQPNP;
    case PnpMethod::kIterative: return cv::SOLVEPNP_ITERATIVE;
  }
  return cv::SOLVEPNP_IPPE;
}

bool AllFinite(const cv::Mat& m) { return cv::checkRange(m); }

}  // namespace

namespace {

struct Candidate {
  PnpStatus status = PnpStatus::kSolverFailed;
  Pose T_camera_marker = Pose::Identity();
  double rms = 0.0;
};

// One cv::solvePnP call on undistorted pixels; the pose is checked (finite, in front of the
// camera) and scored by its RMS reprojection error.
Candidate SolveOnce(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
                    const cv::Matx33d& K, int flag) {
  Candidate c;
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, flag)) return c;
  } catch (const cv::Exception&) {
    // Degenerate input (coincident points, a non-square for IPPE_SQUARE) makes OpenCV throw.
    return c;
  }
  if (rvec.total() != 3 || tvec.total() != 3) return c;
  rvec.convertTo(rvec, CV_64F);
  tvec.convertTo(tvec, CV_64F);
  if (!AllFinite(rvec) || !AllFinite(tvec)) {
    c.status = PnpStatus::kNonFinite;
    return c;
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(R, rotation);
  const Eigen::Vector3d translation(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  if (!rotation.allFinite() || !translation.allFinite()) {
    c.status = PnpStatus::kNonFinite;
    return c;
  }
  c.T_camera_marker.linear() = rotation;
  c.T_camera_marker.translation() = translation;
  double squared_error = 0.0;
  for (size_t i = 0; i < object.size(); ++i) {
    const Eigen::Vector3d pc = c.T_camera_marker * Eigen::Vector3d(object[i].x, object[i].y, object[i].z);
    if (!(pc.z() > 0.0)) {
      c.status = PnpStatus::kBehindCamera;
      return c;
    }
    const double u = K(0, 0) * pc.x() / pc.z() + K(0, 2), v = K(1, 1) * pc.y() / pc.z() + K(1, 2);
    squared_error += (u - image[i].x) * (u - image[i].x) + (v - image[i].y) * (v - image[i].y);
  }
  c.rms = std::sqrt(squared_error / static_cast<double>(object.size()));
  c.status = std::isfinite(c.rms) ? PnpStatus::kOk : PnpStatus::kNonFinite;
  return c;
}

}  // namespace

PnpResult SolveMarkerPose(const std::array<Eigen::Vector3d, 4>& object_points,
                          const std::array<Eigen::Vector2d, 4>& image_pixels, const CameraModel& camera,
                          PnpMethod method) {
  PnpResult result;
  std::vector<cv::Point3d> object(4);
  std::vector<cv::Point2d> image(4);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& p = object_points[i];
    const Eigen::Vector2d& q = image_pixels[i];
    if (!p.allFinite() || !q.allFinite()) {
      result.status = PnpStatus::kInvalidInput;
      return result;
    }
    object[i] = cv::Point3d(p.x(), p.y(), p.z());
    if (camera.HasDistortion()) {
      // Undo distortion on the points, not on frames; back to pixels through K so the solvers
      // keep their usual scale (without distortion the pixels pass through untouched).
      const Eigen::Vector2d n = camera.Undistort(Eigen::Vector2d((q.x() - camera.cx) / camera.fx,
                                                                 (q.y() - camera.cy) / camera.fy));
      image[i] = cv::Point2d(camera.fx * n.x() + camera.cx, camera.fy * n.y() + camera.cy);
    } else {
      image[i] = cv::Point2d(q.x(), q.y());
    }
    if (!std::isfinite(image[i].x) || !std::isfinite(image[i].y)) {
      result.status = PnpStatus::kInvalidInput;
      return result;
    }
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  Candidate best = SolveOnce(object, image, K, OpenCvFlag(method));

  if (method == PnpMethod::kIppe || method == PnpMethod::kIppeSquare) {
    // OpenCV 4.6's IPPE turns its rotation matrix into a vector with w / (2 sin w), which is
    // singular at w = pi: a camera straight over the code (a nadir view, any yaw) comes back
    // with a wrong rotation and a reprojection error of many pixels. Solving again in a marker
    // frame turned by pi about x (x, y, z) -> (x, -y, -z) moves the singularity to other poses;
    // the candidate that reprojects better wins (the first on a tie). Reversing the point order
    // keeps the turned square in IPPE_SQUARE's corner order.
    std::vector<cv::Point3d> turned_object(4);
    std::vector<cv::Point2d> turned_image(4);
    for (int i = 0; i < 4; ++i) {
      const cv::Point3d& p = object[3 - i];
      turned_object[i] = cv::Point3d(p.x, -p.y, -p.z);
      turned_image[i] = image[3 - i];
    }
    Candidate turned = SolveOnce(turned_object, turned_image, K, OpenCvFlag(method));
    if (turned.status == PnpStatus::kOk) {
      // p_camera = R' F p + t with F = diag(1, -1, -1).
      turned.T_camera_marker.linear() = turned.T_camera_marker.linear() * Eigen::Vector3d(1, -1, -1).asDiagonal();
      if (best.status != PnpStatus::kOk || turned.rms < best.rms) best = turned;
    }
  }
  result.status = best.status;
  if (best.status == PnpStatus::kOk) {
    result.T_camera_marker = best.T_camera_marker;
    result.rms_reprojection_px = best.rms;
  }
  return result;
}

Eigen::Vector3d CameraPositionInMarker(const Pose& T_camera_marker) {
  return -(T_camera_marker.linear().transpose() * T_camera_marker.translation());
}

}  // namespace yardstick
