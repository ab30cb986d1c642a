// `yardstick sweep`: Monte Carlo trials over a grid of scene parameters. Each trial renders its
// flight in memory, runs the estimator (one detection pass, every keypoint set and solver of
// the config) and scores the Proposed variant against the scene's own markers.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "app/command.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "estimator/position_estimator.h"
#include "eval/report_plots.h"
#include "eval/score.h"
#include "eval/sweep_config.h"
#include "eval/sweep_results.h"
#include "renderer/frame_renderer.h"
#include "renderer/render_pipeline.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct SweepFlags {
  std::string config, out, shard = "1/1", merge_dir;
  int jobs = 0;
  bool quiet = false;
};

std::vector<TruthMarker> SceneTruth(const Scene& scene) {
  std::vector<TruthMarker> truth;
  for (const MarkerSpec& m : scene.markers) {
    TruthMarker t;
    t.id = m.id;
    t.ground = m.kind == MarkerKind::kGround;
    t.payload = m.payload;
    t.side_m = m.side_m;
    t.T_world_marker = m.T_world_marker;
    truth.push_back(t);
  }
  return truth;
}

std::vector<Json> RunTrial(const SweepConfig& config, const TrialSpec& trial, int jobs) {
  const Scene scene = ParseSceneYaml(TrialSceneYaml(config, trial), config.scene, trial.seed);
  RenderedFrameSource source(scene, [](const Scene& s) { return MakeOsmesaRenderer(s); });
  if (config.segmenter != "classical")
    throw InputError("sweep: estimator.segmenter must be classical (frames are rendered in memory)");
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(config.segmenter, {});
  FrontHalfOptions front;
  front.jobs = jobs;
  front.quiet = true;
  DetectionsHeader header;
  header.camera = scene.camera;
  header.source = "memory";
  header.segmenter = segmenter->name();
  const std::vector<FrameDetections> frames = RunFrontHalf(source, *segmenter, front);
  const std::vector<TruthMarker> truth = SceneTruth(scene);
  Json params = Json::object();
  for (const auto& [key, value] : trial.assignment) params[key] = value;
  std::vector<Json> rows;
  // One row per estimator setting: the paper's method per keypoint set x solver, and the
  // bench's best method (docs/best-estimator.md) once, with its covariance coverage.
  std::vector<std::pair<std::string, EstimatorOptions>> settings;
  for (const std::string& method : config.methods) {
    if (method == "paper") {
      for (const KeypointSet keypoints : config.keypoints) {
        for (const PnpMethod pnp : config.pnp) {
          EstimatorOptions options;
          options.keypoints = keypoints;
          options.pnp = pnp;
          settings.emplace_back(method, options);
        }
      }
    } else {
      EstimatorOptions options;
      ApplyMethodPreset(method, options);
      settings.emplace_back(method, options);
    }
  }
  for (auto& [method, options] : settings) {
    options.num_threads = 1;
    const EstimateResult result = EstimatePositions(header, frames, options);
    const ScoreReport report = ScoreEstimate(truth, ToEstimatedPositions(result.inventory));
    int with_covariance = 0, inside_95 = 0;
    for (const CodeScore& code : report.codes) {
      if (!code.mahalanobis2) continue;
      ++with_covariance;
      inside_95 += *code.mahalanobis2 <= kChiSquare3Dof95;
    }
    rows.push_back({{"trial", trial.index},
                    {"trials_total", config.trials()},
                    {"cell", trial.cell},
                    {"repeat", trial.repeat},
                    {"params", params},
                    {"seed", trial.seed},
                    {"method", method},
                    {"keypoints", std::string(ToString(options.keypoints))},
                    {"pnp", std::string(ToString(options.pnp))},
                    {"frames", static_cast<int>(frames.size())},
                    {"frames_with_pose", result.frames_with_pose},
                    {"codes", static_cast<int>(report.codes.size())},
                    {"located", report.errors.count},
                    {"with_covariance", with_covariance},
                    {"inside_95", inside_95},
                    {"mean_m", report.errors.mean},
                    {"sd_m", report.errors.sd},
                    {"median_m", report.errors.median},
                    {"max_m", report.errors.max}});
  }
  return rows;
}

