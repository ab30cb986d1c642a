// The report plots on synthetic detections (exact geometry, no images): the Fig. 13 pair data
// reproduce the estimator's triangulation, and every plot is a PNG of the expected size.
#include "eval/report_plots.h"

#include <gtest/gtest.h>

#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/pair_errors.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

testing::SyntheticScene Scene(int frames, double pixel_noise) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(frames, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                     {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                     {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
  scene.pixel_noise = pixel_noise;
  return scene;
}

std::vector<TruthMarker> Truth(const testing::SyntheticScene& scene) {
  std::vector<TruthMarker> truth;
  TruthMarker ground;
  ground.id = "G0";
  ground.ground = true;
  ground.payload = "YS1:G:0:+0:+0:+0:0:200";
  ground.side_m = 0.2;
  truth.push_back(ground);
  for (size_t i = 0; i < scene.inventory.size(); ++i) {
    TruthMarker m;
    m.id = "I" + std::to_string(i);
    m.payload = scene.inventory[i].payload;
    m.side_m = 0.2;
    m.T_world_marker.translation() = scene.inventory[i].position;
    truth.push_back(m);
  }
  return truth;
}

AblationRun MakeRun(const testing::SyntheticScene& scene, const std::string& dir) {
  AblationRun run;
  run.run_dir = dir;
  run.header = testing::SyntheticHeader(scene);
  run.frames = testing::SyntheticDetections(scene);
  run.truth = Truth(scene);
  return run;
}

std::vector<TumPose> Trajectory(const testing::SyntheticScene& scene) {
  std::vector<TumPose> tum;
  for (size_t i = 0; i < scene.T_world_camera.size(); ++i) tum.push_back({i / 30.0, scene.T_world_camera[i]});
  return tum;
}

cv::Mat Decode(const std::vector<uint8_t>& png) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<uint8_t*>(png.data())),
                      cv::IMREAD_COLOR);
}

// Share of pixels that are not white: a plot with its data drawn is well above an empty frame.
double InkShare(const cv::Mat& image) {
  int ink = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) ink += image.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
  }
  return static_cast<double>(ink) / (image.rows * image.cols);
}

TEST(PairErrors, AllPairsReproduceTheWeightedTriangulation) {
  const testing::SyntheticScene scene = Scene(30, 0.3);
  const AblationRun run = MakeRun(scene, "synthetic");
  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  const EstimateResult result = EstimatePositions(run.header, run.frames, options);
  PairErrorOptions all;
  all.max_pairs_per_code = 0;  // no subsampling
  const std::vector<PairError> pairs = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, all);
  std::map<int, int64_t> count;
  std::map<int, Eigen::Vector3d> weighted;
  std::map<int, double> weights;
  for (const PairError& p : pairs) {
    ++count[p.code];
    if (!weighted.count(p.code)) weighted[p.code] = Eigen::Vector3d::Zero();
    weighted[p.code] += p.sin_angle * p.midpoint;
    weights[p.code] += p.sin_angle;
    EXPECT_GT(p.sin_angle, 0.0);
    EXPECT_LT(p.ray_a, p.ray_b);
    const Eigen::Vector3d truth = scene.inventory[p.code].position;  // inventory sorted by payload: A, B, C
    EXPECT_NEAR(p.error_m, (p.midpoint - truth).norm(), 1e-12);
  }
  ASSERT_EQ(result.inventory.size(), 3u);
  for (int c = 0; c < 3; ++c) {
    const InventoryEstimate& e = result.inventory[c];
    ASSERT_EQ(e.status, InventoryStatus::kOk);
    EXPECT_EQ(count[c], e.pairs_used);
    EXPECT_LT((weighted[c] / weights[c] - e.position).norm(), 1e-9) << e.payload;
  }
}

TEST(PairErrors, BigCodesKeepADeterministicSubset) {
  const testing::SyntheticScene scene = Scene(40, 0.3);  // 780 pairs per code
  const AblationRun run = MakeRun(scene, "synthetic");
  EstimatorOptions options;
  const EstimateResult result = EstimatePositions(run.header, run.frames, options);
  PairErrorOptions some;
  some.max_pairs_per_code = 100;
  const std::vector<PairError> a = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, some);
  const std::vector<PairError> b = TriangulationPairErrors(run.header, run.frames, result, options, run.truth, some);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].midpoint, b[i].midpoint);
  std::map<int, int> per_code;
  for (const PairError& p : a) ++per_code[p.code];
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(per_code[c], 50);
    EXPECT_LT(per_code[c], 170);
  }
  // A code without a marker of its payload in the truth is skipped.
  std::vector<TruthMarker> partial = run.truth;
  partial.pop_back();
  for (const PairError& p : TriangulationPairErrors(run.header, run.frames, result, options, partial, some)) {
    EXPECT_NE(p.code, 2);
  }
}

