#include "eval/sweep_results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/statistics.h"
#include "core/string_printf.h"
#include "core/world.h"
#include "eval/score.h"

namespace yardstick {
namespace {

// (method, keypoints, pnp): one estimator setting of a trial.
using Setting = std::tuple<std::string, std::string, std::string>;

Setting SettingOf(const Json& row) {
  return Setting(SweepRowMethod(row), row.at("keypoints").get<std::string>(), row.at("pnp").get<std::string>());
}

std::string Describe(const Setting& s) {
  return "method " + std::get<0>(s) + ", keypoints " + std::get<1>(s) + ", pnp " + std::get<2>(s);
}

// Shard lines are input: a row without a field it needs is bad input, not a crash.
void CheckRow(const Json& row, size_t index) {
  const auto where = [&] {
    return "sweep merge: result row " + std::to_string(index + 1) +
           (row.is_object() && row.contains("trial") ? " (trial " + row.at("trial").dump() + ")" : std::string());
  };
  if (!row.is_object()) throw InputError(where() + " is not a JSON object");
  const auto need = [&](const char* field, bool ok) {
    if (!row.contains(field)) throw InputError(where() + ": field '" + field + "' is missing");
    if (!ok) throw InputError(where() + ": field '" + field + "' has the wrong type: " + row.at(field).dump());
  };
  for (const char* field : {"trial", "trials_total", "cell", "codes", "located"}) {
    need(field, row.contains(field) && row.at(field).is_number_integer());
  }
  for (const char* field : {"keypoints", "pnp"}) need(field, row.contains(field) && row.at(field).is_string());
  need("params", row.contains("params") && row.at("params").is_object());
  if (row.at("located").get<int>() > 0) need("mean_m", row.contains("mean_m") && row.at("mean_m").is_number());
  if (row.contains("method") && !row.at("method").is_string()) need("method", false);
  for (const char* field : {"with_covariance", "inside_95", "code_views", "decoded_views"}) {
    if (row.contains(field) && !row.at(field).is_number_integer()) need(field, false);
  }
}

// "0-3, 7, 9-10": sorted indices as ranges, at most 20 of them, then how many more.
std::string IndexRanges(const std::set<int>& indices) {
  std::string text;
  int ranges = 0;
  for (auto it = indices.begin(); it != indices.end();) {
    const int first = *it;
    int last = first;
    for (++it; it != indices.end() && *it == last + 1; ++it) ++last;
    if (++ranges > 20) {
      text += ", ...";
      break;
    }
    text += (text.empty() ? "" : ", ") + std::to_string(first) + (last > first ? "-" + std::to_string(last) : "");
  }
  return text;
}

}  // namespace

std::string SweepRowMethod(const Json& row) {
  return row.contains("method") ? row.at("method").get<std::string>() : std::string("paper");
}

MergedSweep MergeSweepRows(std::vector<Json> rows) {
  if (rows.empty()) throw InputError("sweep merge: no result rows in the shards");
  for (size_t i = 0; i < rows.size(); ++i) CheckRow(rows[i], i);
  using Key = std::tuple<int, Setting>;
  const auto key = [](const Json& r) { return Key(r.at("trial").get<int>(), SettingOf(r)); };
  // Ties (repeated keys) are refused below, so the order does not depend on the shards' order.
  std::sort(rows.begin(), rows.end(), [&](const Json& a, const Json& b) { return key(a) < key(b); });
  const int trials = rows.front().at("trials_total").get<int>();
  std::set<Key> seen;
  std::map<Setting, std::set<int>> trials_of;
  for (const Json& r : rows) {
    const Key k = key(r);
    const int t = std::get<0>(k);
    if (r.at("trials_total").get<int>() != trials) {
      throw InputError("sweep merge: trial " + std::to_string(t) + " says the sweep has " +
                       r.at("trials_total").dump() + " trials, other rows " + std::to_string(trials) +
                       " (shards of different sweeps?)");
    }
    if (t < 0 || t >= trials) {
      throw InputError("sweep merge: trial " + std::to_string(t) + " is outside the sweep's " + std::to_string(trials) +
                       " trials");
    }
    if (!seen.insert(k).second) {
      throw InputError("sweep merge: trial " + std::to_string(t) + " (" + Describe(std::get<1>(k)) +
                       ") appears more than once in the shards");
    }
    trials_of[std::get<1>(k)].insert(t);
  }
  std::set<int> missing;
  std::string missing_for;  // the settings that lack one
  for (const auto& [setting, present] : trials_of) {
    bool lacks = false;
    for (int t = 0; t < trials; ++t) {
      if (present.count(t)) continue;
      missing.insert(t);
      lacks = true;
    }
    if (lacks) missing_for += (missing_for.empty() ? "" : "; ") + Describe(setting);
  }
  if (!missing.empty()) {
    throw InputError("sweep merge: " + std::to_string(missing.size()) + " of " + std::to_string(trials) +
                     " trials are missing: " + IndexRanges(missing) + " (for " + missing_for +
                     "); run their shards (again: a killed shard resumes), then merge again");
  }
  // Aggregate per cell in cell order, then per setting.
  using CellKey = std::tuple<int, Setting>;
  std::map<CellKey, std::vector<const Json*>> cells;
  for (const Json& r : rows) cells[CellKey(r.at("cell").get<int>(), SettingOf(r))].push_back(&r);
  Json summary = Json::array();
  for (const auto& [cell_key, members] : cells) {
    std::vector<double> means;
    std::vector<std::optional<World>> worlds;
    int unrecorded = 0;  // rows of shards written before trials recorded their world
    int located = 0, codes = 0, with_covariance = 0, inside_95 = 0, code_views = 0, decoded_views = 0;
    bool counts_coverage = true, counts_decoding = true;
    for (const Json* r : members) {
      if (r->contains("world")) {
        worlds.push_back(WorldFromJson(r->at("world"), "sweep row of trial " + r->at("trial").dump() + ": world."));
      } else {
        ++unrecorded;
      }
      located += r->at("located").get<int>();
      codes += r->at("codes").get<int>();
      // A trial that located nothing has no error (null): it counts in located_fraction only.
      if (r->at("located").get<int>() > 0 && r->at("mean_m").is_number())
        means.push_back(r->at("mean_m").get<double>());
      // Coverage only when every trial of the cell counts it: a partial sum would be a wrong share.
      counts_coverage = counts_coverage && r->contains("with_covariance") && r->contains("inside_95");
      if (counts_coverage) {
        with_covariance += r->at("with_covariance").get<int>();
        inside_95 += r->at("inside_95").get<int>();
      }
      // Likewise the decode rate (shards written before rows counted views have none).
      counts_decoding = counts_decoding && r->contains("code_views") && r->contains("decoded_views");
      if (counts_decoding) {
        code_views += r->at("code_views").get<int>();
        decoded_views += r->at("decoded_views").get<int>();
      }
    }
    const ErrorStats stats = ComputeErrorStats(means);
    std::vector<double> sorted = means;
    std::sort(sorted.begin(), sorted.end());
    const double half_ci = means.size() > 1 ? 1.96 * stats.sd / std::sqrt(static_cast<double>(means.size())) : 0.0;
    const auto& [method, keypoints, pnp] = std::get<1>(cell_key);
    Json cell = {{"cell", std::get<0>(cell_key)},
                 {"params", members.front()->at("params")},
                 {"method", method},
                 {"keypoints", keypoints},
                 {"pnp", pnp},
                 {"trials", static_cast<int>(members.size())},
                 {"trials_with_estimates", static_cast<int>(means.size())},
                 {"located_fraction", codes > 0 ? static_cast<double>(located) / codes : 0.0},
                 {"mean_of_mean_error_m", stats.mean},
                 {"sd_m", stats.sd},
                 {"median_m", stats.median},
                 {"p5_m", Quantile(sorted, 0.05)},
                 {"p95_m", Quantile(sorted, 0.95)},
                 {"ci95_m", {stats.mean - half_ci, stats.mean + half_ci}},
                 {"world", DescribeWorlds(worlds)}};
    if (unrecorded > 0) {
      cell["world"].push_back(std::to_string(unrecorded) +
                              " trial(s): world not recorded (shards written before rows carried one)");
    }
    if (means.empty()) {
      // No trial of the cell located a code: no error to average (0 would read as perfect).
      for (const char* figure : {"mean_of_mean_error_m", "sd_m", "median_m", "p5_m", "p95_m", "ci95_m"})
        cell[figure] = nullptr;
    }
    if (counts_coverage) {
      cell["with_covariance"] = with_covariance;
      cell["inside_95"] = inside_95;
      // null, not 0, when no located code carried a covariance: there is no share to report.
      cell["coverage_95"] =
          with_covariance > 0 ? Json(static_cast<double>(inside_95) / with_covariance) : Json(nullptr);
    }
    if (counts_decoding) {
      cell["code_views"] = code_views;
      cell["decoded_views"] = decoded_views;
      cell["decode_rate"] = code_views > 0 ? Json(static_cast<double>(decoded_views) / code_views) : Json(nullptr);
    }
    summary.push_back(std::move(cell));
  }
  return {std::move(rows),
          {{"format", "yardstick-sweep-summary"}, {"version", 2}, {"trials", trials}, {"cells", summary}}};
}

std::vector<Json> ReadShardRows(const std::filesystem::path& sweep_dir) {
  const std::filesystem::path shards = sweep_dir / "shards";
  std::error_code ec;
  if (!std::filesystem::is_directory(shards, ec)) {
    throw InputError("sweep merge: '" + shards.string() + "' does not exist");
  }
  std::vector<Json> rows;
  for (const auto& entry : std::filesystem::directory_iterator(shards)) {
    if (entry.path().extension() != ".jsonl") continue;
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      try {
        rows.push_back(Json::parse(line));
      } catch (const nlohmann::json::exception& e) {
        // A last line without its newline is a shard's write cut short (a killed shard): its trial
        // counts as missing, and rerunning the shard cuts it off (eval/sweep_shard.h).
        if (in.eof()) break;
        throw InputError("'" + entry.path().string() + "' line " + std::to_string(number) + ": " + e.what());
      }
    }
  }
  return rows;
}

