// ablation.md, ablation.csv, ablation.json and the findings: text from an AblationReport.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "eval/ablation.h"
#include "eval/ablation_flights.h"

namespace yardstick {
namespace {

const AblationCell* Find(const std::vector<AblationCell>& cells, const char* variant_key, KeypointSet keypoints,
                         PnpMethod pnp) {
  for (const AblationCell& cell : cells) {
    if (std::string(cell.variant->key) == variant_key && cell.keypoints == keypoints && cell.pnp == pnp) return &cell;
  }
  return nullptr;
}

std::vector<std::optional<World>> RunWorlds(const AblationReport& report) {
  std::vector<std::optional<World>> worlds;
  for (const AblationRunResults& run : report.runs) worlds.push_back(run.world);
  return worlds;
}

std::string Fixed(double v, int digits = 4) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

Json PerCodeJson(const std::vector<CodeScore>& scores, const std::vector<std::string>& runs, bool with_mahalanobis) {
  Json per_code = Json::array();
  for (size_t i = 0; i < scores.size(); ++i) {
    const CodeScore& s = scores[i];
    Json code = {{"run", runs[i]},
                 {"marker", s.marker_id},
                 {"payload", s.payload},
                 {"status", s.status},
                 {"error_m", s.error_m ? Json(*s.error_m) : Json(nullptr)}};
    if (with_mahalanobis) code["mahalanobis2"] = s.mahalanobis2 ? Json(*s.mahalanobis2) : Json(nullptr);
    if (s.surveyed_error_m) code["surveyed_error_m"] = *s.surveyed_error_m;
    per_code.push_back(std::move(code));
  }
  return per_code;
}

}  // namespace

std::vector<PnpMethod> SolversOf(const std::vector<AblationCell>& cells) {
  std::vector<PnpMethod> solvers;
  for (const AblationCell& cell : cells) {
    if (std::find(solvers.begin(), solvers.end(), cell.pnp) == solvers.end()) solvers.push_back(cell.pnp);
  }
  return solvers;
}

std::vector<std::string> BeyondPaperFindings(const std::vector<AblationCell>& cells,
                                             const std::vector<BeyondPaperRow>& rows) {
  std::vector<std::string> findings;
  if (rows.empty()) return findings;
  const BeyondPaperRow& best = rows.back();
  // The paper's Proposed on data zone, the better of the solvers in the table.
  const AblationCell* reference = nullptr;
  for (const AblationCell& cell : cells) {
    if (std::string(cell.variant->key) != "proposed" || cell.keypoints != KeypointSet::kDataZone ||
        cell.errors.count == 0)
      continue;
    if (!reference || cell.errors.mean < reference->errors.mean) reference = &cell;
  }
  if (reference && best.errors.count > 0) {
    const double proposed = reference->errors.mean;
    const double target = proposed < 0.02 ? proposed / 2.0 : std::min(0.03, proposed / 4.0);
    findings.push_back("best method: mean " + Fixed(best.errors.mean) + " m vs Proposed (data zone, " +
                       std::string(ToString(reference->pnp)) + ") " + Fixed(proposed) + " m: " +
                       Fixed(proposed / std::max(best.errors.mean, 1e-12), 1) + "x better; target <= " + Fixed(target) +
                       " m (" + (proposed < 0.02 ? "1/2, Proposed under 2 cm" : "1/4 and <= 0.03 m") +
                       "): " + (best.errors.mean <= target ? "met" : "not met"));
  }
  if (best.with_covariance > 0) {
    findings.push_back("best method: " + std::to_string(best.inside_95) + " of " +
                       std::to_string(best.with_covariance) + " located codes (" + Fixed(100.0 * best.coverage(), 1) +
                       "%) lie inside their 95% ellipsoid (target 90-99%)");
  }
  for (const BeyondPaperRow& row : rows) {
    if (row.frames_with_alternative == 0) continue;
    findings.push_back(row.name + ": planar-pose flips " + std::to_string(row.flips) + " of " +
                       std::to_string(row.frames_with_alternative) + " frames with two solutions (" +
                       Fixed(100.0 * row.flip_rate(), 2) + "%)");
  }
  return findings;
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

std::string AblationMarkdown(const AblationReport& report) {
  const std::vector<AblationCell>& cells = report.cells;
  const std::vector<BeyondPaperRow>& beyond = report.beyond;
  std::ostringstream md;
  md << "# Ablation (the paper's Table 2 layout)\n\n";
  md << "Error of the estimated inventory positions in metres, pooled over every inventory code of "
     << report.runs.size() << " run(s), one sample per code located. Paper: Yoon et al. 2023, Table 2.\n\n";
  md << "World (scene and the field sources on, docs/field-model.md):\n\n";
  for (const std::string& line : DescribeWorlds(RunWorlds(report))) md << "- " << line << "\n";
  md << "\n";
  for (const PnpMethod pnp : SolversOf(cells)) {
    md << "## PnP: " << ToString(pnp) << "\n\n";
    md << "| Variant | Quad mean | Quad SD | Data zone mean | Data zone SD | located (quad / data zone) | Paper quad "
          "mean / SD | Paper data zone mean / SD |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const AblationVariant& variant : kAblationVariants) {
      const AblationCell* q = Find(cells, variant.key, KeypointSet::kQuad, pnp);
      const AblationCell* d = Find(cells, variant.key, KeypointSet::kDataZone, pnp);
      const PaperFigure pq = PaperTable2(variant, KeypointSet::kQuad);
      const PaperFigure pd = PaperTable2(variant, KeypointSet::kDataZone);
      md << "| " << variant.name << " | " << Fixed(q->errors.mean) << " | " << Fixed(q->errors.sd) << " | "
         << Fixed(d->errors.mean) << " | " << Fixed(d->errors.sd) << " | " << q->errors.count << "/" << q->codes
         << " / " << d->errors.count << "/" << d->codes << " | " << Fixed(pq.mean) << " / " << Fixed(pq.sd) << " | "
         << Fixed(pd.mean) << " / " << Fixed(pd.sd) << " |\n";
    }
    md << "\n";
  }
  if (!beyond.empty()) {
    md << "## Beyond the paper (cumulative switches on Proposed, data zone, IPPE)\n\n";
    md << "Each row adds one switch to the row above (docs/design/best-estimator.md). Coverage: share of located codes "
          "whose true error lies inside their 95% ellipsoid (Mahalanobis^2 <= 7.815). Flips: frames whose pose is "
          "farther from the true camera rotation than IPPE's other solution.\n\n";
    md << "| Row | mean | SD | median | p90 | max | located | inside 95% ellipsoid | flips |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const BeyondPaperRow& row : beyond) {
      const ErrorStats& e = row.errors;
      md << "| " << row.name << " | " << Fixed(e.mean) << " | " << Fixed(e.sd) << " | " << Fixed(e.median) << " | "
         << Fixed(e.p90) << " | " << Fixed(e.max) << " | " << e.count << "/" << row.codes << " | ";
      if (row.with_covariance > 0) {
        md << row.inside_95 << "/" << row.with_covariance << " (" << Fixed(100.0 * row.coverage(), 1) << "%)";
      } else {
        md << "-";
      }
      md << " | ";
      if (row.frames_with_alternative > 0) {
        md << row.flips << "/" << row.frames_with_alternative << " (" << Fixed(100.0 * row.flip_rate(), 2) << "%)";
      } else {
        md << "-";
      }
      md << " |\n";
    }
    md << "\n";
  }
  md << FlightsMarkdown(report);  // only for several runs
  md << "## Findings\n\n";
  for (const std::string& f : report.findings) md << "- " << f << "\n";
  for (const std::string& f : report.beyond_findings) md << "- " << f << "\n";
  md << "\n## Runs\n\n";
  for (const AblationRunResults& run : report.runs) {
    md << "- `" << run.run_dir.string() << "`: " << run.frames << " frames, segmenter " << run.segmenter << "\n";
  }
  return md.str();
}

