// The report plots on synthetic detections (exact geometry, no images): the ablation report
// keeps the estimates the plots draw, the plots draw the report alone, and every plot is a PNG of
// the expected size (the Fig. 13 pair data themselves: pair_errors_test.cc).
#include "eval/report_plots.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "estimator/position/dbscan.h"
#include "eval/pair_errors.h"
#include "tests/eval/synthetic_flight.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

using eval_testing::Scene;
using eval_testing::Truth;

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

TEST(ReportPlotsTest, AblationPlotsAreNamedPngsWithData) {
  const testing::SyntheticScene scene = Scene(24, 0.5);
  std::vector<AblationRun> runs = {MakeRun(scene, "/tmp/some/run_a/")};
  runs[0].truth_trajectory = Trajectory(scene);
  AblationOptions options;
  options.pnp = {PnpMethod::kEpnp, PnpMethod::kIppe};
  const AblationReport report = RunAblationReport(runs, options);
  const std::vector<ReportPlot> plots = AblationPlots(report);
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
  // Same report, same bytes.
  EXPECT_EQ(AblationPlots(report)[1].png, plots[1].png);

  // Two runs: a trajectory per run, named after the run folders (a repeated name gets its index).
  runs.push_back(MakeRun(scene, "/elsewhere/run_a"));  // no truth trajectory
  runs.push_back(MakeRun(scene, "weird name!"));
  const std::vector<ReportPlot> several = AblationPlots(RunAblationReport(runs, options));
  ASSERT_EQ(several.size(), 5u);
  EXPECT_EQ(several[2].file_name, "trajectory_run_a.png");
  EXPECT_EQ(several[3].file_name, "trajectory_run_a_1.png");
  EXPECT_EQ(several[4].file_name, "trajectory_weird_name_.png");
  EXPECT_FALSE(Decode(several[4].png).empty());  // no ground truth: estimates only
}

// The plots' data are the Proposed (data zone) cell's own estimates: the same trajectory, DBSCAN
// labels and Fig. 13 pairs a separate estimator call gives, and the same located count the
// table prints.
TEST(AblationReportTest, KeepsTheProposedCellsEstimatesForThePlots) {
  const testing::SyntheticScene scene = Scene(40, 0.5);
  std::vector<AblationRun> runs = {MakeRun(scene, "a"), MakeRun(Scene(20, 0.4), "b")};
  runs[1].truth_trajectory = Trajectory(Scene(20, 0.4));
  AblationOptions options;
  options.pnp = {PnpMethod::kIppe, PnpMethod::kEpnp};
  options.pair_sample_points = 120;  // 20 pairs a code: fewer than run a's
  const AblationReport report = RunAblationReport(runs, options);
  ASSERT_EQ(report.runs.size(), 2u);
  EXPECT_EQ(report.cells.size(), 16u);
  EXPECT_FALSE(report.beyond.empty());
  for (size_t p = 0; p < options.pnp.size(); ++p) {
    EstimatorOptions proposed;
    proposed.keypoints = KeypointSet::kDataZone;
    proposed.pnp = options.pnp[p];
    proposed.use_dbscan = proposed.use_correction = true;
    proposed.dbscan_eps = options.dbscan_eps;
    proposed.dbscan_min_pts = options.dbscan_min_pts;
    std::vector<EstimateResult> results;
    int located = 0;
    for (const AblationRun& run : runs) {
      results.push_back(EstimatePositions(run.header, run.frames, proposed));
      for (const InventoryEstimate& e : results.back().inventory) located += e.status == InventoryStatus::kOk;
    }
    PairErrorOptions sampling;
    sampling.max_pairs_per_code = std::max(20, options.pair_sample_points / std::max(1, located));
    const AblationCell* cell = nullptr;
    for (const AblationCell& c : report.cells) {
      if (std::string(c.variant->key) == "proposed" && c.keypoints == KeypointSet::kDataZone && c.pnp == proposed.pnp)
        cell = &c;
    }
    ASSERT_NE(cell, nullptr);
    int report_located = 0;
    for (size_t r = 0; r < runs.size(); ++r) {
      ASSERT_EQ(report.runs[r].proposed.size(), options.pnp.size());
      const ProposedSolverRun& kept = report.runs[r].proposed[p];
      EXPECT_EQ(kept.pnp, proposed.pnp);
      report_located += kept.located;
      std::vector<const FrameEstimate*> posed;
      for (const FrameEstimate& f : results[r].frames) {
        if (f.pose.status == FramePoseStatus::kOk) posed.push_back(&f);
      }
      ASSERT_EQ(kept.trajectory.size(), posed.size());
      for (size_t i = 0; i < posed.size(); ++i) {
        EXPECT_EQ(kept.trajectory[i].frame_index, posed[i]->frame_index);
        EXPECT_EQ(kept.trajectory[i].drone_position, posed[i]->pose.drone_position);
        bool noise = false;
        for (const FrameCodeEstimate& code : posed[i]->codes) noise = noise || code.label == kDbscanNoise;
        EXPECT_EQ(kept.trajectory[i].dbscan_noise, noise);
      }
      const std::vector<PairError> pairs =
          TriangulationPairErrors(runs[r].header, runs[r].frames, results[r], proposed, runs[r].truth, sampling);
      ASSERT_EQ(kept.pairs.size(), pairs.size());
      for (size_t i = 0; i < pairs.size(); ++i) {
        EXPECT_EQ(kept.pairs[i].sin_angle, pairs[i].sin_angle);
        EXPECT_EQ(kept.pairs[i].error_m, pairs[i].error_m);
      }
    }
    EXPECT_EQ(report_located, located);
    EXPECT_EQ(report_located, cell->errors.count);  // the table's "located" for this cell
    EXPECT_LT(static_cast<int64_t>(report.runs[0].proposed[p].pairs.size()),
              report.runs[0].proposed[p].pairs_total);  // subsampled
  }
  // The runs' truth trajectories travel with the report, for trajectory.png.
  EXPECT_TRUE(report.runs[0].truth_trajectory.empty());
  ASSERT_EQ(report.runs[1].truth_trajectory.size(), 20u);
  EXPECT_EQ(report.runs[1].truth_trajectory[7].T_world_camera.matrix(),
            runs[1].truth_trajectory[7].T_world_camera.matrix());
}

