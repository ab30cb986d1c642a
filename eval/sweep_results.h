#pragma once

#include <vector>

#include "core/json_io.h"

namespace yardstick {

// `sweep merge`: rows of all shards, sorted by (trial, keypoints, pnp), checked complete (every
// trial of the sweep exactly once), and aggregated per (cell, keypoints, pnp) over trials: mean,
// SD, median, 5th and 95th percentiles and a 95% confidence interval of the mean of the trials'
// mean errors, and the share of codes located. Throws InputError on missing or repeated trials.
struct MergedSweep {
  std::vector<Json> rows;
  Json summary;
};
MergedSweep MergeSweepRows(std::vector<Json> rows);

}  // namespace yardstick
