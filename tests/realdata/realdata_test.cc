// The real-photo regression (issue 17): every image of zxing-qrcode/ (phone photographs and
// screenshots from ZXing-cpp's test samples, each NAME.{png,jpg,webp} with its expected text in
// NAME.txt) through our front half's own path (segment -> quad -> rectify -> decode, the default
// classical segmenter), against ZXing-cpp's whole-image reader on the same files. Prints both
// counts per folder; fails when ours drops below the recorded floor or any decoded text is wrong.
#define ZX_USE_UTF8 1
#include <ZXing/ReadBarcode.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_io.h"
#include "detector/classical_segmenter.h"
#include "detector/front_half.h"
#include "tests/support/test_skip.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// Today's counts of our front half per folder (docs/results/realdata.md); raise them as the
// front half improves, never lower them to make a change pass.
const std::map<std::string, int> kFloors = {{"qrcode-1", 8}, {"qrcode-2", 45}, {"qrcode-3", 15}};
// The same with the shipped learned segmenter (trained on renders only: the sim-to-real check).
const std::map<std::string, int> kLearnedFloors = {{"qrcode-1", 5}, {"qrcode-2", 33}, {"qrcode-3", 16}};

struct Sample {
  fs::path image;
  std::string expected;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where the photographs are: $YARDSTICK_REALDATA_DIR, then the CMake cache variable of that name
// (../shared/realdata beside the checkout), then shared/realdata inside it (how a device copy
// carries it).
std::vector<fs::path> RealDataCandidates() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("YARDSTICK_REALDATA_DIR"); env && *env)
    candidates.push_back(fs::path(env) / "zxing-qrcode");
  candidates.push_back(fs::path(YARDSTICK_REALDATA_DIR) / "zxing-qrcode");
  candidates.push_back(fs::path(YARDSTICK_SOURCE_DIR) / "shared" / "realdata" / "zxing-qrcode");
  return candidates;
}

fs::path RealDataFolder() {
  for (const fs::path& candidate : RealDataCandidates()) {
    std::error_code ec;
    if (fs::is_directory(candidate, ec)) return candidate;
  }
  return RealDataCandidates().front();
}

// Every image with a NAME.txt beside it, per folder, in name order.
std::map<std::string, std::vector<Sample>> Samples() {
  std::map<std::string, std::vector<Sample>> folders;
  for (const auto& folder : fs::directory_iterator(RealDataFolder())) {
    if (!folder.is_directory()) continue;
    std::vector<Sample>& samples = folders[folder.path().filename().string()];
    for (const auto& entry : fs::directory_iterator(folder.path())) {
      if (!entry.is_regular_file() || !IsImageFileName(entry.path())) continue;
      fs::path text = entry.path();
      text.replace_extension(".txt");
      if (fs::is_regular_file(text)) samples.push_back({entry.path(), ReadText(text)});
    }
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.image < b.image; });
  }
  return folders;
}

// What `ZXingReader FILE` does with its defaults (1.4: try harder, try rotate, every format,
// every symbol in the image), on the image OpenCV decoded.
std::vector<std::string> ZXingWholeImage(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  ZXing::DecodeHints hints;
  const ZXing::Results results = ZXing::ReadBarcodes(
      ZXing::ImageView(gray.data, gray.cols, gray.rows, ZXing::ImageFormat::Lum, static_cast<int>(gray.step[0])),
      hints);
  std::vector<std::string> texts;
  for (const auto& result : results) {
    if (result.isValid()) texts.push_back(result.text());
  }
  return texts;
}

struct Outcome {
  bool ours = false, zxing = false;
  std::vector<std::string> wrong_texts;
};

Outcome ReadSample(const Sample& sample, const Segmenter& segmenter) {
  Outcome outcome;
  Frame frame;
  frame.image = cv::imread(sample.image.string(), cv::IMREAD_COLOR);
  if (frame.image.empty()) {
    ADD_FAILURE() << sample.image << ": OpenCV cannot read it";
    return outcome;
  }
  const std::vector<std::string> zxing = ZXingWholeImage(frame.image);
  for (const std::string& text : zxing) outcome.zxing = outcome.zxing || text == sample.expected;
  // An image may hold other codes than the one its text names (16.webp: a code inside a
  // code): a text of ours that is not the expected one is wrong unless ZXing reads it too.
  for (const CodeDetection& code : DetectCodes(frame, segmenter).codes) {
    outcome.ours = outcome.ours || code.payload == sample.expected;
    if (code.payload != sample.expected && std::find(zxing.begin(), zxing.end(), code.payload) == zxing.end())
      outcome.wrong_texts.push_back(code.payload);
  }
  return outcome;
}

void ExpectFloors(const Segmenter& segmenter, const std::map<std::string, int>& floors) {
  if (!fs::is_directory(RealDataFolder())) {
    // Reported as skipped (ctest counts it apart), never as passed: the photographs are not part
    // of the repository and a clone without ../shared has none to read.
    std::string tried;
    for (const fs::path& candidate : RealDataCandidates()) tried += " " + candidate.string();
    YARDSTICK_SKIP() << "real photographs not found (tried" << tried
                     << "); set YARDSTICK_REALDATA_DIR to the folder holding zxing-qrcode/";
  }
  const auto folders = Samples();
  ASSERT_FALSE(folders.empty()) << RealDataFolder() << " holds no folder";
  int total = 0, total_ours = 0, total_zxing = 0;
  for (const auto& [name, samples] : folders) {
    int ours = 0, zxing = 0;
    for (const Sample& sample : samples) {
      const Outcome outcome = ReadSample(sample, segmenter);
      ours += outcome.ours;
      zxing += outcome.zxing;
      for (const std::string& text : outcome.wrong_texts) {
        ADD_FAILURE() << sample.image << ": decoded '" << text << "', expected '" << sample.expected << "'";
      }
      std::cout << "  " << name << "/" << sample.image.filename().string() << ": ours " << (outcome.ours ? "yes" : "no")
                << ", zxing " << (outcome.zxing ? "yes" : "no") << "\n";
    }
    std::cout << "realdata " << name << " (" << segmenter.name() << "): ours " << ours << " / " << samples.size()
              << ", ZXing whole image " << zxing << " / " << samples.size() << std::endl;
    const auto floor = floors.find(name);
    ASSERT_NE(floor, floors.end()) << "folder '" << name << "' has no recorded floor";
    EXPECT_GE(ours, floor->second) << name << ": our front half decodes fewer images than its recorded floor";
    total += static_cast<int>(samples.size());
    total_ours += ours;
    total_zxing += zxing;
  }
  std::cout << "realdata all (" << segmenter.name() << "): ours " << total_ours << " / " << total
            << ", ZXing whole image " << total_zxing << " / " << total << std::endl;
}

TEST(RealDataTest, FrontHalfDecodesAtLeastTheFloorWithExactTexts) { ExpectFloors(ClassicalSegmenter(), kFloors); }

TEST(RealDataTest, LearnedSegmenterCount) {
  const auto segmenter = MakeSegmenter(std::string("model:") + YARDSTICK_SOURCE_DIR + "/models/qr_unet_w8d5.json", {});
  ExpectFloors(*segmenter, kLearnedFloors);
}

}  // namespace
}  // namespace yardstick
