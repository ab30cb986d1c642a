#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/command.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/flag_text.h"
#include "core/output_guard.h"
#include "renderer/frame_renderer.h"
#include "renderer/render_pipeline.h"
#include "renderer/scene_yaml.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct RenderFlags {
  std::string scene, out, sensor = "on", format = "png", backend = "osmesa";
  uint64_t seed = 0;
  bool seed_given = false, no_video = false;
  RenderRunOptions options;
};

// The embedded default: scenes/paper_yard.yaml of the working folder, else the shipped one.
fs::path DefaultScene() {
  std::error_code ec;
  const fs::path local = fs::path("scenes") / "paper_yard.yaml";
  return fs::is_regular_file(local, ec) ? local : BuiltInScenesDir() / "paper_yard.yaml";
}

int RunRender(RenderFlags& flags) {
  const fs::path scene_path = flags.scene.empty() ? DefaultScene() : fs::path(flags.scene);
  // Everything the user can get wrong is checked before any output exists.
  Scene scene = LoadSceneFile(scene_path, flags.seed_given ? std::optional<uint64_t>(flags.seed) : std::nullopt);
  if (flags.sensor == "off") scene.sensor.enabled = false;
  RenderRunOptions& options = flags.options;
  options.folder.out = flags.out;
  options.folder.video = !flags.no_video;
  options.folder.format = flags.format == "jpg" ? FrameFormat::kJpg : FrameFormat::kPng;
  options.parameters = {{"scene", scene_path.string()},     {"seed", scene.seed},
                        {"layout_seed", scene.layout_seed}, {"layout_seed_fixed", scene.layout_seed_fixed},
                        {"frames", options.frames},         {"sensor", flags.sensor},
                        {"depth", options.folder.depth},    {"video", options.folder.video},
                        {"format", flags.format},           {"strict", options.strict},
                        {"backend", flags.backend}};
  CheckOutputDirectory(options.folder.out, options.folder.overwrite, "--out");
  CheckOutputsApart({{"--out", flags.out}}, {{"--scene", scene_path}});
  const RenderBackend backend = flags.backend == "egl" ? RenderBackend::kEgl : RenderBackend::kOsmesa;
  const RendererFactory factory = [backend](const Scene& s) { return MakeGlRenderer(s, backend); };
  const RenderRunSummary summary = RenderRun(scene, factory, options);
  for (const std::string& warning : summary.warnings) std::fprintf(stderr, "yardstick: warning: %s\n", warning.c_str());
  std::printf(
      "rendered %d frames of '%s' (%zu markers, %d frames with a ground code) to %s in %.1f s (%.1f frames/s)\n",
      summary.frames, scene.name.c_str(), scene.markers.size(), summary.frames_with_ground_code, flags.out.c_str(),
      summary.seconds, summary.frames / std::max(1e-9, summary.seconds));
  return kExitOk;
}

}  // namespace

void RegisterRenderCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<RenderFlags>();
  RenderRunOptions& options = flags->options;
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Fly a virtual drone through a scene and write the run folder: frames, video.mp4, camera.yaml, groundtruth.txt "
      "(TUM), frames.jsonl, markers.json, 16-bit instance masks, scene.yaml, manifest.json.");
  cmd->add_option("--scene", flags->scene,
                  "Scene file (YAML, docs/reference/scene-format.md); default scenes/paper_yard.yaml");
  cmd->add_option("--out", flags->out, "Run folder (created; refused if it exists and is not empty)")->required();
  cmd->add_option("--frames", options.frames, "Keep the first N frames of the flight (0 = all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  auto* seed = cmd->add_option("--seed", flags->seed,
                               "Seed for everything random (layout too, unless the scene fixes layout_seed)")
                   ->check(CLI::Validator(CheckSeedText, "SEED"));
  cmd->add_option("--jobs", options.jobs,
                  "Worker threads, each with its own backend; 0 = all cores (output does not depend on it)")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sensor", flags->sensor, "on, or off for the ideal image (lens distortion is kept)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("--depth", options.folder.depth, "Also write depth/NNNNNN.exr (float32 metres along the optical axis)");
  cmd->add_flag("--no-video", flags->no_video, "Skip video.mp4");
  cmd->add_option("--format", flags->format, "Frame files: png (lossless) or jpg")
      ->capture_default_str()
      ->check(CLI::IsMember({"png", "jpg"}));
  cmd->add_option("--backend", flags->backend, "osmesa (llvmpipe), or egl: a GPU where one is, else llvmpipe")
      ->capture_default_str()
      ->check(CLI::IsMember({"osmesa", "egl"}));
  cmd->add_flag("--strict", options.strict, "Exit 2 when no frame shows a ground code");
  cmd->add_flag("--overwrite", options.folder.overwrite,
                "Replace an existing --out folder once the new one is complete");
  cmd->add_flag("--quiet", options.quiet, "No progress line");
  cmd->callback([flags, seed, &action] {
    flags->seed_given = seed->count() > 0;
    action = [flags] { return RunRender(*flags); };
  });
}

}  // namespace yardstick
