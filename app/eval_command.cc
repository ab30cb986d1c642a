#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "app/command.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/output_guard.h"
#include "detector/segmenter.h"
#include "estimator/detections_io.h"
#include "eval/report_files.h"
#include "eval/run_truth.h"
#include "eval/score.h"

namespace yardstick {
namespace {

struct ScoreFlags {
  std::string run, estimate, out;
};

int RunScore(const ScoreFlags& flags) {
  CheckOutputFilesApart({{"--out", flags.out}}, {{"--run", flags.run}, {"--estimate", flags.estimate}});
  const ScoreReport report = ScoreRunEstimate(flags.run, ReadEstimatedPositions(flags.estimate));
  std::fputs(ScoreTable(report).c_str(), stdout);
  if (!flags.out.empty()) WriteJsonAtomic(flags.out, ScoreReportJson(report));
  return kExitOk;
}

struct AblationFlags {
  std::vector<std::string> runs;
  std::string out, pnp = "epnp,ippe", segmenter = "classical", reference_sd;
  int jobs = 0;
  bool quiet = false, overwrite = false;
  AblationOptions options;
};

int RunAblationCommand(AblationFlags& flags) {
  flags.options.pnp = ParsePnpMethodList(flags.pnp);
  if (!flags.reference_sd.empty()) flags.options.reference_prior = ParseReferencePrior(flags.reference_sd);
  flags.options.Check();
  CheckOutputDirectory(flags.out, flags.overwrite, "--out");
  for (const std::string& run : flags.runs) CheckOutputsApart({{"--out", flags.out}}, {{"--run", run}});
  const std::vector<AblationRun> runs =
      DetectAblationRuns({flags.runs.begin(), flags.runs.end()}, flags.segmenter, flags.jobs, flags.quiet);
  std::vector<OutputFile> detections;
  for (size_t i = 0; i < runs.size(); ++i) {
    detections.push_back(
        {"detections_" + std::to_string(i) + ".jsonl", FormatDetections(runs[i].header, runs[i].frames)});
  }
  std::vector<OutputFile> files = AblationReportFiles(RunAblationReport(runs, flags.options));
  const std::string names = FileNames(files);
  files.insert(files.end(), detections.begin(), detections.end());
  WriteFolderAtomic(flags.out, flags.overwrite, files);
  std::fputs(files.front().bytes.c_str(), stdout);  // ablation.md
  std::printf("\nreport: %s (%s, detections_*.jsonl)\n", flags.out.c_str(), names.c_str());
  return kExitOk;
}

struct SegmentationFlags {
  std::string dataset, run, out, segmenter = "classical";
  bool quiet = false, overwrite = false;
  SegmentationEvalOptions options;
};

int RunSegmentationCommand(const SegmentationFlags& flags) {
  if (flags.dataset.empty() == flags.run.empty()) {
    throw InputError("eval segmentation: give exactly one of --dataset DIR/<split> and --run RUN_DIR");
  }
  SegmentationEvalOptions options = flags.options;
  options.quiet = flags.quiet;
  options.Check();
  CheckOutputDirectory(flags.out, flags.overwrite, "--out");
  CheckOutputsApart({{"--out", flags.out}}, {{"--dataset", flags.dataset}, {"--run", flags.run}});
  const bool run = !flags.run.empty();
  const std::string source = run ? flags.run : flags.dataset;
  // The oracle reads <folder>/masks/NNNNNN.png: a run's instance masks or a split's masks.
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(flags.segmenter, source);
  const SegmentationEvaluation evaluation = EvaluateSegmentation(run, source, *segmenter, options);
  const std::vector<OutputFile> files =
      SegmentationReportFiles(Summarise(evaluation.images), evaluation.info, evaluation.images);
  WriteFolderAtomic(flags.out, flags.overwrite, files);
  std::fputs(files.front().bytes.c_str(), stdout);  // segmentation.md
  std::printf("\nreport: %s (%s)\n", flags.out.c_str(), FileNames(files).c_str());
  return kExitOk;
}

}  // namespace

void RegisterEvalCommand(CLI::App& app, CommandAction& action) {
  CLI::App* eval = app.add_subcommand("eval", "Score estimates against ground truth");
  eval->require_subcommand(1);
  auto flags = std::make_shared<ScoreFlags>();
  CLI::App* score =
      eval->add_subcommand("score", "Per-code position errors of an estimate against a run's markers.json");
  score->add_option("--run", flags->run, "The run folder the estimate was made from")->required();
  score->add_option("--estimate", flags->estimate, "estimate.json")->required();
  score->add_option("--out", flags->out, "Also write the scores as JSON");
  score->callback([flags, &action] { action = [flags] { return RunScore(*flags); }; });

  auto ablation_flags = std::make_shared<AblationFlags>();
  CLI::App* ablation = eval->add_subcommand(
      "ablation",
      "The paper's Table 2: Base, Proposed, w/o DBSCAN, w/o Correction x quad, data zone, per PnP solver, "
      "from one detection pass per run, scored against ground truth");
  ablation->add_option("--run", ablation_flags->runs, "Run folders (errors are pooled over all)")
      ->required()
      ->expected(1, -1);
  ablation
      ->add_option("--out", ablation_flags->out, "Report folder: ablation.md, ablation.csv, ablation.json, PNG plots")
      ->required();
  ablation->add_option("--pnp", ablation_flags->pnp, "Comma-separated PnP solvers")->default_str("epnp,ippe");
  ablation->add_option("--segmenter", ablation_flags->segmenter, "classical | oracle | model:FILE | onnx:FILE")
      ->default_str("classical");
  ablation->add_option("--dbscan-eps", ablation_flags->options.dbscan_eps, "DBSCAN radius, metres")->default_val(0.2);
  ablation->add_option("--dbscan-min-pts", ablation_flags->options.dbscan_min_pts, "DBSCAN minPts")->default_val(3);
  ablation->add_option("--reference-sd", ablation_flags->reference_sd,
                       "Best row's reference tolerances P_M,H_M,YAW_DEG,TILT_DEG,SCALE (0,0,0,0,0: exact world)");
  ablation->add_option("--jobs", ablation_flags->jobs, "Worker threads, 0 = all cores")->default_val(0);
  ablation->add_flag("--overwrite", ablation_flags->overwrite, "Replace an existing report folder");
  ablation->add_flag("--quiet", ablation_flags->quiet, "No progress line");
  ablation->callback(
      [ablation_flags, &action] { action = [ablation_flags] { return RunAblationCommand(*ablation_flags); }; });

  auto seg_flags = std::make_shared<SegmentationFlags>();
  CLI::App* segmentation = eval->add_subcommand(
      "segmentation",
      "The paper's Table 1: mean IoU of the segmenter's masks and the decoding rate, on a generated "
      "dataset split or a rendered run folder");
  segmentation->add_option("--dataset", seg_flags->dataset,
                           "A generated split, DIR/test (images/, masks/, annotations.json)");
  segmentation->add_option("--run", seg_flags->run, "A run folder (frames/, masks/, frames.jsonl, markers.json)");
  segmentation->add_option("--segmenter", seg_flags->segmenter, "classical | oracle | model:FILE | onnx:FILE")
      ->default_str("classical");
  segmentation->add_option("--out", seg_flags->out, "Report folder: segmentation.md, segmentation.json")->required();
  segmentation->add_option("--stride", seg_flags->options.stride, "Every N-th image or frame")->default_val(1);
  segmentation
      ->add_option("--min-side", seg_flags->options.min_side_px,
                   "Run folders: codes in the image with a side >= this many px count in the decoding rate")
      ->default_val(60.0);
  segmentation->add_option("--jobs", seg_flags->options.jobs, "Worker threads, 0 = all cores")->default_val(0);
  segmentation->add_flag("--overwrite", seg_flags->overwrite, "Replace an existing report folder");
  segmentation->add_flag("--quiet", seg_flags->quiet, "No progress line");
  segmentation->callback([seg_flags, &action] { action = [seg_flags] { return RunSegmentationCommand(*seg_flags); }; });
}

}  // namespace yardstick
