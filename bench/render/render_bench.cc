// render_bench [--scene FILE] [--frames N] [--subframes S] [--size PX] [--sample DIR] [--render-only] [--no-shadows]
//              [--field-sensor] [--backend osmesa|egl]
//
// Frames per second of the OSMesa renderer for a paper_yard-like scene built in code (one
// ground code at the origin, 50 inventory objects with a code each, 50 more boxes), on an orbit
// that keeps the ground code in view: render only (read-back included, no MSAA), render + PNG
// encode, render + mp4 (OpenCV mp4v), and motion blur of S sub-frames (+ the sensor model).
// --scene FILE benchmarks a scene file instead (its flight, camera and sensor; --size is then
// ignored), when the scene model is built. --sample DIR writes the first frame and its mask.
// --field-sensor times "render + sensor + PNG" with and without the field sensor
// (docs/field-model.md sections 6-7: raw-space noise, depth-dependent defocus with its depth
// render, auto exposure), frame by frame alternately in one run, and prints both and their ratio.
// --backend egl draws through EGL (gl_context.h) instead of OSMesa. The full run times render +
// sensor + PNG first with glibc's default allocator, as every run did before ApplyProcessSettings
// (core/process_settings.h), then applies it and times everything.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/geometry.h"
#include "core/image_io.h"
#include "core/parallel_for.h"
#include "core/process_settings.h"
#include "core/rng.h"
#include "renderer/frame_renderer.h"
#include "renderer/scene.h"
#include "renderer/sensor/sensor_model.h"
#ifdef YARDSTICK_HAVE_SCENE_MODEL
#include "renderer/scene_yaml.h"
#include "renderer/trajectory.h"
#endif

