#include "eval/ablation.h"

#include <algorithm>

#include "core/error.h"
#include "core/option_error.h"
#include "core/pose.h"
#include "core/run_folder.h"
#include "detector/frame_sources.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "estimator/position/dbscan.h"
#include "estimator/position_estimator.h"

namespace yardstick {
namespace {

// The paper's variants for one solver; the Proposed variant on data-zone keypoints also keeps
// what the plots draw (trajectories, DBSCAN noise, Fig. 13's pairs), from the same estimates.
void RunSolverCells(const std::vector<AblationRun>& runs, const AblationOptions& options, PnpMethod pnp,
                    AblationReport& report) {
  for (const AblationVariant& variant : kAblationVariants) {
    for (const KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
      EstimatorOptions estimator;
      estimator.keypoints = keypoints;
      estimator.pnp = pnp;
      estimator.use_dbscan = variant.dbscan;
      estimator.use_correction = variant.correction;
      estimator.dbscan_eps = options.dbscan_eps;
      estimator.dbscan_min_pts = options.dbscan_min_pts;
      const bool for_plots = std::string(variant.key) == "proposed" && keypoints == KeypointSet::kDataZone;
      AblationCell cell;
      cell.variant = &variant;
      cell.keypoints = keypoints;
      cell.pnp = pnp;
      std::vector<double> errors;
      std::vector<EstimateResult> results;
      for (const AblationRun& run : runs) {
        EstimateResult result = EstimatePositions(run.header, run.frames, estimator);
        const ScoreReport score_report = ScoreEstimate(run.truth, ToEstimatedPositions(result.inventory));
        for (const CodeScore& score : score_report.codes) {
          if (score.error_m) errors.push_back(*score.error_m);
          cell.per_code.push_back(score);
          cell.per_code_run.push_back(run.run_dir.string());
        }
        cell.codes += static_cast<int>(score_report.codes.size());
        if (for_plots) results.push_back(std::move(result));
      }
      cell.errors = ComputeErrorStats(errors);
      report.cells.push_back(std::move(cell));
      if (!for_plots) continue;
      int located = 0;
      for (const EstimateResult& result : results) {
        for (const InventoryEstimate& e : result.inventory) located += e.status == InventoryStatus::kOk;
      }
      PairErrorOptions sampling;
      sampling.max_pairs_per_code = std::max<int64_t>(20, options.pair_sample_points / std::max(1, located));
      for (size_t r = 0; r < runs.size(); ++r) {
        ProposedSolverRun proposed;
        proposed.pnp = pnp;
        for (const FrameEstimate& frame : results[r].frames) {
          if (frame.pose.status != FramePoseStatus::kOk) continue;
          TrajectoryPoint point;
          point.frame_index = frame.frame_index;
          point.drone_position = frame.pose.drone_position;
          for (const FrameCodeEstimate& code : frame.codes) point.dbscan_noise |= code.label == kDbscanNoise;
          proposed.trajectory.push_back(point);
        }
        proposed.pairs =
            TriangulationPairErrors(runs[r].header, runs[r].frames, results[r], estimator, runs[r].truth, sampling);
        for (const InventoryEstimate& e : results[r].inventory) {
          if (e.status != InventoryStatus::kOk) continue;
          proposed.pairs_total += e.pairs_used;
          ++proposed.located;
        }
        report.runs[r].proposed.push_back(std::move(proposed));
      }
    }
  }
}

// The beyond-paper rows, scored; flips against each run's truth trajectory where it has one.
void RunBeyondPaperRows(const std::vector<AblationRun>& runs, std::vector<BeyondPaperRow>& rows) {
  for (BeyondPaperRow& row : rows) {
    std::vector<double> errors;
    for (const AblationRun& run : runs) {
      const EstimateResult result = EstimatePositions(run.header, run.frames, row.options);
      const ScoreReport report = ScoreEstimate(run.truth, ToEstimatedPositions(result.inventory));
      for (const CodeScore& score : report.codes) {
        if (score.error_m) errors.push_back(*score.error_m);
        if (score.mahalanobis2) {
          ++row.with_covariance;
          row.inside_95 += *score.mahalanobis2 <= kChiSquare3Dof95;
        }
        row.per_code.push_back(score);
        row.per_code_run.push_back(run.run_dir.string());
      }
      row.codes += static_cast<int>(report.codes.size());
      const std::vector<TumPose>& trajectory = run.truth_trajectory;
      for (const FrameEstimate& frame : result.frames) {
        const FramePose& pose = frame.pose;
        if (pose.status != FramePoseStatus::kOk || !pose.has_alternative) continue;
        if (frame.frame_index < 0 || frame.frame_index >= static_cast<int>(trajectory.size())) continue;
        const Eigen::Matrix3d& truth = trajectory[frame.frame_index].T_world_camera.linear();
        ++row.frames_with_alternative;
        row.flips += RotationAngle(pose.T_world_camera.linear(), truth) >
                     RotationAngle(pose.T_world_camera_alternative.linear(), truth);
      }
    }
    row.errors = ComputeErrorStats(errors);
  }
}

}  // namespace

PaperFigure PaperTable2(const AblationVariant& variant, KeypointSet keypoints) {
  const bool quad = keypoints == KeypointSet::kQuad;
  const std::string key = variant.key;
  if (key == "base") return quad ? PaperFigure{0.2040, 0.1081} : PaperFigure{0.1440, 0.1080};
  if (key == "proposed") return quad ? PaperFigure{0.1945, 0.0935} : PaperFigure{0.1193, 0.0744};
  if (key == "without_dbscan") return quad ? PaperFigure{0.2416, 0.1487} : PaperFigure{0.1798, 0.1494};
  return quad ? PaperFigure{0.2022, 0.0967} : PaperFigure{0.1463, 0.1106};
}

void AblationOptions::Check() const {
  if (pnp.empty()) throw OptionError("pnp", "is empty: give at least one solver");
  if (!(dbscan_eps > 0.0)) throw OptionError("dbscan_eps", "= " + std::to_string(dbscan_eps) + ": must be positive");
  if (dbscan_min_pts < 1)
    throw OptionError("dbscan_min_pts", "= " + std::to_string(dbscan_min_pts) + ": must be at least 1");
  if (pair_sample_points < 1)
    throw OptionError("pair_sample_points", "= " + std::to_string(pair_sample_points) + ": must be at least 1");
}

std::vector<BeyondPaperRow> BeyondPaperRows(const AblationOptions& options) {
  EstimatorOptions o;
  o.keypoints = KeypointSet::kDataZone;
  o.pnp = PnpMethod::kIppe;
  o.dbscan_eps = options.dbscan_eps;
  o.dbscan_min_pts = options.dbscan_min_pts;
  o.keep_pose_alternatives = true;
  std::vector<BeyondPaperRow> rows;
  auto add = [&](const char* name, const char* key) {
    BeyondPaperRow row;
    row.name = name;
    row.key = key;
    row.options = o;
    rows.push_back(std::move(row));
  };
  add("Proposed (data zone, IPPE)", "proposed");
  o.disambiguate_pose = true;
  add("+ pose disambiguation", "disambiguate");
  o.keypoints = KeypointSet::kPatterns;
  add("+ pattern points", "patterns");
  o.refine_pose = true;
  add("+ Ceres pose refinement", "refine_pose");
  o.position = PositionMethod::kRays;
  add("+ O(n) rays", "rays");
  o.position = PositionMethod::kReprojection;
  add("+ Ceres reprojection position", "reprojection");
  o.fuse_code_pose = true;
  add("+ inventory code's own pose", "own_pose");
  o.reprojection_consensus = true;
  add("+ reprojection consensus", "consensus");
  o.references.all_references = true;
  add("+ every reference code", "all_references");
  o.self_calibrate = true;
  o.reference_prior = options.reference_prior;
  add("+ self-calibration, survey prior", "calibration");
  o.rolling_shutter = true;
  add("+ rolling-shutter poses and rays (best)", "best");
  return rows;
}

AblationReport RunAblationReport(const std::vector<AblationRun>& runs, const AblationOptions& options) {
  options.Check();
  AblationReport report;
  report.options = options;
  for (const AblationRun& run : runs) {
    AblationRunResults results;
    results.run_dir = run.run_dir;
    results.frames = run.frames.size();
    results.segmenter = run.header.segmenter;
    results.truth_trajectory = run.truth_trajectory;
    results.world = run.world;
    report.runs.push_back(std::move(results));
  }
  for (const PnpMethod pnp : options.pnp) RunSolverCells(runs, options, pnp, report);
  report.beyond = BeyondPaperRows(options);  // docs/design/best-estimator.md
  RunBeyondPaperRows(runs, report.beyond);
  report.findings = AblationFindings(report.cells);
  report.beyond_findings = BeyondPaperFindings(report.cells, report.beyond);
  return report;
}

std::vector<AblationRun> DetectAblationRuns(const std::vector<std::filesystem::path>& run_dirs,
                                            const std::string& segmenter_spec, int jobs, bool quiet) {
  std::vector<AblationRun> runs;
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const std::filesystem::path& run_dir : run_dirs) {
    AblationRun run;
    run.run_dir = run_dir;
    run.truth = ReadRunTruth(run_dir);
    run.truth_trajectory = RunFolder(run_dir).ReadTruthTrajectoryIfAny();
    run.world = RunFolder(run_dir).ReadWorld();
    sources.push_back(OpenRunFolderFrames(run_dir));
    runs.push_back(std::move(run));
  }
  FrontHalfOptions front;
  front.jobs = jobs;
  front.quiet = quiet;
  for (size_t i = 0; i < runs.size(); ++i) {
    // One detection pass per run; every variant and solver reuses it.
    DetectionPass pass = DetectAll(*sources[i], *MakeSegmenter(segmenter_spec, runs[i].run_dir), front);
    runs[i].header = std::move(pass.header);
    runs[i].frames = std::move(pass.frames);
  }
  return runs;
}

}  // namespace yardstick
