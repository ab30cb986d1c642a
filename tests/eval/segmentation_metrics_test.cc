// Segmentation metrics (IoU, decoding rate) on hand-made masks, a run folder built in code and
// a tiny generated dataset through `yardstick eval segmentation`.
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/json_io.h"
#include "core/qr_raster.h"
#include "core/qr_symbol.h"
#include "core/run_folder.h"
#include "eval/segmentation_metrics.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

cv::Mat Box(int x, int y, int w, int h, int size = 20) {
  cv::Mat mask = cv::Mat::zeros(size, size, CV_8UC1);
  mask(cv::Rect(x, y, w, h)).setTo(255);
  return mask;
}

TEST(SegmentationMetricsTest, CompareMasksBothEmptyIsOne) {
  const MaskOverlap o = CompareMasks(cv::Mat::zeros(10, 10, CV_8UC1), cv::Mat::zeros(10, 10, CV_8UC1));
  EXPECT_EQ(o.union_pixels, 0);
  EXPECT_DOUBLE_EQ(o.iou, 1.0);
}

TEST(SegmentationMetricsTest, CompareMasksIdenticalDisjointAndPartial) {
  EXPECT_DOUBLE_EQ(CompareMasks(Box(2, 2, 5, 5), Box(2, 2, 5, 5)).iou, 1.0);
  EXPECT_DOUBLE_EQ(CompareMasks(Box(0, 0, 4, 4), Box(10, 10, 4, 4)).iou, 0.0);
  // 4x4 vs the same shifted by 2 columns: intersection 8, union 24.
  const MaskOverlap o = CompareMasks(Box(0, 0, 4, 4), Box(2, 0, 4, 4));
  EXPECT_EQ(o.intersection, 8);
  EXPECT_EQ(o.union_pixels, 24);
  EXPECT_EQ(o.predicted, 16);
  EXPECT_EQ(o.truth, 16);
  EXPECT_DOUBLE_EQ(o.iou, 1.0 / 3.0);
  // Nothing predicted where there is something to find.
  EXPECT_DOUBLE_EQ(CompareMasks(cv::Mat::zeros(20, 20, CV_8UC1), Box(0, 0, 4, 4)).iou, 0.0);
}

TEST(SegmentationMetricsTest, CompareMasksSixteenBitInstanceIdsAreForegroundAboveZero) {
  cv::Mat truth = cv::Mat::zeros(20, 20, CV_16UC1);
  truth(cv::Rect(0, 0, 4, 4)).setTo(1);
  truth(cv::Rect(10, 10, 4, 4)).setTo(300);  // 300 & 0xff would be 44: no truncation to 8 bits
  cv::Mat predicted = Box(0, 0, 4, 4) | Box(10, 10, 4, 4);
  EXPECT_DOUBLE_EQ(CompareMasks(predicted, truth).iou, 1.0);
  truth(cv::Rect(10, 10, 4, 4)).setTo(256);
  EXPECT_DOUBLE_EQ(CompareMasks(predicted, truth).iou, 1.0);
}

