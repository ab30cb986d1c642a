// The render pipeline and run folder with a GL-free stand-in for the backend: it fills each
// marker's pinhole quad into the instance mask (nearest marker last), so the pipeline, the
// sensor model's distortion of labels and every file of the run folder are exercised.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/camera.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/marker_geometry.h"
#include "core/pose.h"
#include "core/run_folder.h"
#include "renderer/field_sources.h"
#include "renderer/ground_truth.h"
#include "renderer/memory_frame_source.h"
#include "renderer/render_pipeline.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class QuadRenderer : public FrameRenderer {
 public:
  explicit QuadRenderer(const Scene& scene) : scene_(scene) {
    pinhole_ = scene.camera;
    pinhole_.distortion = {0, 0, 0, 0, 0};
  }
  RenderedView Render(const Pose& T_world_camera, bool with_depth) override {
    RenderedView view;
    const cv::Size size(scene_.camera.width, scene_.camera.height);
    view.image = cv::Mat(size, CV_8UC3, cv::Scalar(150, 160, 170));
    view.instance_mask = cv::Mat::zeros(size, CV_16UC1);
    std::vector<std::pair<double, size_t>> order;
    for (size_t i = 0; i < scene_.markers.size(); ++i) {
      const MarkerView m = ProjectMarker(scene_.markers[i], T_world_camera, pinhole_);
      if (m.in_front && m.facing) order.emplace_back(-m.distance_m, i);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [unused, i] : order) {
      const MarkerView m = ProjectMarker(scene_.markers[i], T_world_camera, pinhole_);
      std::vector<cv::Point> polygon;
      constexpr int kShift = 8;
      for (const auto& q : m.quad) polygon.emplace_back(cvRound(q.x() * (1 << kShift)), cvRound(q.y() * (1 << kShift)));
      cv::fillConvexPoly(view.instance_mask, polygon, cv::Scalar(scene_.markers[i].mask_id), cv::LINE_8, kShift);
      cv::fillConvexPoly(view.image, polygon, cv::Scalar(30, 30, 30), cv::LINE_8, kShift);
    }
    // A marker of motion: the camera position shades the background, so blur and seeds show.
    view.image += cv::Scalar(std::fmod(std::abs(T_world_camera.translation().y()) * 100.0, 50.0));
    if (with_depth) view.depth = cv::Mat(size, CV_32FC1, cv::Scalar(2.5f));
    return view;
  }

 private:
  const Scene& scene_;
  CameraModel pinhole_;
};

const RendererFactory kFactory = [](const Scene& scene) { return std::make_unique<QuadRenderer>(scene); };

const char* kScene = R"(name: run_folder_test
layout_seed: 4
frames: 8
camera: {width: 320, height: 240, fps: 25, hfov_deg: 65, distortion: [-0.06, 0.01, 0.0005, -0.0003, 0]}
sensor: {enabled: true, exposure_s: 0.01, motion_blur_subframes: 3, noise_sigma: 2}
ground_codes:
  - position: [0, 0, 0]
markers:
  - kind: inventory
    payload: "YS1:I:WALL-1"
    side_m: 0.2
    T_world_marker: [[0, 0, -1, 1.5], [-1, 0, 0, 0.25], [0, 1, 0, 0.5], [0, 0, 0, 1]]
  - kind: inventory
    payload: "YS1:I:WALL-2"
    side_m: 0.2
    T_world_marker: [[0, 0, -1, 1.5], [-1, 0, 0, -0.25], [0, 1, 0, 0.7], [0, 0, 0, 1]]
trajectory:
  type: line
  from: [-1.2, -0.2, 1.0]
  to: [-1.2, 0.2, 1.05]
  duration_s: 0.4
  look_at: [0.8, 0.0, 0.15]
  jitter: {hover_wobble_m: 0.01, yaw_noise_deg: 0.5}
)";

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("yardstick_run_folder_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Scene MakeScene(const std::string& text = kScene, uint64_t seed = 1) {
    return ParseSceneYaml(text, dir_ / "scene.yaml", seed);
  }

  RenderRunSummary Render(const Scene& scene, const fs::path& out, int jobs = 1, bool depth = false,
                          bool strict = false) {
    RenderRunOptions options;
    options.folder.out = out;
    options.folder.depth = depth;
    options.jobs = jobs;
    options.quiet = true;
    options.strict = strict;
    return RenderRun(scene, kFactory, options);
  }

  static std::string Slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

