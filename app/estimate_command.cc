#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "core/frame_source.h"
#include "core/json_io.h"
#include "detector/frame_sources.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "estimator/detections_io.h"
#include "estimator/estimate_io.h"
#include "estimator/position_estimator.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

struct EstimateFlags {
  std::string run, video, images, camera, from_detections;
  std::string out, detections_out;
  std::string segmenter = "classical";
  std::string keypoints = "datazone";
  std::string pnp = "ippe";
  std::string method = "paper", position;
  bool no_dbscan = false, no_correction = false, quiet = false;
  bool disambiguate = false, refine_pose = false, fuse_code_pose = false, consensus = false, all_references = false;
  std::string site_map;
  double inventory_side_m = 0.2;
  double fps = 30.0;
  int jobs = 0;
  bool keypoints_given = false;
  EstimatorOptions options;
};

int RunEstimate(EstimateFlags& flags) {
  const int sources =
      !flags.run.empty() + !flags.video.empty() + !flags.images.empty() + !flags.from_detections.empty();
  if (sources != 1) throw InputError("give exactly one of --run, --video, --images, --from-detections");
  if ((!flags.video.empty() || !flags.images.empty()) && flags.camera.empty()) {
    throw InputError("--video and --images need --camera camera.yaml");
  }
  EstimatorOptions& options = flags.options;
  options.keypoints = ParseKeypointSet(flags.keypoints);
  options.pnp = ParsePnpMethod(flags.pnp);
  options.use_dbscan = !flags.no_dbscan;
  options.use_correction = !flags.no_correction;
  // The preset first, then the single switches on top of it (they only ever add).
  ApplyMethodPreset(flags.method, options);
  if (flags.method == "best" && flags.keypoints_given) options.keypoints = ParseKeypointSet(flags.keypoints);
  if (!flags.position.empty()) options.position = ParsePositionMethod(flags.position);
  if (flags.disambiguate) options.disambiguate_pose = true;
  if (flags.fuse_code_pose) options.fuse_code_pose = true;
  if (flags.consensus) options.reprojection_consensus = true;
  if (flags.all_references) options.references.all_references = true;
  if (!flags.site_map.empty()) options.references.site_map = ReadSiteMap(flags.site_map);
  options.inventory_side_m = flags.inventory_side_m;
  if (flags.refine_pose) options.refine_pose = true;
  options.num_threads = flags.jobs;
  options.Check();
  if (fs::is_directory(flags.out)) throw InputError("--out '" + flags.out + "' is a folder; expected a file name");

  DetectionsHeader header;
  std::vector<FrameDetections> frames;
  Json front_timings = Json::object();
  if (!flags.from_detections.empty()) {
    DetectionsFile file = ReadDetectionsFile(flags.from_detections);
    header = std::move(file.header);
    frames = std::move(file.frames);
  } else {
    std::unique_ptr<FrameSource> source;
    if (!flags.run.empty()) {
      source = OpenRunFolderFrames(flags.run);
    } else if (!flags.video.empty()) {
      source = OpenVideoFrames(flags.video, flags.camera);
    } else {
      source = OpenImageFolderFrames(flags.images, flags.camera, flags.fps);
    }
    const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(flags.segmenter, flags.run);
    header.camera = source->camera();
    header.source = source->description();
    header.segmenter = segmenter->name();
    FrontHalfOptions front;
    front.jobs = flags.jobs;
    front.quiet = flags.quiet;
    const auto start = std::chrono::steady_clock::now();
    frames = RunFrontHalf(*source, *segmenter, front);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    front_timings = {{"front_half_ms", seconds * 1000.0},
                     {"front_half_frames_per_second", frames.size() / std::max(seconds, 1e-9)}};
    if (!flags.detections_out.empty()) WriteDetectionsFile(flags.detections_out, header, frames);
  }
  const EstimateResult result = EstimatePositions(header, frames, options);
  WriteEstimateJson(flags.out, header, options, result, front_timings);

  int located = 0;
  for (const InventoryEstimate& code : result.inventory) located += code.status == InventoryStatus::kOk;
  std::printf("%zu frames (%d with a drone pose), %zu inventory codes, %d located -> %s\n", frames.size(),
              result.frames_with_pose, result.inventory.size(), located, flags.out.c_str());
  if (result.payloads_outside_schema > 0) {
    std::printf("%d decoded payloads were outside the YS1 schema and ignored\n", result.payloads_outside_schema);
  }
  return kExitOk;
}

}  // namespace

