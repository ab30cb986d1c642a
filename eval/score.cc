#include "eval/score.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Cholesky>

#include "core/payload.h"
#include "core/pose.h"
#include "core/run_folder.h"
#include "core/statistics.h"
#include "core/string_printf.h"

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

std::optional<ErrorStats> SurveyedErrorStats(const std::vector<CodeScore>& codes) {
  std::vector<double> errors;
  for (const CodeScore& code : codes) {
    if (code.surveyed_error_m) errors.push_back(*code.surveyed_error_m);
  }
  if (errors.empty()) return std::nullopt;
  return ComputeErrorStats(std::move(errors));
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

Eigen::Vector3d ReferenceFloorPosition(const Pose& T_world_true, double true_side_m, const Pose& T_world_surveyed,
                                       double surveyed_side_m, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d in_marker = T_world_true.inverse(Eigen::Isometry) * p_world;
  return T_world_surveyed * (in_marker * (surveyed_side_m / true_side_m));
}

ScoreReport ScoreEstimate(const std::vector<TruthMarker>& truth, const std::vector<EstimatedPosition>& estimate) {
  // The first ground code is the reference of the floor; none when it agrees with its payload.
  std::optional<std::pair<Pose, double>> surveyed;
  const TruthMarker* reference = nullptr;
  for (const TruthMarker& marker : truth) {
    if (!marker.ground) continue;
    const PayloadParseResult parsed = ParsePayload(marker.payload);
    if (!parsed.payload || parsed.payload->kind != PayloadKind::kGround) break;
    const GroundPayload& payload = parsed.payload->ground;
    const Pose T_surveyed = GroundMarkerPose(payload);
    const double side = payload.side_mm / 1000.0;
    if (!T_surveyed.isApprox(marker.T_world_marker, 1e-12) || std::abs(side - marker.side_m) > 1e-12) {
      surveyed.emplace(T_surveyed, side);
      reference = &marker;
    }
    break;
  }
  std::vector<double> floors;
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
        if (reference && marker.side_m > 0.0) {
          const Eigen::Vector3d p = marker.T_world_marker.translation();
          score.reference_floor_m = (ReferenceFloorPosition(reference->T_world_marker, reference->side_m,
                                                            surveyed->first, surveyed->second, p) -
                                     p)
                                        .norm();
          floors.push_back(*score.reference_floor_m);
        }
        if (marker.surveyed_position)
          score.surveyed_error_m = (found->second->position - *marker.surveyed_position).norm();
      }
    }
    report.codes.push_back(score);
  }
  for (const EstimatedPosition& code : estimate) report.unknown_payloads += known.count(code.payload) == 0;
  report.errors = ComputeErrorStats(errors);
  report.surveyed_errors = SurveyedErrorStats(report.codes);
  if (!floors.empty()) report.reference_floor = ComputeErrorStats(floors);
  return report;
}

ScoreReport ScoreRunEstimate(const std::filesystem::path& run_dir, const std::vector<EstimatedPosition>& estimate) {
  ScoreReport report = ScoreEstimate(ReadRunTruth(run_dir), estimate);
  report.world = RunFolder(run_dir).ReadWorld();
  return report;
}

Json ScoreReportJson(const ScoreReport& report) {
  Json codes = Json::array();
  for (const CodeScore& code : report.codes) {
    codes.push_back({{"marker", code.marker_id},
                     {"payload", code.payload},
                     {"status", code.status},
                     {"error_m", code.error_m ? Json(*code.error_m) : Json(nullptr)}});
    if (code.surveyed_error_m) codes.back()["surveyed_error_m"] = *code.surveyed_error_m;
    if (code.reference_floor_m) codes.back()["reference_floor_m"] = *code.reference_floor_m;
  }
  const auto stats = [](const ErrorStats& e) {
    return Json{{"mean", e.mean}, {"sd", e.sd}, {"median", e.median}, {"p90", e.p90}, {"max", e.max}};
  };
  const ErrorStats& e = report.errors;
  Json out = {{"located", e.count},
              {"codes", static_cast<int>(report.codes.size())},
              // null, not zeros (a perfect score), when nothing was located: there is no error.
              {"error_m", e.count > 0 ? stats(e) : Json(nullptr)},
              {"unknown_payloads", report.unknown_payloads},
              {"per_code", codes}};
  if (report.surveyed_errors) out["surveyed_error_m"] = stats(*report.surveyed_errors);
  if (report.reference_floor) out["reference_floor_m"] = stats(*report.reference_floor);
  out["world"] = report.world ? WorldToJson(*report.world) : Json();
  return out;
}

std::string ScoreTable(const ScoreReport& report) {
  std::string table = StringPrintf("%-8s %-32s %-18s %s\n", "marker", "payload", "status", "error (m)");
  for (const CodeScore& code : report.codes) {
    const std::string error = code.error_m ? StringPrintf("%.4f", *code.error_m) : "-";
    table += StringPrintf("%-8s %-32s %-18s %s\n", code.marker_id.c_str(), code.payload.c_str(), code.status.c_str(),
                          error.c_str());
  }
  const ErrorStats& e = report.errors;
  if (e.count == 0) {
    table += StringPrintf("located 0 of %zu inventory codes: no error to report\n", report.codes.size());
  } else {
    table += StringPrintf(
        "located %d of %zu inventory codes: error mean %.4f m, SD %.4f m, median %.4f m, p90 %.4f m, max %.4f m\n",
        e.count, report.codes.size(), e.mean, e.sd, e.median, e.p90, e.max);
  }
  if (const std::optional<ErrorStats>& s = report.surveyed_errors) {
    table += StringPrintf("against the surveyed positions (%d codes): error mean %.4f m, SD %.4f m, median %.4f m\n",
                          s->count, s->mean, s->sd, s->median);
  }
  if (const std::optional<ErrorStats>& f = report.reference_floor) {
    table += StringPrintf(
        "reference floor (the reference code's survey and print errors alone, for a perfect estimator; %d codes): "
        "mean %.4f m; this estimate is %.2fx it\n",
        f->count, f->mean, e.mean / std::max(f->mean, 1e-12));
  }
  if (report.unknown_payloads > 0) {
    table += StringPrintf("%d estimated payloads match no marker of the run\n", report.unknown_payloads);
  }
  table += "world: " +
           (report.world ? DescribeWorlds({report.world}).front()
                         : "not recorded (real video, or a run folder from before manifest.json named its world)") +
           "\n";
  return table;
}

}  // namespace yardstick
