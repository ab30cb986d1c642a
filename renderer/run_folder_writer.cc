#include "renderer/run_folder_writer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/atomic_write.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/image_io.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

Json PointsJson(const std::array<Eigen::Vector2d, 4>& points) {
  Json list = Json::array();
  for (const Eigen::Vector2d& p : points) list.push_back({p.x(), p.y()});
  return list;
}

Json PointsJson(const std::array<Eigen::Vector3d, 4>& points) {
  Json list = Json::array();
  for (const Eigen::Vector3d& p : points) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

void WriteBytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw InputError("cannot write '" + path.string() + "' (disk full?)");
}

void WriteDepthExr(const fs::path& path, const cv::Mat& depth) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("depth must be 32FC1");
  const cv::Mat pixels = depth.isContinuous() ? depth : depth.clone();
  auto output = OIIO::ImageOutput::create(path.string());
  if (!output) throw std::runtime_error("OpenImageIO cannot create '" + path.string() + "': " + OIIO::geterror());
  OIIO::ImageSpec spec(pixels.cols, pixels.rows, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  spec.attribute("compression", "zip");
  // OpenEXR stamps the write time (capDate) otherwise; a fixed stamp keeps runs byte-identical.
  spec.attribute("DateTime", "2000:01:01 00:00:00");
  if (!output->open(path.string(), spec) || !output->write_image(OIIO::TypeDesc::FLOAT, pixels.data) ||
      !output->close()) {
    throw InputError("cannot write '" + path.string() + "': " + output->geterror());
  }
}

}  // namespace

std::string IndexedFileName(int index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d%s", index, extension);
  return name;
}

std::vector<MarkerInFrame> MarkersInView(const Scene& scene, const Pose& T_world_camera, const cv::Mat& mask) {
  std::vector<int> counts;
  if (!mask.empty()) {
    if (mask.type() != CV_16UC1) throw std::invalid_argument("MarkersInView: mask must be 16UC1");
    counts.assign(65536, 0);
    for (int y = 0; y < mask.rows; ++y) {
      const uint16_t* row = mask.ptr<uint16_t>(y);
      for (int x = 0; x < mask.cols; ++x) ++counts[row[x]];
    }
  }
  std::vector<MarkerInFrame> in_view;
  for (size_t i = 0; i < scene.markers.size(); ++i) {
    const MarkerSpec& marker = scene.markers[i];
    MarkerInFrame m;
    m.marker_index = i;
    m.view = ProjectMarker(marker, T_world_camera, scene.camera);
    if (!MayBeVisible(m.view)) continue;
    if (!counts.empty()) {
      m.visible_pixels = counts[static_cast<size_t>(marker.mask_id)];
      if (m.visible_pixels == 0) continue;
      m.visible_fraction = m.view.area_px > 0 ? std::min(1.0, m.visible_pixels / m.view.area_px) : 0.0;
    }
    in_view.push_back(m);
  }
  return in_view;
}

Json FrameRecordJson(const Scene& scene, int index, double timestamp_s, const std::vector<MarkerInFrame>& markers) {
  Json list = Json::array();
  for (const MarkerInFrame& m : markers) {
    const MarkerSpec& marker = scene.markers[m.marker_index];
    Json entry = {{"id", marker.id},
                  {"mask_id", marker.mask_id},
                  {"kind", marker.kind == MarkerKind::kGround ? "ground" : "inventory"},
                  {"quad", PointsJson(m.view.quad)},
                  {"datazone", PointsJson(m.view.datazone)},
                  {"centre", {m.view.centre.x(), m.view.centre.y()}},
                  {"in_image", m.view.in_image},
                  {"side_px", m.view.min_side_px},
                  {"distance_m", m.view.distance_m},
                  {"viewing_angle_deg", m.view.viewing_angle_deg}};
    if (m.visible_pixels >= 0) {
      entry["visible_pixels"] = m.visible_pixels;
      entry["visible_fraction"] = m.visible_fraction;
    } else {
      entry["visible_fraction"] = nullptr;
    }
    list.push_back(entry);
  }
  return {{"frame", index}, {"timestamp", timestamp_s}, {"markers", list}};
}