namespace yardstick {
namespace {

const std::filesystem::path kAssets = YARDSTICK_ASSETS_DIR;

Pose MakePose(const Eigen::Vector3d& translation, const Eigen::Matrix3d& rotation) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

Scene PaperYardLikeScene(int size) {
  Scene scene;
  scene.name = "paper_yard_like";
  scene.camera = CameraModel::FromFieldOfView(size, size, 70.0);
  MarkerSpec ground;
  ground.id = "G0";
  ground.kind = MarkerKind::kGround;
  ground.payload = "YS1:G:0:+0:+0:+0:0:200";
  ground.mask_id = 1;
  scene.markers.push_back(ground);

  struct Asset {
    const char* file;
    Eigen::Vector3d size;
  };
  const Asset assets[] = {{"carton.obj", {0.6, 0.4, 0.4}},
                          {"stacked_load.obj", {1.2, 0.8, 0.84}},
                          {"drum.obj", {0.58, 0.58, 0.88}},
                          {"pallet.obj", {1.2, 0.8, 0.144}}};
  Rng rng = MakeItemRng(3, "layout", 0);
  for (int i = 0; i < 100; ++i) {
    const bool inventory = i < 50;
    const Asset& asset = assets[i % 4];
    // Rings around the ground code, 2.5 to 7 m out, each object facing the origin.
    const double angle = 2 * std::numbers::pi * (i * 0.618034) + rng.Uniform(-0.05, 0.05);
    const double radius = 2.5 + 4.5 * ((i * 37) % 100) / 100.0;
    const Eigen::Vector3d position(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    const double yaw = std::atan2(position.y(), position.x()) - std::numbers::pi / 2;  // local -y faces the origin
    ObjectSpec object;
    object.id = "O" + std::to_string(i);
    object.asset = kAssets / asset.file;
    object.size_m = asset.size;
    object.T_world_object = MakePose(position, Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    scene.objects.push_back(object);
    if (!inventory) continue;
    MarkerSpec marker;
    marker.id = "I" + std::to_string(i);
    marker.payload = "YS1:I:ITEM" + std::to_string(i);
    marker.side_m = 0.15;
    marker.mask_id = 2 + i;
    // On the face towards the origin (local -y), 2/3 up: marker z = -y, y = up, x = local x.
    const double front = i % 4 == 2 ? asset.size.y() / 2 + 0.002 : asset.size.y() / 2;  // the drum is round
    Eigen::Matrix3d axes;
    axes << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    marker.T_world_marker =
        object.T_world_object * MakePose(Eigen::Vector3d(0, -front, std::max(0.11, asset.size.z() * 0.66)), axes);
    scene.markers.push_back(marker);
  }
  return scene;
}

// The drone orbits the ground code at 3.5 m radius, 2.2 m up, looking at it; `t` in seconds.
Pose OrbitPose(double t) {
  const double a = 0.35 * t;
  return LookAtPose({3.5 * std::cos(a), 3.5 * std::sin(a), 2.2}, {0.0, 0.0, 0.3});
}

struct Timing {
  double wall_s = 0.0;  // per frame
  double cpu_s = 0.0;   // process CPU time per frame, all threads
  double best_s = 0.0;  // fastest single frame: closest to an idle machine when others share the cores
};

// Two variants of one frame's work, alternated frame by frame so that load from others sharing
// the cores falls on both alike (CPU time is not split between them: 0).
std::pair<Timing, Timing> TimeAlternately(int frames, const std::function<void(int)>& a,
                                          const std::function<void(int)>& b) {
  a(0), b(0);  // warm-up
  Timing ta, tb;
  ta.best_s = tb.best_s = 1e9;
  const auto time = [](const std::function<void(int)>& work, int i, Timing* t) {
    const auto start = std::chrono::steady_clock::now();
    work(i);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    t->wall_s += s;
    t->best_s = std::min(t->best_s, s);
  };
  for (int i = 1; i <= frames; ++i) time(a, i, &ta), time(b, i, &tb);
  ta.wall_s /= frames, tb.wall_s /= frames;
  return {ta, tb};
}

Timing Time(int frames, const std::function<void(int)>& work) {
  work(0);  // warm-up: first-use costs (shader variants, allocations) are not the steady state
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  Timing timing;
  timing.best_s = 1e9;
  for (int i = 1; i <= frames; ++i) {
    const auto frame_start = std::chrono::steady_clock::now();
    work(i);
    timing.best_s =
        std::min(timing.best_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_start).count());
  }
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / frames;
  timing.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / frames;
  return timing;
}

// Per frame, for work done `batch` frames at a time (frames [first, first + count)).
Timing TimeBatches(int frames, int batch, const std::function<void(int, int)>& work) {
  work(0, batch);  // warm-up, as Time
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  Timing timing;
  timing.best_s = 1e9;
  int done = 0;
  for (int first = 1; first <= frames; first += batch) {
    const int count = std::min(batch, frames + 1 - first);
    const auto batch_start = std::chrono::steady_clock::now();
    work(first, count);
    timing.best_s = std::min(
        timing.best_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count() / count);
    done += count;
  }
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / done;
  timing.cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / done;
  return timing;
}

void Print(const char* what, const Timing& t) {
  std::printf("%-40s %7.2f ms/frame %6.1f frames/s | best frame %7.2f ms | CPU %7.2f ms/frame\n", what, 1e3 * t.wall_s,
              1.0 / t.wall_s, 1e3 * t.best_s, 1e3 * t.cpu_s);
}

}  // namespace
}  // namespace yardstick

int main(int argc, char** argv) {
  using namespace yardstick;
  int frames = 60, subframes = 4, size = 1440;
  std::filesystem::path sample;
  bool render_only = false, shadows = true, field_sensor = false;
  std::filesystem::path scene_file;
  RenderBackend backend = RenderBackend::kOsmesa;
  for (int i = 1; i < argc; i += 2) {
    std::string flag = argv[i];
    if (flag == "--render-only" || flag == "--no-shadows") {
      (flag == "--render-only" ? render_only : shadows) = flag == "--render-only";
      --i;
      continue;
    }
    if (flag == "--field-sensor") {
      field_sensor = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) flag.clear();
    if (flag == "--frames")
      frames = std::atoi(argv[i + 1]);
    else if (flag == "--subframes")
      subframes = std::atoi(argv[i + 1]);
    else if (flag == "--size")
      size = std::atoi(argv[i + 1]);
    else if (flag == "--sample")
      sample = argv[i + 1];
    else if (flag == "--scene")
      scene_file = argv[i + 1];
    else if (flag == "--backend" && (std::string(argv[i + 1]) == "osmesa" || std::string(argv[i + 1]) == "egl"))
      backend = std::string(argv[i + 1]) == "egl" ? RenderBackend::kEgl : RenderBackend::kOsmesa;
    else {
      std::fprintf(stderr,
                   "usage: render_bench [--scene FILE] [--frames N] [--subframes S] [--size PX] [--sample DIR] "
                   "[--render-only] [--no-shadows] [--field-sensor] [--backend osmesa|egl]\n");
      return 2;
    }
  }
  const bool full_run = !render_only && !field_sensor;
  if (!full_run) ApplyProcessSettings();
  Scene scene = PaperYardLikeScene(size);
  std::function<Pose(double)> pose_at = OrbitPose;
  SensorSpec spec;
  spec.exposure_s = 1.0 / 250.0;
  spec.exposure_jitter = 0.03;
  spec.vignetting = 0.15;
  if (!scene_file.empty()) {
#ifdef YARDSTICK_HAVE_SCENE_MODEL
    scene = LoadSceneFile(scene_file, 3);
    spec = scene.sensor;
    const auto trajectory = std::make_shared<Trajectory>(scene.trajectory);
    pose_at = [trajectory](double t) { return trajectory->PoseAt(t); };
#else
    std::fprintf(stderr, "render_bench: built without the scene model; --scene is unavailable\n");
    return 2;
#endif
  }
  scene.lighting.shadows = scene.lighting.shadows && shadows;
  spec.motion_blur_subframes = subframes;
  const auto setup_start = std::chrono::steady_clock::now();
  auto renderer = MakeGlRenderer(scene, backend);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  const double dt = 1.0 / scene.fps;
  const SensorModel sensor(spec, scene.camera, 3);
  std::printf("scene '%s': %zu markers, %zu objects, %dx%d (distortion %s), %d frames; renderer set-up %.0f ms\n",
              scene.name.c_str(), scene.markers.size(), scene.objects.size(), scene.camera.width, scene.camera.height,
              scene.camera.HasDistortion() ? "on: renders the larger ideal canvas" : "off", frames, 1e3 * setup);

  if (!sample.empty()) {
    std::filesystem::create_directories(sample);
    const RenderedView view = renderer->Render(pose_at(0.0), true);
    cv::imwrite((sample / "frame.png").string(), view.image);
    cv::imwrite((sample / "mask.png").string(), view.instance_mask);
    std::printf("sample written to %s\n", sample.c_str());
  }

  if (field_sensor) {
    // The field sensor as paper_field would use it: raw-space noise instead of noise_sigma
    // (Brooks et al.'s geometric middle of lambda_shot and its lambda_read), defocus from the
    // depth render, auto exposure. What the image costs does not depend on the levels.
    SensorSpec field = spec;
    field.noise_sigma = 0.0;
    field.raw_shot_noise = 1.1e-3;
    field.raw_read_noise = 1.2e-6;
    field.focus_distance_m = 2.5;
    field.f_number = 2.0;
    field.auto_exposure = true;
    const SensorModel field_model(field, scene.camera, 3, scene.lighting);
    const auto [plain, with_field] = TimeAlternately(
        frames,
        [&](int i) {
          const RenderedView view = renderer->Render(pose_at(i * dt), false);
          EncodePng(sensor.ApplyToImage(view.image, i));
          EncodePng(sensor.DistortLabels(view.instance_mask));
        },
        [&](int i) {
          const RenderedView view = renderer->Render(pose_at(i * dt), true);
          EncodePng(field_model.ApplyToImage(view.image, i, view.depth));
          EncodePng(field_model.DistortLabels(view.instance_mask));
        });
    Print("render + sensor + PNG (image, mask)", plain);
    Print("render + field sensor + PNG (+ depth)", with_field);
    std::printf("field sensor / sensor: %.2fx per frame (mean), %.2fx (best frames); field sensor alone:\n",
                with_field.wall_s / plain.wall_s, with_field.best_s / plain.best_s);
    const cv::Mat ideal = renderer->Render(pose_at(0), false).image;
    const cv::Mat depth = renderer->Render(pose_at(0), true).depth;
    Print("  sensor model alone", Time(frames, [&](int i) { sensor.ApplyToImage(ideal, i); }));
    Print("  field sensor model alone", Time(frames, [&](int i) { field_model.ApplyToImage(ideal, i, depth); }));
    return 0;
  }
  if (render_only) {
    Print("render (colour + mask)", Time(frames, [&](int i) { renderer->Render(pose_at(i * dt), false); }));
    return 0;
  }
  // render + sensor + PNG of frame i, one after the other on the calling thread.
  const auto render_sensor_png = [&](FrameRenderer& r, int i) {
    const RenderedView view = r.Render(pose_at(i * dt), false);
    EncodePng(sensor.ApplyToImage(view.image, i));
    EncodePng(sensor.DistortLabels(view.instance_mask));
  };
  // What `render` does by default (--jobs 0): a backend per thread, frames side by side.
  const int threads = ThreadCount(0);
  PerThread<FrameRenderer> renderers([&] { return MakeGlRenderer(scene, backend); });
  const ParallelOptions parallel{.num_threads = threads, .min_items_per_thread = 1};
  ParallelFor(static_cast<size_t>(threads), parallel, [&](size_t) { renderers.Local(); });  // set-up untimed
  const std::string at_once = ", " + std::to_string(threads) + " frames at once";
  const auto side_by_side = [&](const std::function<void(FrameRenderer&, int)>& work) {
    return TimeBatches(frames, threads, [&](int first, int count) {
      ParallelFor(static_cast<size_t>(count), parallel,
                  [&](size_t k) { work(renderers.Local(), first + static_cast<int>(k)); });
    });
  };
  std::printf("with glibc's default allocator (before ApplyProcessSettings):\n");
  Print("  render + sensor + PNG (image, mask)", Time(frames, [&](int i) { render_sensor_png(*renderer, i); }));
  Print(("  render + sensor + PNG" + at_once).c_str(), side_by_side(render_sensor_png));
  ApplyProcessSettings();
  std::printf("with ApplyProcessSettings (every yardstick process):\n");
  Print("render (colour + mask)", Time(frames, [&](int i) { renderer->Render(pose_at(i * dt), false); }));
  Print("render + depth", Time(frames, [&](int i) { renderer->Render(pose_at(i * dt), true); }));
  Print("render + sensor + PNG (image, mask)", Time(frames, [&](int i) { render_sensor_png(*renderer, i); }));
  {
    // Where the sequential figure goes, one step at a time on one frame.
    const RenderedView view = renderer->Render(pose_at(0.0), false);
    const cv::Mat sensed = sensor.ApplyToImage(view.image, 1);
    const cv::Mat labels = sensor.DistortLabels(view.instance_mask);
    Print("  of which: sensor model (image)", Time(frames, [&](int i) { sensor.ApplyToImage(view.image, i); }));
    Print("  of which: PNG of the image", Time(frames, [&](int) { EncodePng(sensed); }));
    Print("  of which: mask distortion", Time(frames, [&](int) { sensor.DistortLabels(view.instance_mask); }));
    Print("  of which: PNG of the mask", Time(frames, [&](int) { EncodePng(labels); }));
  }
  Print(("render (colour + mask)" + at_once).c_str(),
        side_by_side([&](FrameRenderer& r, int i) { r.Render(pose_at(i * dt), false); }));
  Print(("render + sensor + PNG" + at_once).c_str(), side_by_side(render_sensor_png));
  ParallelFor(static_cast<size_t>(threads), parallel, [&](size_t) { renderers.ReleaseLocal(); });
  const std::filesystem::path video = std::filesystem::temp_directory_path() / "render_bench.mp4";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0,
                           cv::Size(scene.camera.width, scene.camera.height));
    if (!writer.isOpened()) {
      std::printf("render + mp4: cannot open an mp4v writer\n");
    } else {
      Print("render + sensor + mp4 (mp4v)", Time(frames, [&](int i) {
              writer.write(sensor.ApplyToImage(renderer->Render(pose_at(i * dt), false).image, i));
            }));
    }
  }
  std::filesystem::remove(video);

  Print("sensor model alone", Time(frames, [&](int i) {
          static const cv::Mat ideal = renderer->Render(pose_at(0), false).image;
          sensor.ApplyToImage(ideal, i);
        }));
  const std::string blur = "motion blur " + std::to_string(subframes) + " sub-frames + sensor";
  Print(blur.c_str(), Time(std::max(1, frames / subframes), [&](int i) {
          std::vector<cv::Mat> images;
          for (double t : sensor.SubframeTimes(i * dt)) images.push_back(renderer->Render(pose_at(t), false).image);
          sensor.ApplyToImage(SensorModel::AverageSubframes(images), i);
        }));
  return 0;
}