namespace {

// With surveyed positions in any run (docs/field-model.md §4): the error against them, in
// columns after the others; a report without any has none of them.
bool HasSurveyedPositions(const AblationReport& report) {
  for (const AblationCell& cell : report.cells) {
    if (SurveyedErrorStats(cell.per_code)) return true;
  }
  for (const BeyondPaperRow& row : report.beyond) {
    if (SurveyedErrorStats(row.per_code)) return true;
  }
  return false;
}

std::string SurveyedCsvColumns(const std::vector<CodeScore>& per_code) {
  const std::optional<ErrorStats> s = SurveyedErrorStats(per_code);
  if (!s) return ",,,,";
  return "," + Fixed(s->mean, 6) + "," + Fixed(s->sd, 6) + "," + Fixed(s->median, 6) + "," + std::to_string(s->count);
}

}  // namespace

std::string AblationCsv(const AblationReport& report) {
  const bool surveyed = HasSurveyedPositions(report);
  std::ostringstream csv;
  csv << "variant,keypoints,pnp,mean_m,sd_m,median_m,p90_m,max_m,located,codes,paper_mean_m,paper_sd_m";
  csv << (surveyed ? ",surveyed_mean_m,surveyed_sd_m,surveyed_median_m,surveyed_located\n" : "\n");
  for (const AblationCell& cell : report.cells) {
    const PaperFigure paper = PaperTable2(*cell.variant, cell.keypoints);
    const ErrorStats& e = cell.errors;
    csv << cell.variant->key << "," << ToString(cell.keypoints) << "," << ToString(cell.pnp) << "," << Fixed(e.mean, 6)
        << "," << Fixed(e.sd, 6) << "," << Fixed(e.median, 6) << "," << Fixed(e.p90, 6) << "," << Fixed(e.max, 6) << ","
        << e.count << "," << cell.codes << "," << Fixed(paper.mean) << "," << Fixed(paper.sd);
    csv << (surveyed ? SurveyedCsvColumns(cell.per_code) : "") << "\n";
  }
  for (const BeyondPaperRow& row : report.beyond) {
    const ErrorStats& e = row.errors;
    csv << "beyond/" << row.key << "," << ToString(row.options.keypoints) << "," << ToString(row.options.pnp) << ","
        << Fixed(e.mean, 6) << "," << Fixed(e.sd, 6) << "," << Fixed(e.median, 6) << "," << Fixed(e.p90, 6) << ","
        << Fixed(e.max, 6) << "," << e.count << "," << row.codes << ",,";
    csv << (surveyed ? SurveyedCsvColumns(row.per_code) : "") << "\n";
  }
  return csv.str();
}

