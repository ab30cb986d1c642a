#include "core/run_folder.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <functional>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

MarkerRecord Marker(const std::string& id, bool ground, int mask_id, double yaw_rad, const Eigen::Vector3d& position) {
  MarkerRecord m;
  m.id = id;
  m.ground = ground;
  m.payload = ground ? "YS1:G:0:+0:+0:+0:0:200" : "YS1:I:BOX " + id;
  m.side_m = 0.2 + 0.01 * mask_id;
  m.mask_id = mask_id;
  m.T_world_marker.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  m.T_world_marker.translation() = position;
  for (int k = 0; k < 4; ++k) {
    m.quad_world[k] = position + Eigen::Vector3d(0.1 * k, -0.1 / 3.0, 1e-17 * k);
    m.datazone_world[k] = position + Eigen::Vector3d(0.07 / (k + 1), 0.3, -2.0 / 7.0);
  }
  return m;
}

FrameMarkerRecord Seen(const std::string& id, int mask_id, bool with_mask) {
  FrameMarkerRecord m;
  m.id = id;
  m.mask_id = mask_id;
  m.ground = id[0] == 'G';
  for (int k = 0; k < 4; ++k) {
    m.quad[k] = Eigen::Vector2d(100.0 / 3.0 + k, 200.125 - k * 0.1);
    m.datazone[k] = Eigen::Vector2d(110.5 + k, 1.0 / (k + 7));
  }
  m.centre = Eigen::Vector2d(120.0 / 7.0, -0.5);
  m.in_image = mask_id % 2 == 1;
  m.side_px = 61.0 / 3.0;
  m.distance_m = 3.14159;
  m.viewing_angle_deg = 89.999;
  if (with_mask) {
    m.visible_pixels = 1234;
    m.visible_fraction = 0.987654321;
  }
  return m;
}

void ExpectSame(const MarkerRecord& a, const MarkerRecord& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.ground, b.ground);
  EXPECT_EQ(a.payload, b.payload);
  EXPECT_EQ(a.side_m, b.side_m);
  EXPECT_EQ(a.mask_id, b.mask_id);
  EXPECT_EQ(a.qr, b.qr);
  EXPECT_EQ(a.T_world_marker.matrix(), b.T_world_marker.matrix());
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(a.quad_world[k], b.quad_world[k]) << a.id << " quad " << k;
    EXPECT_EQ(a.datazone_world[k], b.datazone_world[k]) << a.id << " datazone " << k;
  }
}

void ExpectSame(const FrameMarkerRecord& a, const FrameMarkerRecord& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.mask_id, b.mask_id);
  EXPECT_EQ(a.ground, b.ground);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(a.quad[k], b.quad[k]);
    EXPECT_EQ(a.datazone[k], b.datazone[k]);
  }
  EXPECT_EQ(a.centre, b.centre);
  EXPECT_EQ(a.in_image, b.in_image);
  EXPECT_EQ(a.side_px, b.side_px);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.viewing_angle_deg, b.viewing_angle_deg);
  EXPECT_EQ(a.visible_pixels, b.visible_pixels);
  EXPECT_EQ(a.visible_fraction, b.visible_fraction);
}

class RunFolderFormatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_core_run_folder_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "frames");
    markers_ = {Marker("G0", true, 1, 0.3, {0, 0, 0}), Marker("I1", false, 2, -2.0, {1.5, -0.25, 1.0 / 3.0})};
    records_.resize(2);
    records_[0].frame = 0;
    records_[0].timestamp_s = 0.0;
    records_[0].markers = {Seen("G0", 1, true), Seen("I1", 2, true)};
    records_[1].frame = 1;
    records_[1].timestamp_s = 1.0 / 25.0;
    records_[1].markers = {Seen("I1", 2, false)};
  }
  void TearDown() override { fs::remove_all(root_); }

  // The files as RunFolderWriter writes them: markers.json indented, one record per line.
  void WriteAll() const {
    const RunFolderPaths paths(root_);
    WriteJsonAtomic(paths.markers_json(), MarkersFileJson(markers_));
    std::ofstream frames(paths.frames_jsonl());
    for (const FrameRecord& record : records_) frames << DumpJson(FrameRecordJson(record), -1);
  }

  static std::string Message(const std::function<void()>& read) {
    try {
      read();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  }

  fs::path root_;
  std::vector<MarkerRecord> markers_;
  std::vector<FrameRecord> records_;
};

