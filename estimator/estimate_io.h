#pragma once

// estimate.json (docs/design/contract.md §4): the variant flags, per frame the estimated T_world_camera and
// the DBSCAN label of each inventory code in it, per inventory payload the world position or a
// status saying why none, with frames and pairs used. Everything except the `timings` object
// (last key) is a function of the detections and the options: same inputs, same bytes.

#include <filesystem>
#include <string>
#include <vector>

#include "core/json_io.h"
#include "estimator/detection.h"
#include "estimator/position_estimator.h"

namespace yardstick {

inline constexpr const char* kEstimateFormat = "yardstick-estimate";
inline constexpr int kEstimateVersion = 1;

// The deterministic document, without `timings`. Throws std::invalid_argument if a number to
// be written is not finite (never NaN in the output: that would be a bug upstream).
Json EstimateToJson(const DetectionsHeader& header, const EstimatorOptions& options, const EstimateResult& result);
Json TimingsToJson(const EstimateTimings& timings);

// EstimateToJson plus a `timings` object: the back half's, with the keys of `extra_timings`
// (the front half's, say) appended. Written atomically.
void WriteEstimateJson(const std::filesystem::path& path, const DetectionsHeader& header,
                       const EstimatorOptions& options, const EstimateResult& result,
                       const Json& extra_timings = Json::object());

// What eval needs back: per inventory payload, its status and position.
struct EstimatedPosition {
  std::string payload;
  std::string status;                                  // "ok" or why none (position_estimator.h)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // valid when status == "ok"
  int frames_used = 0;
  int64_t pairs_used = 0;
  // `covariance_m2` (3x3 row-major, world frame, m^2) when the method gives one.
  bool has_covariance = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
// Throws InputError naming the file and field.
std::vector<EstimatedPosition> ReadEstimatedPositions(const std::filesystem::path& path);

// "300 frames (300 with a drone pose), 50 inventory codes, 50 located -> OUT", and a second line
// when decoded payloads were outside the schema: what `estimate` prints.
std::string EstimateSummary(const EstimateResult& result, size_t frames, const std::string& out);

}  // namespace yardstick
