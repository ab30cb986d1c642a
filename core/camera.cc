#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>

#include "core/atomic_write.h"
#include "core/distortion.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"

namespace yardstick {

bool CameraModel::HasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Vector2d CameraModel::Distort(const Eigen::Vector2d& n) const {
  Eigen::Vector2d d;
  DistortNormalised(distortion, n.x(), n.y(), &d.x(), &d.y());
  return d;
}

Eigen::Vector2d CameraModel::Undistort(const Eigen::Vector2d& d) const {
  if (!HasDistortion()) return d;
  Eigen::Vector2d n = d;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d error = Distort(n) - d;
    n -= error;
    if (error.squaredNorm() < 1e-30) break;
  }
  return n;
}

Eigen::Vector2d CameraModel::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d n = Distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return {fx * n.x() + cx, fy * n.y() + cy};
}

Eigen::Vector3d CameraModel::PixelToRay(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = Undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return {n.x(), n.y(), 1.0};
}

CameraModel CameraModel::FromFieldOfView(int width, int height, double horizontal_fov_deg) {
  CameraModel camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = (width / 2.0) / std::tan(horizontal_fov_deg * std::numbers::pi / 360.0);
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  return camera;
}

void CameraModel::Check() const {
  if (width <= 0 || width > 16384)
    throw InputError("camera: image_width = " + std::to_string(width) + " must lie in [1, 16384]");
  if (height <= 0 || height > 16384)
    throw InputError("camera: image_height = " + std::to_string(height) + " must lie in [1, 16384]");
  if (!(fx > 0.0) || !std::isfinite(fx)) throw InputError("camera: fx = " + std::to_string(fx) + " must be positive");
  if (!(fy > 0.0) || !std::isfinite(fy)) throw InputError("camera: fy = " + std::to_string(fy) + " must be positive");
  if (!std::isfinite(cx) || !std::isfinite(cy)) throw InputError("camera: cx, cy must be finite");
  for (double d : distortion) {
    if (!std::isfinite(d)) throw InputError("camera: distortion coefficients must be finite");
  }
}

namespace {

std::string CameraFile(const std::filesystem::path& path) { return "camera file '" + path.string() + "'"; }

// A scalar of camera.yaml as T; InputError naming the field and the value otherwise.
template <typename T>
T CameraScalar(const YAML::Node& node, const std::string& field, const std::filesystem::path& path,
               const char* expected) {
  if (node.IsScalar()) {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
    }
  }
  throw InputError(CameraFile(path) + ": " + field + " = " + YamlValueText(node) + ": expected " + expected);
}

// The values of an opencv-matrix ({rows, cols, dt, data}), its declared shape checked against
// `allowed` (rows x cols) before any value is read (fuzz findings F5, F6).
std::vector<double> MatrixValues(const YAML::Node& node, const std::string& field, const std::filesystem::path& path,
                                 const std::vector<std::pair<int, int>>& allowed, const std::string& shapes) {
  // IsDefined first: asking a missing key anything else throws yaml-cpp's InvalidNode.
  const auto scalar = [&](const char* key) { return node[key].IsDefined() && node[key].IsScalar(); };
  const bool shaped = node.IsMap() && scalar("rows") && scalar("cols");
  int rows = -1, cols = -1;
  if (shaped) {
    rows = CameraScalar<int>(node["rows"], field + ".rows", path, "an integer");
    cols = CameraScalar<int>(node["cols"], field + ".cols", path, "an integer");
  }
  if (std::find(allowed.begin(), allowed.end(), std::make_pair(rows, cols)) == allowed.end()) {
    const auto declared = [&](const char* key) {
      return node.IsMap() && node[key].IsDefined() ? YamlValueText(node[key]) : std::string("(missing)");
    };
    throw InputError(CameraFile(path) + ": " + field + " must be " + shapes + ", got rows " + declared("rows") +
                     ", cols " + declared("cols"));
  }
  for (const auto& entry : node) {  // a garbled key (F1's ": d") is no opencv-matrix
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    if (key != "rows" && key != "cols" && key != "dt" && key != "data") {
      throw InputError(CameraFile(path) + ": " + field + " has the key " + YamlValueText(entry.first) +
                       "; an opencv-matrix holds rows, cols, dt and data");
    }
  }
  const YAML::Node data = node["data"];
  if (!data.IsDefined() || !data.IsSequence() || data.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols)) {
    throw InputError(CameraFile(path) + ": " + field + ".data must list rows x cols = " + std::to_string(rows * cols) +
                     " numbers");
  }
  std::vector<double> values;
  for (size_t i = 0; i < data.size(); ++i)
    values.push_back(CameraScalar<double>(data[i], IndexedField(field + ".data", i), path, "a number"));
  return values;
}

}  // namespace

