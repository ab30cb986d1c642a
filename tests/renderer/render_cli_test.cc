// `yardstick render` end to end with the OSMesa backend (and EGL against it), on the small test scene.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/camera.h"
#include "core/json_io.h"
#include "core/pose.h"
#include "core/qr_decode.h"
#include "core/run_folder.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

int RunCli(const std::string& args, std::string* output = nullptr) {
  const fs::path log = fs::temp_directory_path() / ("yardstick_cli_" + std::to_string(::getpid()) + ".log");
  const std::string command = std::string(YARDSTICK_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class RenderCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("yardstick_render_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const std::string kScene = std::string(YARDSTICK_SOURCE_DIR) + "/scenes/test_small.yaml";

// Each file of `files` is in run folder `a`, not empty, and byte for byte the same in `b`.
void ExpectSameFiles(const fs::path& a, const fs::path& b, std::initializer_list<const char*> files) {
  for (const char* file : files) {
    std::ifstream in_a(a / file, std::ios::binary), in_b(b / file, std::ios::binary);
    std::stringstream bytes_a, bytes_b;
    bytes_a << in_a.rdbuf();
    bytes_b << in_b.rdbuf();
    EXPECT_FALSE(bytes_a.str().empty()) << file;
    EXPECT_EQ(bytes_a.str(), bytes_b.str()) << file;
  }
}

TEST_F(RenderCliTest, RendersTheSmallSceneTwiceIdentically) {
  std::string output;
  ASSERT_EQ(
      RunCli("render --scene " + kScene + " --out " + (dir_ / "a").string() + " --seed 3 --quiet --depth", &output), 0)
      << output;
  ASSERT_EQ(
      RunCli("render --scene " + kScene + " --out " + (dir_ / "b").string() + " --seed 3 --quiet --depth --jobs 2",
             &output),
      0)
      << output;
  EXPECT_EQ(RunFolder(dir_ / "a").ReadTruthTrajectory().size(), 12u);
  ExpectSameFiles(dir_ / "a", dir_ / "b",
                  {"frames/000005.png", "masks/000005.png", "depth/000005.exr", "frames.jsonl", "markers.json",
                   "scene.yaml", "video.mp4"});
  const Json manifest = ReadJsonFile(dir_ / "a" / "manifest.json");
  EXPECT_EQ(manifest["status"], "ok");
}

// --backend egl on two worker threads, held to Mesa's EGL on llvmpipe (also where a GPU is):
// the same run folder as OSMesa on one, byte for byte, and a clean exit (oneTBB's workers that
// had held an EGL context once aborted at process exit).
TEST_F(RenderCliTest, EglBackendWritesWhatOsmesaWrites) {
  std::string output;
  ASSERT_EQ(RunCli("render --scene " + kScene + " --out " + (dir_ / "osmesa").string() + " --seed 3 --quiet --jobs 1",
                   &output),
            0)
      << output;
  ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/usr/share/glvnd/egl_vendor.d/50_mesa.json", 1);
  ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
  ASSERT_EQ(RunCli("render --scene " + kScene + " --out " + (dir_ / "egl").string() +
                       " --seed 3 --quiet --jobs 2 --backend egl",
                   &output),
            0)
      << output;
  ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
  ::unsetenv("LIBGL_ALWAYS_SOFTWARE");
  ExpectSameFiles(dir_ / "osmesa", dir_ / "egl",
                  {"frames/000000.png", "frames/000011.png", "masks/000011.png", "frames.jsonl", "markers.json",
                   "groundtruth.txt", "camera.yaml", "video.mp4"});
  EXPECT_EQ(ReadJsonFile(dir_ / "egl" / "manifest.json")["parameters"]["backend"], "egl");
  EXPECT_EQ(RunCli("render --scene " + kScene + " --out " + (dir_ / "x").string() + " --backend vulkan"), 2);
}

TEST_F(RenderCliTest, BadSceneExitsTwoAndWritesNothing) {
  std::ofstream(dir_ / "bad.yaml") << "name: bad\ncamera: {width: -5}\ntrajectory: {type: line}\n";
  std::string output;
  EXPECT_EQ(RunCli("render --scene " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "out").string(), &output), 2);
  EXPECT_NE(output.find("bad.yaml:2:"), std::string::npos) << output;
  EXPECT_NE(output.find("camera.width"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_EQ(RunCli("render --scene " + (dir_ / "missing.yaml").string() + " --out " + (dir_ / "out").string()), 2);
  EXPECT_EQ(RunCli("render --scene " + kScene + " --out " + (dir_ / "out").string() + " --format gif"), 2);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// The paper's yard, a few frames: ZXing decodes the ground code wherever it spans >= 60 px.
TEST_F(RenderCliTest, GroundCodeDecodesInThePaperYard) {
  const fs::path out = dir_ / "yard";
  std::string output;
  ASSERT_EQ(RunCli("render --scene " + std::string(YARDSTICK_SOURCE_DIR) + "/scenes/paper_yard.yaml --out " +
                       out.string() + " --frames 4 --seed 3 --quiet --no-video",
                   &output),
            0)
      << output;
  const RunFolder run(out);
  int ground_eligible = 0, ground_decoded = 0, inventory_eligible = 0, inventory_decoded = 0;
  std::map<std::string, MarkerRecord> marker_of;
  for (const MarkerRecord& m : run.ReadMarkers()) marker_of[m.id] = m;
  const CameraModel camera = run.ReadCameraTrue();
  const std::vector<TumPose> poses = run.ReadTruthTrajectory();
  ASSERT_EQ(poses.size(), 4u);
  double worst_px = 0.0;
  for (const FrameRecord& record : run.ReadFrameRecords()) {
    // frames.jsonl = projection of markers.json by groundtruth.txt and camera.yaml.
    const Pose T_camera_world = poses[static_cast<size_t>(record.frame)].T_world_camera.inverse();
    for (const FrameMarkerRecord& seen : record.markers) {
      const MarkerRecord& marker = marker_of.at(seen.id);
      for (int k = 0; k < 4; ++k) {
        worst_px = std::max(worst_px, (camera.Project(T_camera_world * marker.quad_world[k]) - seen.quad[k]).norm());
        worst_px =
            std::max(worst_px, (camera.Project(T_camera_world * marker.datazone_world[k]) - seen.datazone[k]).norm());
      }
    }
    const cv::Mat image =
        cv::imread(run.paths().frame_image(record.frame, FrameFormat::kPng).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty());
    for (const FrameMarkerRecord& seen : record.markers) {
      if (!seen.in_image || seen.side_px < 60.0 || seen.visible_fraction.value_or(0.0) < 0.99) continue;
      // Decode a crop around the ground-truth quad with room for the quiet zone, as the
      // estimator does after segmentation (ZXing finds few of many codes in a whole frame).
      double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
      for (const Eigen::Vector2d& p : seen.quad) {
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
      const double margin = 0.3 * std::max(x1 - x0, y1 - y0);
      const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(x0 - margin), static_cast<int>(y0 - margin)),
                                    cv::Point(static_cast<int>(x1 + margin) + 1, static_cast<int>(y1 + margin) + 1)) &
                           cv::Rect(0, 0, image.cols, image.rows);
      bool ok = false;
      for (const DecodedQr& qr : DecodeQrCodes(image(box).clone())) ok = ok || qr.text == marker_of.at(seen.id).payload;
      if (seen.ground) {
        ++ground_eligible;
        ground_decoded += ok ? 1 : 0;
      } else {
        ++inventory_eligible;
        inventory_decoded += ok ? 1 : 0;
      }
    }
  }
  std::printf(
      "paper_yard, 4 frames: ground code decoded in %d of %d frames where it spans >= 60 px (%.0f%%); "
      "inventory codes %d of %d (%.0f%%)\n",
      ground_decoded, ground_eligible, 100.0 * ground_decoded / std::max(1, ground_eligible), inventory_decoded,
      inventory_eligible, 100.0 * inventory_decoded / std::max(1, inventory_eligible));
  EXPECT_LT(worst_px, 1e-6);
  ASSERT_GT(ground_eligible, 0);
  EXPECT_GE(ground_decoded * 2, ground_eligible + 1) << "most frames";
  EXPECT_GT(inventory_eligible, 10);
  EXPECT_GE(inventory_decoded * 2, inventory_eligible + 1) << "most inventory codes of >= 60 px decode too";
}

}  // namespace
}  // namespace yardstick