TEST_F(RunFolderTest, GroundTruthFilesAgreeWithEachOther) {
  const fs::path out = dir_ / "run";
  const RenderRunSummary summary = Render(MakeScene(), out, 1, true);
  EXPECT_EQ(summary.frames, 8);
  for (const char* file : {"camera.yaml", "groundtruth.txt", "frames.jsonl", "markers.json", "scene.yaml",
                           "manifest.json", "video.mp4", "frames/000007.png", "masks/000007.png", "depth/000007.exr"}) {
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
  }
  EXPECT_GT(fs::file_size(out / "video.mp4"), 0u);

  // Everything below is read back from the files alone, through core/run_folder.h's reader.
  const RunFolder run(out);
  const CameraModel camera = run.ReadCameraTrue();
  EXPECT_NE(camera.distortion[0], 0.0);
  const std::vector<TumPose> poses = run.ReadTruthTrajectory();
  ASSERT_EQ(poses.size(), 8u);
  const std::vector<MarkerRecord> markers = run.ReadMarkers();
  std::map<std::string, const MarkerRecord*> by_id;
  for (const MarkerRecord& m : markers) by_id[m.id] = &m;
  ASSERT_EQ(by_id.size(), 3u);
  EXPECT_TRUE(by_id["G0"]->ground);
  EXPECT_EQ(by_id["G0"]->payload, "YS1:G:0:+0:+0:+0:0:200");
  const std::vector<FrameRecord> records = run.ReadFrameRecords();

  // The reader loses nothing: writing what it read gives the renderer's bytes again.
  EXPECT_EQ(DumpJson(MarkersFileJson(markers)), Slurp(out / "markers.json"));
  std::string jsonl;
  for (const FrameRecord& record : records) jsonl += DumpJson(FrameRecordJson(record), -1);
  EXPECT_EQ(jsonl, Slurp(out / "frames.jsonl"));

  int frame = 0, checked = 0, pnp_checked = 0;
  for (const FrameRecord& record : records) {
    EXPECT_EQ(record.frame, frame);
    EXPECT_DOUBLE_EQ(record.timestamp_s, frame / 25.0);
    EXPECT_DOUBLE_EQ(poses[frame].timestamp_s, frame / 25.0);
    const Pose T_camera_world = poses[frame].T_world_camera.inverse();
    const cv::Mat mask = cv::imread(run.paths().mask(frame).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.type(), CV_16UC1);
    EXPECT_GE(record.markers.size(), 3u) << "all three markers are in view in every frame";
    for (const FrameMarkerRecord& seen : record.markers) {
      const MarkerRecord& marker = *by_id.at(seen.id);
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d quad = camera.Project(T_camera_world * marker.quad_world[k]);
        const Eigen::Vector2d datazone = camera.Project(T_camera_world * marker.datazone_world[k]);
        EXPECT_NEAR(seen.quad[k].x(), quad.x(), 1e-6);
        EXPECT_NEAR(seen.quad[k].y(), quad.y(), 1e-6);
        EXPECT_NEAR(seen.datazone[k].x(), datazone.x(), 1e-6);
        EXPECT_NEAR(seen.datazone[k].y(), datazone.y(), 1e-6);
        checked += 2;
      }
      // The mask agrees: the centre pixel carries the marker's mask_id (none overlap here).
      const int cx = static_cast<int>(std::lround(seen.centre.x()));
      const int cy = static_cast<int>(std::lround(seen.centre.y()));
      EXPECT_EQ(mask.at<uint16_t>(cy, cx), marker.mask_id);
      EXPECT_EQ(seen.mask_id, marker.mask_id);
      ASSERT_TRUE(seen.visible_fraction.has_value());
      EXPECT_GT(*seen.visible_fraction, 0.7);
      EXPECT_LE(*seen.visible_fraction, 1.0);

      // IPPE_SQUARE on the ground-truth quad recovers the TUM pose.
      std::vector<cv::Point3d> object;
      for (const auto& p : QuadCornersInMarker(marker.side_m)) object.emplace_back(p.x(), p.y(), p.z());
      std::vector<cv::Point2d> image;
      for (int k = 0; k < 4; ++k) image.emplace_back(seen.quad[k].x(), seen.quad[k].y());
      const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
      cv::Mat D(1, 5, CV_64F);
      for (int k = 0; k < 5; ++k) D.at<double>(k) = camera.distortion[k];
      cv::Mat rvec, tvec, r;
      ASSERT_TRUE(cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE));
      cv::Rodrigues(rvec, r);
      Eigen::Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = r.at<double>(a, b);
      const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
      const Eigen::Vector3d drone = marker.T_world_marker * (-R.transpose() * t);
      EXPECT_LT((drone - poses[frame].T_world_camera.translation()).norm(), 1e-3);
      ++pnp_checked;
    }
    ++frame;
  }
  EXPECT_EQ(frame, 8);
  EXPECT_GE(checked, 8 * 3 * 8);
  EXPECT_GE(pnp_checked, 24);
  const Json manifest = ReadJsonFile(out / "manifest.json");
  EXPECT_EQ(manifest["status"], "ok");
  EXPECT_EQ(manifest["counts"]["frames_with_ground_code"], 8);
  // The world it was rendered in, as every report names it (core/world.h).
  const std::optional<World> world = run.ReadWorld();
  ASSERT_TRUE(world.has_value());
  EXPECT_EQ(world->frames, 8);
  EXPECT_TRUE(world->sensor);
  EXPECT_EQ(world->seed, MakeScene().seed);
  EXPECT_EQ(world->field_sources.size(), FieldSources(MakeScene()).size());
  // The resolved scene renders the same markers again.
  const Scene resolved = LoadSceneFile(out / "scene.yaml");
  EXPECT_EQ(resolved.markers.size(), 3u);
  EXPECT_EQ(resolved.layout_seed, 4u);
}

