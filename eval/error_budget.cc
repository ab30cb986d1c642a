#include "eval/error_budget.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>

#include "core/string_printf.h"
#include "eval/plot_canvas.h"

namespace yardstick {
namespace {

struct Figure {
  double mean = 0.0, half = 0.0;
};

std::optional<Figure> FigureOf(const Json& cell) {
  if (!cell.at("mean_of_mean_error_m").is_number()) return std::nullopt;
  const double mean = cell.at("mean_of_mean_error_m").get<double>();
  return Figure{mean, cell.at("ci95_m")[1].get<double>() - mean};
}

Json FigureJson(const std::optional<Figure>& f) {
  if (!f) return nullptr;
  return {{"mean_m", f->mean}, {"ci95_m", {f->mean - f->half, f->mean + f->half}}};
}

std::optional<Figure> Difference(const std::optional<Figure>& a, const std::optional<Figure>& b) {
  if (!a || !b) return std::nullopt;
  return Figure{a->mean - b->mean, std::hypot(a->half, b->half)};
}

std::string FigureText(const Json& f) {
  if (f.is_null()) return "-";
  return StringPrintf("%.4f [%.4f, %.4f]", f.at("mean_m").get<double>(), f.at("ci95_m")[0].get<double>(),
                      f.at("ci95_m")[1].get<double>());
}

std::string SettingName(const Json& s) {
  return s.at("method").get<std::string>() + " / " + s.at("keypoints").get<std::string>() + " / " +
         s.at("pnp").get<std::string>();
}

}  // namespace

Json ErrorBudgetJson(const Json& sweep_summary) {
  using Setting = std::tuple<std::string, std::string, std::string, std::string>;  // method, kp, pnp, other params
  std::map<Setting, std::map<std::string, std::optional<Figure>>> cases;
  std::vector<Setting> order;
  std::vector<std::string> sources;
  Json world = Json::array();  // the all_on case's: the world the budget takes apart
  for (const Json& cell : sweep_summary.at("cells")) {
    const Json& params = cell.at("params");
    if (!params.contains("case") || !params.at("case").is_string()) continue;
    const std::string name = params.at("case").get<std::string>();
    if (name == "all_on" && world.empty() && cell.contains("world")) world = cell.at("world");
    Json others = params;
    others.erase("case");
    const Setting setting(cell.value("method", std::string("paper")), cell.at("keypoints").get<std::string>(),
                          cell.at("pnp").get<std::string>(), others.dump());
    if (!cases.count(setting)) order.push_back(setting);
    cases[setting][name] = FigureOf(cell);
    if (name.rfind("only:", 0) == 0) {
      const std::string source = name.substr(5);
      if (std::find(sources.begin(), sources.end(), source) == sources.end()) sources.push_back(source);
    }
  }
  if (order.empty()) return nullptr;
  Json settings = Json::array();
  for (const Setting& setting : order) {
    const auto& by_case = cases.at(setting);
    if (!by_case.count("all_on") || !by_case.count("all_off")) return nullptr;
    const auto get = [&](const std::string& name) {
      const auto it = by_case.find(name);
      return it == by_case.end() ? std::nullopt : it->second;
    };
    Json entry = {{"method", std::get<0>(setting)},      {"keypoints", std::get<1>(setting)},
                  {"pnp", std::get<2>(setting)},         {"params", Json::parse(std::get<3>(setting))},
                  {"all_on", FigureJson(get("all_on"))}, {"all_off", FigureJson(get("all_off"))}};
    Json rows = Json::array();
    for (const std::string& source : sources) {
      const auto only = get("only:" + source), without = get("without:" + source);
      rows.push_back({{"source", source},
                      {"only", FigureJson(only)},
                      {"without", FigureJson(without)},
                      {"alone", FigureJson(Difference(only, get("all_off")))},
                      {"leave_one_out", FigureJson(Difference(get("all_on"), without))}});
      if (source == kErrorBudgetFloorSource) entry["floor"] = FigureJson(only);
    }
    entry["sources"] = std::move(rows);
    settings.push_back(std::move(entry));
  }
  return {{"format", "yardstick-error-budget"},
          {"version", 1},
          {"world", world},
          {"sources", sources},
          {"settings", settings}};
}

std::string ErrorBudgetMarkdown(const Json& budget) {
  std::string md =
      "# Error budget\n\nMean error (m) of each estimator setting with every source on (`all_on`), off (`all_off`), "
      "and each source's contribution: **alone** = only it on minus all off, **leave-one-out** = all on minus all "
      "but it. Brackets: 95% intervals over the trials (docs/field-model.md).\n";
  if (budget.contains("world") && !budget.at("world").empty()) {
    md += "\nWorld (all sources on):\n\n";
    for (const Json& line : budget.at("world")) md += "- " + line.get<std::string>() + "\n";
  }
  for (const Json& s : budget.at("settings")) {
    md += "\n## " + SettingName(s);
    if (s.at("params").size() > 0) md += " " + s.at("params").dump();
    md += "\n\nall on: " + FigureText(s.at("all_on")) + " · all off: " + FigureText(s.at("all_off"));
    if (s.contains("floor"))
      md += " · floor (only `" + std::string(kErrorBudgetFloorSource) +
            "`: what one reference code cannot observe): " + FigureText(s.at("floor"));
    md += "\n\n| source | alone | leave-one-out | only it on | all but it |\n| --- | --- | --- | --- | --- |\n";
    for (const Json& r : s.at("sources")) {
      md += "| " + r.at("source").get<std::string>() + " | " + FigureText(r.at("alone")) + " | " +
            FigureText(r.at("leave_one_out")) + " | " + FigureText(r.at("only")) + " | " + FigureText(r.at("without")) +
            " |\n";
    }
  }
  return md;
}

std::vector<uint8_t> ErrorBudgetPlot(const Json& budget) {
  Chart chart;
  chart.title = "Error budget: each source's contribution to the mean error";
  chart.subtitle = "bars: alone (only it on - all off) and leave-one-out (all on - all but it), 95% intervals";
  // One panel a row, wide enough for a dozen sources' names side by side.
  const size_t panels = budget.at("settings").size();
  chart.columns = 1;
  chart.width = 1400;
  chart.height = 480 * static_cast<int>(std::max<size_t>(panels, 1)) + 120;
  chart.shared_legend = true;
  const std::vector<std::string> sources = budget.at("sources").get<std::vector<std::string>>();
  for (const Json& s : budget.at("settings")) {
    ChartPanel panel;
    panel.title = SettingName(s);
    panel.y.label = "contribution to mean error (m)";
    panel.y.include_zero = true;
    for (size_t i = 0; i < sources.size(); ++i) {
      panel.x.tick_values.push_back(static_cast<double>(i));
      std::string label = sources[i];  // rolling_shutter -> rolling / shutter, on two lines
      std::replace(label.begin(), label.end(), '_', '\n');
      panel.x.tick_labels.push_back(label);
    }
    panel.x.min = -0.6;
    panel.x.max = static_cast<double>(sources.size()) - 0.4;
    const char* kinds[] = {"alone", "leave_one_out"};
    for (int k = 0; k < 2; ++k) {
      ChartSeries legend;
      legend.name = k == 0 ? "alone" : "leave-one-out";
      legend.colour = PaletteColour(k);
      legend.marker = MarkerShape::kSquare;
      for (size_t i = 0; i < s.at("sources").size(); ++i) {
        const Json& f = s.at("sources")[i].at(kinds[k]);
        if (f.is_null()) continue;
        const double x = static_cast<double>(i) + (k == 0 ? -0.18 : 0.18);
        const double mean = f.at("mean_m").get<double>();
        ChartBox box;
        box.x = x;
        box.width = 0.32;
        box.q1 = std::min(0.0, mean);
        box.q3 = std::max(0.0, mean);
        box.median = mean;
        box.whisker_low = f.at("ci95_m")[0].get<double>();
        box.whisker_high = f.at("ci95_m")[1].get<double>();
        box.colour = legend.colour;
        panel.boxes.push_back(box);
      }
      panel.series.push_back(std::move(legend));  // no points: the legend entry of the boxes
    }
    chart.panels.push_back(std::move(panel));
  }
  return RenderChartPng(chart);
}

}  // namespace yardstick
