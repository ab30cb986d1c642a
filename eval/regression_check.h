#pragma once

#include <filesystem>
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
// is malformed (naming the field) or has no figures.
std::vector<FigureCheck> CompareWithBaseline(const Json& ablation, const Json& baseline,
                                             const std::string& baseline_name);

// How far an error figure (mean_m, sd_m, median_m) may grow before it regresses: kSpreadMultiple
// times its bootstrap spread over the row's per-code errors, kept within kRelativeFloor and
// kRelativeCap of the value (the cap: a doubling always regresses, whatever the spread) and no
// less than kAbsoluteFloorM. Without per-code errors, the floor alone. located: 2 codes.
inline constexpr int kBootstrapResamples = 1000;
inline constexpr double kSpreadMultiple = 3.0;
inline constexpr double kRelativeFloor = 0.10;
inline constexpr double kRelativeCap = 0.50;
inline constexpr double kAbsoluteFloorM = 1e-6;
inline constexpr double kLocatedTolerance = 2.0;
double FigureTolerance(const std::string& figure, double value, const std::vector<double>& errors,
                       const std::string& key);

// A baseline of the report's current figures, each with its FigureTolerance (the row's
// per_code errors; the bootstrap is seeded by the figure's key, so remaking is reproducible).
Json MakeBaseline(const Json& ablation);

std::string FormatChecks(const std::vector<FigureCheck>& checks);

// `yardstick check`: REPORT_DIR/ablation.json against the baseline file (the table and a count
// line), or with `update` the baseline rewritten from it. InputError when a file is missing.
struct RegressionCheckOutcome {
  std::string text;  // what the command prints
  int regressed = 0;
};
RegressionCheckOutcome RunRegressionCheck(const std::filesystem::path& report_dir,
                                          const std::filesystem::path& baseline, bool update);

}  // namespace yardstick
