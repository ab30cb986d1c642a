// The learned segmenter through cv::dnn: the shipped model (models/) on freshly generated
// images, reduced-resolution segmentation of large frames, one net per concurrent caller, and
// the InputErrors of bad `onnx:` / `model:` specs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/coco.h"
#include "core/error.h"
#include "core/json_io.h"
#include "detector/front_half.h"
#include "detector/onnx_segmenter.h"
#include "detector/segmenter.h"
#include "eval/segmentation_metrics.h"
#include "tests/support/cli_runner.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

const fs::path kShippedModel = fs::path(YARDSTICK_SOURCE_DIR) / "models" / "qr_unet_w8d5.json";

class OnnxSegmenterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("yardstick_onnx_segmenter_" + std::to_string(::getpid()));
    fs::create_directories(root_);
    ASSERT_EQ(RunYardstick("generate --quiet --split 1,1,6 --seed 23 --size 320 --codes-per-image 1-2 --jobs 2 --out " +
                           (root_ / "ds").string()),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path test_split() { return root_ / "ds" / "test"; }
  static fs::path root_;
};
fs::path OnnxSegmenterTest::root_;

// InputError from `make`, whose message must contain `needle`.
template <typename F>
void ExpectInputErrorNaming(F make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "no InputError; expected one naming " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(OnnxSegmenterTest, ShippedModelReachesIouOnFreshImages) {
  const auto segmenter = MakeSegmenter("model:" + kShippedModel.string(), {});
  SegmentationEvalOptions options;
  options.quiet = true;
  options.jobs = 2;
  const SegmentationSummary s = Summarise(EvaluateDatasetSegmentation(test_split(), *segmenter, options));
  ASSERT_EQ(s.images, 6);
  EXPECT_GE(s.mean_iou, 0.9);
  EXPECT_GE(s.decoding_rate, 0.8);
}

TEST_F(OnnxSegmenterTest, ModelSpecWithoutJsonExtensionAndBareOnnx) {
  fs::path stem = kShippedModel;
  stem.replace_extension();
  EXPECT_EQ(MakeSegmenter("model:" + stem.string(), {})->name(), "model:" + stem.string());
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  const auto from_sidecar = MakeOnnxSegmenter(options);
  Frame frame;
  frame.image = cv::imread((test_split() / "images" / "000000.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(frame.image.empty());
  const cv::Mat a = from_sidecar->Segment(frame);
  EXPECT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(a.size(), frame.image.size());
  // The same net as a bare ONNX file: loads, but `onnx:` feeds 3-channel RGB and this net
  // takes grayscale, which is an InputError at the first frame, not a crash.
  const auto bare = MakeSegmenter("onnx:" + options.onnx_path.string(), {});
  EXPECT_THROW(bare->Segment(frame), InputError);
  // Told the sidecar's preprocessing in code, the bare file gives the same mask.
  options.name = "onnx:" + options.onnx_path.string();
  EXPECT_EQ(cv::countNonZero(MakeOnnxSegmenter(options)->Segment(frame) != a), 0);
}

TEST_F(OnnxSegmenterTest, LargeFramesAreSegmentedAtReducedSizeAndMatchFullSize) {
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  Frame small;
  small.image = cv::imread((test_split() / "images" / "000001.png").string(), cv::IMREAD_COLOR);
  options.max_side = small.image.cols;  // the generated images' own size
  const auto reduced = MakeOnnxSegmenter(options);
  const cv::Mat truth = cv::imread((test_split() / "masks" / "000001.png").string(), cv::IMREAD_GRAYSCALE);
  Frame large;
  cv::resize(small.image, large.image, small.image.size() * 2, 0, 0, cv::INTER_CUBIC);
  cv::Mat truth_large;
  cv::resize(truth, truth_large, truth.size() * 2, 0, 0, cv::INTER_NEAREST);
  const cv::Mat mask = reduced->Segment(large);
  ASSERT_EQ(mask.size(), large.image.size());
  EXPECT_GE(CompareMasks(mask, truth_large).iou, 0.85);
}

// A frame twice the generated images' size, so the coarse pass at their own size sees codes as
// the net was trained to, and the fine pass sees them at full resolution.
Frame DoubledImage(const fs::path& split, const char* name, cv::Mat* truth_out = nullptr) {
  Frame frame;
  const cv::Mat image = cv::imread((split / "images" / name).string(), cv::IMREAD_COLOR);
  cv::resize(image, frame.image, image.size() * 2, 0, 0, cv::INTER_CUBIC);
  if (truth_out) {
    const cv::Mat truth = cv::imread((split / "masks" / name).string(), cv::IMREAD_GRAYSCALE);
    cv::resize(truth, *truth_out, truth.size() * 2, 0, 0, cv::INTER_NEAREST);
  }
  return frame;
}

TEST_F(OnnxSegmenterTest, CoarseToFineFindsWhatTheWholeFrameDoes) {
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = 1;
  cv::Mat truth;
  const Frame frame = DoubledImage(test_split(), "000001.png", &truth);
  const cv::Mat whole = MakeOnnxSegmenter(options)->Segment(frame);
  options.coarse_side = frame.image.cols / 2;
  const cv::Mat coarse_to_fine = MakeOnnxSegmenter(options)->Segment(frame);
  ASSERT_EQ(coarse_to_fine.size(), frame.image.size());
  ASSERT_GT(cv::countNonZero(whole), 0);
  EXPECT_GE(CompareMasks(coarse_to_fine, whole).iou, 0.97);
  EXPECT_GE(CompareMasks(coarse_to_fine, truth).iou, 0.85);
  // Far from every code the net was not run at all: the mask is 0 there by construction.
  cv::Mat near_codes;
  cv::dilate(truth, near_codes, cv::Mat(), cv::Point(-1, -1), 4 * options.crop_margin_px);
  EXPECT_EQ(cv::countNonZero(coarse_to_fine & ~near_codes), 0);
}

TEST_F(OnnxSegmenterTest, TrackedFramesSearchOnlyNearThePreviousMask) {
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = 1;
  options.keyframe_interval = 4;
  const auto segmenter = MakeOnnxSegmenter(options);
  EXPECT_EQ(segmenter->keyframe_interval(), 4);
  cv::Mat truth;
  const Frame frame = DoubledImage(test_split(), "000002.png", &truth);
  const cv::Mat whole = segmenter->Segment(frame);
  ASSERT_GT(cv::countNonZero(whole), 0);
  EXPECT_GE(CompareMasks(segmenter->SegmentAfter(frame, whole), whole).iou, 0.97);
  EXPECT_EQ(cv::countNonZero(segmenter->SegmentAfter(frame, cv::Mat::zeros(whole.size(), CV_8UC1))), 0)
      << "nothing before, nothing searched";
  // Half the previous mask: only the codes it held are found again.
  cv::Mat left = whole.clone();
  left(cv::Rect(left.cols / 2, 0, left.cols - left.cols / 2, left.rows)).setTo(0);
  const cv::Mat tracked = segmenter->SegmentAfter(frame, left);
  EXPECT_LT(cv::countNonZero(tracked), cv::countNonZero(whole) + 1);
  cv::Mat near_left;
  cv::dilate(left, near_left, cv::Mat(), cv::Point(-1, -1), 2 * options.crop_margin_px);
  EXPECT_EQ(cv::countNonZero(tracked & ~near_left), 0);
  // Without temporal reuse SegmentAfter is Segment.
  options.keyframe_interval = 1;
  EXPECT_EQ(cv::countNonZero(MakeOnnxSegmenter(options)->SegmentAfter(frame, left) != whole), 0);
}

TEST_F(OnnxSegmenterTest, VideoDetectionsDoNotDependOnTheThreadCount) {
  // A short synthetic video: one frame panning 3 px a frame, 10 frames, keyframes every 4th.
  const Frame base = DoubledImage(test_split(), "000005.png");
  std::vector<Frame> video(10);
  for (int i = 0; i < 10; ++i) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 3.0 * i, 0, 1, 2.0 * i);
    cv::warpAffine(base.image, video[i].image, shift, base.image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    video[i].index = i;
  }
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = 1;
  const auto every_frame = MakeOnnxSegmenter(options);
  options.keyframe_interval = 4;
  const auto tracked = MakeOnnxSegmenter(options);
  const std::vector<FrameDetections> reference = DetectInSequence(video, *every_frame, 2);
  const std::vector<FrameDetections> one = DetectInSequence(video, *tracked, 1);
  int decoded = 0;
  for (int jobs : {2, 3, 5}) {
    const std::vector<FrameDetections> many = DetectInSequence(video, *tracked, jobs);
    ASSERT_EQ(many.size(), one.size());
    for (size_t f = 0; f < one.size(); ++f) {
      ASSERT_EQ(many[f].codes.size(), one[f].codes.size()) << "frame " << f << ", " << jobs << " jobs";
      for (size_t c = 0; c < one[f].codes.size(); ++c) {
        EXPECT_EQ(many[f].codes[c].payload, one[f].codes[c].payload);
        EXPECT_EQ(many[f].codes[c].quad, one[f].codes[c].quad) << "frame " << f << ", " << jobs << " jobs";
      }
    }
  }
  // Tracking keeps what the per-frame segmentation reads, give or take a code on the edge of
  // readability: a crop's mask differs from the whole frame's by a few pixels where the net
  // is unsure.
  int kept = 0;
  for (size_t f = 0; f < one.size(); ++f) {
    std::vector<std::string> found;
    for (const auto& c : one[f].codes) found.push_back(c.payload);
    for (const auto& c : reference[f].codes) {
      ++decoded;
      kept += std::find(found.begin(), found.end(), c.payload) != found.end();
    }
  }
  EXPECT_GE(kept, 0.85 * decoded) << kept << " of " << decoded << " readings kept";

  // RunFrontHalf reads batches of whole keyframe intervals from a source (one interval a thread
  // here: batches of 4 and 12 frames over 10) and gives what DetectInSequence gives.
  class VectorSource final : public FrameSource {
   public:
    explicit VectorSource(const std::vector<Frame>& frames) : frames_(frames) {}
    const CameraModel& camera() const override { return camera_; }
    std::optional<int> frame_count() const override { return static_cast<int>(frames_.size()); }
    bool Next(Frame* frame) override {
      if (next_ == frames_.size()) return false;
      *frame = frames_[next_++];
      return true;
    }
    std::string description() const override { return "memory:pan"; }

   private:
    const std::vector<Frame>& frames_;
    CameraModel camera_;
    size_t next_ = 0;
  };
  for (int jobs : {1, 3}) {
    VectorSource source(video);
    const std::vector<FrameDetections> streamed = RunFrontHalf(source, *tracked, {.jobs = jobs, .quiet = true});
    ASSERT_EQ(streamed.size(), one.size());
    for (size_t f = 0; f < one.size(); ++f) {
      ASSERT_EQ(streamed[f].codes.size(), one[f].codes.size()) << "frame " << f << ", " << jobs << " jobs";
      for (size_t c = 0; c < one[f].codes.size(); ++c) EXPECT_EQ(streamed[f].codes[c].quad, one[f].codes[c].quad);
    }
  }
  EXPECT_GE(decoded, 10) << "the pan should show a code in every frame";
}

TEST_F(OnnxSegmenterTest, SmallComponentsAreDropped) {
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  Frame frame;
  frame.image = cv::imread((test_split() / "images" / "000002.png").string(), cv::IMREAD_COLOR);
  options.min_component_px = 0;
  const cv::Mat all = MakeOnnxSegmenter(options)->Segment(frame);
  ASSERT_GT(cv::countNonZero(all), 0);
  options.min_component_px = frame.image.rows * frame.image.cols + 1;  // larger than any component
  EXPECT_EQ(cv::countNonZero(MakeOnnxSegmenter(options)->Segment(frame)), 0);
}

// The shipped model's mask of `frame` with `views` test-time views (other options as shipped).
cv::Mat SegmentWithViews(const Frame& frame, int views) {
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = views;
  return MakeOnnxSegmenter(options)->Segment(frame);
}

TEST_F(OnnxSegmenterTest, TestTimeViewsOnANonSquareFrame) {
  Frame frame;
  const cv::Mat image = cv::imread((test_split() / "images" / "000003.png").string(), cv::IMREAD_COLOR);
  const cv::Mat truth = cv::imread((test_split() / "masks" / "000003.png").string(), cv::IMREAD_GRAYSCALE);
  // Not square and not a multiple of the net's 32: the transposed views pad differently.
  const cv::Rect roi(0, 0, image.cols - 17, image.rows - 90);
  frame.image = image(roi).clone();
  const cv::Mat one = SegmentWithViews(frame, 1);
  const cv::Mat four = SegmentWithViews(frame, 4);
  ASSERT_EQ(four.size(), frame.image.size());
  ASSERT_GT(cv::countNonZero(truth(roi)), 0);
  // The views are mapped back where they belong: the averaged mask still fits the codes and
  // is the plain mask give or take the pixels where the views disagree.
  EXPECT_GE(CompareMasks(four, truth(roi)).iou, 0.85);
  EXPECT_GE(CompareMasks(four, one).iou, 0.85);
  EXPECT_GT(cv::countNonZero(four != one), 0) << "four views changed nothing: were they run?";
}

TEST_F(OnnxSegmenterTest, ViewsRunOnlyWhereTheFirstViewIsUncertain) {
  Frame frame;
  frame.image = cv::imread((test_split() / "images" / "000003.png").string(), cv::IMREAD_COLOR);
  const cv::Mat one = SegmentWithViews(frame, 1);
  const cv::Mat four = SegmentWithViews(frame, 4);
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = 4;
  ASSERT_GT(cv::countNonZero(four != one), 0) << "the views must change something for this test to mean anything";
  // Nearly all of the foreground would have to be uncertain: the first view is kept.
  options.uncertain_share = 0.99;
  EXPECT_EQ(cv::countNonZero(MakeOnnxSegmenter(options)->Segment(frame) != one), 0);
  // Any uncertain pixel at all: the four views, exactly as without the gate.
  options.uncertain_share = 1e-9;
  EXPECT_EQ(cv::countNonZero(MakeOnnxSegmenter(options)->Segment(frame) != four), 0);
  options.uncertain_share = 1.0;
  EXPECT_THROW(MakeOnnxSegmenter(options), InputError);
}

TEST_F(OnnxSegmenterTest, ASmallImageACodeFillsIsSegmentedInsideAWhiteMargin) {
  // Each test image's codes cut out with no quiet zone: the code fills its image, as in a
  // screenshot or a crop, which the net never saw in training.
  const std::vector<CocoImage> images = ReadCocoAnnotations(test_split() / "annotations.json");
  OnnxSegmenterOptions options = ReadModelSidecar(kShippedModel);
  options.test_time_views = 1;
  options.small_image_px = 0;
  const auto plain = MakeOnnxSegmenter(options);
  options.small_image_px = 400;
  const auto margin = MakeOnnxSegmenter(options);
  int codes = 0, read_plain = 0, read_margin = 0;
  for (const CocoImage& image : images) {
    const cv::Mat pixels = cv::imread((test_split() / "images" / image.file_name).string(), cv::IMREAD_COLOR);
    for (const CocoCode& code : image.codes) {
      std::vector<cv::Point2f> corners;
      for (const auto& c : code.corners) corners.emplace_back(static_cast<float>(c.x), static_cast<float>(c.y));
      const cv::Rect box = cv::boundingRect(corners) & cv::Rect(0, 0, pixels.cols, pixels.rows);
      Frame frame;
      frame.image = pixels(box).clone();
      ++codes;
      const auto reads = [&](const Segmenter& segmenter) {
        for (const auto& found : DetectCodes(frame, segmenter).codes)
          if (found.payload == code.payload) return 1;
        return 0;
      };
      read_plain += reads(*plain);
      read_margin += reads(*margin);
      const cv::Mat mask = margin->Segment(frame);
      EXPECT_EQ(mask.size(), frame.image.size());
    }
  }
  std::cout << "codes cut out of their images: " << read_margin << " of " << codes << " read inside the margin, "
            << read_plain << " without" << std::endl;
  ASSERT_GE(codes, 6);
  EXPECT_GE(read_margin, read_plain) << read_margin << " against " << read_plain << " of " << codes;
  EXPECT_GE(read_margin, codes - 2) << read_margin << " of " << codes << " read inside the margin";
}

TEST_F(OnnxSegmenterTest, ConcurrentCallersGetTheSameMasks) {
  const auto segmenter = MakeSegmenter("model:" + kShippedModel.string(), {});
  std::vector<Frame> frames(4);
  for (int i = 0; i < 4; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    frames[i].image = cv::imread((test_split() / "images" / name).string(), cv::IMREAD_COLOR);
    frames[i].index = i;
  }
  std::vector<cv::Mat> serial, parallel(4);
  for (const Frame& f : frames) serial.push_back(segmenter->Segment(f));
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([&, i] { parallel[i] = segmenter->Segment(frames[i]); });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(cv::countNonZero(serial[i] != parallel[i]), 0) << "frame " << i;
}

TEST_F(OnnxSegmenterTest, BadSpecsAreInputErrorsNamingTheFile) {
  const fs::path missing = root_ / "missing.onnx";
  ExpectInputErrorNaming([&] { MakeSegmenter("onnx:" + missing.string(), {}); }, missing.string());
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + (root_ / "nope.json").string(), {}); },
                         (root_ / "nope.json").string());
  const fs::path garbage = root_ / "garbage.onnx";
  std::ofstream(garbage) << "not a network";
  ExpectInputErrorNaming([&] { MakeSegmenter("onnx:" + garbage.string(), {}); }, garbage.string());

  Json sidecar = ReadJsonFile(kShippedModel);
  sidecar["onnx"] =
      fs::absolute(fs::path(YARDSTICK_SOURCE_DIR) / "models" / sidecar["onnx"].get<std::string>()).string();
  const fs::path bad = root_ / "bad.json";
  auto write = [&](const Json& j) { WriteJsonAtomic(bad, j); };
  write(sidecar);
  EXPECT_NO_THROW(MakeSegmenter("model:" + bad.string(), {}));  // an absolute "onnx" path works
  Json j = sidecar;
  j["format"] = "something-else";
  write(j);
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, "format");
  j = sidecar;
  j["input"].erase("channels");
  write(j);
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, "input.channels");
  j = sidecar;
  j["threshold"] = 1.5;
  write(j);
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, bad.string());
  j = sidecar;
  j["min_component_px"] = "many";
  write(j);
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, "min_component_px");
  for (const Json& views : {Json(0), Json(9), Json("four")}) {
    j = sidecar;
    j["test_time_views"] = views;
    write(j);
    ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, "test_time_views");
  }
  for (const auto& [field, value] : std::vector<std::pair<std::string, Json>>{{"coarse_side", -1},
                                                                              {"coarse_threshold", 1.0},
                                                                              {"crop_margin_px", -4},
                                                                              {"fine_scale", 0.0},
                                                                              {"fine_scale", 1.5},
                                                                              {"keyframe_interval", 0},
                                                                              {"uncertain_share", -0.1},
                                                                              {"small_image_px", -1},
                                                                              {"keyframe_interval", "often"}}) {
    j = sidecar;
    j[field] = value;
    write(j);
    ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, field);
  }
  j = sidecar;
  j["onnx"] = (root_ / "gone.onnx").string();
  write(j);
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, "gone.onnx");
  std::ofstream(bad) << "{ not json";
  ExpectInputErrorNaming([&] { MakeSegmenter("model:" + bad.string(), {}); }, bad.string());

  // The CLI maps them to exit 2 and writes no report.
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test_split().string() +
                         " --segmenter onnx:" + missing.string() + " --out " + (root_ / "r1").string()),
            2);
  EXPECT_EQ(RunYardstick("eval segmentation --quiet --dataset " + test_split().string() +
                         " --segmenter model:" + bad.string() + " --out " + (root_ / "r2").string()),
            2);
  EXPECT_FALSE(fs::exists(root_ / "r1"));
  EXPECT_FALSE(fs::exists(root_ / "r2"));
}

}  // namespace
}  // namespace yardstick