// Read with yaml-cpp, not cv::FileStorage: OpenCV 4.6's YAML parser never returns on some
// 130-byte inputs (fuzz finding F8) and allocates whatever a matrix header claims (F5, F6).
// WriteCameraYaml still writes through FileStorage, so files keep OpenCV's layout.
CameraModel ReadCameraYaml(const std::filesystem::path& path) {
  std::string text = ReadInputFile(path, InputKind::kCameraYaml);
  // OpenCV's "%YAML:1.0" is no YAML directive (that is "%YAML 1.0"): blank it, keeping lines.
  if (text.rfind("%YAML:", 0) == 0) text.replace(0, std::min(text.find('\n'), text.size()), "");
  const YAML::Node root = LoadYamlText(text, path);
  if (!root.IsMap()) throw InputError(CameraFile(path) + ": expected a map of image_width, image_height, ...");
  const auto need = [&](const char* name) {
    const YAML::Node node = root[name];
    if (!node.IsDefined() || node.IsNull()) throw InputError(CameraFile(path) + ": missing field '" + name + "'");
    return node;
  };
  CameraModel camera;
  camera.width = CameraScalar<int>(need("image_width"), "image_width", path, "an integer");
  camera.height = CameraScalar<int>(need("image_height"), "image_height", path, "an integer");
  const std::vector<double> k = MatrixValues(need("camera_matrix"), "camera_matrix", path, {{3, 3}},
                                             "3x3 (an opencv-matrix with rows: 3 and cols: 3)");
  camera.fx = k[0];
  camera.fy = k[4];
  camera.cx = k[2];
  camera.cy = k[5];
  // Required: a file that forgot its lens must not pass for a pinhole camera. No distortion
  // is said outright, by an empty list or by zeros (what WriteCameraYaml writes).
  const YAML::Node dist = root["distortion_coefficients"];
  if (!dist.IsDefined()) {
    throw InputError(CameraFile(path) + ": missing field 'distortion_coefficients' (k1 k2 p1 p2 [k3]; [] for none)");
  }
  std::vector<double> coefficients;
  if (dist.IsSequence()) {  // a plain list
    for (size_t i = 0; i < dist.size(); ++i)
      coefficients.push_back(
          CameraScalar<double>(dist[i], IndexedField("distortion_coefficients", i), path, "a number"));
  } else {  // an opencv-matrix, as WriteCameraYaml writes
    coefficients = MatrixValues(dist, "distortion_coefficients", path, {{0, 0}, {1, 4}, {4, 1}, {1, 5}, {5, 1}},
                                "a list or an opencv-matrix of 4 or 5 values (rows: 1, cols: 5)");
  }
  if (coefficients.size() != 0 && coefficients.size() != 4 && coefficients.size() != 5) {
    throw InputError(CameraFile(path) + ": distortion_coefficients must hold 4 or 5 values, got " +
                     std::to_string(coefficients.size()));
  }
  for (size_t i = 0; i < coefficients.size(); ++i) camera.distortion[i] = coefficients[i];
  try {
    camera.Check();
  } catch (const InputError& e) {
    throw InputError(CameraFile(path) + ": " + e.what());
  }
  return camera;
}

void WriteCameraYaml(const std::filesystem::path& path, const CameraModel& camera) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << camera.width;
  fs << "image_height" << camera.height;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  fs << "camera_matrix" << k;
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = camera.distortion[i];
  fs << "distortion_coefficients" << d;
  WriteFileAtomic(path, fs.releaseAndGetString());
}

}  // namespace yardstick
