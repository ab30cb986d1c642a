#pragma once

// The files of each report folder, as bytes: the CLI only writes them (core/atomic_write.h).

#include <vector>

#include "core/atomic_write.h"
#include "eval/ablation.h"
#include "eval/report_plots.h"
#include "eval/segmentation_metrics.h"
#include "eval/sweep_results.h"

namespace yardstick {

// PNG plots as files.
std::vector<OutputFile> PlotFiles(const std::vector<ReportPlot>& plots);

// `eval ablation` less the detections: ablation.md, ablation.csv, ablation.json, AblationPlots.
std::vector<OutputFile> AblationReportFiles(const AblationReport& report);

// `eval segmentation`: segmentation.md, segmentation.json.
std::vector<OutputFile> SegmentationReportFiles(const SegmentationSummary& summary, const SegmentationReportInfo& info,
                                                const std::vector<ImageSegmentation>& images);

// `sweep merge`: results.jsonl (a row per line), summary.json, SweepPlots.
std::vector<OutputFile> SweepMergeFiles(const MergedSweep& merged);

}  // namespace yardstick
