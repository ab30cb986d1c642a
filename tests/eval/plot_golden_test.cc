// Golden hashes of the ablation plots, drawn from a fixed hand-made AblationReport: a change to
// the chart renderer, the plots or the quantiles they draw shows here. The hash is of the
// decoded pixels, not of the PNG bytes, so a different zlib or PNG encoder does not fail it;
// a change of what is drawn, by one pixel, does. After an intended change, update the values
// from the failure message and say in the commit which pixels moved and why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/report_plots.h"

namespace yardstick {
namespace {

// FNV-1a over the image size and its BGR rows.
uint64_t PixelHash(const std::vector<uint8_t>& png) {
  const cv::Mat image = cv::imdecode(
      cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<uint8_t*>(png.data())), cv::IMREAD_COLOR);
  uint64_t hash = 1469598103934665603ull;
  const auto add = [&](uint8_t byte) {
    hash ^= byte;
    hash *= 1099511628211ull;
  };
  if (image.empty()) return 0;
  for (const int v : {image.cols, image.rows}) {
    for (int shift = 0; shift < 32; shift += 8) add(static_cast<uint8_t>(v >> shift));
  }
  for (int y = 0; y < image.rows; ++y) {
    const uint8_t* row = image.ptr<uint8_t>(y);
    for (int x = 0; x < image.cols * 3; ++x) add(row[x]);
  }
  return hash;
}

std::string Hex(uint64_t v) {
  char text[32];
  std::snprintf(text, sizeof(text), "0x%016llx", static_cast<unsigned long long>(v));
  return text;
}

// Two solvers, three codes, twenty frames: small numbers chosen by formula, no estimator.
AblationReport FixedReport() {
  AblationReport report;
  report.options.pnp = {PnpMethod::kEpnp, PnpMethod::kIppe};
  for (size_t p = 0; p < report.options.pnp.size(); ++p) {
    for (size_t v = 0; v < std::size(kAblationVariants); ++v) {
      for (const KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
        AblationCell cell;
        cell.variant = &kAblationVariants[v];
        cell.keypoints = keypoints;
        cell.pnp = report.options.pnp[p];
        std::vector<double> errors;
        for (int c = 0; c < 3; ++c) {
          CodeScore score;
          score.marker_id = "I" + std::to_string(c);
          score.payload = "YS1:I:" + std::to_string(c);
          score.status = "ok";
          const double e =
              (p == 0 ? 0.1 : 0.01) * (1.0 + 0.3 * v + 0.2 * c) * (keypoints == KeypointSet::kQuad ? 1.5 : 1.0);
          score.error_m = e;
          errors.push_back(e);
          cell.per_code.push_back(score);
          cell.per_code_run.push_back("run");
        }
        cell.codes = 3;
        cell.errors = ComputeErrorStats(errors);
        report.cells.push_back(cell);
      }
    }
  }
  AblationRunResults run;
  run.run_dir = "fixed_run";
  run.frames = 20;
  run.segmenter = "classical";
  for (int f = 0; f < 20; ++f) {
    const double a = 0.1 * f;
    Pose T_world_camera = Pose::Identity();
    T_world_camera.translation() = Eigen::Vector3d(std::cos(a), std::sin(a), 1.3);
    run.truth_trajectory.push_back({f / 30.0, T_world_camera});
  }
  for (size_t p = 0; p < report.options.pnp.size(); ++p) {
    ProposedSolverRun solver;
    solver.pnp = report.options.pnp[p];
    for (int f = 0; f < 20; f += 1 + static_cast<int>(p)) {
      TrajectoryPoint point;
      point.frame_index = f;
      const Eigen::Vector3d truth = run.truth_trajectory[f].T_world_camera.translation();
      point.drone_position =
          truth + Eigen::Vector3d(0.02 * std::sin(3.0 * f), 0.03 * std::cos(2.0 * f), 0.01 * (f % 3));
      point.dbscan_noise = f % 7 == 3;
      solver.trajectory.push_back(point);
    }
    // 240 pairs: enough per sin bin for the median and its 10-90% bars.
    for (int k = 0; k < 240; ++k) {
      PairError pair;
      pair.code = k % 3;
      pair.sin_angle = 0.05 + 0.6 * ((k * 37) % 240) / 240.0;
      const double spread = 0.5 + ((k * 101) % 17) / 8.0;
      pair.error_m = (p == 0 ? 0.02 : 0.004) * spread / (pair.sin_angle + 0.05);
      solver.pairs.push_back(pair);
    }
    solver.pairs_total = 600;
    solver.located = 3;
    run.proposed.push_back(solver);
  }
  report.runs.push_back(run);
  return report;
}

TEST(PlotGoldenTest, AblationPlotsPixelHashes) {
  const std::vector<ReportPlot> plots = AblationPlots(FixedReport());
  ASSERT_EQ(plots.size(), 3u);
  const uint64_t golden[] = {0xc59a5e6146392170ull, 0x34ba2d09563716a8ull, 0x1e4aa746344d4e2aull};
  // To look at what moved: YARDSTICK_GOLDEN_PLOTS=DIR writes the plots there.
  const char* dump = std::getenv("YARDSTICK_GOLDEN_PLOTS");
  for (size_t i = 0; i < plots.size(); ++i) {
    EXPECT_EQ(Hex(PixelHash(plots[i].png)), Hex(golden[i])) << plots[i].file_name;
    if (dump) {
      std::ofstream(std::filesystem::path(dump) / plots[i].file_name, std::ios::binary)
          .write(reinterpret_cast<const char*>(plots[i].png.data()), static_cast<std::streamsize>(plots[i].png.size()));
    }
  }
}

}  // namespace
}  // namespace yardstick