int RunSweep(const SweepFlags& flags) {
  const SweepConfig config = LoadSweepConfig(flags.config);
  const auto [k, n] = ParseShard(flags.shard);
  if (fs::exists(flags.out) && !fs::is_directory(flags.out)) throw InputError("--out '" + flags.out + "' is a file");
  fs::create_directories(fs::path(flags.out) / "shards");
  // Check the scene of the first trial before the long work.
  ParseSceneYaml(TrialSceneYaml(config, MakeTrial(config, 0)), config.scene, MakeTrial(config, 0).seed);
  std::vector<int> mine;
  for (int t = k - 1; t < config.trials(); t += n) mine.push_back(t);
  Progress progress("sweep " + flags.shard, static_cast<int64_t>(mine.size()), flags.quiet);
  const auto start = std::chrono::steady_clock::now();
  std::string lines;
  for (const int t : mine) {
    for (const Json& row : RunTrial(config, MakeTrial(config, t), flags.jobs)) lines += row.dump() + "\n";
    progress.Advance();
  }
  progress.Finish();
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;
  // One file per shard, written whole: re-running a shard replaces it.
  const fs::path shard_file =
      fs::path(flags.out) / "shards" / ("shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl");
  WriteFileAtomic(shard_file, lines);
  std::printf("sweep '%s' shard %d/%d: %zu of %d trials in %.2f min (%.1f trials/min) -> %s\n", config.name.c_str(), k,
              n, mine.size(), config.trials(), minutes, mine.size() / std::max(minutes, 1e-9), shard_file.c_str());
  return kExitOk;
}

int RunMerge(const SweepFlags& flags) {
  const fs::path shards = fs::path(flags.merge_dir) / "shards";
  std::error_code ec;
  if (!fs::is_directory(shards, ec)) throw InputError("sweep merge: '" + shards.string() + "' does not exist");
  std::vector<Json> rows;
  for (const auto& entry : fs::directory_iterator(shards)) {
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
        throw InputError("'" + entry.path().string() + "' line " + std::to_string(number) + ": " + e.what());
      }
    }
  }
  const MergedSweep merged = MergeSweepRows(std::move(rows));
  std::string results;
  for (const Json& row : merged.rows) results += row.dump() + "\n";
  WriteFileAtomic(fs::path(flags.merge_dir) / "results.jsonl", results);
  WriteJsonAtomic(fs::path(flags.merge_dir) / "summary.json", merged.summary);
  std::string plot_names;
  for (const ReportPlot& plot : SweepPlots(merged)) {
    WriteFileAtomic(fs::path(flags.merge_dir) / plot.file_name,
                    std::string_view(reinterpret_cast<const char*>(plot.png.data()), plot.png.size()));
    plot_names += ", " + plot.file_name;
  }
  std::printf("%-6s %-40s %-6s %-9s %-6s %7s %10s %10s %22s %10s\n", "cell", "params", "method", "keypoints", "pnp",
              "trials", "located", "mean (m)", "95% CI (m)", "in 95% ell");
  for (const Json& cell : merged.summary["cells"]) {
    const bool has_coverage = cell.contains("coverage_95") && cell["coverage_95"].is_number();
    const std::string coverage =
        has_coverage ? std::to_string(static_cast<int>(std::lround(100.0 * cell["coverage_95"].get<double>()))) + "%"
                     : "-";
    std::printf("%-6d %-40s %-6s %-9s %-6s %7d %9.1f%% %10.4f   [%.4f, %.4f] %10s\n", cell["cell"].get<int>(),
                cell["params"].dump().c_str(), cell.value("method", std::string("paper")).c_str(),
                cell["keypoints"].get<std::string>().c_str(), cell["pnp"].get<std::string>().c_str(),
                cell["trials"].get<int>(), 100.0 * cell["located_fraction"].get<double>(),
                cell["mean_of_mean_error_m"].get<double>(), cell["ci95_m"][0].get<double>(),
                cell["ci95_m"][1].get<double>(), coverage.c_str());
  }
  std::printf("merged %zu rows -> %s/results.jsonl, summary.json%s\n", merged.rows.size(), flags.merge_dir.c_str(),
              plot_names.c_str());
  return kExitOk;
}

}  // namespace

void RegisterSweepCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<SweepFlags>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Monte Carlo sweep over scene parameters (docs/sweeps.md); `sweep merge DIR` combines the shards");
  cmd->add_option("--config", flags->config, "Sweep file (sweeps/NAME.yaml)");
  cmd->add_option("--out", flags->out, "Sweep folder; each shard writes shards/shard-K-of-N.jsonl");
  cmd->add_option("--shard", flags->shard, "Run slice K of N (trials with index % N == K-1), e.g. for a Slurm array")
      ->default_str("1/1");
  cmd->add_option("--jobs", flags->jobs, "Worker threads for detection, 0 = all cores")->default_val(0);
  cmd->add_flag("--quiet", flags->quiet, "No progress line");
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Combine the shards of a sweep folder: results.jsonl, summary.json, plot_<parameter>.png");
  merge->add_option("dir", flags->merge_dir, "Sweep folder")->required();
  cmd->callback([flags, cmd, merge, &action] {
    if (merge->parsed()) {
      action = [flags] { return RunMerge(*flags); };
      return;
    }
    if (flags->config.empty() || flags->out.empty())
      throw CLI::ValidationError("sweep", "--config and --out are required");
    action = [flags] { return RunSweep(*flags); };
  });
}

}  // namespace yardstick
