#include "eval/regression_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"

namespace yardstick {
namespace {

bool HigherIsBetter(const std::string& key) {
  return key.size() >= 8 && key.compare(key.size() - 8, 8, "/located") == 0;
}

// Rows of a report with their key prefixes: the paper's cells and the beyond-the-paper rows.
std::vector<std::pair<std::string, const Json*>> AblationRows(const Json& ablation) {
  if (!ablation.contains("cells") || !ablation["cells"].is_array()) {
    throw InputError("report: ablation.json has no 'cells' list");
  }
  std::vector<std::pair<std::string, const Json*>> rows;
  for (const Json& cell : ablation["cells"]) {
    rows.emplace_back(cell.value("variant", "?") + "/" + cell.value("keypoints", "?") + "/" + cell.value("pnp", "?"),
                      &cell);
  }
  // Beyond-the-paper rows (docs/design/best-estimator.md), when the report has them.
  if (ablation.contains("beyond_paper") && ablation["beyond_paper"].is_array()) {
    for (const Json& row : ablation["beyond_paper"]) rows.emplace_back("beyond/" + row.value("key", "?"), &row);
  }
  return rows;
}

// The located codes' errors of a row (per_code entries with status ok and a number error_m).
std::vector<double> PerCodeErrors(const Json& row) {
  std::vector<double> errors;
  if (!row.contains("per_code") || !row["per_code"].is_array()) return errors;
  for (const Json& code : row["per_code"]) {
    if (code.is_object() && code.value("status", "") == "ok" && code.contains("error_m") && code["error_m"].is_number())
      errors.push_back(code["error_m"].get<double>());
  }
  return errors;
}

double Statistic(const std::string& figure, std::vector<double> values) {
  const double n = static_cast<double>(values.size());
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= n;
  if (figure == "mean_m") return mean;
  if (figure == "sd_m") {
    double squares = 0.0;
    for (double v : values) squares += (v - mean) * (v - mean);
    return values.size() > 1 ? std::sqrt(squares / (n - 1)) : 0.0;
  }
  std::sort(values.begin(), values.end());
  const size_t half = values.size() / 2;
  return values.size() % 2 ? values[half] : (values[half - 1] + values[half]) / 2;  // median_m
}

// Standard deviation of `figure` over bootstrap resamples of the codes' errors: how much the
// figure moves when the yard had drawn other codes of the same kind. Seeded by the key, so a
// baseline is remade bit for bit.
double BootstrapSpread(const std::string& figure, const std::vector<double>& errors, const std::string& key) {
  Rng rng = MakeItemRng(0, "baseline_bootstrap:" + key, 0);
  std::vector<double> sample(errors.size()), statistics;
  for (int b = 0; b < kBootstrapResamples; ++b) {
    for (double& v : sample)
      v = errors[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(errors.size()) - 1))];
    statistics.push_back(Statistic(figure, sample));
  }
  return Statistic("sd_m", statistics);
}

}  // namespace

double FigureTolerance(const std::string& figure, double value, const std::vector<double>& errors,
                       const std::string& key) {
  if (figure == "located") return kLocatedTolerance;
  const double magnitude = std::abs(value);
  if (errors.size() < 2) return std::max(kAbsoluteFloorM, kRelativeFloor * magnitude);
  const double spread = kSpreadMultiple * BootstrapSpread(figure, errors, key);
  return std::max(kAbsoluteFloorM, std::clamp(spread, kRelativeFloor * magnitude, kRelativeCap * magnitude));
}

namespace {}  // namespace

bool FigureCheck::regressed() const {
  if (!present) return true;
  return higher_is_better ? current < baseline - tolerance : current > baseline + tolerance;
}

std::vector<std::pair<std::string, double>> AblationFigures(const Json& ablation) {
  std::vector<std::pair<std::string, double>> figures;
  for (const auto& [prefix, row] : AblationRows(ablation)) {
    for (const char* figure : {"mean_m", "sd_m", "median_m", "located"}) {
      if (row->contains(figure) && (*row)[figure].is_number())
        figures.emplace_back(prefix + "/" + figure, (*row)[figure].get<double>());
    }
  }
  return figures;
}

