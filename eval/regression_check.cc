#include "eval/regression_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/error.h"

namespace yardstick {
namespace {

bool HigherIsBetter(const std::string& key) {
  return key.size() >= 8 && key.compare(key.size() - 8, 8, "/located") == 0;
}

}  // namespace

bool FigureCheck::regressed() const {
  if (!present) return true;
  return higher_is_better ? current < baseline - tolerance : current > baseline + tolerance;
}

std::vector<std::pair<std::string, double>> AblationFigures(const Json& ablation) {
  if (!ablation.contains("cells") || !ablation["cells"].is_array()) {
    throw InputError("report: ablation.json has no 'cells' list");
  }
  std::vector<std::pair<std::string, double>> figures;
  for (const Json& cell : ablation["cells"]) {
    const std::string prefix =
        cell.value("variant", "?") + "/" + cell.value("keypoints", "?") + "/" + cell.value("pnp", "?");
    for (const char* figure : {"mean_m", "sd_m", "median_m", "located"}) {
      if (cell.contains(figure) && cell[figure].is_number())
        figures.emplace_back(prefix + "/" + figure, cell[figure].get<double>());
    }
  }
  // Beyond-the-paper rows (docs/design/best-estimator.md), when the report has them.
  if (ablation.contains("beyond_paper") && ablation["beyond_paper"].is_array()) {
    for (const Json& row : ablation["beyond_paper"]) {
      const std::string prefix = "beyond/" + row.value("key", "?");
      for (const char* figure : {"mean_m", "sd_m", "median_m", "located"}) {
        if (row.contains(figure) && row[figure].is_number())
          figures.emplace_back(prefix + "/" + figure, row[figure].get<double>());
      }
    }
  }
  return figures;
}

std::vector<FigureCheck> CompareWithBaseline(const Json& ablation, const Json& baseline, const std::string& name) {
  if (!baseline.contains("figures") || !baseline["figures"].is_object()) {
    throw InputError("baseline '" + name + "': field 'figures' is missing or not an object");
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

Json MakeBaseline(const Json& ablation, const Json& previous) {
  Json figures = Json::object();
  for (const auto& [key, value] : AblationFigures(ablation)) {
    double tolerance = HigherIsBetter(key) ? 2.0 : std::max(0.02, 0.25 * std::abs(value));
    if (previous.contains("figures") && previous["figures"].contains(key) &&
        previous["figures"][key].contains("tolerance")) {
      tolerance = previous["figures"][key]["tolerance"].get<double>();
    }
    figures[key] = {{"value", value}, {"tolerance", tolerance}};
  }
  return {{"format", "yardstick-baseline"}, {"version", 1}, {"figures", figures}};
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

}  // namespace yardstick
