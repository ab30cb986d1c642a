#include "estimator/pose/pnp.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/error.h"
#include "core/marker_geometry.h"

namespace yardstick {

std::string_view ToString(KeypointSet keypoints) {
  switch (keypoints) {
    case KeypointSet::kQuad:
      return "quad";
    case KeypointSet::kDataZone:
      return "datazone";
    case KeypointSet::kPatterns:
      return "patterns";
  }
  return "?";
}

std::string_view ToString(PnpMethod method) {
  switch (method) {
    case PnpMethod::kEpnp:
      return "epnp";
    case PnpMethod::kIppe:
      return "ippe";
    case PnpMethod::kIppeSquare:
      return "ippe_square";
    case PnpMethod::kSqpnp:
      return "sqpnp";
    case PnpMethod::kIterative:
      return "iterative";
  }
  return "?";
}

std::string_view ToString(PnpStatus status) {
  switch (status) {
    case PnpStatus::kOk:
      return "ok";
    case PnpStatus::kInvalidInput:
      return "invalid_input";
    case PnpStatus::kSolverFailed:
      return "solver_failed";
    case PnpStatus::kNonFinite:
      return "non_finite";
    case PnpStatus::kBehindCamera:
      return "behind_camera";
  }
  return "?";
}

KeypointSet ParseKeypointSet(std::string_view text) {
  if (text == "quad") return KeypointSet::kQuad;
  if (text == "datazone") return KeypointSet::kDataZone;
  if (text == "patterns") return KeypointSet::kPatterns;
  throw InputError("--keypoints: '" + std::string(text) + "' is not one of quad, datazone, patterns");
}

PnpMethod ParsePnpMethod(std::string_view text) {
  for (PnpMethod m :
       {PnpMethod::kEpnp, PnpMethod::kIppe, PnpMethod::kIppeSquare, PnpMethod::kSqpnp, PnpMethod::kIterative}) {
    if (text == ToString(m)) return m;
  }
  throw InputError("--pnp: '" + std::string(text) + "' is not one of epnp, ippe, ippe_square, sqpnp, iterative");
}

std::vector<PnpMethod> ParsePnpMethodList(std::string_view text) {
  std::vector<PnpMethod> list;
  for (size_t start = 0; start <= text.size();) {
    const size_t comma = std::min(text.find(',', start), text.size());
    if (comma > start) list.push_back(ParsePnpMethod(text.substr(start, comma - start)));
    start = comma + 1;
  }
  if (list.empty())
    throw InputError("--pnp = '" + std::string(text) + "': give a comma-separated list such as epnp,ippe");
  return list;
}

PnpMethod EffectivePnpMethod(PnpMethod requested, KeypointSet keypoints) {
  if (requested == PnpMethod::kIppeSquare && keypoints != KeypointSet::kQuad) return PnpMethod::kIppe;
  return requested;
}

std::array<Eigen::Vector3d, 4> MarkerKeypoints(KeypointSet keypoints, double side_m, int modules) {
  return keypoints == KeypointSet::kQuad ? QuadCornersInMarker(side_m, modules) : DataZoneInMarker(side_m, modules);
}

const std::array<Eigen::Vector2d, 4>& DetectionKeypoints(const CodeDetection& code, KeypointSet keypoints) {
  return keypoints == KeypointSet::kQuad ? code.quad : code.datazone;
}

Correspondences KeypointCorrespondences(const CodeDetection& code, KeypointSet keypoints, double side_m) {
  Correspondences c;
  const int modules = QrModulesOfVersion(code.version);
  auto add4 = [&](const std::array<Eigen::Vector3d, 4>& object, const std::array<Eigen::Vector2d, 4>& image) {
    for (int i = 0; i < 4; ++i) {
      c.object.push_back(object[i]);
      c.image.push_back(image[i]);
    }
  };
  if (keypoints != KeypointSet::kPatterns || code.pattern_points.empty()) {
    add4(MarkerKeypoints(keypoints, side_m, modules), DetectionKeypoints(code, keypoints));
    return c;
  }
  // The quad corners stay out: approxPolyDP's integer, contour-biased corners pulled the
  // pose (measured: docs/design/best-estimator.md); the data zone comes first.
  add4(DataZoneInMarker(side_m, modules), code.datazone);
  for (const PatternPoint& p : code.pattern_points) {
    c.object.push_back(ModuleCentreInMarker(side_m, p.module.x(), p.module.y(), modules));
    c.image.push_back(p.pixel);
  }
  return c;
}

namespace {

int OpenCvFlag(PnpMethod method) {
  switch (method) {
    case PnpMethod::kEpnp:
      return cv::SOLVEPNP_EPNP;
    case PnpMethod::kIppe:
      return cv::SOLVEPNP_IPPE;
    case PnpMethod::kIppeSquare:
      return cv::SOLVEPNP_IPPE_SQUARE;
    case PnpMethod::kSqpnp:
      return cv::SOLVEPNP_SQPNP;
    case PnpMethod::kIterative:
      return cv::SOLVEPNP_ITERATIVE;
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

// Checks one solution (finite, in front of the camera) and scores it by its RMS reprojection error.
Candidate Score(const cv::Mat& rvec_in, const cv::Mat& tvec_in, const std::vector<cv::Point3d>& object,
                const std::vector<cv::Point2d>& image, const cv::Matx33d& K) {
  Candidate c;
  if (rvec_in.total() != 3 || tvec_in.total() != 3) return c;
  cv::Mat rvec, tvec;
  rvec_in.convertTo(rvec, CV_64F);
  tvec_in.convertTo(tvec, CV_64F);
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

// One cv::solvePnP call on undistorted pixels.
Candidate SolveOnce(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const cv::Matx33d& K,
                    int flag) {
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, flag)) return {};
  } catch (const cv::Exception&) {
    // Degenerate input (coincident points, a non-square for IPPE_SQUARE) makes OpenCV throw.
    return {};
  }
  return Score(rvec, tvec, object, image, K);
}

}  // namespace

namespace {

// What every solve starts from: the points as OpenCV takes them, with undistorted pixels
// (through K again, so solvers keep their usual scale; without distortion the pixels pass
// through untouched), the camera matrix, and the method (IPPE_SQUARE needs exactly 4 points,
// IPPE takes any planar set).
struct SolverInput {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  cv::Matx33d K;
  PnpMethod method = PnpMethod::kIppe;
};

// Empty on mismatched sizes, fewer than 4 points or a non-finite point.
std::optional<SolverInput> PrepareInput(const std::vector<Eigen::Vector3d>& object_points,
                                        const std::vector<Eigen::Vector2d>& image_pixels, const CameraModel& camera,
                                        PnpMethod method) {
  if (object_points.size() != image_pixels.size() || object_points.size() < 4) return std::nullopt;
  SolverInput input;
  input.K = cv::Matx33d(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  input.method = method == PnpMethod::kIppeSquare && object_points.size() != 4 ? PnpMethod::kIppe : method;
  std::vector<cv::Point3d>& object = input.object;
  std::vector<cv::Point2d>& image = input.image;
  object.resize(object_points.size());
  image.resize(object_points.size());
  for (size_t i = 0; i < object_points.size(); ++i) {
    const Eigen::Vector3d& p = object_points[i];
    const Eigen::Vector2d& q = image_pixels[i];
    if (!p.allFinite() || !q.allFinite()) return std::nullopt;
    object[i] = cv::Point3d(p.x(), p.y(), p.z());
    if (camera.HasDistortion()) {
      const Eigen::Vector2d n =
          camera.Undistort(Eigen::Vector2d((q.x() - camera.cx) / camera.fx, (q.y() - camera.cy) / camera.fy));
      image[i] = cv::Point2d(camera.fx * n.x() + camera.cx, camera.fy * n.y() + camera.cy);
    } else {
      image[i] = cv::Point2d(q.x(), q.y());
    }
    if (!std::isfinite(image[i].x) || !std::isfinite(image[i].y)) return std::nullopt;
  }
  return input;
}

// The marker frame turned by pi about x, (x, y, z) -> (x, -y, -z), and reversed point order
// (which keeps a turned square in IPPE_SQUARE's corner order).
void Turn(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
          std::vector<cv::Point3d>& turned_object, std::vector<cv::Point2d>& turned_image) {
  const size_t n = object.size();
  turned_object.resize(n);
  turned_image.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point3d& p = object[n - 1 - i];
    turned_object[i] = cv::Point3d(p.x, -p.y, -p.z);
    turned_image[i] = image[n - 1 - i];
  }
}

const Eigen::Matrix3d kTurn = Eigen::Vector3d(1, -1, -1).asDiagonal();

// cv::solvePnPGeneric: every solution the solver reports (IPPE: two), scored.
std::vector<Candidate> SolveAll(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image,
                                const cv::Matx33d& K, int flag) {
  std::vector<Candidate> out;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(object, image, K, cv::noArray(), rvecs, tvecs, false, static_cast<cv::SolvePnPMethod>(flag));
  } catch (const cv::Exception&) {
    return out;
  }
  for (size_t i = 0; i < rvecs.size() && i < tvecs.size(); ++i)
    out.push_back(Score(rvecs[i], tvecs[i], object, image, K));
  return out;
}

PnpResult ToResult(const Candidate& c) {
  PnpResult r;
  r.status = c.status;
  if (c.status == PnpStatus::kOk) {
    r.T_camera_marker = c.T_camera_marker;
    r.rms_reprojection_px = c.rms;
  }
  return r;
}

}  // namespace

