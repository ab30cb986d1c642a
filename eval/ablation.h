#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/json_io.h"
#include "core/pose.h"
#include "core/world.h"
#include "estimator/detection.h"
#include "estimator/pose/pnp.h"
#include "estimator/position/reference_prior.h"
#include "estimator/position_estimator.h"
#include "eval/pair_errors.h"
#include "eval/run_truth.h"
#include "eval/score.h"

namespace yardstick {

// The paper's four variants (docs/design/contract.md §5).
struct AblationVariant {
  const char* name;  // as in the paper's Table 2
  const char* key;   // as in files
  bool dbscan;
  bool correction;
};
inline constexpr AblationVariant kAblationVariants[] = {
    {"Base", "base", false, false},
    {"Proposed", "proposed", true, true},
    {"w/o DBSCAN", "without_dbscan", false, true},
    {"w/o Correction", "without_correction", true, false},
};

// The paper's Table 2 (mean, SD of the error in metres) for a variant and keypoint set.
struct PaperFigure {
  double mean;
  double sd;
};
PaperFigure PaperTable2(const AblationVariant& variant, KeypointSet keypoints);

// One run's detections (one front-half pass) and its ground truth.
struct AblationRun {
  std::filesystem::path run_dir;
  DetectionsHeader header;
  std::vector<FrameDetections> frames;
  std::vector<TruthMarker> truth;
  std::vector<TumPose> truth_trajectory;  // groundtruth.txt, one pose per frame; empty when the run has none
  std::optional<World> world;             // manifest.json's: the scene and field sources it was rendered in
};

// `eval ablation`'s input: every run folder read and checked first (markers, trajectory, frames),
// then one detection pass per run with the segmenter `segmenter_spec` on `jobs` threads.
std::vector<AblationRun> DetectAblationRuns(const std::vector<std::filesystem::path>& run_dirs,
                                            const std::string& segmenter_spec, int jobs, bool quiet);

struct AblationCell {
  const AblationVariant* variant = nullptr;
  KeypointSet keypoints = KeypointSet::kQuad;
  PnpMethod pnp = PnpMethod::kEpnp;
  ErrorStats errors;                // pooled: one sample per inventory code of every run
  int codes = 0;                    // inventory codes of all runs
  std::vector<CodeScore> per_code;  // run order, then markers.json order
  std::vector<std::string> per_code_run;
};

struct AblationOptions {
  std::vector<PnpMethod> pnp = {PnpMethod::kEpnp, PnpMethod::kIppe};
  double dbscan_eps = 0.2;
  int dbscan_min_pts = 3;
  // Fig. 13's sample: about this many ray pairs per solver, spread over the located codes (at
  // least 20 a code), so a long flight's pairs stay plottable.
  int pair_sample_points = 20000;
  // The best row's survey and print tolerances of the reference code (--reference-sd): the
  // typical ones, unless the world is known to be exact (paper_yard: 0,0,0,0,0).
  ReferencePrior reference_prior = TypicalReferencePrior();
  void Check() const;
};

// Beyond the paper (docs/design/best-estimator.md): rows that add one switch at a time, cumulatively,
// on top of Proposed / data zone / IPPE, on the same runs and detections as the cells above.
struct BeyondPaperRow {
  std::string name;  // "+ pose disambiguation", ...
  std::string key;   // "disambiguate", ... (files, regression keys beyond/<key>/...)
  EstimatorOptions options;
  ErrorStats errors;
  int codes = 0;
  int with_covariance = 0;  // located codes with a covariance
  int inside_95 = 0;        // ... whose true error lies inside their 95% ellipsoid
  // Planar-pose flips against ground truth: frames whose pose is farther from the true camera
  // rotation than IPPE's other solution, of the frames with two solutions (runs with a
  // truth trajectory only).
  int flips = 0;
  int frames_with_alternative = 0;
  std::vector<CodeScore> per_code;
  std::vector<std::string> per_code_run;
  double coverage() const { return with_covariance > 0 ? static_cast<double>(inside_95) / with_covariance : 0.0; }
  double flip_rate() const {
    return frames_with_alternative > 0 ? static_cast<double>(flips) / frames_with_alternative : 0.0;
  }
};

// The switches, cumulative: Proposed (data zone, IPPE), + disambiguation, + pattern points,
// + Ceres pose refinement, + O(n) rays, + Ceres reprojection position, + the inventory code's own
// pose, + reprojection consensus, + every reference code (= `--method best`).
std::vector<BeyondPaperRow> BeyondPaperRows(const AblationOptions& options);

// A frame the Proposed variant (data zone) posed: what trajectory.png draws.
struct TrajectoryPoint {
  int frame_index = 0;
  Eigen::Vector3d drone_position = Eigen::Vector3d::Zero();  // world
  bool dbscan_noise = false;  // DBSCAN labelled the frame noise for at least one inventory code
};

// The Proposed variant with data-zone keypoints on one run with one solver: the cell's own
// estimate, kept for the plots.
struct ProposedSolverRun {
  PnpMethod pnp = PnpMethod::kEpnp;
  std::vector<TrajectoryPoint> trajectory;  // posed frames, in frame order
  std::vector<PairError> pairs;             // Fig. 13's sample (options.pair_sample_points)
  int64_t pairs_total = 0;                  // pairs the located codes' triangulations averaged
  int located = 0;                          // inventory codes located
};

// What the report keeps of a run: no detections, no images.
struct AblationRunResults {
  std::filesystem::path run_dir;
  size_t frames = 0;
  std::string segmenter;
  std::vector<TumPose> truth_trajectory;
  std::optional<World> world;
  std::vector<ProposedSolverRun> proposed;  // one per options.pnp entry, in that order
};

// Everything `eval ablation` writes: the tables and the plots only draw it.
struct AblationReport {
  AblationOptions options;
  std::vector<AblationCell> cells;  // per solver: 4 variants x quad / data zone
  std::vector<BeyondPaperRow> beyond;
  std::vector<std::string> findings;         // AblationFindings(cells)
  std::vector<std::string> beyond_findings;  // BeyondPaperFindings(cells, beyond)
  std::vector<AblationRunResults> runs;      // input order
};

// Runs each estimator configuration once per run: the eight variants (4 x quad / data zone)
// for each PnP solver and the beyond-paper rows, from the runs' detections alone.
AblationReport RunAblationReport(const std::vector<AblationRun>& runs, const AblationOptions& options);

// The qualitative checks, as sentences: data zone better than quad? Proposed <= Base? ...
std::vector<std::string> AblationFindings(const std::vector<AblationCell>& cells);

// The PnP solvers of the cells, in the order they first appear.
std::vector<PnpMethod> SolversOf(const std::vector<AblationCell>& cells);

// Sentences on the beyond-paper rows against the acceptance targets of docs/design/best-estimator.md.
std::vector<std::string> BeyondPaperFindings(const std::vector<AblationCell>& cells,
                                             const std::vector<BeyondPaperRow>& rows);

// ablation.md (Table 2 layout, the paper's figures beside ours), ablation.csv, ablation.json;
// with beyond-paper rows, a section after Table 2, rows after the cells in the CSV (variant
// `beyond/<key>`, no paper figures) and a `beyond_paper` list in the JSON.
std::string AblationMarkdown(const AblationReport& report);
std::string AblationCsv(const AblationReport& report);
Json AblationJson(const AblationReport& report);

}  // namespace yardstick
