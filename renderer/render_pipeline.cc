#include "renderer/render_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>

#include "core/error.h"
#include "core/parallel_for.h"
#include "core/progress.h"
#include "renderer/field_sources.h"
#include "renderer/sensor/rolling_shutter.h"
#include "renderer/video/video_codec.h"
#include "yardstick/version.h"

namespace yardstick {
namespace {

bool SeesGroundCode(const Scene& scene, const std::vector<MarkerInFrame>& markers) {
  for (const MarkerInFrame& m : markers) {
    if (scene.markers[m.marker_index].kind != MarkerKind::kGround || !m.view.in_image) continue;
    if (m.visible_fraction < 0.0 || m.visible_fraction >= 0.5) return true;
  }
  return false;
}

VideoCodecOptions VideoOptions(const Scene& scene) {
  VideoCodecOptions o;
  o.codec = scene.sensor.video_codec;
  o.bitrate_mbps = scene.sensor.video_bitrate_mbps;
  o.gop_frames = scene.sensor.video_gop_frames;
  o.preset = scene.sensor.video_preset;
  o.fps = scene.fps;
  o.width = scene.camera.width;
  o.height = scene.camera.height;
  return o;
}

}  // namespace

FramePipeline::FramePipeline(const Scene& scene)
    : scene_(scene),
      trajectory_(scene.trajectory, scene.vibration),
      sensor_(scene.sensor, scene.camera, scene.seed, scene.lighting) {
  if (scene_.rolling_shutter.enabled()) {
    shutter_ = std::make_shared<const RollingShutter>(scene_.rolling_shutter, scene_.camera, sensor_);
  }
}

std::vector<MarkerInFrame> FramePipeline::MarkersInFrame(const RenderedFrame& frame) const {
  if (!shutter_) return MarkersInView(scene_, frame.T_world_camera, frame.mask);
  const PoseAtRow pose_at_row = [&](double row) {
    return trajectory_.PoseAt(frame.timestamp_s + scene_.rolling_shutter.RowOffsetS(row, scene_.camera.height));
  };
  return MarkersInView(scene_, frame.T_world_camera, frame.mask, &pose_at_row);
}

Json FramePipeline::FrameLine(const RenderedFrame& frame, const std::vector<MarkerInFrame>& markers) const {
  Json record = FrameRecordJson(scene_, frame.index, frame.timestamp_s, markers);
  if (shutter_) {
    record["first_row_time_s"] = frame.timestamp_s + scene_.rolling_shutter.RowOffsetS(0, scene_.camera.height);
    record["readout_s"] = scene_.rolling_shutter.readout_s;
  }
  return record;
}

RenderedFrame FramePipeline::RenderRollingShutter(FrameRenderer& renderer, int index, bool with_mask,
                                                  bool with_depth) const {
  RenderedFrame frame;
  frame.index = index;
  frame.timestamp_s = index / scene_.fps;
  frame.T_world_camera = trajectory_.PoseAt(frame.timestamp_s);
  const auto t0 = std::chrono::steady_clock::now();
  const auto pose_at = [&](double t) { return trajectory_.PoseAt(t); };
  const bool render_depth = with_depth || sensor_.needs_depth();  // depth-dependent defocus reads it
  RollingShutterExposure exposure =
      shutter_->Render(renderer, sensor_, pose_at, frame.timestamp_s, with_mask || render_depth, render_depth);
  frame.renders = exposure.renders;
  const auto t1 = std::chrono::steady_clock::now();
  const cv::Mat ideal = SensorModel::AverageSubframes(exposure.subframes);
  frame.image = sensor_.ApplyToImage(ideal, index, exposure.depth);
  if (with_mask) frame.mask = sensor_.DistortLabels(exposure.instance_mask);
  if (with_depth) frame.depth = sensor_.DistortLabels(exposure.depth);
  frame.backend_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  frame.sensor_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  return frame;
}

RenderedFrame FramePipeline::Render(FrameRenderer& renderer, int index, bool with_mask, bool with_depth) const {
  if (shutter_) return RenderRollingShutter(renderer, index, with_mask, with_depth);
  RenderedFrame frame;
  frame.index = index;
  frame.timestamp_s = index / scene_.fps;
  frame.T_world_camera = trajectory_.PoseAt(frame.timestamp_s);
  const std::vector<double> times = sensor_.SubframeTimes(frame.timestamp_s);
  const auto t0 = std::chrono::steady_clock::now();
  const bool render_depth = with_depth || sensor_.needs_depth();  // depth-dependent defocus reads it
  RenderedView centre;  // the render at mid-exposure, when a sub-frame falls on it
  cv::Mat ideal;
  std::vector<cv::Mat> subframes;
  if (times.size() == 1) {
    centre = renderer.Render(trajectory_.PoseAt(times[0]), render_depth);
    ++frame.renders;
    ideal = centre.image;
  } else {
    subframes.reserve(times.size());
    for (double t : times) {
      const bool at_centre = t == frame.timestamp_s;
      RenderedView view = renderer.Render(trajectory_.PoseAt(t), at_centre && render_depth);
      ++frame.renders;
      subframes.push_back(view.image);
      if (at_centre) centre = std::move(view);
    }
  }
  if ((with_mask || render_depth) && centre.instance_mask.empty()) {
    centre = renderer.Render(frame.T_world_camera, render_depth);
    ++frame.renders;
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (times.size() > 1) ideal = SensorModel::AverageSubframes(subframes);
  frame.image = sensor_.ApplyToImage(ideal, index, centre.depth);
  if (with_mask) frame.mask = sensor_.DistortLabels(centre.instance_mask);
  if (with_depth) frame.depth = sensor_.DistortLabels(centre.depth);
  frame.backend_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  frame.sensor_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  return frame;
}

RenderRunSummary RenderRun(const Scene& scene, const RendererFactory& factory, const RenderRunOptions& options) {
  if (options.frames < 0) throw InputError("--frames = " + std::to_string(options.frames) + ": must be at least 1");
  if (options.jobs < 0)
    throw InputError("--jobs = " + std::to_string(options.jobs) + ": must be 0 (all cores) or more");
  const auto start = std::chrono::steady_clock::now();
  const int frames = options.frames > 0 ? std::min(options.frames, scene.frame_count) : scene.frame_count;
  const int jobs = ThreadCount(options.jobs);
  const FramePipeline pipeline(scene);
  // With compression, video.mp4 is the codec's own stream (not OpenCV's mp4v of the frames).
  RunFolderOptions folder = options.folder;
  folder.video = options.folder.video && !scene.sensor.video_compression();
  RunFolderWriter writer(scene, folder);
  std::unique_ptr<VideoCodec> codec;
  if (scene.sensor.video_compression()) {
    codec = std::make_unique<VideoCodec>(
        VideoOptions(scene), options.folder.video ? RunFolderPaths(writer.staging()).video() : std::filesystem::path());
  }
  double video_ms = 0.0, video_psnr_db = 0.0;

  RenderRunSummary summary;
  summary.frames = frames;
  Progress progress("render", frames, options.quiet);
  double render_ms = 0.0, write_ms = 0.0, backend_ms = 0.0, sensor_ms = 0.0;
  int renders = 0;

  struct Done {
    RenderedFrame frame;
    Json record;
    bool ground = false;
    double render_ms = 0.0, write_ms = 0.0, backend_ms = 0.0, sensor_ms = 0.0;
  };
  const auto render = [&](FrameRenderer& renderer, int i, Done* done) {
    const auto t0 = std::chrono::steady_clock::now();
    done->frame = pipeline.Render(renderer, i, true, options.folder.depth);
    const std::vector<MarkerInFrame> markers = pipeline.MarkersInFrame(done->frame);
    done->record = pipeline.FrameLine(done->frame, markers);
    done->ground = SeesGroundCode(scene, markers);
    done->render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto write_files = [&](Done* done) {
    const auto t0 = std::chrono::steady_clock::now();
    writer.WriteFrameFiles(done->frame.index, done->frame.image, done->frame.mask, done->frame.depth);
    done->write_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    progress.Advance();
  };
  const auto work = [&](FrameRenderer& renderer, int i, Done* done) {
    render(renderer, i, done);
    write_files(done);
  };
  // In frame order (the codec's state runs across frames), before the frame's files are written.
  const auto compress = [&](Done* done) {
    if (!codec) return;
    const auto t0 = std::chrono::steady_clock::now();
    EncodedFrameInfo info;
    done->frame.image = codec->Encode(done->frame.image, &info);
    done->record["video"] = {{"bytes", info.bytes}, {"keyframe", info.keyframe}, {"psnr_db", info.psnr_db}};
    video_psnr_db += info.psnr_db;
    video_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto append = [&](Done& done) {
    const auto t0 = std::chrono::steady_clock::now();
    writer.AppendFrame(done.frame.index, done.frame.image, done.frame.T_world_camera, done.record);
    write_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() + done.write_ms;
    render_ms += done.render_ms;
    backend_ms += done.frame.backend_ms;
    sensor_ms += done.frame.sensor_ms;
    renders += done.frame.renders;
    summary.frames_with_ground_code += done.ground ? 1 : 0;
  };

  if (jobs == 1) {
    // One backend; frame i's files are encoded on a helper thread while frame i + 1 renders
    // (PNG encoding is single-threaded, the rasteriser leaves cycles idle).
    std::unique_ptr<FrameRenderer> renderer = factory(scene);
    std::unique_ptr<Done> writing;
    std::future<void> pending;
    const auto finish_pending = [&] {
      if (!pending.valid()) return;
      pending.get();
      append(*writing);
    };
    try {
      for (int i = 0; i < frames; ++i) {
        auto done = std::make_unique<Done>();
        render(*renderer, i, done.get());
        compress(done.get());
        finish_pending();
        writing = std::move(done);
        pending = std::async(std::launch::async, [&write_files, ptr = writing.get()] { write_files(ptr); });
      }
      finish_pending();
    } catch (...) {
      if (pending.valid()) pending.wait();
      throw;
    }
  } else {
    // Each worker thread owns a backend (a GL context is current on one thread); frames are written
    // in order after each chunk, so the output does not depend on the thread count.
    PerThread<FrameRenderer> renderers([&] { return factory(scene); });
    const ParallelOptions parallel{.num_threads = jobs, .min_items_per_thread = 1};
    const int chunk = 2 * jobs;
    std::vector<Done> batch;
    for (int first = 0; first < frames; first += chunk) {
      const int last = std::min(frames, first + chunk);
      batch.assign(static_cast<size_t>(last - first), Done{});
      if (!codec) {
        ParallelFor(batch.size(), parallel,
                    [&](size_t k) { work(renderers.Local(), first + static_cast<int>(k), &batch[k]); });
      } else {
        ParallelFor(batch.size(), parallel,
                    [&](size_t k) { render(renderers.Local(), first + static_cast<int>(k), &batch[k]); });
        for (Done& done : batch) compress(&done);
        ParallelFor(batch.size(), parallel, [&](size_t k) { write_files(&batch[k]); });
      }
      for (Done& done : batch) append(done);
    }
    // Release each backend on the thread that made it (those this pass misses go with
    // `renderers`, as before).
    ParallelFor(static_cast<size_t>(jobs), parallel, [&](size_t) { renderers.ReleaseLocal(); });
  }
  progress.Finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Json warnings = Json::array();
  if (summary.frames_with_ground_code == 0) {
    const std::string warning =
        "no frame shows a ground code (wholly in the image, at least half visible): the estimator cannot place this "
        "flight";
    summary.warnings.push_back(warning);
    warnings.push_back(warning);
    if (options.strict) throw InputError("--strict: scene '" + scene.source_file.string() + "': " + warning);
  }
  int inventory = 0, ground = 0;
  for (const MarkerSpec& m : scene.markers) (m.kind == MarkerKind::kGround ? ground : inventory)++;
  const Json manifest = {{"tool", "yardstick"},
                         {"version", kVersion},
                         {"command", "render"},
                         {"scene", scene.source_file.string()},
                         {"parameters", options.parameters},
                         {"world", WorldToJson(MakeWorld(scene, frames))},
                         {"counts",
                          {{"frames", frames},
                           {"frames_in_flight", scene.frame_count},
                           {"markers", scene.markers.size()},
                           {"ground_codes", ground},
                           {"inventory_codes", inventory},
                           {"objects", scene.objects.size()},
                           {"frames_with_ground_code", summary.frames_with_ground_code}}},
                         {"status", summary.frames_with_ground_code == 0 ? "no_ground_code" : "ok"},
                         {"warnings", warnings},
                         {"timings",
                          {{"seconds", summary.seconds},
                           {"frames_per_second", frames / std::max(1e-9, summary.seconds)},
                           {"jobs", jobs},
                           {"backend_renders", renders},
                           {"render_ms_per_frame", render_ms / std::max(1, frames)},
                           {"backend_ms_per_frame", backend_ms / std::max(1, frames)},
                           {"sensor_ms_per_frame", sensor_ms / std::max(1, frames)},
                           {"write_ms_per_frame", write_ms / std::max(1, frames)}}}};
  if (!codec) {
    writer.Finish(manifest);
    return summary;
  }
  codec->Finish();
  const VideoStreamStats& stats = codec->stats();
  Json with_video = manifest;
  with_video["video"] = {{"codec", scene.sensor.video_codec},
                         {"encoder", codec->encoder_name()},
                         {"preset", scene.sensor.video_preset},
                         {"gop_frames", scene.sensor.video_gop_frames},
                         {"requested_mbps", scene.sensor.video_bitrate_mbps},
                         {"measured_mbps", stats.bitrate_mbps()},
                         {"bytes", stats.bytes},
                         {"frames", stats.frames},
                         {"keyframes", stats.keyframes},
                         {"mean_psnr_db", video_psnr_db / std::max(1, frames)}};
  with_video["timings"]["video_ms_per_frame"] = video_ms / std::max(1, frames);
  writer.Finish(with_video);
  return summary;
}

RenderedFrameSource::RenderedFrameSource(const Scene& scene, const RendererFactory& factory, int frames)
    : pipeline_(scene),
      renderer_(factory(scene)),
      codec_(scene.sensor.video_compression() ? std::make_unique<VideoCodec>(VideoOptions(scene)) : nullptr),
      frames_(frames > 0 ? std::min(frames, scene.frame_count) : scene.frame_count) {}

RenderedFrameSource::~RenderedFrameSource() = default;

bool RenderedFrameSource::Next(Frame* frame) {
  if (next_ >= frames_) return false;
  RenderedFrame rendered = pipeline_.Render(*renderer_, next_++, false, false);
  frame->index = rendered.index;
  frame->timestamp_s = rendered.timestamp_s;
  frame->image = codec_ ? codec_->Encode(rendered.image) : std::move(rendered.image);
  return true;
}

std::string RenderedFrameSource::description() const {
  return "render:" + pipeline_.scene().name + " seed " + std::to_string(pipeline_.scene().seed);
}

}  // namespace yardstick
