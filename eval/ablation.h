#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "estimator/detection.h"
#include "estimator/pnp.h"
#include "eval/run_truth.h"
#include "eval/score.h"

namespace yardstick {

// The paper's four variants (DESIGN.md §5).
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
};

struct AblationCell {
  const AblationVariant* variant = nullptr;
  KeypointSet keypoints = KeypointSet::kQuad;
  PnpMethod pnp = PnpMethod::kEpnp;
  ErrorStats errors;            // pooled: one sample per inventory code of every run
  int codes = 0;                // inventory codes of all runs
  std::vector<CodeScore> per_code;  // run order, then markers.json order
  std::vector<std::string> per_code_run;
};

struct AblationOptions {
  std::vector<PnpMethod> pnp = {PnpMethod::kEpnp, PnpMethod::kIppe};
  double dbscan_eps = 0.2;
  int dbscan_min_pts = 3;
  void Check() const;
};

// Eight variants (4 x quad/data zone) for each PnP solver, from the runs' detections alone.
std::vector<AblationCell> RunAblation(const std::vector<AblationRun>& runs, const AblationOptions& options);

// The qualitative checks, as sentences: data zone better than quad? Proposed <= Base? ...
std::vector<std::string> AblationFindings(const std::vector<AblationCell>& cells);

// ablation.md (Table 2 layout, the paper's figures beside ours), ablation.csv, ablation.json.
std::string AblationMarkdown(const std::vector<AblationCell>& cells, const std::vector<std::string>& findings,
                             const std::vector<AblationRun>& runs);
std::string AblationCsv(const std::vector<AblationCell>& cells);
Json AblationJson(const std::vector<AblationCell>& cells, const std::vector<std::string>& findings,
                  const std::vector<AblationRun>& runs);

}  // namespace yardstick