TEST_F(RunFolderFormatTest, PathsFollowTheLayout) {
  EXPECT_EQ(IndexedFileName(42, ".png"), "000042.png");
  EXPECT_EQ(IndexedFileName(1234567, ".exr"), "1234567.exr");
  const RunFolderPaths paths("run");
  EXPECT_EQ(paths.frame_image(7, FrameFormat::kPng), fs::path("run/frames/000007.png"));
  EXPECT_EQ(paths.frame_image(7, FrameFormat::kJpg), fs::path("run/frames/000007.jpg"));
  EXPECT_EQ(paths.mask(12), fs::path("run/masks/000012.png"));
  EXPECT_EQ(paths.depth(3), fs::path("run/depth/000003.exr"));
  EXPECT_EQ(paths.camera_yaml(), fs::path("run/camera.yaml"));
  EXPECT_EQ(paths.groundtruth_txt(), fs::path("run/groundtruth.txt"));
  EXPECT_EQ(paths.frames_jsonl(), fs::path("run/frames.jsonl"));
  EXPECT_EQ(paths.markers_json(), fs::path("run/markers.json"));
  EXPECT_EQ(paths.scene_yaml(), fs::path("run/scene.yaml"));
  EXPECT_EQ(paths.manifest_json(), fs::path("run/manifest.json"));
  EXPECT_EQ(paths.video(), fs::path("run/video.mp4"));
}

// The keys and their order are docs/reference/run-folder.md's; the renderer's files are byte-compared
// against this writer in tests/renderer/run_folder_test.cc.
TEST_F(RunFolderFormatTest, JsonKeysAreTheContracts) {
  const Json markers = MarkersFileJson(markers_);
  std::vector<std::string> keys;
  for (const auto& [key, unused] : markers.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"qr", "units", "markers"}));
  EXPECT_EQ(markers["qr"], Json::parse(R"({"version": 3, "ec_level": "H", "modules": 29, "quiet_zone_modules": 4})"));
  keys.clear();
  for (const auto& [key, unused] : markers["markers"][0].items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"id", "kind", "payload", "side", "mask_id", "T_world_marker", "quad",
                                            "datazone"}));
  EXPECT_EQ(markers["markers"][0]["kind"], "ground");
  EXPECT_EQ(markers["markers"][1]["kind"], "inventory");

  const Json with_mask = FrameRecordJson(records_[0]);
  keys.clear();
  for (const auto& [key, unused] : with_mask.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"frame", "timestamp", "markers"}));
  keys.clear();
  for (const auto& [key, unused] : with_mask["markers"][0].items()) keys.push_back(key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"id", "mask_id", "kind", "quad", "datazone", "centre", "in_image", "side_px",
                                      "distance_m", "viewing_angle_deg", "visible_pixels", "visible_fraction"}));
  // Without a mask: no visible_pixels, and visible_fraction is null.
  const Json without_mask = FrameRecordJson(records_[1])["markers"][0];
  EXPECT_FALSE(without_mask.contains("visible_pixels"));
  EXPECT_TRUE(without_mask["visible_fraction"].is_null());
}

TEST_F(RunFolderFormatTest, WhatIsWrittenReadsBackExactly) {
  WriteAll();
  {
    std::ofstream append(RunFolderPaths(root_).frames_jsonl(), std::ios::app);
    append << "\n  \n";  // blank lines are skipped
  }
  const RunFolder run(root_);
  const std::vector<MarkerRecord> markers = run.ReadMarkers();
  ASSERT_EQ(markers.size(), markers_.size());
  for (size_t i = 0; i < markers.size(); ++i) ExpectSame(markers[i], markers_[i]);
  const std::vector<FrameRecord> records = run.ReadFrameRecords();
  ASSERT_EQ(records.size(), records_.size());
  for (size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].frame, records_[i].frame);
    EXPECT_EQ(records[i].timestamp_s, records_[i].timestamp_s);
    ASSERT_EQ(records[i].markers.size(), records_[i].markers.size());
    for (size_t k = 0; k < records[i].markers.size(); ++k) ExpectSame(records[i].markers[k], records_[i].markers[k]);
  }
}

