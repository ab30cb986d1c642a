#include "eval/report_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <tuple>

#include "core/statistics.h"
#include "eval/plot_canvas.h"

namespace yardstick {
namespace {

const Rgb kQuadColour = PaletteColour(3);      // orange
const Rgb kDataZoneColour = PaletteColour(0);  // blue
const Rgb kNoiseColour = PaletteColour(1);     // vermillion
const Rgb kTruthColour = {40, 40, 40};

std::string Format(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof(text), format, v);
  return text;
}

std::string SolverName(PnpMethod pnp) {
  switch (pnp) {
    case PnpMethod::kEpnp:
      return "EPnP";
    case PnpMethod::kIppe:
      return "IPPE";
    case PnpMethod::kIppeSquare:
      return "IPPE_SQUARE";
    case PnpMethod::kSqpnp:
      return "SQPnP";
    case PnpMethod::kIterative:
      return "iterative";
  }
  return "?";
}

// Deterministic jitter in [-0.5, 0.5): the golden-ratio sequence spreads points evenly.
double Jitter(int k) {
  const double v = (k + 1) * 0.6180339887498949;
  return v - std::floor(v) - 0.5;
}

// "data zone, IPPE" for the row keys "datazone", "ippe".
std::string LineName(const std::string& keypoints, const std::string& pnp) {
  std::string solver = pnp;
  try {
    solver = SolverName(ParsePnpMethod(pnp));
  } catch (const std::exception&) {
  }
  return (keypoints == "datazone" ? std::string("data zone") : keypoints) + ", " + solver;
}

// The axis label of a swept scene parameter: its path with the unit its name implies
// (docs/reference/scene-format.md), e.g. "trajectory.altitude_m (m)".
std::string ParameterLabel(const std::string& path) {
  const auto ends = [&](const std::string& suffix) {
    return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("noise_sigma")) return path + " (8-bit levels)";
  if (ends("_subframes")) return path + " (sub-frames)";
  if (ends("_deg")) return path + " (degrees)";
  if (ends("_m")) return path + " (m)";
  if (ends("_s")) return path + " (s)";
  if (ends("_px") || ends("width") || ends("height")) return path + " (px)";
  return path;
}

std::string SafeName(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

std::string RunName(const std::filesystem::path& run_dir) {
  std::filesystem::path p = run_dir.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return SafeName(p.filename().string());
}

}  // namespace

std::vector<uint8_t> AblationErrorsPlot(const AblationReport& report) {
  const std::vector<AblationCell>& cells = report.cells;
  Chart chart;
  chart.title = "Per-code position error of each variant";
  const std::vector<PnpMethod> solvers = SolversOf(cells);
  std::set<std::string> runs;
  for (const AblationCell& cell : cells) runs.insert(cell.per_code_run.begin(), cell.per_code_run.end());
  const int codes = cells.empty() ? 0 : cells.front().codes;
  chart.subtitle =
      std::to_string(codes) + " inventory codes, " + std::to_string(runs.size()) +
      (runs.size() == 1 ? " run" : " runs") +
      "; a point per located code; box: quartiles, whiskers 1.5 IQR. Paper: Yoon et al. 2023, Table 2 (EPnP).";
  chart.height = solvers.size() > 2 ? 460 * static_cast<int>((solvers.size() + 1) / 2) + 80 : 800;
  chart.columns = std::min<int>(2, static_cast<int>(std::max<size_t>(1, solvers.size())));
  chart.shared_legend = true;

  // One y range for all panels, so solvers compare at a glance.
  std::vector<double> all;
  for (const AblationCell& cell : cells) {
    for (const CodeScore& s : cell.per_code) {
      if (s.error_m) all.push_back(*s.error_m);
    }
    all.push_back(PaperTable2(*cell.variant, cell.keypoints).mean);
  }
  const AxisRange y_range = AutoRange(all, AxisScale::kLog10, false, 0.04);

  const double offset = 0.19, width = 0.32;
  for (const PnpMethod pnp : solvers) {
    ChartPanel panel;
    panel.title = "PnP: " + SolverName(pnp);
    panel.y.label = "error (m), log scale";
    panel.y.scale = AxisScale::kLog10;
    panel.y.min = y_range.lo;
    panel.y.max = y_range.hi;
    panel.x.min = -0.55;
    panel.x.max = 3.55;
    for (int v = 0; v < 4; ++v) panel.x.tick_values.push_back(v);
    panel.x.tick_labels = {"Base", "Proposed", "w/o\nDBSCAN", "w/o\nCorrection"};
    ChartSeries quad, datazone, ours, paper;
    quad.name = "quad corners";
    quad.colour = kQuadColour;
    datazone.name = "data zone";
    datazone.colour = kDataZoneColour;
    for (ChartSeries* s : {&quad, &datazone}) {
      s->marker_radius = 2.6;
      s->opacity = 0.55;
    }
    ours.name = "our mean";
    ours.colour = kBlack;
    ours.marker = MarkerShape::kDiamond;
    ours.marker_radius = 5.0;
    paper.name = "paper's mean";
    paper.colour = kBlack;
    paper.marker = MarkerShape::kSquare;
    paper.marker_radius = 5.5;
    paper.filled = false;
    std::string located;
    bool all_located = true;
    for (int v = 0; v < 4; ++v) {
      const AblationVariant& variant = kAblationVariants[v];
      std::string counts;
      for (const KeypointSet keypoints : {KeypointSet::kQuad, KeypointSet::kDataZone}) {
        const AblationCell* cell = nullptr;
        for (const AblationCell& c : cells) {
          if (c.variant == &variant && c.keypoints == keypoints && c.pnp == pnp) cell = &c;
        }
        if (!cell) continue;
        const bool quad_set = keypoints == KeypointSet::kQuad;
        const double x = v + (quad_set ? -offset : offset);
        std::vector<double> errors;
        for (const CodeScore& s : cell->per_code) {
          if (s.error_m) errors.push_back(*s.error_m);
        }
        ChartSeries& points = quad_set ? quad : datazone;
        for (size_t k = 0; k < errors.size(); ++k) {
          points.x.push_back(x + Jitter(static_cast<int>(k)) * width * 0.8);
          points.y.push_back(errors[k]);
        }
        if (!errors.empty()) {
          panel.boxes.push_back(BoxOf(errors, x, width, points.colour));
          ours.x.push_back(x);
          ours.y.push_back(cell->errors.mean);
        }
        paper.x.push_back(x);
        paper.y.push_back(PaperTable2(variant, keypoints).mean);
        all_located = all_located && cell->errors.count == cell->codes;
        counts += (counts.empty() ? "" : "/") + std::to_string(cell->errors.count);
      }
      located += std::string(located.empty() ? "" : ", ") + variant.name + " " + counts;
    }
    panel.note = all_located ? "every code located in every variant"
                             : "codes located (quad/data zone, of " + std::to_string(codes) + "): " + located;
    panel.series = {quad, datazone, paper, ours};
    chart.panels.push_back(std::move(panel));
  }
  return RenderChartPng(chart);
}

std::vector<uint8_t> PairsSinVsErrorPlot(const AblationReport& report) {
  const AblationOptions& options = report.options;
  Chart chart;
  chart.title = "Pair error against sin of the pair angle (the paper's Fig. 13 view)";
  chart.subtitle =
      "Proposed, data-zone keypoints: every pair of rays a located code's triangulation averages; "
      "error = distance of the pair midpoint from the code's true centre.";
  const int n_solvers = static_cast<int>(options.pnp.size());
  chart.columns = std::min(n_solvers, 3);
  chart.shared_legend = true;
  chart.height = n_solvers > 3 ? 430 * ((n_solvers + 2) / 3) + 80 : 800;

  struct PanelData {
    std::vector<double> sin, error;
    int64_t pairs_total = 0;
    int codes = 0;
  };
  std::vector<PanelData> data(n_solvers);
  std::vector<double> all_errors;
  for (int p = 0; p < n_solvers; ++p) {
    for (const AblationRunResults& run : report.runs) {
      if (static_cast<size_t>(p) >= run.proposed.size()) continue;
      const ProposedSolverRun& proposed = run.proposed[p];
      for (const PairError& e : proposed.pairs) {
        data[p].sin.push_back(e.sin_angle);
        data[p].error.push_back(e.error_m);
      }
      data[p].pairs_total += proposed.pairs_total;
      data[p].codes += proposed.located;
    }
    all_errors.insert(all_errors.end(), data[p].error.begin(), data[p].error.end());
  }
  const AxisRange y_range = AutoRange(all_errors, AxisScale::kLog10, false, 0.03);
  double max_sin = 0.0;
  for (const PanelData& d : data) {
    for (const double s : d.sin) max_sin = std::max(max_sin, s);
  }
  const double x_max = max_sin > 0 ? std::min(1.0, max_sin * 1.05) : 1.0;

  for (int p = 0; p < n_solvers; ++p) {
    const PanelData& d = data[p];
    ChartPanel panel;
    panel.title = "PnP: " + SolverName(options.pnp[p]);
    panel.note = std::to_string(d.sin.size()) + " of " + std::to_string(d.pairs_total) + " pairs shown, " +
                 std::to_string(d.codes) + " codes";
    panel.x.label = "sin(angle between the two rays)";
    panel.x.min = 0.0;
    panel.x.max = x_max;
    panel.y.label = "pair midpoint error (m), log scale";
    panel.y.scale = AxisScale::kLog10;
    panel.y.min = y_range.lo;
    panel.y.max = y_range.hi;
    ChartSeries points;
    points.name = "pairs";
    points.colour = kDataZoneColour;
    points.marker_radius = 2.0;
    // Faint when dense, so the cloud shows where pairs pile up; plain when sparse.
    points.opacity = std::clamp(0.5 * std::sqrt(2000.0 / std::max<size_t>(1, d.sin.size())), 0.12, 0.7);
    points.x = d.sin;
    points.y = d.error;
    // The median per sin bin, with its 10th-90th percentiles: where the pairs' errors sit as
    // the angle opens. Bins with few pairs are left out (their quantiles would be noise).
    ChartSeries median;
    median.name = "median per bin, bars 10-90%";
    median.colour = kNoiseColour;
    median.line = true;
    median.line_width = 2.5;
    median.marker = MarkerShape::kCircle;
    median.marker_radius = 4.5;
    constexpr int kBins = 12;
    std::vector<std::vector<double>> bins(kBins);
    for (size_t i = 0; i < d.sin.size(); ++i) {
      const int b = std::min(kBins - 1, static_cast<int>(d.sin[i] / x_max * kBins));
      bins[std::max(0, b)].push_back(d.error[i]);
    }
    const size_t enough = std::max<size_t>(20, d.sin.size() / 200);
    for (int b = 0; b < kBins; ++b) {
      if (bins[b].size() < enough) continue;
      std::sort(bins[b].begin(), bins[b].end());
      median.x.push_back((b + 0.5) * x_max / kBins);
      median.y.push_back(Quantile(bins[b], 0.5));
      median.y_low.push_back(Quantile(bins[b], 0.1));
      median.y_high.push_back(Quantile(bins[b], 0.9));
    }
    panel.series = {points, median};
    chart.panels.push_back(std::move(panel));
  }
  return RenderChartPng(chart);
}

std::vector<uint8_t> TrajectoryPlot(const AblationReport& report, size_t run_index) {
  const AblationOptions& options = report.options;
  const AblationRunResults& run = report.runs.at(run_index);
  const std::vector<TumPose>& truth = run.truth_trajectory;
  Chart chart;
  chart.title = "Drone trajectory from the ground code against ground truth: " + RunName(run.run_dir);
  chart.subtitle = truth.empty() ? "Data-zone keypoints. No groundtruth.txt in the run folder."
                                 : "Data-zone keypoints. DBSCAN noise: frames labelled noise for at least one "
                                   "inventory code (Proposed, eps " +
                                       Format("%.2f", options.dbscan_eps) + " m, minPts " +
                                       std::to_string(options.dbscan_min_pts) + ")";
  const int n_solvers = static_cast<int>(options.pnp.size());
  chart.columns = 3;
  chart.shared_legend = true;
  chart.height = n_solvers > 2 ? 380 * n_solvers + 80 : 800;

  // Truth bounds decide the view: a wrong pose metres away would otherwise squeeze the flight
  // into a dot; such points are drawn hollow on the frame's edge.
  std::vector<double> tx, ty, tz;
  for (const TumPose& p : truth) {
    tx.push_back(p.T_world_camera.translation().x());
    ty.push_back(p.T_world_camera.translation().y());
    tz.push_back(p.T_world_camera.translation().z());
  }
  for (int p = 0; p < n_solvers && static_cast<size_t>(p) < run.proposed.size(); ++p) {
    ChartSeries truth_xy, truth_z, good_xy, good_z, noise_xy, noise_z, good_err, noise_err;
    // The truth is drawn last, thin and dark, so it stays visible where the estimates cover it.
    for (ChartSeries* s : {&truth_xy, &truth_z}) {
      s->name = "ground truth";
      s->colour = kTruthColour;
      s->line = true;
      s->line_width = 1.0;
      s->marker = MarkerShape::kNone;
    }
    for (ChartSeries* s : {&good_xy, &good_z, &good_err}) {
      s->name = "PnP estimate";
      s->colour = kDataZoneColour;
      s->marker_radius = 2.5;
      s->opacity = 0.7;
      s->clamp_to_frame = true;
    }
    for (ChartSeries* s : {&noise_xy, &noise_z, &noise_err}) {
      s->name = "DBSCAN noise";
      s->colour = kNoiseColour;
      s->marker = MarkerShape::kTriangle;
      s->marker_radius = 4.0;
      s->opacity = 0.85;
      s->clamp_to_frame = true;
    }
    for (size_t i = 0; i < truth.size(); ++i) {
      truth_xy.x.push_back(tx[i]);
      truth_xy.y.push_back(ty[i]);
      truth_z.x.push_back(static_cast<double>(i));
      truth_z.y.push_back(tz[i]);
    }
    int posed = 0, noise = 0;
    std::vector<double> ex, ey, ez;
    for (const TrajectoryPoint& frame : run.proposed[p].trajectory) {
      ++posed;
      const bool is_noise = frame.dbscan_noise;
      noise += is_noise;
      const Eigen::Vector3d& d = frame.drone_position;
      ex.push_back(d.x());
      ey.push_back(d.y());
      ez.push_back(d.z());
      ChartSeries& xy = is_noise ? noise_xy : good_xy;
      ChartSeries& z = is_noise ? noise_z : good_z;
      xy.x.push_back(d.x());
      xy.y.push_back(d.y());
      z.x.push_back(frame.frame_index);
      z.y.push_back(d.z());
      if (frame.frame_index >= 0 && static_cast<size_t>(frame.frame_index) < truth.size()) {
        ChartSeries& err = is_noise ? noise_err : good_err;
        err.x.push_back(frame.frame_index);
        err.y.push_back(std::max(1e-6, (d - truth[frame.frame_index].T_world_camera.translation()).norm()));
      }
    }
    // The view: the truth's extent (or the estimates' when there is no truth), widened.
    const std::vector<double>& bx = truth.empty() ? ex : tx;
    const std::vector<double>& by = truth.empty() ? ey : ty;
    const std::vector<double>& bz = truth.empty() ? ez : tz;
    const AxisRange rx = AutoRange(bx, AxisScale::kLinear), ry = AutoRange(by, AxisScale::kLinear);
    const double margin = std::max({0.25, 0.2 * (rx.hi - rx.lo), 0.2 * (ry.hi - ry.lo)});
    const AxisRange rz = AutoRange(bz, AxisScale::kLinear);
    const double z_margin = std::max(0.25, 0.3 * (rz.hi - rz.lo));
    int off_scale = 0;
    for (size_t i = 0; i < ex.size(); ++i) {
      const bool inside =
          ex[i] >= rx.lo - margin && ex[i] <= rx.hi + margin && ey[i] >= ry.lo - margin && ey[i] <= ry.hi + margin;
      off_scale += !inside;
    }
    const std::string solver = SolverName(options.pnp[p]);
    ChartPanel top;
    top.title = solver + ": top view";
    top.note = std::to_string(posed) + " of " + std::to_string(run.frames) + " frames posed, " + std::to_string(noise) +
               " noise" + (off_scale ? ", " + std::to_string(off_scale) + " off scale (hollow, on the edge)" : "");
    top.x.label = "x (m)";
    top.y.label = "y (m)";
    top.x.min = rx.lo - margin;
    top.x.max = rx.hi + margin;
    top.y.min = ry.lo - margin;
    top.y.max = ry.hi + margin;
    top.equal_aspect = true;
    top.series = {good_xy, noise_xy, truth_xy};
    ChartPanel altitude;
    altitude.title = solver + ": altitude";
    altitude.x.label = "frame";
    altitude.y.label = "z (m)";
    altitude.y.min = rz.lo - z_margin;
    altitude.y.max = rz.hi + z_margin;
    altitude.series = {good_z, noise_z, truth_z};
    ChartPanel error;
    error.title = solver + ": position error (log scale)";
    error.x.label = "frame";
    error.y.label = "|estimate - truth| (m)";
    error.y.scale = AxisScale::kLog10;
    error.series = {good_err, noise_err};
    if (truth.empty()) error.note = "no ground truth";
    chart.panels.push_back(std::move(top));
    chart.panels.push_back(std::move(altitude));
    chart.panels.push_back(std::move(error));
  }
  return RenderChartPng(chart);
}

std::vector<ReportPlot> AblationPlots(const AblationReport& report) {
  std::vector<ReportPlot> plots;
  plots.push_back({"errors.png", AblationErrorsPlot(report)});
  plots.push_back({"pairs_sin_vs_error.png", PairsSinVsErrorPlot(report)});
  std::set<std::string> names;
  for (size_t i = 0; i < report.runs.size(); ++i) {
    std::string name = "trajectory.png";
    if (report.runs.size() > 1) {
      std::string stem = "trajectory_" + RunName(report.runs[i].run_dir);
      if (names.count(stem)) stem += "_" + std::to_string(i);
      names.insert(stem);
      name = stem + ".png";
    }
    plots.push_back({name, TrajectoryPlot(report, i)});
  }
  return plots;
}

std::string SweepPlotFileName(const std::string& parameter) { return "plot_" + SafeName(parameter) + ".png"; }

std::vector<ReportPlot> SweepPlots(const MergedSweep& merged) {
  std::vector<ReportPlot> plots;
  if (merged.rows.empty()) return plots;
  std::vector<std::string> parameters;
  for (const auto& [key, value] : merged.rows.front().at("params").items()) parameters.push_back(key);
  // Lines in the rows' order of (method, keypoints, pnp); rows without a method are the paper's.
  using Line = std::tuple<std::string, std::string, std::string>;
  const auto line_of = [](const Json& row) {
    const std::string method = row.contains("method") ? row.at("method").get<std::string>() : std::string("paper");
    return Line(method, row.at("keypoints").get<std::string>(), row.at("pnp").get<std::string>());
  };
  std::vector<Line> lines;
  for (const Json& row : merged.rows) {
    const Line line = line_of(row);
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
  }
  const int trials = merged.summary.contains("trials") ? merged.summary.at("trials").get<int>() : 0;
  for (const std::string& parameter : parameters) {
    // The parameter's values: numeric when every value reads as a number (sorted by value),
    // categories otherwise (in the order of the grid).
    std::vector<std::string> values;
    for (const Json& row : merged.rows) {
      const Json& v = row.at("params").at(parameter);
      const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
      if (std::find(values.begin(), values.end(), text) == values.end()) values.push_back(text);
    }
    bool numeric = true;
    std::map<std::string, double> number;
    for (const std::string& v : values) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      numeric = numeric && !v.empty() && end && *end == '\0' && std::isfinite(d);
      number[v] = d;
    }
    if (numeric)
      std::sort(values.begin(), values.end(),
                [&](const std::string& a, const std::string& b) { return number[a] < number[b]; });
    std::vector<double> positions;
    for (size_t i = 0; i < values.size(); ++i)
      positions.push_back(numeric ? number[values[i]] : static_cast<double>(i));
    const double span = positions.size() > 1 ? positions.back() - positions.front() : 1.0;
    const double dodge = numeric ? 0.012 * span : 0.06;

    ChartPanel error, located;
    error.title = "mean error with 95% CI";
    error.y.label = "error (m)";
    located.title = "codes located";
    located.y.label = "codes located (% of the scene's)";
    located.y.min = 0.0;
    located.y.max = 105.0;
    for (ChartPanel* panel : {&error, &located}) {
      panel->x.label = ParameterLabel(parameter);
      panel->x.tick_values = positions;
      panel->x.tick_labels = values;
      if (!numeric) {
        panel->x.min = -0.5;
        panel->x.max = values.size() - 0.5;
      }
    }
    std::vector<double> all_means;
    for (size_t l = 0; l < lines.size(); ++l) {
      ChartSeries mean, share;
      const auto& [method, keypoints, pnp] = lines[l];
      mean.name = share.name = (method == "paper" ? std::string() : method + ": ") + LineName(keypoints, pnp);
      mean.colour = share.colour = PaletteColour(static_cast<int>(l));
      mean.line = share.line = true;
      mean.marker_radius = share.marker_radius = 4.5;
      mean.marker = share.marker = l % 2 ? MarkerShape::kSquare : MarkerShape::kCircle;
      for (size_t i = 0; i < values.size(); ++i) {
        std::vector<double> means;
        int64_t codes = 0, found = 0;
        for (const Json& row : merged.rows) {
          if (line_of(row) != lines[l]) continue;
          const Json& v = row.at("params").at(parameter);
          if ((v.is_string() ? v.get<std::string>() : v.dump()) != values[i]) continue;
          codes += row.at("codes").get<int>();
          found += row.at("located").get<int>();
          if (row.at("located").get<int>() > 0) means.push_back(row.at("mean_m").get<double>());
        }
        const double x = positions[i] + (l - (lines.size() - 1) / 2.0) * dodge;
        if (codes > 0) {
          share.x.push_back(x);
          share.y.push_back(100.0 * found / codes);
        }
        if (means.empty()) continue;
        const ErrorStats stats = ComputeErrorStats(means);
        const double half = means.size() > 1 ? 1.96 * stats.sd / std::sqrt(static_cast<double>(means.size())) : 0.0;
        mean.x.push_back(x);
        mean.y.push_back(stats.mean);
        mean.y_low.push_back(stats.mean - half);
        mean.y_high.push_back(stats.mean + half);
        all_means.push_back(stats.mean - half);
        all_means.push_back(stats.mean + half);
      }
      error.series.push_back(mean);
      located.series.push_back(share);
    }
    // Log when the lines differ by an order of magnitude (EPnP against IPPE, say).
    double lo = 0.0, hi = 0.0;
    for (const double v : all_means) {
      if (v > 0.0) {
        lo = lo == 0.0 ? v : std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (lo > 0.0 && hi / lo > 8.0) {
      error.y.scale = AxisScale::kLog10;
      error.y.label = "error (m), log scale";
      for (ChartSeries& s : error.series) {
        for (double& v : s.y_low) v = std::max(v, lo * 0.5);
      }
    } else {
      error.y.include_zero = true;
    }
    Chart chart;
    chart.title = "Error against " + parameter;
    chart.subtitle = std::to_string(trials) + " trials. Point: mean over trials of each trial's mean error" +
                     (parameters.size() > 1 ? ", pooled over the other swept parameters" : std::string()) +
                     "; bars: 95% CI (1.96 SD / sqrt(n)).";
    chart.columns = 2;
    chart.shared_legend = true;
    chart.panels = {error, located};
    plots.push_back({SweepPlotFileName(parameter), RenderChartPng(chart)});
  }
  return plots;
}

}  // namespace yardstick
