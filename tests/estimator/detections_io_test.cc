#include "estimator/detections_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "core/error.h"
#include "estimator/estimate_io.h"
#include "estimator/position_estimator.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "detections_io_" + name; }

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void ExpectSame(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  EXPECT_TRUE(SameBits(a.x(), b.x()) && SameBits(a.y(), b.y())) << a.transpose() << " vs " << b.transpose();
}

TEST(DetectionsIoTest, RoundTripIsBitExact) {
  testing::SyntheticScene scene;
  scene.camera.distortion = {-0.05, 0.01, 1.0 / 3.0, -1e-300, 0.0};
  scene.camera.cx = 719.5 + 1.0 / 7.0;
  scene.T_world_camera = testing::OrbitPoses(7, 0.8, 1.3, 0.0, 40.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)}};
  scene.pixel_noise = 0.37;  // points with all 17 digits
  scene.extra_payloads = {"not \"ours\" \\ at all \n"};
  DetectionsHeader header = testing::SyntheticHeader(scene);
  header.source = "run:/tmp/some run";
  std::vector<FrameDetections> frames = testing::SyntheticDetections(scene);
  frames[2].frame_index = 10;  // gaps are fine
  frames[3].frame_index = 11;
  frames[4].frame_index = 12;
  frames[5].frame_index = 13;
  frames[6].frame_index = 14;
  frames[1].codes.clear();  // a frame with nothing decoded
  frames[1].candidates = 3;
  // Pattern points with all 17 digits on every code but one (which has none).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pixel(0.0, 1440.0);
  bool first = true;
  for (FrameDetections& f : frames) {
    for (CodeDetection& code : f.codes) {
      if (first) {
        first = false;
        continue;
      }
      for (int k = 0; k < 40; ++k) {
        code.pattern_points.push_back({Eigen::Vector2d(-0.5 + k % 29, 6.5), Eigen::Vector2d(pixel(rng), pixel(rng))});
      }
    }
  }
  const std::string path = TempPath("roundtrip.jsonl");
  WriteDetectionsFile(path, header, frames);
  const DetectionsFile file = ReadDetectionsFile(path);

  EXPECT_EQ(file.header.source, header.source);
  EXPECT_EQ(file.header.segmenter, header.segmenter);
  const CameraModel& a = file.header.camera;
  const CameraModel& b = header.camera;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_TRUE(SameBits(a.fx, b.fx) && SameBits(a.fy, b.fy) && SameBits(a.cx, b.cx) && SameBits(a.cy, b.cy));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(SameBits(a.distortion[i], b.distortion[i]));
  ASSERT_EQ(file.frames.size(), frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(file.frames[f].frame_index, frames[f].frame_index);
    EXPECT_TRUE(SameBits(file.frames[f].timestamp_s, frames[f].timestamp_s));
    EXPECT_EQ(file.frames[f].candidates, frames[f].candidates);
    ASSERT_EQ(file.frames[f].codes.size(), frames[f].codes.size());
    for (size_t c = 0; c < frames[f].codes.size(); ++c) {
      const CodeDetection& x = file.frames[f].codes[c];
      const CodeDetection& y = frames[f].codes[c];
      EXPECT_EQ(x.payload, y.payload);
      for (int i = 0; i < 4; ++i) {
        ExpectSame(x.quad[i], y.quad[i]);
        ExpectSame(x.datazone[i], y.datazone[i]);
      }
      ExpectSame(x.centre, y.centre);
      ASSERT_EQ(x.pattern_points.size(), y.pattern_points.size());
      for (size_t k = 0; k < y.pattern_points.size(); ++k) {
        ExpectSame(x.pattern_points[k].module, y.pattern_points[k].module);
        ExpectSame(x.pattern_points[k].pixel, y.pattern_points[k].pixel);
      }
    }
  }
  // Writing what was read gives the same bytes.
  EXPECT_EQ(FormatDetections(file.header, file.frames), FormatDetections(header, frames));
}

// Each malformed file must name the file, the line and the field.
void ExpectInputError(const std::string& name, const std::string& text, const std::vector<std::string>& needles) {
  const std::string path = TempPath(name);
  WriteText(path, text);
  try {
    ReadDetectionsFile(path);
    ADD_FAILURE() << name << ": no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (const std::string& needle : needles)
      EXPECT_NE(message.find(needle), std::string::npos) << name << ": " << message;
  }
}

std::string HeaderLine() {
  DetectionsHeader header;
  header.source = "memory";
  header.segmenter = "oracle";
  return DumpJson(DetectionsHeaderToJson(header), -1);
}

std::string FrameLine(int index) {
  FrameDetections frame;
  frame.frame_index = index;
  CodeDetection code;
  code.payload = "YS1:I:A";
  code.quad.fill(Eigen::Vector2d::Zero());  // Eigen leaves fixed-size vectors uninitialised
  code.datazone.fill(Eigen::Vector2d::Zero());
  frame.codes.push_back(code);
  return DumpJson(FrameDetectionsToJson(frame), -1);
}

