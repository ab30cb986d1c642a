#include "eval/sweep_results.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "core/error.h"
#include "eval/score.h"

namespace yardstick {

MergedSweep MergeSweepRows(std::vector<Json> rows) {
  using Key = std::tuple<int, std::string, std::string>;
  const auto key = [](const Json& r) {
    return Key(r.at("trial").get<int>(), r.at("keypoints").get<std::string>(), r.at("pnp").get<std::string>());
  };
  std::sort(rows.begin(), rows.end(), [&](const Json& a, const Json& b) { return key(a) < key(b); });
  if (rows.empty()) throw InputError("sweep merge: no result rows in the shards");
  const int trials = rows.front().at("trials_total").get<int>();
  std::set<Key> seen;
  std::set<int> trial_indices;
  for (const Json& r : rows) {
    if (!seen.insert(key(r)).second) {
      throw InputError("sweep merge: trial " + std::to_string(std::get<0>(key(r))) + " appears in more than one shard");
    }
    trial_indices.insert(r.at("trial").get<int>());
  }
  for (int t = 0; t < trials; ++t) {
    if (!trial_indices.count(t)) {
      throw InputError("sweep merge: trial " + std::to_string(t) + " of " + std::to_string(trials) +
                       " is missing (run its shard, then merge again)");
    }
  }
  // Aggregate per cell in cell order.
  using CellKey = std::tuple<int, std::string, std::string>;
  std::map<CellKey, std::vector<const Json*>> cells;
  for (const Json& r : rows) {
    cells[CellKey(r.at("cell").get<int>(), r.at("keypoints").get<std::string>(), r.at("pnp").get<std::string>())].push_back(&r);
  }
  Json summary = Json::array();
  for (const auto& [cell_key, members] : cells) {
    std::vector<double> means;
    int located = 0, codes = 0;
    for (const Json* r : members) {
      located += r->at("located").get<int>();
      codes += r->at("codes").get<int>();
      if (r->at("located").get<int>() > 0) means.push_back(r->at("mean_m").get<double>());
    }
    const ErrorStats stats = ComputeErrorStats(means);
    std::vector<double> sorted = means;
    std::sort(sorted.begin(), sorted.end());
    const auto quantile = [&](double q) {
      if (sorted.empty()) return 0.0;
      const double at = q * (sorted.size() - 1);
      const size_t lo = static_cast<size_t>(std::floor(at));
      const size_t hi = std::min(lo + 1, sorted.size() - 1);
      return sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo);
    };
    const double half_ci = means.size() > 1 ? 1.96 * stats.sd / std::sqrt(static_cast<double>(means.size())) : 0.0;
    summary.push_back({{"cell", std::get<0>(cell_key)},
                       {"params", members.front()->at("params")},
                       {"keypoints", std::get<1>(cell_key)},
                       {"pnp", std::get<2>(cell_key)},
                       {"trials", static_cast<int>(members.size())},
                       {"trials_with_estimates", static_cast<int>(means.size())},
                       {"located_fraction", codes > 0 ? static_cast<double>(located) / codes : 0.0},
                       {"mean_of_mean_error_m", stats.mean},
                       {"sd_m", stats.sd},
                       {"median_m", stats.median},
                       {"p5_m", quantile(0.05)},
                       {"p95_m", quantile(0.95)},
                       {"ci95_m", {stats.mean - half_ci, stats.mean + half_ci}}});
  }
  return {std::move(rows), {{"format", "yardstick-sweep-summary"}, {"version", 1}, {"trials", trials}, {"cells", summary}}};
}

}  // namespace yardstick