TEST_F(RunFolderTest, SameSeedSameBytesWhateverTheJobs) {
  const Scene scene = MakeScene();
  Render(scene, dir_ / "a", 1, true);
  // A second later, so a file that stamps the time (EXR's capDate) would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  Render(scene, dir_ / "b", 2, true);
  Render(MakeScene(kScene, 2), dir_ / "c", 1);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!entry.is_regular_file() || entry.path().filename() == "manifest.json") continue;
    const fs::path relative = fs::relative(entry.path(), dir_ / "a");
    EXPECT_EQ(Slurp(entry.path()), Slurp(dir_ / "b" / relative)) << relative;
    ++compared;
  }
  EXPECT_GE(compared, 8 * 3 + 5);
  // Another seed draws other sensor noise.
  EXPECT_NE(Slurp(dir_ / "a" / "frames" / "000003.png"), Slurp(dir_ / "c" / "frames" / "000003.png"));
  EXPECT_EQ(Slurp(dir_ / "a" / "groundtruth.txt"), Slurp(dir_ / "c" / "groundtruth.txt"));  // layout_seed is fixed
}

TEST_F(RunFolderTest, FramesKeepsTheFirstN) {
  RenderRunOptions options;
  options.folder.out = dir_ / "short";
  options.folder.video = false;
  options.frames = 3;
  options.quiet = true;
  RenderRun(MakeScene(), kFactory, options);
  EXPECT_EQ(RunFolder(dir_ / "short").ReadTruthTrajectory().size(), 3u);
  EXPECT_FALSE(fs::exists(dir_ / "short" / "frames" / "000003.png"));
  EXPECT_FALSE(fs::exists(dir_ / "short" / "video.mp4"));
}

TEST_F(RunFolderTest, FlightWithoutGroundCodeIsHardDataUnlessStrict) {
  std::string text = kScene;
  text.replace(text.find("look_at: [0.8, 0.0, 0.15]"), 25, "look_at: [-3.0, 0.0, 1.0]");
  text.replace(text.find("  - position: [0, 0, 0]"), 23, "  - position: [3, 3, 0]");
  const Scene scene = MakeScene(text);
  EXPECT_THROW(Render(scene, dir_ / "strict", 1, false, true), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "strict"));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".strict"), std::string::npos)
        << "staging left behind: " << entry.path();
  }
  const RenderRunSummary summary = Render(scene, dir_ / "lenient");
  EXPECT_EQ(summary.frames_with_ground_code, 0);
  ASSERT_EQ(summary.warnings.size(), 1u);
  const Json manifest = ReadJsonFile(dir_ / "lenient" / "manifest.json");
  EXPECT_EQ(manifest["status"], "no_ground_code");
  EXPECT_EQ(manifest["warnings"].size(), 1u);
}