TEST(DetectionsIoTest, MalformedFilesNameFileLineAndField) {
  EXPECT_THROW(ReadDetectionsFile(TempPath("does_not_exist.jsonl")), InputError);
  ExpectInputError("empty.jsonl", "", {"empty"});
  ExpectInputError("not_json.jsonl", HeaderLine() + "{\"frame\": 0,\n", {"line 2", "not valid JSON"});
  ExpectInputError("no_format.jsonl", "{\"camera\": {}}\n", {"line 1", "format"});
  std::string header = HeaderLine();
  const std::string fx = "[[1000.0,";
  ASSERT_NE(header.find(fx), std::string::npos);
  std::string bad_fx = header;
  bad_fx.replace(bad_fx.find(fx), fx.size(), "[[\"big\",");
  ExpectInputError("bad_fx.jsonl", bad_fx, {"line 1", "camera.camera_matrix[0][0]"});
  std::string negative_fx = header;
  negative_fx.replace(negative_fx.find(fx), fx.size(), "[[-5.0,");
  ExpectInputError("negative_fx.jsonl", negative_fx, {"line 1", "fx"});
  std::string frame = FrameLine(0);
  const std::string quad = "\"quad\":[[0.0,0.0],";
  ASSERT_NE(frame.find(quad), std::string::npos) << frame;
  std::string bad_quad = frame;
  bad_quad.replace(bad_quad.find(quad), quad.size(), "\"quad\":[[0.0],");
  ExpectInputError("bad_quad.jsonl", HeaderLine() + FrameLine(0) + bad_quad, {"line 3", "codes[0].quad[0]"});
  std::string no_payload = frame;
  no_payload.replace(no_payload.find("\"payload\""), 9, "\"text\"");
  ExpectInputError("no_payload.jsonl", HeaderLine() + no_payload, {"line 2", "codes[0].payload"});
  ExpectInputError("order.jsonl", HeaderLine() + FrameLine(4) + FrameLine(4), {"line 3", "frame"});
  ExpectInputError("blank.jsonl", HeaderLine() + "\n" + FrameLine(0), {"line 2", "empty line"});
  std::string negative_frame = FrameLine(0);
  negative_frame.replace(negative_frame.find("\"frame\":0"), 9, "\"frame\":-1");
  ExpectInputError("negative_frame.jsonl", HeaderLine() + negative_frame, {"line 2", "frame"});
}

TEST(DetectionsIoTest, PatternPointsAreOptionalAndChecked) {
  // A file from before pattern points: no key, codes read with none.
  std::string frame = FrameLine(0);
  const std::string key = ",\"pattern_points\":[]";
  ASSERT_NE(frame.find(key), std::string::npos) << frame;
  std::string old = frame;
  old.erase(old.find(key), key.size());
  const std::string path = TempPath("old.jsonl");
  WriteText(path, HeaderLine() + old);
  const DetectionsFile file = ReadDetectionsFile(path);
  ASSERT_EQ(file.frames.size(), 1u);
  ASSERT_EQ(file.frames[0].codes.size(), 1u);
  EXPECT_TRUE(file.frames[0].codes[0].pattern_points.empty());

  const auto with = [&](const std::string& value) {
    std::string line = frame;
    line.replace(line.find(key), key.size(), ",\"pattern_points\":" + value);
    return HeaderLine() + line;
  };
  WriteText(path, with("[[-0.5,-0.5,811.25,1243.5],[22.5,21.5,700.0,1357.0]]"));
  const DetectionsFile two = ReadDetectionsFile(path);
  ASSERT_EQ(two.frames[0].codes[0].pattern_points.size(), 2u);
  EXPECT_EQ(two.frames[0].codes[0].pattern_points[1].module, Eigen::Vector2d(22.5, 21.5));
  EXPECT_EQ(two.frames[0].codes[0].pattern_points[1].pixel, Eigen::Vector2d(700.0, 1357.0));

  ExpectInputError("pp_not_array.jsonl", with("{}"), {"line 2", "codes[0].pattern_points"});
  ExpectInputError("pp_triple.jsonl", with("[[1.5,2.5,3.0]]"), {"line 2", "codes[0].pattern_points[0]"});
  ExpectInputError("pp_string.jsonl", with("[[-0.5,-0.5,811.25,1243.5],[1.5,2.5,\"x\",4.0]]"),
                   {"line 2", "codes[0].pattern_points[1][2]"});
  ExpectInputError("pp_range.jsonl", with("[[1.5,400.5,3.0,4.0]]"), {"line 2", "codes[0].pattern_points[0][1]"});
}

