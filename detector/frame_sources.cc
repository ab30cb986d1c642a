#include "detector/frame_sources.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/image_list.h"
#include "core/run_folder.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class ImageListSource final : public FrameSource {
 public:
  ImageListSource(std::vector<fs::path> paths, CameraModel camera, double fps, std::string description)
      : paths_(std::move(paths)), camera_(camera), fps_(fps), description_(std::move(description)) {}
  const CameraModel& camera() const override { return camera_; }
  std::optional<int> frame_count() const override { return static_cast<int>(paths_.size()); }
  std::string description() const override { return description_; }
  bool Next(Frame* frame) override {
    if (next_ >= paths_.size()) return false;
    const fs::path& path = paths_[next_];
    CheckImageFile(path);  // before imread, which would allocate what a forged header claims
    try {
      frame->image = cv::imread(path.string(), cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      throw InputError("cannot read frame '" + path.string() + "': " + e.err);
    }
    if (frame->image.empty()) throw InputError("cannot read frame '" + path.string() + "'");
    if (frame->image.cols != camera_.width || frame->image.rows != camera_.height) {
      throw InputError("frame '" + path.string() + "' is " + std::to_string(frame->image.cols) + "x" +
                       std::to_string(frame->image.rows) + " but the camera file says " +
                       std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
    }
    frame->index = static_cast<int>(next_);
    frame->timestamp_s = fps_ > 0 ? next_ / fps_ : 0.0;
    ++next_;
    return true;
  }

 private:
  std::vector<fs::path> paths_;
  CameraModel camera_;
  double fps_;
  std::string description_;
  size_t next_ = 0;
};

class VideoSource final : public FrameSource {
 public:
  VideoSource(const fs::path& video, CameraModel camera) : camera_(camera), description_("video:" + video.string()) {
    std::error_code ec;
    if (!fs::is_regular_file(video, ec)) throw InputError("--video '" + video.string() + "' does not exist");
    if (!capture_.open(video.string(), cv::CAP_FFMPEG) || !capture_.isOpened()) {
      throw InputError("--video '" + video.string() + "' cannot be opened as a video");
    }
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (count > 0) count_ = static_cast<int>(count);
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    path_ = video;
  }
  const CameraModel& camera() const override { return camera_; }
  std::optional<int> frame_count() const override { return count_; }
  std::string description() const override { return description_; }
  bool Next(Frame* frame) override {
    if (!capture_.read(frame->image) || frame->image.empty()) {
      if (next_ == 0) throw InputError("--video '" + path_.string() + "' holds no readable frame");
      return false;  // a truncated video ends early; the report counts the frames read
    }
    if (frame->image.cols != camera_.width || frame->image.rows != camera_.height) {
      throw InputError("--video '" + path_.string() + "' frames are " + std::to_string(frame->image.cols) + "x" +
                       std::to_string(frame->image.rows) + " but the camera file says " +
                       std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
    }
    frame->index = next_;
    frame->timestamp_s = fps_ > 0 ? next_ / fps_ : 0.0;
    ++next_;
    return true;
  }

 private:
  cv::VideoCapture capture_;
  CameraModel camera_;
  std::string description_;
  fs::path path_;
  std::optional<int> count_;
  double fps_ = 0.0;
  int next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenRunFolderFrames(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw InputError("--run '" + run_dir.string() + "' is not a folder");
  const RunFolder run(run_dir);
  const CameraModel camera = run.ReadCamera();
  // Numbered 000000..N-1 without a gap: frame i's truth is line i of groundtruth.txt.
  const std::vector<fs::path> frames = run.FrameImages();
  if (frames.empty()) throw InputError("--run '" + run_dir.string() + "': frames/ holds no image");
  return std::make_unique<ImageListSource>(frames, camera, run.ReadFrameRate(), "run:" + run_dir.string());
}

std::unique_ptr<FrameSource> OpenVideoFrames(const fs::path& video, const fs::path& camera_yaml) {
  return std::make_unique<VideoSource>(video, ReadCameraYaml(camera_yaml));
}

std::unique_ptr<FrameSource> OpenImageFolderFrames(const fs::path& folder, const fs::path& camera_yaml, double fps) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError("--images '" + folder.string() + "' is not a folder");
  const CameraModel camera = ReadCameraYaml(camera_yaml);
  std::vector<fs::path> frames = ListImageFiles(folder);
  if (frames.empty()) throw InputError("--images '" + folder.string() + "' holds no image");
  return std::make_unique<ImageListSource>(std::move(frames), camera, fps, "images:" + folder.string());
}

std::unique_ptr<FrameSource> OpenFrames(const FrameSourceSpec& spec) {
  if (!spec.run.empty() + !spec.video.empty() + !spec.images.empty() != 1) {
    throw InputError("give exactly one of --run, --video, --images");
  }
  if (!spec.run.empty()) return OpenRunFolderFrames(spec.run);
  if (spec.camera.empty()) throw InputError("--video and --images need --camera camera.yaml");
  if (!spec.video.empty()) return OpenVideoFrames(spec.video, spec.camera);
  return OpenImageFolderFrames(spec.images, spec.camera, spec.fps);
}

}  // namespace yardstick
