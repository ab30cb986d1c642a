#pragma once

// Scene -> frames: per frame i at t = i / fps, the sensor's sub-frame times are rendered along
// the true motion and averaged (motion blur), then the sensor model turns the ideal image into
// the camera's; the instance mask (and depth) are rendered at the mid-exposure pose and
// distorted like the image. Also the whole `render` run into a run folder, and a FrameSource
// that renders on demand (sweeps never touch the disk).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/frame_source.h"
#include "core/json_io.h"
#include "renderer/frame_renderer.h"
#include "renderer/run_folder_writer.h"
#include "renderer/scene.h"
#include "renderer/sensor/sensor_model.h"
#include "renderer/trajectory.h"

namespace yardstick {

class VideoCodec;

// Makes a backend for one thread (a GL context is current on one thread at a time).
using RendererFactory = std::function<std::unique_ptr<FrameRenderer>(const Scene&)>;

struct RenderedFrame {
  int index = 0;
  double timestamp_s = 0.0;
  Pose T_world_camera = Pose::Identity();  // at mid-exposure
  cv::Mat image;                           // 8UC3 BGR as the camera delivers it
  cv::Mat mask;                            // 16UC1, distorted like the image; empty unless asked
  cv::Mat depth;                           // 32FC1, distorted like the image; empty unless asked
  int renders = 0;                         // backend calls spent on this frame
  double backend_ms = 0.0;                 // in FrameRenderer::Render (readback included)
  double sensor_ms = 0.0;                  // averaging, sensor effects, distortion of image and labels
};

class RollingShutter;

class FramePipeline {
 public:
  // The sensor model is seeded with scene.seed.
  explicit FramePipeline(const Scene& scene);
  // With camera.readout_s > 0 the image, mask and depth are drawn in row bands, each at its own
  // time (renderer/sensor/rolling_shutter.h); T_world_camera stays the frame time's (centre row).
  RenderedFrame Render(FrameRenderer& renderer, int index, bool with_mask, bool with_depth) const;
  // The markers in view of a rendered frame (MarkersInView; with a rolling shutter each point
  // at its own row's time) and its frames.jsonl line (with the row timing when the shutter rolls).
  std::vector<MarkerInFrame> MarkersInFrame(const RenderedFrame& frame) const;
  Json FrameLine(const RenderedFrame& frame, const std::vector<MarkerInFrame>& markers) const;
  const Scene& scene() const { return scene_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const RollingShutter* rolling_shutter() const { return shutter_.get(); }  // null for a global shutter

 private:
  RenderedFrame RenderRollingShutter(FrameRenderer& renderer, int index, bool with_mask, bool with_depth) const;

  Scene scene_;
  Trajectory trajectory_;
  SensorModel sensor_;
  std::shared_ptr<const RollingShutter> shutter_;
};

struct RenderRunOptions {
  RunFolderOptions folder;
  int frames = 0;       // 0 = the whole flight; else the first N frames
  int jobs = 1;         // worker threads, each with its own backend; 0 = all cores
  bool strict = false;  // a flight that never sees a ground code is bad input (exit 2)
  bool quiet = false;
  Json parameters;  // recorded in manifest.json
};

struct RenderRunSummary {
  int frames = 0;
  int frames_with_ground_code = 0;  // a ground code wholly in the image and >= half visible
  std::vector<std::string> warnings;
  double seconds = 0.0;
};

// Renders the run folder. Output depends only on the scene (seeds included) and the options,
// never on `jobs`. Throws InputError on bad options or, with strict, a flight without a ground
// code in view; then nothing is left at options.folder.out. With sensor.video_codec on, the
// frames are encoded in index order: frames/ holds them decoded, video.mp4 is the stream.
RenderRunSummary RenderRun(const Scene& scene, const RendererFactory& factory, const RenderRunOptions& options);

// Frames rendered on demand, in order, with one backend (decoded through sensor.video_codec
// when it is on, as RenderRun's frames/ holds them).
class RenderedFrameSource : public FrameSource {
 public:
  RenderedFrameSource(const Scene& scene, const RendererFactory& factory, int frames = 0);
  ~RenderedFrameSource() override;
  // The camera as the user calibrated it: what the estimator is told (the truth films).
  const CameraModel& camera() const override { return pipeline_.scene().calibrated(); }
  std::optional<int> frame_count() const override { return frames_; }
  bool Next(Frame* frame) override;
  std::string description() const override;

 private:
  FramePipeline pipeline_;
  std::unique_ptr<FrameRenderer> renderer_;
  std::unique_ptr<VideoCodec> codec_;  // null unless sensor.video_codec is on
  int frames_;
  int next_ = 0;
};

}  // namespace yardstick
