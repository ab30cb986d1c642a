#include "core/camera.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>

#include "core/atomic_write.h"
#include "core/distortion.h"
#include "core/error.h"
#include "core/input_file.h"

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

CameraModel ReadCameraYaml(const std::filesystem::path& path) {
  CheckInputFile(path, InputKind::kCameraYaml);
  cv::FileStorage fs;
  try {
    if (!fs.open(path.string(), cv::FileStorage::READ))
      throw InputError("cannot read camera file '" + path.string() + "'");
  } catch (const cv::Exception& e) {
    throw InputError("camera file '" + path.string() + "' is not valid OpenCV YAML: " + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // FileStorage's parser lets std::length_error out on an empty key (fuzz finding F1).
    throw InputError("camera file '" + path.string() + "' is not valid OpenCV YAML: " + e.what());
  }
  CameraModel camera;
  try {
    const auto need = [&](const char* name) {
      cv::FileNode node = fs[name];
      if (node.empty()) throw InputError("camera file '" + path.string() + "': missing field '" + name + "'");
      return node;
    };
    camera.width = static_cast<int>(need("image_width"));
    camera.height = static_cast<int>(need("image_height"));
    cv::Mat k, d;
    // Check the matrix's declared shape before FileStorage allocates it (`cols: s` asked for 48 GB).
    const cv::FileNode matrix = need("camera_matrix");
    if (!matrix.isMap() || !matrix["rows"].isInt() || !matrix["cols"].isInt() ||
        static_cast<int>(matrix["rows"]) != 3 || static_cast<int>(matrix["cols"]) != 3) {
      throw InputError("camera file '" + path.string() +
                       "': camera_matrix must be 3x3 (an opencv-matrix with rows: 3 and cols: 3)");
    }
    matrix >> k;
    if (k.rows != 3 || k.cols != 3) {
      throw InputError("camera file '" + path.string() + "': camera_matrix must be 3x3, got " + std::to_string(k.rows) +
                       "x" + std::to_string(k.cols));
    }
    k.convertTo(k, CV_64F);
    camera.fx = k.at<double>(0, 0);
    camera.fy = k.at<double>(1, 1);
    camera.cx = k.at<double>(0, 2);
    camera.cy = k.at<double>(1, 2);
    // Required: a file that forgot its lens must not pass for a pinhole camera. No distortion
    // is said outright, by an empty list or by zeros (what WriteCameraYaml writes).
    cv::FileNode dist = fs["distortion_coefficients"];
    if (dist.empty()) {
      throw InputError("camera file '" + path.string() +
                       "': missing field 'distortion_coefficients' (k1 k2 p1 p2 [k3]; [] for none)");
    }
    std::vector<double> coefficients;
    if (dist.isSeq()) {
      dist >> coefficients;  // a plain list
    } else {
      // An opencv-matrix, as WriteCameraYaml writes; its declared shape checked first, as the
      // camera matrix's (`rows: x` asked for 80 GB, fuzz finding F6).
      const bool shaped = dist.isMap() && dist["rows"].isInt() && dist["cols"].isInt();
      const int rows = shaped ? static_cast<int>(dist["rows"]) : -1,
                cols = shaped ? static_cast<int>(dist["cols"]) : -1;
      if (rows < 0 || cols < 0 || rows > 5 || cols > 5 || (rows * cols != 0 && rows * cols != 4 && rows * cols != 5)) {
        throw InputError("camera file '" + path.string() +
                         "': distortion_coefficients must be a list or an opencv-matrix of 4 or 5 values (rows: 1, "
                         "cols: 5), got rows " +
                         (dist["rows"].isInt() ? std::to_string(static_cast<int>(dist["rows"])) : "not an integer") +
                         ", cols " +
                         (dist["cols"].isInt() ? std::to_string(static_cast<int>(dist["cols"])) : "not an integer"));
      }
      dist >> d;
      if (!d.empty()) {
        d.convertTo(d, CV_64F);
        coefficients.assign(d.begin<double>(), d.end<double>());
      }
    }
    if (coefficients.size() != 0 && coefficients.size() != 4 && coefficients.size() != 5) {
      throw InputError("camera file '" + path.string() + "': distortion_coefficients must hold 4 or 5 values, got " +
                       std::to_string(coefficients.size()));
    }
    for (size_t i = 0; i < coefficients.size(); ++i) camera.distortion[i] = coefficients[i];
  } catch (const cv::Exception& e) {
    // FileStorage asserts on a field of the wrong shape (a list where a map is expected).
    throw InputError("camera file '" + path.string() + "' is malformed: " + e.err);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // FileStorage lets std::length_error and friends out on some malformed keys (fuzz finding F1).
    throw InputError("camera file '" + path.string() + "' is malformed: " + e.what());
  }
  try {
    camera.Check();
  } catch (const InputError& e) {
    throw InputError("camera file '" + path.string() + "': " + e.what());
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