PnpResult SolveMarkerPose(const std::vector<Eigen::Vector3d>& object_points,
                          const std::vector<Eigen::Vector2d>& image_pixels, const CameraModel& camera,
                          PnpMethod method) {
  const std::optional<SolverInput> input = PrepareInput(object_points, image_pixels, camera, method);
  if (!input) {
    PnpResult result;
    result.status = PnpStatus::kInvalidInput;
    return result;
  }
  const auto& [object, image, K, solver] = *input;
  Candidate best = SolveOnce(object, image, K, OpenCvFlag(solver));

  if (solver == PnpMethod::kIppe || solver == PnpMethod::kIppeSquare) {
    // OpenCV 4.6's IPPE turns its rotation matrix into a vector with w / (2 sin w), which is
    // singular at w = pi: a camera straight over the code (a nadir view, any yaw) comes back
    // with a wrong rotation and a reprojection error of many pixels. Solving again in a marker
    // frame turned by pi about x moves the singularity to other poses; the candidate that
    // reprojects better wins (the first on a tie).
    std::vector<cv::Point3d> turned_object;
    std::vector<cv::Point2d> turned_image;
    Turn(object, image, turned_object, turned_image);
    Candidate turned = SolveOnce(turned_object, turned_image, K, OpenCvFlag(solver));
    if (turned.status == PnpStatus::kOk) {
      // p_camera = R' F p + t with F = diag(1, -1, -1).
      turned.T_camera_marker.linear() = turned.T_camera_marker.linear() * kTurn;
      if (best.status != PnpStatus::kOk || turned.rms < best.rms) best = turned;
    }
  }
  return ToResult(best);
}

