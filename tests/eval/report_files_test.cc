// The report folders' files (eval/report_files.h): their names, in order, and bytes equal to
// what the single writers give, so writing the list is writing the report.
#include "eval/report_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "core/pose.h"

namespace yardstick {
namespace {

std::vector<std::string> Names(const std::vector<OutputFile>& files) {
  std::vector<std::string> names;
  for (const OutputFile& file : files) names.push_back(file.name);
  return names;
}

std::string Bytes(const std::vector<uint8_t>& png) { return std::string(png.begin(), png.end()); }

// One solver, the eight cells with two codes each, a run of ten frames: small formulaic numbers.
AblationReport SmallReport() {
  AblationReport report;
  report.options.pnp = {PnpMethod::kIppe};
  for (size_t v = 0; v < std::size(kAblationVariants); ++v) {
    for (const KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
      AblationCell cell;
      cell.variant = &kAblationVariants[v];
      cell.keypoints = keypoints;
      cell.pnp = PnpMethod::kIppe;
      std::vector<double> errors;
      for (int c = 0; c < 2; ++c) {
        CodeScore score;
        score.marker_id = "I" + std::to_string(c);
        score.payload = "YS1:I:" + std::to_string(c);
        score.status = "ok";
        score.error_m = 0.01 * (1.0 + 0.3 * v + 0.5 * c) * (keypoints == KeypointSet::kQuad ? 1.5 : 1.0);
        errors.push_back(*score.error_m);
        cell.per_code.push_back(score);
        cell.per_code_run.push_back("run");
      }
      cell.codes = 2;
      cell.errors = ComputeErrorStats(errors);
      report.cells.push_back(cell);
    }
  }
  report.findings = AblationFindings(report.cells);
  AblationRunResults run;
  run.run_dir = "small_run";
  run.frames = 10;
  run.segmenter = "classical";
  for (int f = 0; f < 10; ++f) {
    Pose T_world_camera = Pose::Identity();
    T_world_camera.translation() = Eigen::Vector3d(std::cos(0.2 * f), std::sin(0.2 * f), 1.2);
    run.truth_trajectory.push_back({f / 30.0, T_world_camera});
  }
  ProposedSolverRun solver;
  solver.pnp = PnpMethod::kIppe;
  for (int f = 0; f < 10; ++f) {
    TrajectoryPoint point;
    point.frame_index = f;
    point.drone_position = run.truth_trajectory[f].T_world_camera.translation() + Eigen::Vector3d(0.01 * (f % 3), 0, 0);
    solver.trajectory.push_back(point);
  }
  for (int k = 0; k < 60; ++k) {
    PairError pair;
    pair.code = k % 2;
    pair.sin_angle = 0.05 + 0.9 * k / 60.0;
    pair.error_m = 0.002 / pair.sin_angle;
    solver.pairs.push_back(pair);
  }
  solver.pairs_total = 60;
  solver.located = 2;
  run.proposed.push_back(solver);
  report.runs.push_back(run);
  return report;
}

TEST(ReportFilesTest, AblationFilesAreTheWritersOutput) {
  const AblationReport report = SmallReport();
  const std::vector<OutputFile> files = AblationReportFiles(report);
  const std::vector<ReportPlot> plots = AblationPlots(report);
  ASSERT_FALSE(plots.empty());
  ASSERT_EQ(files.size(), 3 + plots.size());
  EXPECT_EQ(files[0].name, "ablation.md");
  EXPECT_EQ(files[0].bytes, AblationMarkdown(report));
  EXPECT_EQ(files[1].name, "ablation.csv");
  EXPECT_EQ(files[1].bytes, AblationCsv(report));
  EXPECT_EQ(files[2].name, "ablation.json");
  EXPECT_EQ(files[2].bytes, DumpJson(AblationJson(report)));
  for (size_t i = 0; i < plots.size(); ++i) {
    EXPECT_EQ(files[3 + i].name, plots[i].file_name);
    EXPECT_EQ(files[3 + i].bytes, Bytes(plots[i].png)) << plots[i].file_name;
    EXPECT_GT(files[3 + i].bytes.size(), 8u);
    EXPECT_EQ(files[3 + i].bytes.substr(1, 3), "PNG") << plots[i].file_name;
  }
  EXPECT_EQ(Names(files), (std::vector<std::string>{"ablation.md", "ablation.csv", "ablation.json", "errors.png",
                                                    "pairs_sin_vs_error.png", "trajectory.png"}));
}

TEST(ReportFilesTest, SegmentationFilesAreTheWritersOutput) {
  std::vector<ImageSegmentation> images(2);
  images[0].index = 0;
  images[0].name = "images/000000.png";
  images[0].codes = images[0].codes_in_view = 3;
  images[0].decoded = images[0].decoded_in_view = 2;
  images[1].index = 1;
  images[1].name = "images/000001.png";
  images[1].codes = images[1].codes_in_view = 1;
  images[1].decoded = images[1].decoded_in_view = 1;
  images[1].spurious = 1;
  const SegmentationSummary summary = Summarise(images);
  SegmentationReportInfo info;
  info.source_kind = "dataset";
  info.source = "data/val";
  info.segmenter = "classical";
  const std::vector<OutputFile> files = SegmentationReportFiles(summary, info, images);
  EXPECT_EQ(Names(files), (std::vector<std::string>{"segmentation.md", "segmentation.json"}));
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].bytes, SegmentationMarkdown(summary, info));
  EXPECT_EQ(files[1].bytes, DumpJson(SegmentationJson(summary, info, images)));
  EXPECT_NE(files[1].bytes.find("images/000001.png"), std::string::npos);
}