// A report made by hand, without detections: the plots draw it and nothing else, and every
// edit shows in the plot it belongs to.
TEST(ReportPlotsTest, DrawOnlyTheReport) {
  const testing::SyntheticScene scene = Scene(24, 0.5);
  std::vector<AblationRun> runs = {MakeRun(scene, "run")};
  runs[0].truth_trajectory = Trajectory(scene);
  AblationOptions options;
  options.pnp = {PnpMethod::kIppe};
  const AblationReport report = RunAblationReport(runs, options);
  const std::vector<ReportPlot> plots = AblationPlots(report);
  ASSERT_EQ(plots.size(), 3u);

  AblationReport moved = report;  // one drone position 0.5 m off: only the trajectory changes
  ASSERT_FALSE(moved.runs[0].proposed[0].trajectory.empty());
  moved.runs[0].proposed[0].trajectory[3].drone_position.x() += 0.5;
  std::vector<ReportPlot> edited = AblationPlots(moved);
  EXPECT_EQ(edited[0].png, plots[0].png);
  EXPECT_EQ(edited[1].png, plots[1].png);
  EXPECT_NE(edited[2].png, plots[2].png);

  AblationReport noise = report;  // a frame relabelled DBSCAN noise
  noise.runs[0].proposed[0].trajectory[5].dbscan_noise = !noise.runs[0].proposed[0].trajectory[5].dbscan_noise;
  EXPECT_NE(AblationPlots(noise)[2].png, plots[2].png);

  AblationReport pairs = report;  // Fig. 13 draws the report's pairs
  ASSERT_FALSE(pairs.runs[0].proposed[0].pairs.empty());
  pairs.runs[0].proposed[0].pairs.resize(pairs.runs[0].proposed[0].pairs.size() / 2);
  edited = AblationPlots(pairs);
  EXPECT_EQ(edited[0].png, plots[0].png);
  EXPECT_NE(edited[1].png, plots[1].png);
  EXPECT_EQ(edited[2].png, plots[2].png);

  AblationReport errors = report;  // errors.png draws the cells' per-code errors
  for (AblationCell& cell : errors.cells) {
    for (CodeScore& s : cell.per_code) {
      if (s.error_m) *s.error_m *= 3.0;
    }
  }
  edited = AblationPlots(errors);
  EXPECT_NE(edited[0].png, plots[0].png);
  EXPECT_EQ(edited[1].png, plots[1].png);

  AblationReport truth = report;  // the truth trajectory is the report's too
  truth.runs[0].truth_trajectory.clear();
  EXPECT_NE(AblationPlots(truth)[2].png, plots[2].png);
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

TEST(ReportPlotsTest, SweepPlotsOnePerParameter) {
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
