// `yardstick sweep`: Monte Carlo trials over a grid of scene parameters. Each trial renders its
// flight in memory, runs the estimator (one detection pass, every keypoint set and solver of
// the config) and scores the Proposed variant against the scene's own markers.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/command.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "eval/report_files.h"
#include "eval/sweep_config.h"
#include "eval/sweep_results.h"
#include "eval/sweep_trial.h"
#include "renderer/frame_renderer.h"
#include "renderer/render_pipeline.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct SweepFlags {
  std::string config, out, shard = "1/1", merge_dir;
  int jobs = 0;
  bool quiet = false;
};

int RunSweep(const SweepFlags& flags) {
  const SweepConfig config = LoadSweepConfig(flags.config);
  const auto [k, n] = ParseShard(flags.shard);
  if (fs::exists(flags.out) && !fs::is_directory(flags.out)) throw InputError("--out '" + flags.out + "' is a file");
  CheckSweepScene(config);
  const fs::path shard_file = fs::path(flags.out) / "shards" / ShardFileName(k, n);
  fs::create_directories(shard_file.parent_path());
  const TrialFramesFactory frames = [](const Scene& scene) -> std::unique_ptr<FrameSource> {
    return std::make_unique<RenderedFrameSource>(scene, [](const Scene& s) { return MakeOsmesaRenderer(s); });
  };
  const SweepShard shard = RunSweepShard(config, k, n, frames, flags.jobs, flags.quiet);
  WriteFileAtomic(shard_file, shard.lines);  // written whole: re-running a shard replaces it
  const double minutes = shard.seconds / 60.0;
  std::printf("sweep '%s' shard %d/%d: %zu of %d trials in %.2f min (%.1f trials/min) -> %s\n", config.name.c_str(), k,
              n, shard.trials.size(), config.trials(), minutes, shard.trials.size() / std::max(minutes, 1e-9),
              shard_file.c_str());
  return kExitOk;
}

int RunMerge(const SweepFlags& flags) {
  const MergedSweep merged = MergeSweepRows(ReadShardRows(flags.merge_dir));
  const std::vector<OutputFile> files = SweepMergeFiles(merged);
  WriteFilesAtomic(flags.merge_dir, files);
  std::fputs(SweepSummaryTable(merged.summary).c_str(), stdout);
  std::printf("merged %zu rows -> %s: %s\n", merged.rows.size(), flags.merge_dir.c_str(), FileNames(files).c_str());
  return kExitOk;
}

}  // namespace

void RegisterSweepCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<SweepFlags>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Monte Carlo sweep over scene parameters (docs/design/sweeps.md); `sweep merge DIR` combines the shards");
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
