#pragma once

#include <string>
#include <vector>

#include "core/json_io.h"

namespace yardstick {

// One figure of a report with its baseline: errors regress when they grow beyond the
// tolerance, counts of located codes when they fall below it.
struct FigureCheck {
  std::string key;  // "<variant>/<keypoints>/<pnp>/<figure>", e.g. proposed/datazone/ippe/mean_m
  double baseline = 0.0;
  double tolerance = 0.0;
  double current = 0.0;
  bool present = true;  // the report has this figure
  bool higher_is_better = false;
  bool regressed() const;
};

// Figures of an ablation.json, keyed as above.
std::vector<std::pair<std::string, double>> AblationFigures(const Json& ablation);

// Compares the report's figures with a baseline file's. Throws InputError when the baseline
// is malformed (naming the field).
std::vector<FigureCheck> CompareWithBaseline(const Json& ablation, const Json& baseline,
                                             const std::string& baseline_name);

// A baseline of the report's current figures; tolerances kept from `previous` where it has the
// key, else 0.02 m or 25% of the value for errors, 2 codes for located counts.
Json MakeBaseline(const Json& ablation, const Json& previous);

std::string FormatChecks(const std::vector<FigureCheck>& checks);

}  // namespace yardstick
