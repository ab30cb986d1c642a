#include "eval/score.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Cholesky>

#include "core/statistics.h"

namespace yardstick {

ErrorStats ComputeErrorStats(std::vector<double> errors) {
  ErrorStats stats;
  stats.count = static_cast<int>(errors.size());
  if (errors.empty()) return stats;
  std::sort(errors.begin(), errors.end());
  double sum = 0.0;
  for (double e : errors) sum += e;
  stats.mean = sum / errors.size();
  double squares = 0.0;
  for (double e : errors) squares += (e - stats.mean) * (e - stats.mean);
  stats.sd = errors.size() > 1 ? std::sqrt(squares / (errors.size() - 1)) : 0.0;
  stats.median = Quantile(errors, 0.5);
  stats.p90 = Quantile(errors, 0.9);
  stats.max = errors.back();
  return stats;
}

std::vector<EstimatedPosition> ToEstimatedPositions(const std::vector<InventoryEstimate>& inventory) {
  std::vector<EstimatedPosition> estimated;
  for (const InventoryEstimate& code : inventory) {
    EstimatedPosition e;
    e.payload = code.payload;
    e.status = std::string(ToString(code.status));
    e.position = code.position;
    e.frames_used = code.frames_used;
    e.pairs_used = code.pairs_used;
    e.has_covariance = code.has_covariance;
    e.covariance = code.covariance;
    estimated.push_back(e);
  }
  return estimated;
}

ScoreReport ScoreEstimate(const std::vector<TruthMarker>& truth, const std::vector<EstimatedPosition>& estimate) {
  std::map<std::string, const EstimatedPosition*> by_payload;
  for (const EstimatedPosition& code : estimate) by_payload[code.payload] = &code;
  ScoreReport report;
  std::vector<double> errors;
  std::set<std::string> known;
  for (const TruthMarker& marker : truth) {
    known.insert(marker.payload);
    if (marker.ground) continue;
    CodeScore score;
    score.marker_id = marker.id;
    score.payload = marker.payload;
    const auto found = by_payload.find(marker.payload);
    if (found == by_payload.end()) {
      score.status = "not_seen";
    } else {
      score.status = found->second->status;
      if (found->second->status == "ok") {
        const Eigen::Vector3d error = found->second->position - marker.T_world_marker.translation();
        score.error_m = error.norm();
        if (found->second->has_covariance) {
          const Eigen::LDLT<Eigen::Matrix3d> ldlt(found->second->covariance);
          if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
            const double d2 = error.dot(ldlt.solve(error));
            if (std::isfinite(d2) && d2 >= 0.0) score.mahalanobis2 = d2;
          }
        }
        errors.push_back(*score.error_m);
      }
    }
    report.codes.push_back(score);
  }
  for (const EstimatedPosition& code : estimate) report.unknown_payloads += known.count(code.payload) == 0;
  report.errors = ComputeErrorStats(errors);
  return report;
}

}  // namespace yardstick
