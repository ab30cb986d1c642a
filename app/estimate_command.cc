#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/command.h"
#include "core/error.h"
#include "core/flag_text.h"
#include "core/frame_source.h"
#include "core/json_io.h"
#include "core/output_guard.h"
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
  std::string run, video, images, camera, from_detections, out, detections_out, site_map, reference_sd, calibration;
  std::string segmenter = "classical", keypoints = "datazone", pnp = "ippe", method = "paper", position;
  bool no_dbscan = false, no_correction = false, quiet = false, keypoints_given = false;
  bool disambiguate = false, refine_pose = false, fuse_code_pose = false, consensus = false, all_references = false;
  bool rolling_shutter = false;
  double inventory_side_m = 0.2, fps = 30.0;
  int jobs = 0;
  EstimatorOptions options;
};

int RunEstimate(EstimateFlags& flags) {
  const bool from_frames = !flags.run.empty() || !flags.video.empty() || !flags.images.empty();
  if (from_frames == !flags.from_detections.empty()) {
    throw InputError("give exactly one of --run, --video, --images, --from-detections");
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
  if (flags.rolling_shutter) options.rolling_shutter = true;
  if (!flags.calibration.empty()) ApplyCalibrationMode(flags.calibration, options);
  if (!flags.reference_sd.empty()) options.reference_prior = ParseReferencePrior(flags.reference_sd);
  options.num_threads = flags.jobs;
  options.Check();
  const std::vector<FlagPath> outputs = {{"--out", flags.out}, {"--detections-out", flags.detections_out}};
  CheckOutputFilesApart(outputs, {{"--run", flags.run}, {"--video", flags.video}, {"--images", flags.images}});
  CheckOutputFilesApart(outputs, {{"--camera", flags.camera}, {"--site-map", flags.site_map}});
  CheckOutputFilesApart(outputs, {{"--from-detections", flags.from_detections}});

  DetectionsHeader header;
  std::vector<FrameDetections> frames;
  Json front_timings = Json::object();
  if (!flags.from_detections.empty()) {
    DetectionsFile file = ReadDetectionsFile(flags.from_detections);
    header = std::move(file.header);
    frames = std::move(file.frames);
  } else {
    const std::unique_ptr<FrameSource> source =
        OpenFrames({flags.run, flags.video, flags.images, flags.camera, flags.fps});
    const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(flags.segmenter, flags.run);
    FrontHalfOptions front;
    front.jobs = flags.jobs;
    front.quiet = flags.quiet;
    DetectionPass pass = DetectAll(*source, *segmenter, front);
    header = std::move(pass.header);
    frames = std::move(pass.frames);
    front_timings = {{"front_half_ms", pass.seconds * 1000.0},
                     {"front_half_frames_per_second", frames.size() / std::max(pass.seconds, 1e-9)}};
    if (!flags.detections_out.empty()) WriteDetectionsFile(flags.detections_out, header, frames);
  }
  const EstimateResult result = EstimatePositions(header, frames, options);
  WriteEstimateJson(flags.out, header, options, result, front_timings);

  std::puts(EstimateSummary(result, frames.size(), flags.out).c_str());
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
  cmd->add_option("--fps", flags->fps, "Frame rate of --images, for timestamps")
      ->default_val(30.0)
      ->check(CLI::Validator(CheckPositiveFiniteText, "FPS"));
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
  cmd->add_flag("--no-correction", flags->no_correction, "Plain mean of pair midpoints, not the sin-weighted one");
  cmd->add_option("--dbscan-eps", flags->options.dbscan_eps, "DBSCAN radius, metres")->default_val(0.2);
  cmd->add_option("--dbscan-min-pts", flags->options.dbscan_min_pts, "DBSCAN minPts (counts the point itself)")
      ->default_val(3);
  cmd->add_option("--method", flags->method,
                  "paper (the defaults) | best (every switch below that measured better, self-calibration and the "
                  "survey prior included: docs/design/best-estimator.md); single flags add to it")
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
                "Drop outlier frames at the --position reprojection solution, solve again");
  cmd->add_flag("--rolling-shutter", flags->rolling_shutter,
                "Poses and rays with each point seen at its row's time (needs --refine-pose; readout: --readout, "
                "else the self-calibration's)");
  cmd->add_option("--readout", flags->options.rolling_shutter_readout_s,
                  "Rolling-shutter readout, first row to last, seconds (0 = estimate it with --calibration)")
      ->capture_default_str();
  cmd->add_option("--calibration", flags->calibration, "Self-calibration: off | plain | rolling | full (best: full)");
  cmd->add_option("--calibration-views", flags->options.calibration.max_views, "Views the calibration uses (0 = all)")
      ->capture_default_str();
  cmd->add_option("--reference-sd", flags->reference_sd, "P_M,H_M,YAW_DEG,TILT_DEG,SCALE: reference code tolerances");
  cmd->add_flag("--all-references", flags->all_references, "Solve each frame's pose from all its decoded ground codes");
  cmd->add_option(
      "--site-map", flags->site_map,
      "JSON of reference codes' full world poses by id (codes on walls or racks; docs/design/best-estimator.md)");
  cmd->add_option("--inventory-side", flags->inventory_side_m, "Inventory codes' symbol side, m (--fuse-code-pose)")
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