TEST_F(RunFolderTest, RefusesANonEmptyOut) {
  fs::create_directories(dir_ / "busy");
  std::ofstream(dir_ / "busy" / "keep.txt") << "mine";
  EXPECT_THROW(Render(MakeScene(), dir_ / "busy"), InputError);
  EXPECT_EQ(Slurp(dir_ / "busy" / "keep.txt"), "mine");
}

TEST_F(RunFolderTest, FrameSourcesYieldTheRenderedFrames) {
  const Scene scene = MakeScene();
  RenderedFrameSource source(scene, kFactory, 4);
  EXPECT_EQ(source.frame_count(), 4);
  std::vector<Frame> frames;
  Frame frame;
  while (source.Next(&frame)) frames.push_back(frame);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[3].index, 3);
  EXPECT_DOUBLE_EQ(frames[3].timestamp_s, 3 / 25.0);
  EXPECT_EQ(frames[0].image.size(), cv::Size(320, 240));
  // The same pixels as the pipeline gives directly.
  QuadRenderer renderer(scene);
  const RenderedFrame direct = FramePipeline(scene).Render(renderer, 2, false, false);
  EXPECT_EQ(cv::norm(direct.image, frames[2].image, cv::NORM_INF), 0.0);
  MemoryFrameSource memory(scene.camera, frames, "memory:test");
  Frame again;
  int n = 0;
  while (memory.Next(&again)) EXPECT_EQ(again.index, n++);
  EXPECT_EQ(n, 4);
}

// sensor.video_codec: frames/ holds the decoded stream, video.mp4 the stream itself; the
// codec runs in frame order, so the bytes do not depend on --jobs.
std::string WithVideo(const std::string& fields) {
  std::string text = kScene;
  const std::string sensor = "noise_sigma: 2}";
  text.replace(text.find(sensor), sensor.size(), "noise_sigma: 2, " + fields + "}");
  return text;
}

TEST_F(RunFolderTest, VideoCodecFramesAreTheDecodedStreamWhateverTheJobs) {
  const Scene scene = MakeScene(WithVideo("video_codec: h264, video_bitrate_mbps: 1.5, video_gop_frames: 4"));
  Render(scene, dir_ / "a", 1);
  Render(scene, dir_ / "b", 2);
  Render(MakeScene(), dir_ / "lossless", 1);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!entry.is_regular_file() || entry.path().filename() == "manifest.json") continue;
    const fs::path relative = fs::relative(entry.path(), dir_ / "a");
    EXPECT_EQ(Slurp(entry.path()), Slurp(dir_ / "b" / relative)) << relative;
    ++compared;
  }
  EXPECT_GE(compared, 8 * 2 + 5);
  EXPECT_EQ(Slurp(dir_ / "a" / "masks" / "000005.png"), Slurp(dir_ / "lossless" / "masks" / "000005.png"));
  EXPECT_EQ(Slurp(dir_ / "a" / "groundtruth.txt"), Slurp(dir_ / "lossless" / "groundtruth.txt"));
  const std::string mp4 = Slurp(dir_ / "a" / "video.mp4");
  EXPECT_NE(mp4.find("avc1"), std::string::npos);  // H.264, not OpenCV's mp4v

  // Each frame is the lossless one through the codec: close, not equal, and what frames/ holds.
  RenderedFrameSource source(scene, kFactory);
  const Json manifest = ReadJsonFile(dir_ / "a" / "manifest.json");
  const std::vector<std::string> lines = [&] {
    std::vector<std::string> out;
    std::istringstream in(Slurp(dir_ / "a" / "frames.jsonl"));
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }();
  ASSERT_EQ(lines.size(), 8u);
  int64_t bytes = 0;
  Frame frame;
  for (int i = 0; i < 8; ++i) {
    const std::string name = "frames/00000" + std::to_string(i) + ".png";
    const cv::Mat decoded = cv::imread((dir_ / "a" / name).string(), cv::IMREAD_COLOR);
    const cv::Mat lossless = cv::imread((dir_ / "lossless" / name).string(), cv::IMREAD_COLOR);
    const double psnr = cv::PSNR(decoded, lossless);
    EXPECT_GT(psnr, 25.0) << i;
    EXPECT_LT(psnr, 60.0) << i;
    ASSERT_TRUE(source.Next(&frame));
    EXPECT_EQ(cv::norm(frame.image, decoded, cv::NORM_INF), 0.0) << i;  // sweeps see what estimate --run reads
    const Json record = Json::parse(lines[static_cast<size_t>(i)]);
    EXPECT_EQ(record["video"]["keyframe"].get<bool>(), i % 4 == 0) << i;
    EXPECT_NEAR(record["video"]["psnr_db"].get<double>(), psnr, 1e-6) << i;
    bytes += record["video"]["bytes"].get<int64_t>();
  }
  EXPECT_FALSE(source.Next(&frame));
  EXPECT_EQ(manifest["video"]["bytes"].get<int64_t>(), bytes);
  EXPECT_EQ(manifest["video"]["keyframes"].get<int>(), 2);
  EXPECT_NEAR(manifest["video"]["measured_mbps"].get<double>(), bytes * 8.0 * 25.0 / 8 / 1e6, 1e-9);
  EXPECT_GT(mp4.size(), static_cast<size_t>(bytes));  // the stream in its container, once
  EXPECT_LT(mp4.size(), static_cast<size_t>(bytes) + 4096);
}

