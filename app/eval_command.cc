#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <sstream>

#include "app/command.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/pose.h"
#include "core/run_folder.h"
#include "detector/frame_sources.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "estimator/detections_io.h"
#include "estimator/estimate_io.h"
#include "eval/ablation.h"
#include "eval/report_plots.h"
#include "eval/run_truth.h"
#include "eval/score.h"
#include "eval/segmentation_metrics.h"

namespace yardstick {
namespace {

struct ScoreFlags {
  std::string run, estimate, out;
};

Json ScoreJson(const ScoreReport& report) {
  Json codes = Json::array();
  for (const CodeScore& code : report.codes) {
    codes.push_back({{"marker", code.marker_id},
                     {"payload", code.payload},
                     {"status", code.status},
                     {"error_m", code.error_m ? Json(*code.error_m) : Json(nullptr)}});
  }
  const ErrorStats& e = report.errors;
  return {{"located", e.count},
          {"codes", static_cast<int>(report.codes.size())},
          {"error_m", {{"mean", e.mean}, {"sd", e.sd}, {"median", e.median}, {"p90", e.p90}, {"max", e.max}}},
          {"unknown_payloads", report.unknown_payloads},
          {"per_code", codes}};
}

int RunScore(const ScoreFlags& flags) {
  const std::vector<TruthMarker> truth = ReadRunTruth(flags.run);
  const std::vector<EstimatedPosition> estimate = ReadEstimatedPositions(flags.estimate);
  const ScoreReport report = ScoreEstimate(truth, estimate);
  std::printf("%-8s %-32s %-18s %s\n", "marker", "payload", "status", "error (m)");
  for (const CodeScore& code : report.codes) {
    char error[32] = "-";
    if (code.error_m) std::snprintf(error, sizeof(error), "%.4f", *code.error_m);
    std::printf("%-8s %-32s %-18s %s\n", code.marker_id.c_str(), code.payload.c_str(), code.status.c_str(), error);
  }
  const ErrorStats& e = report.errors;
  std::printf(
      "located %d of %zu inventory codes: error mean %.4f m, SD %.4f m, median %.4f m, p90 %.4f m, max %.4f m\n",
      e.count, report.codes.size(), e.mean, e.sd, e.median, e.p90, e.max);
  if (report.unknown_payloads > 0)
    std::printf("%d estimated payloads match no marker of the run\n", report.unknown_payloads);
  if (!flags.out.empty()) WriteJsonAtomic(flags.out, ScoreJson(report));
  return kExitOk;
}

struct AblationFlags {
  std::vector<std::string> runs;
  std::string out;
  std::string pnp = "epnp,ippe";
  std::string segmenter = "classical";
  int jobs = 0;
  bool quiet = false, overwrite = false;
  AblationOptions options;
};

std::vector<PnpMethod> ParsePnpList(const std::string& text) {
  std::vector<PnpMethod> list;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (!item.empty()) list.push_back(ParsePnpMethod(item));
  }
  if (list.empty()) throw InputError("--pnp = '" + text + "': give a comma-separated list such as epnp,ippe");
  return list;
}

int RunAblationCommand(AblationFlags& flags) {
  flags.options.pnp = ParsePnpList(flags.pnp);
  flags.options.Check();
  CheckOutputDirectory(flags.out, flags.overwrite, "--out");
  // Read and check every run before the long work starts.
  std::vector<AblationRun> runs;
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const std::string& run_dir : flags.runs) {
    AblationRun run;
    run.run_dir = run_dir;
    run.truth = ReadRunTruth(run_dir);
    run.truth_trajectory = RunFolder(run_dir).ReadTruthTrajectoryIfAny();
    sources.push_back(OpenRunFolderFrames(run_dir));
    runs.push_back(std::move(run));
  }
  StagedDirectory staged(flags.out, flags.overwrite);
  for (size_t i = 0; i < runs.size(); ++i) {
    // One detection pass per run; every variant and solver reuses it.
    const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(flags.segmenter, runs[i].run_dir);
    runs[i].header.camera = sources[i]->camera();
    runs[i].header.source = sources[i]->description();
    runs[i].header.segmenter = segmenter->name();
    FrontHalfOptions front;
    front.jobs = flags.jobs;
    front.quiet = flags.quiet;
    runs[i].frames = RunFrontHalf(*sources[i], *segmenter, front);
    WriteDetectionsFile(staged.staging() / ("detections_" + std::to_string(i) + ".jsonl"), runs[i].header,
                        runs[i].frames);
  }
  const AblationReport report = RunAblationReport(runs, flags.options);
  const std::string markdown = AblationMarkdown(report);
  WriteFileAtomic(staged.staging() / "ablation.md", markdown);
  WriteFileAtomic(staged.staging() / "ablation.csv", AblationCsv(report));
  WriteJsonAtomic(staged.staging() / "ablation.json", AblationJson(report));
  std::string plot_names;
  for (const ReportPlot& plot : AblationPlots(report)) {
    WriteFileAtomic(staged.staging() / plot.file_name,
                    std::string_view(reinterpret_cast<const char*>(plot.png.data()), plot.png.size()));
    plot_names += ", " + plot.file_name;
  }
  staged.Commit();
  std::fputs(markdown.c_str(), stdout);
  std::printf("\nreport: %s (ablation.md, ablation.csv, ablation.json%s, detections_*.jsonl)\n", flags.out.c_str(),
              plot_names.c_str());
  return kExitOk;
}

struct SegmentationFlags {
  std::string dataset, run, out;
  std::string segmenter = "classical";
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
  const bool run = !flags.run.empty();
  const std::string source = run ? flags.run : flags.dataset;
  // The oracle reads <folder>/masks/NNNNNN.png: a run's instance masks or a split's masks.
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(flags.segmenter, source);
  const std::vector<ImageSegmentation> images = run ? EvaluateRunSegmentation(flags.run, *segmenter, options)
                                                    : EvaluateDatasetSegmentation(flags.dataset, *segmenter, options);
  SegmentationReportInfo info;
  info.source_kind = run ? "run" : "dataset";
  info.source = source;
  info.segmenter = segmenter->name();
  info.stride = options.stride;
  info.min_side_px = options.min_side_px;
  const SegmentationSummary summary = Summarise(images);
  const std::string markdown = SegmentationMarkdown(summary, info);
  StagedDirectory staged(flags.out, flags.overwrite);
  WriteFileAtomic(staged.staging() / "segmentation.md", markdown);
  WriteJsonAtomic(staged.staging() / "segmentation.json", SegmentationJson(summary, info, images));
  staged.Commit();
  std::fputs(markdown.c_str(), stdout);
  std::printf("\nreport: %s (segmentation.md, segmentation.json)\n", flags.out.c_str());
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