TEST(SegmentationMetricsTest, CompareMasksMismatchThrows) {
  EXPECT_THROW(CompareMasks(cv::Mat::zeros(10, 10, CV_8UC1), cv::Mat::zeros(10, 11, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(CompareMasks(cv::Mat::zeros(10, 10, CV_8UC3), cv::Mat::zeros(10, 10, CV_8UC1)), std::invalid_argument);
}

TEST(SegmentationMetricsTest, CountDecodedMultisetMatch) {
  EXPECT_EQ(CountDecoded({"A", "B", "C"}, {"B", "X", "A"}), 2);
  EXPECT_EQ(CountDecoded({"A", "A"}, {"A"}), 1);  // one decoding finds one code
  EXPECT_EQ(CountDecoded({"A"}, {"A", "A"}), 1);
  EXPECT_EQ(CountDecoded({}, {"A"}), 0);
  EXPECT_EQ(CountDecoded({"A"}, {}), 0);
}

TEST(SegmentationMetricsTest, SummariseMeanPooledAndRates) {
  ImageSegmentation a, b;
  a.overlap.iou = 1.0;  // both empty
  a.codes = 0;
  b.overlap = CompareMasks(Box(0, 0, 4, 4), Box(2, 0, 4, 4));
  b.codes = 4;
  b.decoded = 3;
  b.codes_in_view = 5;
  b.decoded_in_view = 3;
  b.spurious = 1;
  const SegmentationSummary s = Summarise({a, b});
  EXPECT_EQ(s.images, 2);
  EXPECT_DOUBLE_EQ(s.mean_iou, (1.0 + 1.0 / 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.pooled_iou, 1.0 / 3.0);
  EXPECT_EQ(s.codes, 4);
  EXPECT_DOUBLE_EQ(s.decoding_rate, 0.75);
  EXPECT_DOUBLE_EQ(s.decoding_rate_in_view, 0.6);
  EXPECT_EQ(s.spurious, 1);
  const SegmentationSummary empty = Summarise({});
  EXPECT_EQ(empty.images, 0);
  EXPECT_DOUBLE_EQ(empty.decoding_rate, 0.0);
}

TEST(SegmentationMetricsTest, ReportTable1LayoutWithPaperRow) {
  ImageSegmentation b;
  b.overlap = CompareMasks(Box(0, 0, 4, 4), Box(0, 0, 4, 4));
  b.codes = 2;
  b.decoded = 1;
  b.codes_in_view = 2;
  b.decoded_in_view = 1;
  SegmentationReportInfo info{"dataset", "ds/test", "classical", 1, 60.0};
  const SegmentationSummary s = Summarise({b});
  const std::string md = SegmentationMarkdown(s, info);
  EXPECT_NE(md.find("| Model | IoU | Decoding rate |"), std::string::npos);
  EXPECT_NE(md.find("| classical (ours) | 1.0000 | 50.00% (1 / 2 codes) |"), std::string::npos);
  EXPECT_NE(md.find("| U-Net++ / Xception (paper) | 0.9898 | 99.07% (1,931 codes) |"), std::string::npos);
  const Json json = SegmentationJson(s, info, {b});
  EXPECT_DOUBLE_EQ(json["iou"]["mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(json["decoding"]["rate"].get<double>(), 0.5);
  EXPECT_EQ(json["per_image"].size(), 1u);
  EXPECT_EQ(json["paper"]["codes"].get<int>(), 1931);
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_seg_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

// A run folder by hand: one 400x400 frame with a real code at 8 px/module (232 px symbol) and
// a second marker listed in view but too small to count in the decoding rate.
class RunFolderSegmentationTest : public TempDir {
 protected:
  void SetUp() override {
    TempDir::SetUp();
    run_ = root_ / "run";
    fs::create_directories(run_ / "frames");
    fs::create_directories(run_ / "masks");
    const std::string payload = "YS1:I:BOX42";
    const cv::Mat code = RasterizeQrSymbol(EncodeQrSymbol(payload), 8, kQuietZoneModules);
    cv::Mat grey(400, 400, CV_8UC1, cv::Scalar(255));
    const int at = 40;
    code.copyTo(grey(cv::Rect(at, at, code.cols, code.rows)));
    cv::Mat frame;
    cv::cvtColor(grey, frame, cv::COLOR_GRAY2BGR);
    ASSERT_TRUE(cv::imwrite((run_ / "frames" / "000000.png").string(), frame));
    cv::Mat mask = cv::Mat::zeros(400, 400, CV_16UC1);
    const int symbol = at + kQuietZoneModules * 8;
    mask(cv::Rect(symbol, symbol, kQrModules * 8, kQrModules * 8)).setTo(7);
    ASSERT_TRUE(cv::imwrite((run_ / "masks" / "000000.png").string(), mask));
    // Only id, payload, in_image and side_px matter here; the rest fills the format.
    std::vector<MarkerRecord> markers(2);
    markers[0].id = "I1";
    markers[0].payload = payload;
    markers[0].mask_id = 7;
    markers[1].id = "I2";
    markers[1].payload = "YS1:I:FAR";
    markers[1].mask_id = 8;
    for (MarkerRecord& m : markers) m.side_m = 0.2;
    WriteJsonAtomic(run_ / "markers.json", MarkersFileJson(markers));
    record_.markers.resize(2);
    record_.markers[0] = InView("I1", 7, 232.0);
    record_.markers[1] = InView("I2", 8, 30.0);
    WriteFrames(record_);
  }
  static FrameMarkerRecord InView(const std::string& id, int mask_id, double side_px) {
    FrameMarkerRecord m;
    m.id = id;
    m.mask_id = mask_id;
    m.in_image = true;
    m.side_px = side_px;
    return m;
  }
  void WriteFrames(const FrameRecord& record) const {
    std::ofstream(run_ / "frames.jsonl") << DumpJson(FrameRecordJson(record), -1);
  }
  fs::path run_;
  FrameRecord record_;
};

TEST_F(RunFolderSegmentationTest, OracleGivesIouOneAndDecodesTheReadableCode) {
  SegmentationEvalOptions options;
  options.quiet = true;
  options.jobs = 1;
  const auto oracle = MakeSegmenter("oracle", run_);
  const std::vector<ImageSegmentation> images = EvaluateRunSegmentation(run_, *oracle, options);
  ASSERT_EQ(images.size(), 1u);
  EXPECT_DOUBLE_EQ(images[0].overlap.iou, 1.0);
  EXPECT_EQ(images[0].codes, 1);
  EXPECT_EQ(images[0].decoded, 1);
  EXPECT_EQ(images[0].codes_in_view, 2);
  EXPECT_EQ(images[0].decoded_in_view, 1);
  EXPECT_EQ(images[0].spurious, 0);

  const auto classical = MakeSegmenter("classical", run_);
  const SegmentationSummary s = Summarise(EvaluateRunSegmentation(run_, *classical, options));
  EXPECT_GE(s.mean_iou, 0.0);
  EXPECT_LE(s.mean_iou, 1.0);
  EXPECT_GE(s.decoding_rate, 0.0);
  EXPECT_LE(s.decoding_rate, 1.0);
}

TEST_F(RunFolderSegmentationTest, MalformedInputIsInputError) {
  SegmentationEvalOptions options;
  options.quiet = true;
  const auto oracle = MakeSegmenter("oracle", run_);
  FrameRecord unknown = record_;
  unknown.markers[1].id = "NOPE";
  WriteFrames(unknown);
  try {
    EvaluateRunSegmentation(run_, *oracle, options);
    ADD_FAILURE() << "a marker id that markers.json lacks is bad input";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("markers[1].id = \"NOPE\""), std::string::npos) << e.what();
  }
  fs::remove(run_ / "markers.json");
  EXPECT_THROW(EvaluateRunSegmentation(run_, *oracle, options), InputError);
  options.stride = 0;
  EXPECT_THROW(options.Check(), InputError);
}

// `yardstick generate` then `yardstick eval segmentation` as a user runs them.
class GeneratedDatasetSegmentationTest : public TempDir {};

TEST_F(GeneratedDatasetSegmentationTest, EndToEnd) {
  const fs::path ds = root_ / "ds";
  ASSERT_EQ(RunYardstick("generate --quiet --count 12 --seed 5 --jobs 2 --out " + ds.string()), 0);
  const fs::path test = ds / "test";
  ASSERT_TRUE(fs::is_regular_file(test / "annotations.json"));

  SegmentationEvalOptions options;
  options.quiet = true;
  const auto oracle = MakeSegmenter("oracle", test);
  const SegmentationSummary o = Summarise(EvaluateDatasetSegmentation(test, *oracle, options));
  ASSERT_GT(o.images, 0);
  ASSERT_GT(o.codes, 0);
  EXPECT_DOUBLE_EQ(o.mean_iou, 1.0);
  EXPECT_GE(o.decoding_rate, 0.0);
  EXPECT_LE(o.decoding_rate, 1.0);

  const fs::path report = root_ / "report";
  ASSERT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test.string() +
                         " --segmenter classical --jobs 2 --out " + report.string()),
            0);
  const Json json = ReadJsonFile(report / "segmentation.json");
  EXPECT_EQ(json["images"].get<int>(), o.images);
  EXPECT_EQ(json["decoding"]["codes"].get<int>(), o.codes);
  for (const char* key : {"mean", "pooled"}) {
    EXPECT_GE(json["iou"][key].get<double>(), 0.0);
    EXPECT_LE(json["iou"][key].get<double>(), 1.0);
  }
  EXPECT_GE(json["decoding"]["rate"].get<double>(), 0.0);
  EXPECT_LE(json["decoding"]["rate"].get<double>(), 1.0);
  EXPECT_TRUE(fs::is_regular_file(report / "segmentation.md"));
  // The speed beside the figures: a timing of this run, on the threads asked for.
  EXPECT_EQ(json["timing"]["threads"].get<int>(), 2);
  EXPECT_GT(json["timing"]["segment_decode_ms_per_image"].get<double>(), 0.0);
  EXPECT_GT(json["timing"]["wall_s"].get<double>(), 0.0);
  std::ifstream md_file(report / "segmentation.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("ms per image on one thread"), std::string::npos) << md;

  // Refuses an existing report without --overwrite; bad input exits 2 and writes nothing.
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test.string() + " --out " + report.string()), 2);
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + (root_ / "missing").string() + " --out " +
                         (root_ / "r2").string()),
            2);
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test.string() + " --run " + test.string() +
                         " --out " + (root_ / "r3").string()),
            2);
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test.string() + " --stride 0 --out " +
                         (root_ / "r4").string()),
            2);
  EXPECT_FALSE(fs::exists(root_ / "r2"));
  EXPECT_FALSE(fs::exists(root_ / "r3"));
  EXPECT_FALSE(fs::exists(root_ / "r4"));
}

}  // namespace
}  // namespace yardstick
