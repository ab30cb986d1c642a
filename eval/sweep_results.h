#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_io.h"

namespace yardstick {

// `sweep merge`: rows of all shards, sorted by (trial, method, keypoints, pnp), checked complete
// (every trial of the sweep exactly once per (method, keypoints, pnp) present), and aggregated
// per (cell, method, keypoints, pnp) over trials: mean, SD, median, 5th and 95th percentiles and
// a 95% confidence interval of the mean of the trials' mean errors, the share of codes located
// and, where the rows count them, the share of covariance-carrying codes inside their 95%
// ellipsoid. A row without `method` is the paper's (shards written before methods existed).
// Throws InputError on missing or repeated trials and on rows that lack a field.
struct MergedSweep {
  std::vector<Json> rows;
  Json summary;
};
MergedSweep MergeSweepRows(std::vector<Json> rows);

// Every row of the shard files SWEEP_DIR/shards/*.jsonl. Throws InputError naming the file and
// line of a row that is no JSON, and when the folder has no shards/.
std::vector<Json> ReadShardRows(const std::filesystem::path& sweep_dir);

// The summary's cells as the text table `sweep merge` prints: params, setting, trials, share
// located, mean error with its 95% interval, ellipsoid coverage.
std::string SweepSummaryTable(const Json& summary);
// The summary's worlds (each cell's "world", core/world.h): one line when every cell shares one,
// else a line per cell. SweepSummaryTable ends with them.
std::string SweepWorldLines(const Json& summary);

// The row's `method`, "paper" when it has none.
std::string SweepRowMethod(const Json& row);

}  // namespace yardstick
