#include "eval/ablation.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "estimator/position_estimator.h"

namespace yardstick {
namespace {

const AblationCell* Find(const std::vector<AblationCell>& cells, const char* variant_key, KeypointSet keypoints,
                         PnpMethod pnp) {
  for (const AblationCell& cell : cells) {
    if (std::string(cell.variant->key) == variant_key && cell.keypoints == keypoints && cell.pnp == pnp) return &cell;
  }
  return nullptr;
}

std::string Fixed(double v, int digits = 4) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

std::vector<PnpMethod> SolversOf(const std::vector<AblationCell>& cells) {
  std::vector<PnpMethod> solvers;
  for (const AblationCell& cell : cells) {
    if (std::find(solvers.begin(), solvers.end(), cell.pnp) == solvers.end()) solvers.push_back(cell.pnp);
  }
  return solvers;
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
  if (pnp.empty()) throw InputError("--pnp: give at least one solver");
  if (!(dbscan_eps > 0.0)) throw InputError("--dbscan-eps = " + std::to_string(dbscan_eps) + ": must be positive");
  if (dbscan_min_pts < 1) throw InputError("--dbscan-min-pts = " + std::to_string(dbscan_min_pts) + ": must be at least 1");
}

std::vector<AblationCell> RunAblation(const std::vector<AblationRun>& runs, const AblationOptions& options) {
  options.Check();
  std::vector<AblationCell> cells;
  for (const PnpMethod pnp : options.pnp) {
    for (const AblationVariant& variant : kAblationVariants) {
      for (const KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
        EstimatorOptions estimator;
        estimator.keypoints = keypoints;
        estimator.pnp = pnp;
        estimator.use_dbscan = variant.dbscan;
        estimator.use_correction = variant.correction;
        estimator.dbscan_eps = options.dbscan_eps;
        estimator.dbscan_min_pts = options.dbscan_min_pts;
        AblationCell cell;
        cell.variant = &variant;
        cell.keypoints = keypoints;
        cell.pnp = pnp;
        std::vector<double> errors;
        for (const AblationRun& run : runs) {
          const EstimateResult result = EstimatePositions(run.header, run.frames, estimator);
          const ScoreReport report = ScoreEstimate(run.truth, ToEstimatedPositions(result.inventory));
          for (const CodeScore& score : report.codes) {
            if (score.error_m) errors.push_back(*score.error_m);
            cell.per_code.push_back(score);
            cell.per_code_run.push_back(run.run_dir.string());
          }
          cell.codes += static_cast<int>(report.codes.size());
        }
        cell.errors = ComputeErrorStats(errors);
        cells.push_back(std::move(cell));
      }
    }
  }
  return cells;
}

std::vector<std::string> AblationFindings(const std::vector<AblationCell>& cells) {
  std::vector<std::string> findings;
  for (const PnpMethod pnp : SolversOf(cells)) {
    const std::string solver(ToString(pnp));
    const AblationCell* pq = Find(cells, "proposed", KeypointSet::kQuad, pnp);
    const AblationCell* pd = Find(cells, "proposed", KeypointSet::kDataZone, pnp);
    const AblationCell* bd = Find(cells, "base", KeypointSet::kDataZone, pnp);
    const AblationCell* bq = Find(cells, "base", KeypointSet::kQuad, pnp);
    if (!pq || !pd || !bd || !bq) continue;
    const auto verdict = [](bool yes) { return yes ? std::string("yes") : std::string("no"); };
    findings.push_back(solver + ": data zone better than quad (Proposed)? " +
                       verdict(pd->errors.count > 0 && pd->errors.mean < pq->errors.mean) + " (" +
                       Fixed(pd->errors.mean) + " vs " + Fixed(pq->errors.mean) + " m)");
    findings.push_back(solver + ": Proposed <= Base (data zone)? " +
                       verdict(pd->errors.count > 0 && pd->errors.mean <= bd->errors.mean) + " (" +
                       Fixed(pd->errors.mean) + " vs " + Fixed(bd->errors.mean) + " m)");
    findings.push_back(solver + ": Proposed <= Base (quad)? " +
                       verdict(pq->errors.count > 0 && pq->errors.mean <= bq->errors.mean) + " (" +
                       Fixed(pq->errors.mean) + " vs " + Fixed(bq->errors.mean) + " m)");
    findings.push_back(solver + ": codes located (Proposed, data zone): " + std::to_string(pd->errors.count) + " of " +
                       std::to_string(pd->codes));
  }
  return findings;
}

std::string AblationMarkdown(const std::vector<AblationCell>& cells, const std::vector<std::string>& findings,
                             const std::vector<AblationRun>& runs) {
  std::ostringstream md;
  md << "# Ablation (the paper's Table 2 layout)\n\n";
  md << "Error of the estimated inventory positions in metres, pooled over every inventory code of "
     << runs.size() << " run(s), one sample per code located. Paper: Yoon et al. 2023, Table 2.\n\n";
  for (const PnpMethod pnp : SolversOf(cells)) {
    md << "## PnP: " << ToString(pnp) << "\n\n";
    md << "| Variant | Quad mean | Quad SD | Data zone mean | Data zone SD | located (quad / data zone) | Paper quad mean / SD | Paper data zone mean / SD |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const AblationVariant& variant : kAblationVariants) {
      const AblationCell* q = Find(cells, variant.key, KeypointSet::kQuad, pnp);
      const AblationCell* d = Find(cells, variant.key, KeypointSet::kDataZone, pnp);
      const PaperFigure pq = PaperTable2(variant, KeypointSet::kQuad);
      const PaperFigure pd = PaperTable2(variant, KeypointSet::kDataZone);
      md << "| " << variant.name << " | " << Fixed(q->errors.mean) << " | " << Fixed(q->errors.sd) << " | "
         << Fixed(d->errors.mean) << " | " << Fixed(d->errors.sd) << " | " << q->errors.count << "/" << q->codes << " / "
         << d->errors.count << "/" << d->codes << " | " << Fixed(pq.mean) << " / " << Fixed(pq.sd) << " | "
         << Fixed(pd.mean) << " / " << Fixed(pd.sd) << " |\n";
    }
    md << "\n";
  }
  md << "## Findings\n\n";
  for (const std::string& f : findings) md << "- " << f << "\n";
  md << "\n## Runs\n\n";
  for (const AblationRun& run : runs) {
    md << "- `" << run.run_dir.string() << "`: " << run.frames.size() << " frames, segmenter " << run.header.segmenter
       << "\n";
  }
  return md.str();
}

std::string AblationCsv(const std::vector<AblationCell>& cells) {
  std::ostringstream csv;
  csv << "variant,keypoints,pnp,mean_m,sd_m,median_m,p90_m,max_m,located,codes,paper_mean_m,paper_sd_m\n";
  for (const AblationCell& cell : cells) {
    const PaperFigure paper = PaperTable2(*cell.variant, cell.keypoints);
    const ErrorStats& e = cell.errors;
    csv << cell.variant->key << "," << ToString(cell.keypoints) << "," << ToString(cell.pnp) << ","
        << Fixed(e.mean, 6) << "," << Fixed(e.sd, 6) << "," << Fixed(e.median, 6) << "," << Fixed(e.p90, 6) << ","
        << Fixed(e.max, 6) << "," << e.count << "," << cell.codes << "," << Fixed(paper.mean) << "," << Fixed(paper.sd)
        << "\n";
  }
  return csv.str();
}

Json AblationJson(const std::vector<AblationCell>& cells, const std::vector<std::string>& findings,
                  const std::vector<AblationRun>& runs) {
  Json rows = Json::array();
  for (const AblationCell& cell : cells) {
    const PaperFigure paper = PaperTable2(*cell.variant, cell.keypoints);
    Json per_code = Json::array();
    for (size_t i = 0; i < cell.per_code.size(); ++i) {
      const CodeScore& s = cell.per_code[i];
      per_code.push_back({{"run", cell.per_code_run[i]},
                          {"marker", s.marker_id},
                          {"payload", s.payload},
                          {"status", s.status},
                          {"error_m", s.error_m ? Json(*s.error_m) : Json(nullptr)}});
    }
    const ErrorStats& e = cell.errors;
    rows.push_back({{"variant", cell.variant->key},
                    {"keypoints", std::string(ToString(cell.keypoints))},
                    {"pnp", std::string(ToString(cell.pnp))},
                    {"mean_m", e.mean},
                    {"sd_m", e.sd},
                    {"median_m", e.median},
                    {"p90_m", e.p90},
                    {"max_m", e.max},
                    {"located", e.count},
                    {"codes", cell.codes},
                    {"paper", {{"mean_m", paper.mean}, {"sd_m", paper.sd}}},
                    {"per_code", per_code}});
  }
  Json run_list = Json::array();
  for (const AblationRun& run : runs) {
    run_list.push_back({{"run", run.run_dir.string()}, {"frames", run.frames.size()}, {"segmenter", run.header.segmenter}});
  }
  return {{"format", "yardstick-ablation"}, {"version", 1}, {"runs", run_list}, {"cells", rows}, {"findings", findings}};
}

}  // namespace yardstick