TEST(DetectionsIoTest, VersionAndEcLevelOnlyWhenNotThePapers) {
  // The paper's 3 / H: no key, so version-3 flights keep their bytes.
  const std::string frame = FrameLine(0);
  EXPECT_EQ(frame.find("\"version\""), std::string::npos) << frame;
  EXPECT_EQ(frame.find("\"ec_level\""), std::string::npos) << frame;
  const std::string path = TempPath("versions.jsonl");
  WriteText(path, HeaderLine() + frame);
  EXPECT_EQ(ReadDetectionsFile(path).frames[0].codes[0].version, 3);
  EXPECT_EQ(ReadDetectionsFile(path).frames[0].codes[0].ec_level, "H");
  // Another version and level round-trip.
  FrameDetections other = ReadDetectionsFile(path).frames[0];
  other.codes[0].version = 7;
  other.codes[0].ec_level = "M";
  const std::string line = DumpJson(FrameDetectionsToJson(other), -1);
  EXPECT_NE(line.find("\"version\":7"), std::string::npos) << line;
  EXPECT_NE(line.find("\"ec_level\":\"M\""), std::string::npos) << line;
  WriteText(path, HeaderLine() + line);
  EXPECT_EQ(ReadDetectionsFile(path).frames[0].codes[0].version, 7);
  EXPECT_EQ(ReadDetectionsFile(path).frames[0].codes[0].ec_level, "M");
  const auto with = [&](const std::string& field, const std::string& value) {
    std::string bad = line;
    const std::string key = "\"" + field + "\":";
    const size_t at = bad.find(key) + key.size();
    bad.replace(at, bad.find_first_of(",}", at) - at, value);
    return HeaderLine() + bad;
  };
  ExpectInputError("version_range.jsonl", with("version", "41"), {"line 2", "codes[0].version"});
  ExpectInputError("version_text.jsonl", with("version", "\"7\""), {"line 2", "codes[0].version"});
  ExpectInputError("ec_level.jsonl", with("ec_level", "\"X\""), {"line 2", "codes[0].ec_level"});
  // "mirrored" only when true, read back; anything but a boolean is named.
  EXPECT_EQ(line.find("\"mirrored\""), std::string::npos) << line;
  other.codes[0].mirrored = true;
  const std::string mirrored = DumpJson(FrameDetectionsToJson(other), -1);
  EXPECT_NE(mirrored.find("\"mirrored\":true"), std::string::npos) << mirrored;
  WriteText(path, HeaderLine() + mirrored);
  EXPECT_TRUE(ReadDetectionsFile(path).frames[0].codes[0].mirrored);
  std::string bad = mirrored;
  bad.replace(bad.find("\"mirrored\":true"), 15, "\"mirrored\":1");
  ExpectInputError("mirrored.jsonl", HeaderLine() + bad, {"line 2", "codes[0].mirrored"});
}

TEST(DetectionsIoTest, NonFiniteNumbersAreNotWritten) {
  FrameDetections frame;
  CodeDetection code;
  code.quad.fill(Eigen::Vector2d::Zero());
  code.datazone.fill(Eigen::Vector2d::Zero());
  code.centre = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0);
  frame.codes.push_back(code);
  EXPECT_THROW(FrameDetectionsToJson(frame), std::invalid_argument);
  frame.codes[0].centre = Eigen::Vector2d::Zero();
  frame.codes[0].pattern_points.push_back(
      {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0)});
  EXPECT_THROW(FrameDetectionsToJson(frame), std::invalid_argument);
}

// Damaged files: reading either succeeds or names the problem (InputError); whatever is read,
// the back half runs and writes finite numbers only.
TEST(DetectionsIoTest, DamagedFilesNeverCrashTheBackHalf) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(6, 0.8, 1.3, 0.0, 10.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)}};
  const std::string text = FormatDetections(testing::SyntheticHeader(scene), testing::SyntheticDetections(scene));
  const std::string path = TempPath("damaged.jsonl");
  std::mt19937_64 rng(99);
  const std::string alphabet = "0123456789.-e+:,[]{}\"a ";
  int read_ok = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::string damaged = text;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % damaged.size();
      switch (rng() % 3) {
        case 0:
          damaged[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          damaged.erase(damaged.begin() + static_cast<std::ptrdiff_t>(at));
          break;
        default:
          damaged.insert(damaged.begin() + static_cast<std::ptrdiff_t>(at), alphabet[rng() % alphabet.size()]);
          break;
      }
    }
    WriteText(path, damaged);
    DetectionsFile file;
    try {
      file = ReadDetectionsFile(path);
    } catch (const InputError&) {
      continue;
    }
    ++read_ok;
    EstimatorOptions options;
    EstimateResult result;
    try {
      result = EstimatePositions(file.header, file.frames, options);
    } catch (const InputError&) {
      continue;  // e.g. a camera made impossible by the damage
    }
    EXPECT_NO_THROW(EstimateToJson(file.header, options, result)) << damaged;
  }
  EXPECT_GT(read_ok, 10);  // some damage leaves a readable file (a digit changed)
}

}  // namespace
}  // namespace yardstick