// Two cells of one swept parameter, two trials each, one setting.
MergedSweep SmallSweep() {
  std::vector<Json> rows;
  for (int t = 0; t < 4; ++t) {
    rows.push_back({{"trial", t},
                    {"trials_total", 4},
                    {"cell", t / 2},
                    {"repeat", t % 2},
                    {"params", {{"sensor.noise_sigma", t / 2 ? "8" : "1"}}},
                    {"seed", 7 + t},
                    {"method", "paper"},
                    {"keypoints", "datazone"},
                    {"pnp", "ippe"},
                    {"frames", 6},
                    {"frames_with_pose", 6},
                    {"codes", 3},
                    {"located", 2 + t % 2},
                    {"mean_m", 0.01 + 0.002 * t},
                    {"sd_m", 0.0},
                    {"median_m", 0.01},
                    {"max_m", 0.02}});
  }
  return MergeSweepRows(rows);
}

TEST(ReportFilesTest, SweepMergeFilesAreTheWritersOutput) {
  const MergedSweep merged = SmallSweep();
  const std::vector<OutputFile> files = SweepMergeFiles(merged);
  const std::vector<ReportPlot> plots = SweepPlots(merged);
  ASSERT_EQ(plots.size(), 1u);
  EXPECT_EQ(Names(files),
            (std::vector<std::string>{"results.jsonl", "summary.json", SweepPlotFileName("sensor.noise_sigma")}));
  ASSERT_EQ(files.size(), 3u);
  // results.jsonl: a merged row per line, in merge order, each reading back to the same row.
  std::vector<Json> lines;
  for (size_t start = 0; start < files[0].bytes.size();) {
    const size_t end = files[0].bytes.find('\n', start);
    ASSERT_NE(end, std::string::npos);
    lines.push_back(Json::parse(files[0].bytes.substr(start, end - start)));
    start = end + 1;
  }
  EXPECT_EQ(lines, merged.rows);
  EXPECT_EQ(files[1].bytes, DumpJson(merged.summary));
  EXPECT_EQ(files[2].bytes, Bytes(plots[0].png));
}

}  // namespace
}  // namespace yardstick
