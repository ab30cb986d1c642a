// `yardstick sweep`: Monte Carlo trials over a grid of scene parameters. Each trial renders its
// flight in memory, runs the estimator (one detection pass, every keypoint set and solver of
// the config) and scores the Proposed variant against the scene's own markers.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "eval/sweep_config.h"
#include "eval/sweep_plan.h"
#include "eval/sweep_shard.h"
#include "renderer/frame_renderer.h"
#include "renderer/render_pipeline.h"

namespace yardstick {
namespace {

struct SweepFlags {
  std::string config, out, shard = "1/1", merge_dir, backend = "osmesa";
  SweepPlanOptions plan;
  bool plan_only = false, quiet = false;
};

int RunSweep(const SweepFlags& flags) {
  const SweepConfig config = LoadSweepConfig(flags.config);
  const RenderBackend backend = flags.backend == "egl" ? RenderBackend::kEgl : RenderBackend::kOsmesa;
  const TrialFramesFactory frames = [backend](const Scene& scene) -> std::unique_ptr<FrameSource> {
    return std::make_unique<RenderedFrameSource>(scene,
                                                 [backend](const Scene& s) { return MakeGlRenderer(s, backend); });
  };
  if (flags.plan_only) {
    std::fputs(SweepPlanText(config, PlanSweep(config, flags.plan, frames)).c_str(), stdout);
    return kExitOk;
  }
  const auto [k, n] = ParseShard(flags.shard);
  const ShardRun run = RunSweepShardInto(config, flags.out, k, n, frames, flags.plan.jobs, flags.quiet);
  std::puts(ShardRunMessage(config, k, n, run).c_str());
  return kExitOk;
}

int RunMerge(const SweepFlags& flags) {
  std::fputs(MergeSweepFolder(flags.merge_dir).c_str(), stdout);
  return kExitOk;
}

}  // namespace

void RegisterSweepCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<SweepFlags>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Monte Carlo sweep over scene parameters (docs/design/sweeps.md); `sweep merge DIR` combines the shards");
  cmd->add_option("--config", flags->config, "Sweep file (sweeps/NAME.yaml)");
  cmd->add_option("--out", flags->out,
                  "Sweep folder; each shard appends its finished trials to shards/shard-K-of-N.jsonl "
                  "(a rerun resumes)");
  cmd->add_option("--shard", flags->shard, "Run slice K of N (trials with index % N == K-1), e.g. for a Slurm array")
      ->default_str("1/1");
  cmd->add_option("--jobs", flags->plan.jobs, "Worker threads for detection, 0 = all cores")->default_val(0);
  cmd->add_option("--backend", flags->backend, "GL backend of the trials' renders, as render's (osmesa or egl)")
      ->capture_default_str()
      ->check(CLI::IsMember({"osmesa", "egl"}));
  cmd->add_flag("--plan", flags->plan_only,
                "Print trials, frames and each shard's estimated wall time; writes nothing");
  cmd->add_option("--shards", flags->plan.shards, "With --plan: the shards N to estimate")->default_val(1);
  cmd->add_flag("--quiet", flags->quiet, "No progress line");
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Combine the shards of a sweep folder: results.jsonl, summary.json, plot_<parameter>.png");
  merge->add_option("dir", flags->merge_dir, "Sweep folder")->required();
  cmd->callback([flags, cmd, merge, &action] {
    if (merge->parsed()) {
      action = [flags] { return RunMerge(*flags); };
      return;
    }
    if (flags->config.empty() || (flags->out.empty() && !flags->plan_only))
      throw CLI::ValidationError("sweep", "--config and --out (or --plan) are required");
    action = [flags] { return RunSweep(*flags); };
  });
}

}  // namespace yardstick
