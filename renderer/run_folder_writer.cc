#include "renderer/run_folder_writer.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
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

std::vector<MarkerInFrame> MarkersInView(const Scene& scene, const Pose& T_world_camera, const cv::Mat& mask,
                                         const PoseAtRow* pose_at_row) {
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
    m.view = ProjectMarker(marker, T_world_camera, scene.camera, pose_at_row);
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

FrameRecord MakeFrameRecord(const Scene& scene, int index, double timestamp_s,
                            const std::vector<MarkerInFrame>& markers) {
  FrameRecord record;
  record.frame = index;
  record.timestamp_s = timestamp_s;
  for (const MarkerInFrame& m : markers) {
    const MarkerSpec& marker = scene.markers[m.marker_index];
    FrameMarkerRecord entry;
    entry.id = marker.id;
    entry.mask_id = marker.mask_id;
    entry.ground = marker.kind == MarkerKind::kGround;
    entry.quad = m.view.quad;
    entry.datazone = m.view.datazone;
    entry.centre = m.view.centre;
    entry.in_image = m.view.in_image;
    entry.side_px = m.view.min_side_px;
    entry.distance_m = m.view.distance_m;
    entry.viewing_angle_deg = m.view.viewing_angle_deg;
    if (m.visible_pixels >= 0) {
      entry.visible_pixels = m.visible_pixels;
      entry.visible_fraction = m.visible_fraction;
    }
    record.markers.push_back(std::move(entry));
  }
  return record;
}

Json FrameRecordJson(const Scene& scene, int index, double timestamp_s, const std::vector<MarkerInFrame>& markers) {
  return FrameRecordJson(MakeFrameRecord(scene, index, timestamp_s, markers));
}

std::vector<MarkerRecord> MakeMarkerRecords(const Scene& scene) {
  std::vector<MarkerRecord> records;
  for (const MarkerSpec& m : scene.markers) {
    MarkerRecord record;
    record.id = m.id;
    record.ground = m.kind == MarkerKind::kGround;
    record.payload = m.payload;
    record.side_m = m.side_m;
    record.qr = m.qr;
    record.mask_id = m.mask_id;
    record.T_world_marker = m.T_world_marker;
    record.surveyed_position = m.surveyed_position;
    record.quad_world = MarkerQuadInWorld(m);
    record.datazone_world = MarkerDataZoneInWorld(m);
    records.push_back(std::move(record));
  }
  return records;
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
  const RunFolderPaths paths(impl_->staged->staging());
  fs::create_directories(paths.frames_dir());
  fs::create_directories(paths.masks_dir());
  if (o.depth) fs::create_directories(paths.depth_dir());
  WriteCameraYaml(paths.camera_yaml(), scene.calibrated());  // what the user has (and estimate reads)
  WriteCameraYaml(paths.camera_true_yaml(), scene.camera);   // what filmed: ground truth only
  WriteJsonAtomic(paths.markers_json(), MarkersFileJson(MakeMarkerRecords(scene)));
  WriteFileAtomic(paths.scene_yaml(), ResolvedSceneYaml(scene));
  if (o.video) {
    impl_->video = std::make_unique<cv::VideoWriter>();
    const bool opened =
        impl_->video->open(paths.video().string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                           scene.fps, cv::Size(scene.camera.width, scene.camera.height), true);
    if (!opened) throw std::runtime_error("OpenCV videoio (FFmpeg, mp4v) cannot open '" + paths.video().string() + "'");
  }
}

RunFolderWriter::~RunFolderWriter() = default;

const fs::path& RunFolderWriter::staging() const { return impl_->staged->staging(); }

void RunFolderWriter::WriteFrameFiles(int index, const cv::Mat& image, const cv::Mat& mask,
                                      const cv::Mat& depth) const {
  const RunFolderPaths paths(impl_->staged->staging());
  const FrameFormat format = impl_->options.format;
  if (format == FrameFormat::kPng) {
    WriteBytes(paths.frame_image(index, format), EncodePng(image));
  } else {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, impl_->options.jpeg_quality});
    WriteBytes(paths.frame_image(index, format), bytes);
  }
  if (!mask.empty()) WriteBytes(paths.mask(index), EncodePng(mask));
  if (impl_->options.depth && !depth.empty()) WriteDepthExr(paths.depth(index), depth);
}

void RunFolderWriter::AppendFrame(int index, const cv::Mat& image, const Pose& T_world_camera, const Json& record) {
  if (index != impl_->next_index) throw std::logic_error("RunFolderWriter::AppendFrame: frames out of order");
  ++impl_->next_index;
  if (impl_->video) impl_->video->write(image);
  impl_->tum += FormatTumLine({index / impl_->scene.fps, T_world_camera}) + "\n";
  impl_->jsonl += DumpJson(record, -1);
}

void RunFolderWriter::Finish(const Json& manifest) {
  const RunFolderPaths paths(impl_->staged->staging());
  if (impl_->video) {
    impl_->video->release();
    impl_->video.reset();
  }
  WriteFileAtomic(paths.groundtruth_txt(), impl_->tum);
  WriteFileAtomic(paths.frames_jsonl(), impl_->jsonl);
  WriteJsonAtomic(paths.manifest_json(), manifest);
  impl_->staged->Commit();
}

}  // namespace yardstick