namespace {

// The error statistics every ablation row carries, for the table and the regression check.
Json StatsJson(const ErrorStats& e, int codes) {
  return {{"mean_m", e.mean}, {"sd_m", e.sd},       {"median_m", e.median}, {"p90_m", e.p90},
          {"max_m", e.max},   {"located", e.count}, {"codes", codes}};
}

// "surveyed": the error against the surveyed positions, on rows of runs that have them.
void AddSurveyedJson(Json& row, const std::vector<CodeScore>& per_code) {
  const std::optional<ErrorStats> s = SurveyedErrorStats(per_code);
  if (!s) return;
  row["surveyed"] = {{"mean_m", s->mean}, {"sd_m", s->sd},   {"median_m", s->median},
                     {"p90_m", s->p90},   {"max_m", s->max}, {"located", s->count}};
}

}  // namespace

Json AblationJson(const AblationReport& report) {
  Json rows = Json::array();
  for (const AblationCell& cell : report.cells) {
    const PaperFigure paper = PaperTable2(*cell.variant, cell.keypoints);
    const Json per_code = PerCodeJson(cell.per_code, cell.per_code_run, /*with_mahalanobis=*/false);
    rows.push_back({{"variant", cell.variant->key},
                    {"keypoints", std::string(ToString(cell.keypoints))},
                    {"pnp", std::string(ToString(cell.pnp))}});
    rows.back().update(StatsJson(cell.errors, cell.codes));
    rows.back()["paper"] = {{"mean_m", paper.mean}, {"sd_m", paper.sd}};
    rows.back()["per_code"] = per_code;
    AddSurveyedJson(rows.back(), cell.per_code);
  }
  Json run_list = Json::array();
  for (const AblationRunResults& run : report.runs) {
    run_list.push_back({{"run", run.run_dir.string()},
                        {"frames", run.frames},
                        {"segmenter", run.segmenter},
                        {"world", run.world ? WorldToJson(*run.world) : Json()}});
  }
  Json out = {{"format", "yardstick-ablation"},
              {"version", 1},
              {"runs", run_list},
              {"world", DescribeWorlds(RunWorlds(report))},
              {"cells", rows},
              {"findings", report.findings}};
  if (!report.beyond.empty()) {
    Json extra = Json::array();
    for (const BeyondPaperRow& row : report.beyond) {
      const Json per_code = PerCodeJson(row.per_code, row.per_code_run, /*with_mahalanobis=*/true);
      extra.push_back({{"key", row.key},
                       {"name", row.name},
                       {"keypoints", std::string(ToString(row.options.keypoints))},
                       {"pnp", std::string(ToString(row.options.pnp))},
                       {"position", std::string(ToString(row.options.position))},
                       {"disambiguate_pose", row.options.disambiguate_pose},
                       {"refine_pose", row.options.refine_pose},
                       {"fuse_code_pose", row.options.fuse_code_pose},
                       {"consensus", row.options.reprojection_consensus},
                       {"all_references", row.options.references.all_references},
                       {"calibrate", row.options.self_calibrate},
                       {"rolling_shutter", row.options.rolling_shutter}});
      Json& entry = extra.back();
      entry.update(StatsJson(row.errors, row.codes));
      entry["with_covariance"] = row.with_covariance;
      entry["inside_95"] = row.inside_95;
      entry["coverage"] = row.coverage();
      entry["flips"] = row.flips;
      entry["frames_with_alternative"] = row.frames_with_alternative;
      entry["flip_rate"] = row.flip_rate();
      entry["per_code"] = per_code;
      AddSurveyedJson(entry, row.per_code);
    }
    out["beyond_paper"] = std::move(extra);
    Json all_findings = out["findings"];
    for (const std::string& f : report.beyond_findings) all_findings.push_back(f);
    out["findings"] = std::move(all_findings);
  }
  return out;
}

}  // namespace yardstick
