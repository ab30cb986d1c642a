#pragma once

// One Monte Carlo trial of a sweep (docs/design/sweeps.md): the trial's scene rendered in memory, one
// detection pass, the estimator once per setting of the config, each scored against the
// scene's own markers. The frames come from a factory the caller injects (the app hands in the
// OSMesa renderer), so eval needs no GL.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/frame_source.h"
#include "core/json_io.h"
#include "core/world.h"
#include "estimator/detection.h"
#include "estimator/pose/pnp.h"
#include "eval/sweep_config.h"

namespace yardstick {

struct Scene;

// The frames of a trial's scene.
using TrialFramesFactory = std::function<std::unique_ptr<FrameSource>(const Scene& scene)>;

// One row of a shard file: a trial under one estimator setting.
struct SweepRow {
  int trial = 0;
  int trials_total = 0;
  int cell = 0;
  int repeat = 0;
  std::vector<std::pair<std::string, std::string>> params;  // the cell's grid values
  uint64_t seed = 0;
  std::string method;  // "paper" or a preset of `estimate --method`
  KeypointSet keypoints = KeypointSet::kDataZone;
  PnpMethod pnp = PnpMethod::kIppe;
  int frames = 0;
  int frames_with_pose = 0;
  int codes = 0;
  int located = 0;
  int with_covariance = 0;  // located codes with a covariance
  int inside_95 = 0;        // ... whose true error lies inside their 95% ellipsoid
  // The decode rate's counts: (frame, code) pairs with the whole symbol in the image and its
  // face towards the camera, and those of them the front half decoded (same for every setting).
  int code_views = 0;
  int decoded_views = 0;
  double mean_m = 0.0;
  double sd_m = 0.0;
  double median_m = 0.0;
  double max_m = 0.0;
  // The error against the surveyed positions (docs/field-model.md §4), when the scene has a
  // survey error and the trial located a code; the row's JSON leaves them out otherwise.
  std::optional<double> surveyed_mean_m, surveyed_sd_m, surveyed_median_m;
  std::optional<World> world;  // the trial's scene and field sources (renderer/field_sources.h)
};

// How many (frame, code) views of `scene` show a code whole and facing the camera, and how many
// of them `frames` decoded (by payload), at each frame's pose at its timestamp.
std::pair<int, int> CountDecodedViews(const Scene& scene, const std::vector<FrameDetections>& frames);

// The shard file's JSON object of a row (the keys `sweep merge` reads).
Json SweepRowJson(const SweepRow& row);

// The trial's rows: the paper's method per keypoint set x solver of the config, then each other
// method once. `jobs` threads detect; the back half runs on one thread per setting.
std::vector<SweepRow> RunSweepTrial(const SweepConfig& config, const TrialSpec& trial, const TrialFramesFactory& frames,
                                    int jobs);

// The rows of one trial: a row per keypoint set x solver of the paper's method, one per other
// method (RunSweepTrial's rows, without running it).
int SweepSettingCount(const SweepConfig& config);

// The trial indices of shard k of n (1-based): index % n == k - 1.
std::vector<int> ShardTrials(const SweepConfig& config, int k, int n);

// Parses the first trial's scene, so a bad scene or override fails before any output or work.
void CheckSweepScene(const SweepConfig& config);

// Shard k of n run whole in memory: its trials in index order, the lines of its shard file (a row
// per line) and the wall time. `sweep` itself writes them as they finish (eval/sweep_shard.h).
struct SweepShard {
  std::vector<int> trials;
  std::string lines;
  double seconds = 0.0;
};
SweepShard RunSweepShard(const SweepConfig& config, int k, int n, const TrialFramesFactory& frames, int jobs,
                         bool quiet);

// "shard-K-of-N.jsonl", the shard's file in SWEEP_DIR/shards/.
std::string ShardFileName(int k, int n);

}  // namespace yardstick