TEST(ReportPlots, AblationPlotsAreNamedPngsWithData) {
  const testing::SyntheticScene scene = Scene(24, 0.5);
  std::vector<AblationRun> runs = {MakeRun(scene, "/tmp/some/run_a/")};
  AblationOptions options;
  options.pnp = {PnpMethod::kEpnp, PnpMethod::kIppe};
  const std::vector<AblationCell> cells = RunAblation(runs, options);
  const std::vector<ReportPlot> plots = AblationPlots(runs, {Trajectory(scene)}, cells, options);
  ASSERT_EQ(plots.size(), 3u);
  EXPECT_EQ(plots[0].file_name, "errors.png");
  EXPECT_EQ(plots[1].file_name, "pairs_sin_vs_error.png");
  EXPECT_EQ(plots[2].file_name, "trajectory.png");
  for (const ReportPlot& plot : plots) {
    const cv::Mat image = Decode(plot.png);
    ASSERT_FALSE(image.empty()) << plot.file_name;
    EXPECT_EQ(image.cols, 1200) << plot.file_name;
    EXPECT_EQ(image.rows, 800) << plot.file_name;
    EXPECT_GT(InkShare(image), 0.03) << plot.file_name;
  }
  // Same inputs, same bytes.
  EXPECT_EQ(AblationPlots(runs, {Trajectory(scene)}, cells, options)[1].png, plots[1].png);

  // Two runs: a trajectory per run, named after the run folders (a repeated name gets its index).
  runs.push_back(MakeRun(scene, "/elsewhere/run_a"));
  runs.push_back(MakeRun(scene, "weird name!"));
  const std::vector<ReportPlot> several =
      AblationPlots(runs, {Trajectory(scene), {}, {}}, RunAblation(runs, options), options);
  ASSERT_EQ(several.size(), 5u);
  EXPECT_EQ(several[2].file_name, "trajectory_run_a.png");
  EXPECT_EQ(several[3].file_name, "trajectory_run_a_1.png");
  EXPECT_EQ(several[4].file_name, "trajectory_weird_name_.png");
  EXPECT_FALSE(Decode(several[4].png).empty());  // no ground truth: estimates only
}

Json Row(int trial, int cell, const std::string& noise, const std::string& blur, const std::string& pnp, double mean,
         int located) {
  return {{"trial", trial},
          {"trials_total", 8},
          {"cell", cell},
          {"repeat", trial % 2},
          {"params", {{"sensor.noise_sigma", noise}, {"sensor.motion_blur_subframes", blur}}},
          {"seed", trial},
          {"keypoints", "datazone"},
          {"pnp", pnp},
          {"frames", 12},
          {"frames_with_pose", 12},
          {"codes", 10},
          {"located", located},
          {"mean_m", mean},
          {"sd_m", 0.0},
          {"median_m", mean},
          {"max_m", mean}};
}

TEST(ReportPlots, SweepPlotsOnePerParameter) {
  std::vector<Json> rows;
  const char* noise[] = {"1", "8"};
  const char* blur[] = {"1", "4"};
  for (int t = 0; t < 8; ++t) {
    const int cell = t / 2;
    const std::string n = noise[cell / 2], b = blur[cell % 2];
    rows.push_back(Row(t, cell, n, b, "epnp", 0.04 + 0.01 * cell + 0.001 * t, 4 + cell));
    rows.push_back(Row(t, cell, n, b, "ippe", 0.004 + 0.001 * cell, t == 7 ? 0 : 4));
  }
  const MergedSweep merged = MergeSweepRows(rows);
  const std::vector<ReportPlot> plots = SweepPlots(merged);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[0].file_name, "plot_sensor.noise_sigma.png");
  EXPECT_EQ(plots[1].file_name, "plot_sensor.motion_blur_subframes.png");
  for (const ReportPlot& plot : plots) {
    const cv::Mat image = Decode(plot.png);
    ASSERT_FALSE(image.empty());
    EXPECT_EQ(image.cols, 1200);
    EXPECT_EQ(image.rows, 800);
    EXPECT_GT(InkShare(image), 0.02);
  }
  EXPECT_EQ(SweepPlots(merged)[0].png, plots[0].png);
  // Values that are no numbers are categories.
  for (Json& row : rows)
    row["params"]["sensor.noise_sigma"] = row["params"]["sensor.noise_sigma"] == "1" ? "low" : "high";
  EXPECT_FALSE(Decode(SweepPlots(MergeSweepRows(rows))[0].png).empty());
  // Rows of several estimator methods become lines of their own.
  MergedSweep methods = merged;
  for (Json row : merged.rows) {
    row["method"] = "best";
    row["mean_m"] = row["mean_m"].get<double>() / 2;
    methods.rows.push_back(row);
  }
  const std::vector<ReportPlot> with_methods = SweepPlots(methods);
  ASSERT_EQ(with_methods.size(), 2u);
  EXPECT_FALSE(Decode(with_methods[0].png).empty());
  EXPECT_NE(with_methods[0].png, plots[0].png);
  EXPECT_EQ(SweepPlotFileName("a/b c"), "plot_a_b_c.png");
  EXPECT_EQ(SweepPlotFileName(".."), "plot__...png");
}

}  // namespace
}  // namespace yardstick
