#include "eval/sweep_trial.h"

#include <chrono>
#include <set>

#include "core/error.h"
#include "core/progress.h"
#include "detector/front_half.h"
#include "detector/segmenter.h"
#include "estimator/position_estimator.h"
#include "eval/score.h"
#include "renderer/field_sources.h"
#include "renderer/run_folder_writer.h"
#include "renderer/scene.h"
#include "renderer/scene_yaml.h"
#include "renderer/trajectory.h"

namespace yardstick {
namespace {

// The paper's method per keypoint set x solver, and each other method once (it fixes its own
// keypoints and solver).
std::vector<std::pair<std::string, EstimatorOptions>> TrialSettings(const SweepConfig& config) {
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
  return settings;
}

}  // namespace

Json SweepRowJson(const SweepRow& row) {
  Json params = Json::object();
  for (const auto& [key, value] : row.params) params[key] = value;
  Json out = {{"trial", row.trial},
              {"trials_total", row.trials_total},
              {"cell", row.cell},
              {"repeat", row.repeat},
              {"params", params},
              {"seed", row.seed},
              {"method", row.method},
              {"keypoints", std::string(ToString(row.keypoints))},
              {"pnp", std::string(ToString(row.pnp))},
              {"frames", row.frames},
              {"frames_with_pose", row.frames_with_pose},
              {"codes", row.codes},
              {"located", row.located},
              {"with_covariance", row.with_covariance},
              {"inside_95", row.inside_95},
              {"code_views", row.code_views},
              {"decoded_views", row.decoded_views},
              // null, not 0 (a perfect score), when the trial located nothing: there is no error.
              {"mean_m", row.located > 0 ? Json(row.mean_m) : Json(nullptr)},
              {"sd_m", row.located > 0 ? Json(row.sd_m) : Json(nullptr)},
              {"median_m", row.located > 0 ? Json(row.median_m) : Json(nullptr)},
              {"max_m", row.located > 0 ? Json(row.max_m) : Json(nullptr)}};
  if (row.surveyed_mean_m) out["surveyed_mean_m"] = *row.surveyed_mean_m;
  if (row.surveyed_sd_m) out["surveyed_sd_m"] = *row.surveyed_sd_m;
  if (row.surveyed_median_m) out["surveyed_median_m"] = *row.surveyed_median_m;
  if (row.world) out["world"] = WorldToJson(*row.world);
  return out;
}

std::pair<int, int> CountDecodedViews(const Scene& scene, const std::vector<FrameDetections>& frames) {
  const Trajectory trajectory(scene.trajectory, scene.vibration);
  int views = 0, decoded = 0;
  for (const FrameDetections& frame : frames) {
    std::set<std::string> payloads;
    for (const CodeDetection& code : frame.codes) payloads.insert(code.payload);
    for (const MarkerInFrame& m : MarkersInView(scene, trajectory.PoseAt(frame.timestamp_s), cv::Mat())) {
      if (!m.view.in_image || !m.view.facing) continue;
      ++views;
      decoded += payloads.count(scene.markers[m.marker_index].payload) > 0 ? 1 : 0;
    }
  }
  return {views, decoded};
}

std::vector<SweepRow> RunSweepTrial(const SweepConfig& config, const TrialSpec& trial,
                                    const TrialFramesFactory& frames_factory, int jobs) {
  const Scene scene = ParseSceneYaml(TrialSceneYaml(config, trial), config.scene, trial.seed);
  const std::unique_ptr<FrameSource> source = frames_factory(scene);
  if (config.segmenter != "classical") {
    throw InputError("sweep: estimator.segmenter must be classical (frames are rendered in memory)");
  }
  const std::unique_ptr<Segmenter> segmenter = MakeSegmenter(config.segmenter, {});
  FrontHalfOptions front;
  front.jobs = jobs;
  front.quiet = true;
  DetectionsHeader header;
  header.camera = scene.calibrated();  // what the user calibrated; the truth (markers) scores
  header.source = "memory";
  header.segmenter = segmenter->name();
  const std::vector<FrameDetections> frames = RunFrontHalf(*source, *segmenter, front);
  const std::vector<TruthMarker> truth = MakeMarkerRecords(scene);
  const auto [code_views, decoded_views] = CountDecodedViews(scene, frames);
  std::vector<SweepRow> rows;
  for (auto& [method, options] : TrialSettings(config)) {
    options.num_threads = 1;
    const EstimateResult result = EstimatePositions(header, frames, options);
    const ScoreReport report = ScoreEstimate(truth, ToEstimatedPositions(result.inventory));
    SweepRow row;
    row.trial = trial.index;
    row.trials_total = config.trials();
    row.cell = trial.cell;
    row.repeat = trial.repeat;
    row.params = trial.assignment;
    row.seed = trial.seed;
    row.method = method;
    row.keypoints = options.keypoints;
    row.pnp = options.pnp;
    row.frames = static_cast<int>(frames.size());
    row.frames_with_pose = result.frames_with_pose;
    row.codes = static_cast<int>(report.codes.size());
    row.located = report.errors.count;
    row.code_views = code_views;
    row.decoded_views = decoded_views;
    for (const CodeScore& code : report.codes) {
      if (!code.mahalanobis2) continue;
      ++row.with_covariance;
      row.inside_95 += *code.mahalanobis2 <= kChiSquare3Dof95;
    }
    row.mean_m = report.errors.mean;
    row.sd_m = report.errors.sd;
    row.median_m = report.errors.median;
    row.max_m = report.errors.max;
    row.world = MakeWorld(scene, row.frames);
    if (report.surveyed_errors) {
      row.surveyed_mean_m = report.surveyed_errors->mean;
      row.surveyed_sd_m = report.surveyed_errors->sd;
      row.surveyed_median_m = report.surveyed_errors->median;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

int SweepSettingCount(const SweepConfig& config) { return static_cast<int>(TrialSettings(config).size()); }

std::vector<int> ShardTrials(const SweepConfig& config, int k, int n) {
  std::vector<int> mine;
  for (int t = k - 1; t < config.trials(); t += n) mine.push_back(t);
  return mine;
}

void CheckSweepScene(const SweepConfig& config) {
  CheckSweepValues(config, [&](const std::string& text, uint64_t seed) { ParseSceneYaml(text, config.scene, seed); });
  const TrialSpec first = MakeTrial(config, 0);
  ParseSceneYaml(TrialSceneYaml(config, first), config.scene, first.seed);
}

SweepShard RunSweepShard(const SweepConfig& config, int k, int n, const TrialFramesFactory& frames, int jobs,
                         bool quiet) {
  SweepShard shard;
  shard.trials = ShardTrials(config, k, n);
  Progress progress("sweep " + std::to_string(k) + "/" + std::to_string(n), static_cast<int64_t>(shard.trials.size()),
                    quiet);
  const auto start = std::chrono::steady_clock::now();
  for (const int t : shard.trials) {
    for (const SweepRow& row : RunSweepTrial(config, MakeTrial(config, t), frames, jobs)) {
      shard.lines += SweepRowJson(row).dump() + "\n";
    }
    progress.Advance();
  }
  progress.Finish();
  shard.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return shard;
}

std::string ShardFileName(int k, int n) { return "shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl"; }

}  // namespace yardstick