void RegisterEstimateCommand(CLI::App& app, CommandAction& action) {
  auto flags = std::make_shared<EstimateFlags>();
  CLI::App* cmd = app.add_subcommand(
      "estimate",
      "Locate inventory codes in 3D from drone video (the paper's pipeline): segment, fit quads, decode, PnP on the "
      "ground code, DBSCAN over drone positions, rays, sin-weighted pair midpoints.");
  cmd->add_option("--run", flags->run, "A run folder (frames/ and camera.yaml)");
  cmd->add_option("--video", flags->video, "A video file (needs --camera)");
  cmd->add_option("--images", flags->images, "A folder of images in name order (needs --camera)");
  cmd->add_option("--camera", flags->camera, "camera.yaml (OpenCV FileStorage) for --video / --images");
  cmd->add_option("--fps", flags->fps, "Frame rate of --images, for timestamps")->default_val(30.0);
  cmd->add_option("--from-detections", flags->from_detections, "Run the back half alone on a saved detections file");
  cmd->add_option("--out", flags->out, "estimate.json to write")->required();
  cmd->add_option("--detections-out", flags->detections_out, "Also save the detections (JSON lines)");
  cmd->add_option("--segmenter", flags->segmenter,
                  "classical | oracle (run folders only) | model:FILE (models/qr_unet_w8d5.json ships) | onnx:FILE")
      ->default_str("classical");
  CLI::Option* keypoints =
      cmd->add_option("--keypoints", flags->keypoints, "PnP keypoints of the ground code: quad | datazone | patterns")
          ->default_str("datazone");
  cmd->add_option("--pnp", flags->pnp, "epnp (the paper's) | ippe | ippe_square | sqpnp | iterative")
      ->default_str("ippe");
  cmd->add_flag("--no-dbscan", flags->no_dbscan, "Keep every frame (no DBSCAN over drone positions)");
  cmd->add_flag("--no-correction", flags->no_correction,
                "Plain mean of pair midpoints instead of the sin-weighted one");
  cmd->add_option("--dbscan-eps", flags->options.dbscan_eps, "DBSCAN radius, metres")->default_val(0.2);
  cmd->add_option("--dbscan-min-pts", flags->options.dbscan_min_pts, "DBSCAN minPts (counts the point itself)")
      ->default_val(3);
  cmd->add_option("--method", flags->method,
                  "paper (the defaults) | best (patterns, disambiguation, Ceres pose refinement, reprojection "
                  "position with covariance, the code's own pose, consensus, every reference code: "
                  "docs/best-estimator.md); single "
                  "flags below add to it")
      ->default_str("paper");
  cmd->add_option("--position", flags->position,
                  "pairwise (the paper's pair midpoints) | rays (O(n) least squares, covariance) | reprojection "
                  "(Ceres, pose covariance propagated)");
  cmd->add_flag("--disambiguate", flags->disambiguate, "Choose between IPPE's two poses by continuity over the flight");
  cmd->add_flag("--refine-pose", flags->refine_pose,
                "Refine each ground-code pose with Ceres (raw pixels, Huber loss)");
  cmd->add_flag("--fuse-code-pose", flags->fuse_code_pose,
                "Add each inventory code's own PnP distance (its side known) to --position reprojection");
  cmd->add_flag("--consensus", flags->consensus,
                "Drop frames whose centre residual is an outlier at the --position reprojection solution, solve again");
  cmd->add_flag("--all-references", flags->all_references,
                "Solve each frame's pose from every decoded ground code at once, not only the largest");
  cmd->add_option("--site-map", flags->site_map,
                  "JSON of reference codes' full world poses by id (codes on walls or racks; docs/best-estimator.md)");
  cmd->add_option("--inventory-side", flags->inventory_side_m,
                  "Symbol side of the inventory codes, metres (for --fuse-code-pose)")
      ->capture_default_str();
  cmd->add_option("--jobs", flags->jobs, "Worker threads, 0 = all cores (output does not depend on it)")
      ->default_val(0);
  cmd->add_flag("--quiet", flags->quiet, "No progress line");
  cmd->callback([flags, keypoints, &action] {
    flags->keypoints_given = keypoints->count() > 0;
    action = [flags] { return RunEstimate(*flags); };
  });
}

}  // namespace yardstick