TEST_F(RunFolderTest, VideoCodecNoneLeavesEveryFileAsItWas) {
  Render(MakeScene(WithVideo("video_codec: none, video_bitrate_mbps: 3")), dir_ / "none", 1);
  Render(MakeScene(), dir_ / "default", 1);
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "default")) {
    if (!entry.is_regular_file() || entry.path().filename() == "manifest.json") continue;
    const fs::path relative = fs::relative(entry.path(), dir_ / "default");
    EXPECT_EQ(Slurp(entry.path()), Slurp(dir_ / "none" / relative)) << relative;
  }
  EXPECT_FALSE(ReadJsonFile(dir_ / "none" / "manifest.json").contains("video"));
  EXPECT_EQ(Slurp(dir_ / "none" / "frames.jsonl").find("\"video\""), std::string::npos);
}

TEST_F(RunFolderTest, VideoCodecResolvedSceneRendersTheSameStream) {
  const Scene scene = MakeScene(WithVideo("video_codec: h265, video_bitrate_mbps: 2, video_gop_frames: 3"));
  Render(scene, dir_ / "a", 1);
  const Scene resolved = ParseSceneYaml(Slurp(dir_ / "a" / "scene.yaml"), dir_ / "a" / "scene.yaml", 1);
  EXPECT_EQ(resolved.sensor.video_codec, "h265");
  EXPECT_EQ(resolved.sensor.video_gop_frames, 3);
  Render(resolved, dir_ / "b", 2);
  EXPECT_EQ(Slurp(dir_ / "a" / "video.mp4"), Slurp(dir_ / "b" / "video.mp4"));
  EXPECT_EQ(Slurp(dir_ / "a" / "frames" / "000004.png"), Slurp(dir_ / "b" / "frames" / "000004.png"));
}

TEST_F(RunFolderTest, VideoCodecBadValuesNameTheField) {
  const auto message = [&](const std::string& fields) {
    try {
      MakeScene(WithVideo(fields));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("video_codec: vp9").find("sensor.video_codec"), std::string::npos);
  EXPECT_NE(message("video_codec: h264, video_bitrate_mbps: 0").find("sensor.video_bitrate_mbps"), std::string::npos);
  EXPECT_NE(message("video_codec: h264, video_gop_frames: 0").find("sensor.video_gop_frames"), std::string::npos);
  EXPECT_NE(message("video_codec: h264, video_preset: quick").find("sensor.video_preset"), std::string::npos);
}

}  // namespace
}  // namespace yardstick