PnpResult SolveMarkerPose(const std::array<Eigen::Vector3d, 4>& object_points,
                          const std::array<Eigen::Vector2d, 4>& image_pixels, const CameraModel& camera,
                          PnpMethod method) {
  return SolveMarkerPose(std::vector<Eigen::Vector3d>(object_points.begin(), object_points.end()),
                         std::vector<Eigen::Vector2d>(image_pixels.begin(), image_pixels.end()), camera, method);
}

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // atan2 of sin and cos: acos alone loses half the digits near 0.
  const Eigen::Matrix3d r = a.transpose() * b;
  const double c = (r.trace() - 1.0) / 2.0;
  const double s = 0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)).norm();
  return std::atan2(s, c);
}

PnpCandidates SolveMarkerPoseCandidates(const std::vector<Eigen::Vector3d>& object_points,
                                        const std::vector<Eigen::Vector2d>& image_pixels, const CameraModel& camera,
                                        PnpMethod method) {
  PnpCandidates out;
  if (method != PnpMethod::kIppe && method != PnpMethod::kIppeSquare) {
    const PnpResult one = SolveMarkerPose(object_points, image_pixels, camera, method);
    out.status = one.status;
    if (one.status == PnpStatus::kOk) out.solutions.push_back(one);
    return out;
  }
  const std::optional<SolverInput> input = PrepareInput(object_points, image_pixels, camera, method);
  if (!input) {
    out.status = PnpStatus::kInvalidInput;
    return out;
  }
  const auto& [object, image, K, solver] = *input;
  // Both frames (see SolveMarkerPose on the nadir singularity): up to four candidates, of
  // which two are the good versions of IPPE's two solutions.
  std::vector<Candidate> all = SolveAll(object, image, K, OpenCvFlag(solver));
  std::vector<cv::Point3d> turned_object;
  std::vector<cv::Point2d> turned_image;
  Turn(object, image, turned_object, turned_image);
  for (Candidate c : SolveAll(turned_object, turned_image, K, OpenCvFlag(solver))) {
    if (c.status == PnpStatus::kOk) c.T_camera_marker.linear() = c.T_camera_marker.linear() * kTurn;
    all.push_back(c);
  }
  PnpStatus last = PnpStatus::kSolverFailed;
  std::vector<Candidate> ok;
  for (const Candidate& c : all) {
    if (c.status == PnpStatus::kOk) {
      ok.push_back(c);
    } else {
      last = c.status;
    }
  }
  if (ok.empty()) {
    out.status = last;
    return out;
  }
  std::stable_sort(ok.begin(), ok.end(), [](const Candidate& a, const Candidate& b) { return a.rms < b.rms; });
  out.status = PnpStatus::kOk;
  out.solutions.push_back(ToResult(ok[0]));
  for (size_t i = 1; i < ok.size(); ++i) {
    if (RotationAngle(ok[i].T_camera_marker.linear(), ok[0].T_camera_marker.linear()) > 1e-6) {
      out.solutions.push_back(ToResult(ok[i]));
      break;
    }
  }
  return out;
}

Eigen::Vector3d CameraPositionInMarker(const Pose& T_camera_marker) {
  return -(T_camera_marker.linear().transpose() * T_camera_marker.translation());
}

}  // namespace yardstick
