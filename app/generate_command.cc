#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <numeric>

#include "app/command.h"
#include "core/error.h"
#include "core/flag_text.h"
#include "core/output_guard.h"
#include "generator/dataset_writer.h"

namespace yardstick {
namespace {

struct GenerateFlags {
  DatasetOptions options;
  int count = 0;
  std::string split, codes_per_image = "2-5", out, backgrounds, payloads, versions = "3", ec_levels = "H";
  CLI::Option* count_option = nullptr;
};

int RunGenerate(GenerateFlags& flags) {
  DatasetOptions& options = flags.options;
  options.out = flags.out;
  options.backgrounds = flags.backgrounds;
  options.payloads = flags.payloads;
  if (!flags.split.empty()) {
    options.split_counts = ParseSplitCounts("--split", flags.split);
  } else if (flags.count_option->count() > 0) {
    if (flags.count <= 0) throw InputError("--count = " + std::to_string(flags.count) + ": must be at least 1 image");
    options.split_counts = SplitCountsFor(flags.count);
  }
  const auto [lo, hi] = ParseCodesPerImage("--codes-per-image", flags.codes_per_image);
  options.generator.codes_min = lo;
  options.generator.codes_max = hi;
  options.generator.specs = ParseQrSpecs("--versions", flags.versions, "--ec-levels", flags.ec_levels);
  CheckOutputsApart({{"--out", flags.out}}, {{"--backgrounds", flags.backgrounds}, {"--payloads", flags.payloads}});
  const DatasetSummary summary = GenerateDataset(options);
  const int images = std::accumulate(summary.images.begin(), summary.images.end(), 0);
  const int codes = std::accumulate(summary.codes.begin(), summary.codes.end(), 0);
  std::printf("wrote %d images (train %d, val %d, test %d) with %d codes to %s in %.1f s (%.1f images/s)\n", images,
              summary.images[0], summary.images[1], summary.images[2], codes, options.out.string().c_str(),
              summary.seconds, images / std::max(1e-9, summary.seconds));
  return kExitOk;
}

}  // namespace

void RegisterGenerateCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<GenerateFlags>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Make a segmentation training set: warped QR codes (version 3-H by default) composited onto backgrounds, with "
      "masks "
      "and COCO annotations (DIR/<split>/{images,masks}/NNNNNN.png, annotations.json, manifest.json).");
  GeneratorOptions& g = flags->options.generator;
  cmd->add_option("--out", flags->out, "Output folder (created; refused if it exists and is not empty)")->required();
  auto* count = flags->count_option = cmd->add_option("--count", flags->count, "Total images, split 4:1:1");
  auto* split =
      cmd->add_option("--split", flags->split, "Images per split as TRAIN,VAL,TEST")->default_str("4000,1000,1000");
  count->excludes(split);
  cmd->add_option("--seed", flags->options.seed, "Seed for everything random")
      ->default_val(0)
      ->check(CLI::Validator(CheckSeedText, "SEED"));
  cmd->add_option("--size", g.image_size, "Image side in pixels")->default_val(640);
  cmd->add_option("--backgrounds", flags->backgrounds,
                  "Folder of background images (any depth; a Places365 folder works). Default: Debian's "
                  "wallpaper photos, or procedural textures if none are installed");
  cmd->add_option("--payloads", flags->payloads,
                  "Text file of payloads to encode, one per line (each must fit every version and level). "
                  "Default: random payloads of the YS1 schema that fit each code");
  cmd->add_option("--versions", flags->versions, "QR versions drawn per code: N, A-B or a list (1-40)")
      ->default_str("3");
  cmd->add_option("--ec-levels", flags->ec_levels, "EC levels drawn per code: any of L,M,Q,H")->default_str("H");
  cmd->add_option("--codes-per-image", flags->codes_per_image, "Codes per image, N or MIN-MAX")->default_str("2-5");
  cmd->add_option("--min-side", g.min_side_px, "Smallest version 3 side in pixels (others: same module size)")
      ->default_val(58.0);
  cmd->add_option("--max-side-fraction", g.max_side_fraction, "Largest symbol side as a fraction of --size")
      ->default_val(0.35);
  cmd->add_option("--hard-negatives", g.hard_negative_rate, "Share of images with code-like clutter")->default_val(0.5);
  cmd->add_option("--occlusion", g.occlusion_rate, "Share of codes partly occluded (occluder cut from the mask)")
      ->default_val(0.0);
  cmd->add_option("--dirt", g.dirt_rate, "Share of codes with dirt smudges (kept in the mask)")->default_val(0.0);
  cmd->add_option("--photometric", g.photometric_strength, "Strength of photometric perturbations, 0 = none")
      ->default_val(1.0);
  cmd->add_option("--jobs", flags->options.jobs, "Worker threads, 0 = all cores (output does not depend on it)")
      ->default_val(0);
  cmd->add_flag("--overwrite", flags->options.overwrite,
                "Replace an existing --out folder once the new one is complete");
  cmd->add_flag("--quiet", flags->options.quiet, "No progress line");
  cmd->callback([flags, &action] { action = [flags] { return RunGenerate(*flags); }; });
}

}  // namespace yardstick
