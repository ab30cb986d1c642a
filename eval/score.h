#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/json_io.h"
#include "core/world.h"
#include "estimator/estimate_io.h"
#include "estimator/position_estimator.h"
#include "eval/run_truth.h"

namespace yardstick {

struct CodeScore {
  std::string marker_id;
  std::string payload;
  std::string status;             // estimator status, or "not_seen" when the estimate lacks the code
  std::optional<double> error_m;  // Euclidean distance to the truth, when located
  // ... and to the code's surveyed (tape-measured) position, when the run has one
  // (docs/field-model.md §4: the paper scored against such positions).
  std::optional<double> surveyed_error_m;
  // e^T C^-1 e of the true error e under the estimate's covariance C, when it has one
  // (chi-square with 3 dof when C is calibrated: <= 7.815 inside the 95% ellipsoid).
  std::optional<double> mahalanobis2;
  // The reference floor: where a perfect estimator would put this code given only the reference
  // code's survey and print errors (its payload pose and side against its true ones), and how
  // far that is from the truth. What no method can remove with one reference code; present when
  // the run's first ground code is off its payload (ReferenceFloorPosition).
  std::optional<double> reference_floor_m;
};

// A perfect estimator's position of a code truly at `p_world` when the reference code truly
// lies at T_world_true with side true_side_m but its payload says T_world_surveyed and
// surveyed_side_m: everything it measures relative to the code, scaled by the believed size.
Eigen::Vector3d ReferenceFloorPosition(const Pose& T_world_true, double true_side_m, const Pose& T_world_surveyed,
                                       double surveyed_side_m, const Eigen::Vector3d& p_world);

// The 95% quantile of chi-square with 3 degrees of freedom.
inline constexpr double kChiSquare3Dof95 = 7.815;

struct ErrorStats {
  int count = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1), 0 for n < 2
  double median = 0.0;
  double p90 = 0.0;
  double max = 0.0;
};

struct ScoreReport {
  std::vector<CodeScore> codes;               // one per inventory marker of the run, in markers.json order
  ErrorStats errors;                          // over the located codes
  std::optional<ErrorStats> surveyed_errors;  // SurveyedErrorStats(codes)
  std::optional<ErrorStats> reference_floor;  // over the located codes that have one
  int unknown_payloads = 0;                   // estimated payloads that are no marker of the run
  std::optional<World> world;                 // the run's (RunFolder::ReadWorld), printed beside the figures
};

ErrorStats ComputeErrorStats(std::vector<double> errors);
// The statistics of the errors against the surveyed positions, over the codes that have one;
// none when no code has (a run without a survey error).
std::optional<ErrorStats> SurveyedErrorStats(const std::vector<CodeScore>& codes);

// The back half's per-code results in the form eval scores (as estimate.json would give them).
std::vector<EstimatedPosition> ToEstimatedPositions(const std::vector<InventoryEstimate>& inventory);

// `eval score --out`: the located count, error statistics and every code's status and error.
Json ScoreReportJson(const ScoreReport& report);

// What `eval score` prints: a line per code, then the statistics.
std::string ScoreTable(const ScoreReport& report);

// One sample per inventory code of the run.
ScoreReport ScoreEstimate(const std::vector<TruthMarker>& truth, const std::vector<EstimatedPosition>& estimate);
// ScoreEstimate against the run folder's markers.json, with its world (`eval score`).
ScoreReport ScoreRunEstimate(const std::filesystem::path& run_dir, const std::vector<EstimatedPosition>& estimate);

}  // namespace yardstick