std::string SweepWorldLines(const Json& summary) {
  std::map<int, std::string> by_cell;  // one line per cell: every setting of a cell shares its world
  std::set<std::string> distinct;
  for (const Json& cell : summary.at("cells")) {
    if (!cell.contains("world") || cell["world"].empty()) continue;
    std::string text;
    for (const Json& line : cell["world"]) text += (text.empty() ? "" : "; ") + line.get<std::string>();
    by_cell.emplace(cell["cell"].get<int>(), text);
    distinct.insert(text);
  }
  if (distinct.empty()) return "";
  if (distinct.size() == 1) return "world: " + *distinct.begin() + "\n";
  std::string lines;
  for (const auto& [cell, text] : by_cell) lines += StringPrintf("world of cell %d: %s\n", cell, text.c_str());
  return lines;
}

std::string SweepSummaryTable(const Json& summary) {
  std::string table =
      StringPrintf("%-6s %-40s %-6s %-9s %-6s %7s %8s %10s %10s %22s %10s\n", "cell", "params", "method", "keypoints",
                   "pnp", "trials", "decoded", "located", "mean (m)", "95% CI (m)", "in 95% ell");
  for (const Json& cell : summary.at("cells")) {
    const bool has_coverage = cell.contains("coverage_95") && cell["coverage_95"].is_number();
    const std::string coverage =
        has_coverage ? std::to_string(static_cast<int>(std::lround(100.0 * cell["coverage_95"].get<double>()))) + "%"
                     : "-";
    const bool has_decode_rate = cell.contains("decode_rate") && cell["decode_rate"].is_number();
    const std::string decoded =
        has_decode_rate ? StringPrintf("%.1f%%", 100.0 * cell["decode_rate"].get<double>()) : "-";
    const std::string prefix =
        StringPrintf("%-6d %-40s %-6s %-9s %-6s %7d %8s %9.1f%% ", cell["cell"].get<int>(),
                     cell["params"].dump().c_str(), cell.value("method", std::string("paper")).c_str(),
                     cell["keypoints"].get<std::string>().c_str(), cell["pnp"].get<std::string>().c_str(),
                     cell["trials"].get<int>(), decoded.c_str(), 100.0 * cell["located_fraction"].get<double>());
    if (!cell["mean_of_mean_error_m"].is_number()) {
      table += prefix + StringPrintf("%10s   %-16s %10s\n", "-", "[-]", coverage.c_str());
      continue;
    }
    table += prefix + StringPrintf("%10.4f   [%.4f, %.4f] %10s\n", cell["mean_of_mean_error_m"].get<double>(),
                                   cell["ci95_m"][0].get<double>(), cell["ci95_m"][1].get<double>(), coverage.c_str());
  }
  table += SweepWorldLines(summary);
  return table;
}

}  // namespace yardstick