// A code printed at another version carries its own "qr"; a 3-H one none (paper runs keep
// their bytes), and a bad one is named.
TEST_F(RunFolderFormatTest, AMarkerOfAnotherVersionCarriesItsOwnQr) {
  markers_[1].qr = QrSpec{6, QrEcLevel::kM};
  const Json json = MarkersFileJson(markers_);
  EXPECT_FALSE(json["markers"][0].contains("qr"));
  EXPECT_EQ(json["markers"][1]["qr"], Json::parse(R"({"version": 6, "ec_level": "M", "modules": 41})"));
  WriteAll();
  const std::vector<MarkerRecord> markers = RunFolder(root_).ReadMarkers();
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_EQ(markers[0].qr, QrSpec{});
  EXPECT_EQ(markers[1].qr, (QrSpec{6, QrEcLevel::kM}));
  for (const auto& [breaks, expected] : std::vector<std::pair<Json, std::string>>{
           {Json::parse(R"({"version": 41, "ec_level": "M"})"), "markers[1].qr.version = 41: expected a QR version"},
           {Json::parse(R"({"version": 2, "ec_level": "Z"})"), "markers[1].qr.ec_level = \"Z\": expected one of"},
           {Json(7), "markers[1].qr = 7: expected an object"}}) {
    Json bad = json;
    bad["markers"][1]["qr"] = breaks;
    WriteJsonAtomic(RunFolderPaths(root_).markers_json(), bad);
    const std::string message = Message([&] { RunFolder(root_).ReadMarkers(); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

TEST_F(RunFolderFormatTest, CameraAndTruthTrajectory) {
  const RunFolder run(root_);
  EXPECT_TRUE(run.ReadTruthTrajectoryIfAny().empty()) << "real video has no groundtruth.txt";
  EXPECT_NE(Message([&] { run.ReadTruthTrajectory(); }).find("groundtruth.txt is missing"), std::string::npos);
  EXPECT_NE(Message([&] { run.ReadCamera(); }).find("camera.yaml is missing"), std::string::npos);

  CameraModel camera = CameraModel::FromFieldOfView(640, 480, 70.0);
  camera.distortion = {-0.1, 0.02, 0.001, -0.002, 0.003};
  WriteCameraYaml(run.paths().camera_yaml(), camera);
  const CameraModel read = run.ReadCamera();
  EXPECT_EQ(read.width, 640);
  EXPECT_EQ(read.fx, camera.fx);
  EXPECT_EQ(read.distortion, camera.distortion);

  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -2.5, 3.0 / 7.0);
  {
    std::ofstream tum(run.paths().groundtruth_txt());
    tum << FormatTumLine({0.0, Pose::Identity()}) << "\n" << FormatTumLine({1.0 / 3.0, T}) << "\n";
  }
  for (const std::vector<TumPose>& poses : {run.ReadTruthTrajectory(), run.ReadTruthTrajectoryIfAny()}) {
    ASSERT_EQ(poses.size(), 2u);
    EXPECT_EQ(poses[1].timestamp_s, 1.0 / 3.0);
    EXPECT_TRUE(poses[1].T_world_camera.isApprox(T, 1e-14));
  }
  std::ofstream(run.paths().groundtruth_txt()) << "0 1 2\n";
  const std::string message = Message([&] { run.ReadTruthTrajectoryIfAny(); });
  EXPECT_NE(message.find("groundtruth.txt' line 1"), std::string::npos) << message;
}

TEST_F(RunFolderFormatTest, FrameImagePrefersPngThenJpgAndFrameRateDefaultsTo30) {
  const RunFolder run(root_);
  std::ofstream(run.paths().frame_image(0, FrameFormat::kPng)) << "png";
  EXPECT_EQ(run.FrameImage(0), run.paths().frame_image(0, FrameFormat::kPng));
  EXPECT_EQ(run.FrameImage(1), run.paths().frame_image(1, FrameFormat::kJpg));
  EXPECT_EQ(run.ReadFrameRate(), 30.0);
  WriteJsonAtomic(run.paths().manifest_json(), {{"fps", 25}});
  EXPECT_EQ(run.ReadFrameRate(), 25.0);
}

// Each broken field gives an InputError that names the file, the place and the value.
TEST_F(RunFolderFormatTest, MalformedMarkersNameFileFieldAndValue) {
  const RunFolder run(root_);
  EXPECT_NE(Message([&] { run.ReadMarkers(); }).find("markers.json is missing"), std::string::npos);
  struct Case {
    std::function<void(Json&)> breaks;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j["markers"] = 3; }, "': markers = 3: expected a list"},
      {[](Json& j) { j["markers"][1].erase("payload"); }, "': markers[1].payload is missing"},
      {[](Json& j) { j["markers"][0]["side"] = "big"; }, "markers[0].side = \"big\": expected a finite number"},
      {[](Json& j) { j["markers"][0]["side"] = -0.2; }, "markers[0].side = -0.2: expected a positive number of metres"},
      {[](Json& j) { j["markers"][1]["kind"] = "sky"; }, "markers[1].kind = \"sky\": expected \"ground\""},
      {[](Json& j) { j["markers"][1]["mask_id"] = 0; }, "markers[1].mask_id = 0: expected 1 to 65535"},
      {[](Json& j) { j["markers"][1]["mask_id"] = 2.5; }, "markers[1].mask_id = 2.5: expected an integer"},
      {[](Json& j) { j["markers"][1]["id"] = "G0"; }, "markers[1].id = \"G0\": expected an id no other marker has"},
      {[](Json& j) { j["markers"][0]["T_world_marker"][0][0] = 2.0; }, "': markers[0].T_world_marker: not a rigid"},
      {[](Json& j) { j["markers"][0]["quad"].erase(3); }, "markers[0].quad = [[0.0,-0.0333"},
      {[](Json& j) {
         j["markers"][1]["datazone"][2] = Json::array({1, 2});
       },
       "markers[1].datazone[2] = [1,2]: expected [x, y, z] of finite numbers"},
  };
  for (const Case& c : cases) {
    Json json = MarkersFileJson(markers_);
    c.breaks(json);
    WriteJsonAtomic(run.paths().markers_json(), json);
    const std::string message = Message([&] { run.ReadMarkers(); });
    EXPECT_NE(message.find(run.paths().markers_json().string()), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message << "\n  expected: " << c.expected;
  }
}

TEST_F(RunFolderFormatTest, MalformedFrameRecordsNameFileLineFieldAndValue) {
  WriteAll();
  const RunFolder run(root_);
  struct Case {
    std::function<void(Json&)> breaks;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j.erase("timestamp"); }, "line 2: timestamp is missing"},
      {[](Json& j) { j["frame"] = -1; }, "line 2: frame = -1: expected a frame index >= 0"},
      {[](Json& j) { j["markers"] = Json::object(); }, "line 2: markers = {}: expected a list"},
      {[](Json& j) { j["markers"][0]["in_image"] = 1; }, "line 2: markers[0].in_image = 1: expected true or false"},
      {[](Json& j) { j["markers"][0]["side_px"] = nullptr; },
       "line 2: markers[0].side_px = null: expected a finite number"},
      {[](Json& j) { j["markers"][0]["centre"] = Json::array({1}); },
       "line 2: markers[0].centre = [1]: expected [x, y]"},
      {[](Json& j) { j["markers"][0]["quad"][1] = "x"; }, "line 2: markers[0].quad[1] = \"x\": expected [x, y]"},
      {[](Json& j) { j["markers"][0]["visible_fraction"] = "most"; },
       "line 2: markers[0].visible_fraction = \"most\": expected a finite number"},
      {[](Json& j) { j["markers"][0].erase("visible_fraction"); }, "line 2: markers[0].visible_fraction is missing"},
      {[](Json& j) { j["markers"][0]["visible_pixels"] = -4; },
       "line 2: markers[0].visible_pixels = -4: expected a pixel count"},
  };
  for (const Case& c : cases) {
    Json second = FrameRecordJson(records_[1]);
    c.breaks(second);
    std::ofstream(run.paths().frames_jsonl()) << DumpJson(FrameRecordJson(records_[0]), -1) << DumpJson(second, -1);
    const std::string message = Message([&] { run.ReadFrameRecords(); });
    EXPECT_NE(message.find(run.paths().frames_jsonl().string() + "' line 2"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message << "\n  expected: " << c.expected;
  }
  std::ofstream(run.paths().frames_jsonl()) << DumpJson(FrameRecordJson(records_[0]), -1) << "\n{\"frame\": 1,\n";
  const std::string message = Message([&] { run.ReadFrameRecords(); });
  EXPECT_NE(message.find("frames.jsonl' line 3 is not valid JSON"), std::string::npos) << message;
}

}  // namespace
}  // namespace yardstick