std::vector<FigureCheck> CompareWithBaseline(const Json& ablation, const Json& baseline, const std::string& name) {
  if (!baseline.contains("figures") || !baseline["figures"].is_object()) {
    throw InputError("baseline '" + name + "': field 'figures' is missing or not an object");
  }
  if (baseline["figures"].empty()) {
    throw InputError("baseline '" + name + "': field 'figures' is empty, so nothing would be checked; make one with " +
                     "`yardstick check --update-baseline`");
  }
  std::map<std::string, double> current;
  for (const auto& [key, value] : AblationFigures(ablation)) current[key] = value;
  std::vector<FigureCheck> checks;
  for (const auto& [key, entry] : baseline["figures"].items()) {
    if (!entry.is_object() || !entry.contains("value") || !entry["value"].is_number() || !entry.contains("tolerance") ||
        !entry["tolerance"].is_number() || entry["tolerance"].get<double>() < 0) {
      throw InputError("baseline '" + name + "': figures." + key +
                       " needs a number 'value' and a non-negative 'tolerance'");
    }
    FigureCheck check;
    check.key = key;
    check.baseline = entry["value"].get<double>();
    check.tolerance = entry["tolerance"].get<double>();
    check.higher_is_better = HigherIsBetter(key);
    const auto found = current.find(key);
    check.present = found != current.end();
    check.current = check.present ? found->second : 0.0;
    checks.push_back(check);
  }
  return checks;
}

Json MakeBaseline(const Json& ablation) {
  std::map<std::string, std::vector<double>> errors;
  for (const auto& [prefix, row] : AblationRows(ablation)) errors[prefix] = PerCodeErrors(*row);
  Json figures = Json::object();
  for (const auto& [key, value] : AblationFigures(ablation)) {
    const size_t slash = key.rfind('/');
    figures[key] = {{"value", value},
                    {"tolerance", FigureTolerance(key.substr(slash + 1), value, errors[key.substr(0, slash)], key)}};
  }
  return {{"format", "yardstick-baseline"}, {"version", 2}, {"figures", figures}};
}

std::string FormatChecks(const std::vector<FigureCheck>& checks) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-44s %10s %10s %10s %10s  %s\n", "figure", "baseline", "tolerance", "current",
                "change", "verdict");
  out << line;
  for (const FigureCheck& c : checks) {
    if (!c.present) {
      std::snprintf(line, sizeof(line), "%-44s %10.4f %10.4f %10s %10s  REGRESSED (missing)\n", c.key.c_str(),
                    c.baseline, c.tolerance, "-", "-");
    } else {
      std::snprintf(line, sizeof(line), "%-44s %10.4f %10.4f %10.4f %+10.4f  %s\n", c.key.c_str(), c.baseline,
                    c.tolerance, c.current, c.current - c.baseline, c.regressed() ? "REGRESSED" : "ok");
    }
    out << line;
  }
  return out.str();
}

RegressionCheckOutcome RunRegressionCheck(const std::filesystem::path& report_dir,
                                          const std::filesystem::path& baseline, bool update) {
  const std::filesystem::path ablation_path = report_dir / "ablation.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(ablation_path, ec))
    throw InputError("--report '" + report_dir.string() + "' has no ablation.json");
  const Json ablation = ReadJsonFile(ablation_path);
  RegressionCheckOutcome outcome;
  if (update) {
    WriteJsonAtomic(baseline, MakeBaseline(ablation));
    outcome.text = "baseline " + baseline.string() + " rewritten from " + ablation_path.string() + "\n";
    return outcome;
  }
  if (!std::filesystem::is_regular_file(baseline, ec))
    throw InputError("--baseline '" + baseline.string() + "' does not exist");
  const std::vector<FigureCheck> checks = CompareWithBaseline(ablation, ReadJsonFile(baseline), baseline.string());
  for (const FigureCheck& c : checks) outcome.regressed += c.regressed();
  outcome.text = FormatChecks(checks) + std::to_string(outcome.regressed) + " of " + std::to_string(checks.size()) +
                 " figures regressed\n";
  return outcome;
}

}  // namespace yardstick