Json MarkersJson(const Scene& scene) {
  Json list = Json::array();
  for (const MarkerSpec& m : scene.markers) {
    list.push_back({{"id", m.id},
                    {"kind", m.kind == MarkerKind::kGround ? "ground" : "inventory"},
                    {"payload", m.payload},
                    {"side", m.side_m},
                    {"mask_id", m.mask_id},
                    {"T_world_marker", PoseToJson(m.T_world_marker)},
                    {"quad", PointsJson(MarkerQuadInWorld(m))},
                    {"datazone", PointsJson(MarkerDataZoneInWorld(m))}});
  }
  return {{"qr", {{"version", 3}, {"ec_level", "H"}, {"modules", 29}, {"quiet_zone_modules", 4}}},
          {"units", "metres; side is the 29-module symbol without its quiet zone"},
          {"markers", list}};
}

struct RunFolderWriter::Impl {
  Scene scene;
  RunFolderOptions options;
  std::unique_ptr<StagedDirectory> staged;
  std::unique_ptr<cv::VideoWriter> video;
  std::string tum;
  std::string jsonl;
  int next_index = 0;
};

RunFolderWriter::RunFolderWriter(const Scene& scene, RunFolderOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->scene = scene;
  impl_->options = std::move(options);
  const RunFolderOptions& o = impl_->options;
  CheckOutputDirectory(o.out, o.overwrite, "--out");
  impl_->staged = std::make_unique<StagedDirectory>(o.out, o.overwrite);
  const fs::path& dir = impl_->staged->staging();
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "masks");
  if (o.depth) fs::create_directories(dir / "depth");
  WriteCameraYaml(dir / "camera.yaml", scene.camera);
  WriteJsonAtomic(dir / "markers.json", MarkersJson(scene));
  WriteFileAtomic(dir / "scene.yaml", ResolvedSceneYaml(scene));
  if (o.video) {
    impl_->video = std::make_unique<cv::VideoWriter>();
    const bool opened =
        impl_->video->open((dir / "video.mp4").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                           scene.fps, cv::Size(scene.camera.width, scene.camera.height), true);
    if (!opened)
      throw std::runtime_error("OpenCV videoio (FFmpeg, mp4v) cannot open '" + (dir / "video.mp4").string() + "'");
  }
}

RunFolderWriter::~RunFolderWriter() = default;

const fs::path& RunFolderWriter::staging() const { return impl_->staged->staging(); }

void RunFolderWriter::WriteFrameFiles(int index, const cv::Mat& image, const cv::Mat& mask,
                                      const cv::Mat& depth) const {
  const fs::path& dir = impl_->staged->staging();
  if (impl_->options.format == FrameFormat::kPng) {
    WriteBytes(dir / "frames" / IndexedFileName(index, ".png"), EncodePng(image));
  } else {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, impl_->options.jpeg_quality});
    WriteBytes(dir / "frames" / IndexedFileName(index, ".jpg"), bytes);
  }
  if (!mask.empty()) WriteBytes(dir / "masks" / IndexedFileName(index, ".png"), EncodePng(mask));
  if (impl_->options.depth && !depth.empty()) WriteDepthExr(dir / "depth" / IndexedFileName(index, ".exr"), depth);
}

void RunFolderWriter::AppendFrame(int index, const cv::Mat& image, const Pose& T_world_camera, const Json& record) {
  if (index != impl_->next_index) throw std::logic_error("RunFolderWriter::AppendFrame: frames out of order");
  ++impl_->next_index;
  if (impl_->video) impl_->video->write(image);
  impl_->tum += FormatTumLine({index / impl_->scene.fps, T_world_camera}) + "\n";
  impl_->jsonl += DumpJson(record, -1);
}

void RunFolderWriter::Finish(const Json& manifest) {
  const fs::path& dir = impl_->staged->staging();
  if (impl_->video) {
    impl_->video->release();
    impl_->video.reset();
  }
  WriteFileAtomic(dir / "groundtruth.txt", impl_->tum);
  WriteFileAtomic(dir / "frames.jsonl", impl_->jsonl);
  WriteJsonAtomic(dir / "manifest.json", manifest);
  impl_->staged->Commit();
}

}  // namespace yardstick
