#pragma once

// The PNG plots of the ablation report and of a merged sweep (docs/results/reproduction.md,
// docs/design/sweeps.md), drawn with plot_canvas.h. Every function is deterministic: the same inputs
// give the same PNG bytes.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "eval/ablation.h"
#include "eval/sweep_results.h"

namespace yardstick {

struct ReportPlot {
  std::string file_name;  // e.g. "errors.png"
  std::vector<uint8_t> png;
};

// The plots of `eval ablation` draw an AblationReport and nothing else: they run no estimator,
// so they show exactly the estimates the tables score.

// errors.png: the per-code errors of the eight variants (four variants x quad / data zone),
// box and points on a log axis, our mean and the paper's beside, one panel per PnP solver.
std::vector<uint8_t> AblationErrorsPlot(const AblationReport& report);

// pairs_sin_vs_error.png, the paper's Fig. 13 view: sin of the angle between the two rays of a
// pair against the distance of the pair's midpoint from the code's true position, over the
// report's pair sample of the Proposed variant with data-zone keypoints, with the median and
// 10th-90th percentiles (Quantile, core/statistics.h) per sin bin; one panel per solver.
std::vector<uint8_t> PairsSinVsErrorPlot(const AblationReport& report);

// trajectory.png for report.runs[run]: the drone positions PnP gave from the ground code
// (Proposed, data zone, per solver) against the run's truth trajectory (may be empty), the
// frames DBSCAN labelled noise for at least one inventory code marked; top view x-y, altitude
// and position error against frame index, a row per solver.
std::vector<uint8_t> TrajectoryPlot(const AblationReport& report, size_t run);

// All plots of `eval ablation`: errors.png, pairs_sin_vs_error.png and trajectory.png, or one
// trajectory_<run folder name>.png per run when there are several.
std::vector<ReportPlot> AblationPlots(const AblationReport& report);

// `sweep merge`: plot_<parameter>.png per swept parameter (characters other than letters,
// digits, '.', '-' and '_' become '_'): mean error with its 95% confidence interval and the
// share of codes located against the parameter's values, one line per (method, keypoints,
// pnp) (rows without a `method` are the paper's), pooled over the other parameters.
std::vector<ReportPlot> SweepPlots(const MergedSweep& merged);

// "plot_" + the parameter with unsafe characters replaced + ".png".
std::string SweepPlotFileName(const std::string& parameter);

}  // namespace yardstick
