#include "estimator/estimate_io.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/error.h"

namespace yardstick {
namespace {

double Finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("estimate.json: non-finite ") + what);
  return v;
}

Json FinitePose(const Pose& pose, const char* what) {
  if (!pose.matrix().allFinite()) throw std::invalid_argument(std::string("estimate.json: non-finite ") + what);
  return PoseToJson(pose);
}

Json Vector(const Eigen::Vector3d& v, const char* what) {
  return Json::array({Finite(v.x(), what), Finite(v.y(), what), Finite(v.z(), what)});
}

Json IntrinsicsJson(const CameraModel& camera) {
  const Vector6d v = IntrinsicsVector(camera);
  return Json{{"fx", Finite(v[0], "fx")}, {"fy", Finite(v[1], "fy")}, {"cx", Finite(v[2], "cx")},
              {"cy", Finite(v[3], "cy")}, {"k1", Finite(v[4], "k1")}, {"k2", Finite(v[5], "k2")}};
}

// --calibration: the camera the flight gave beside the one supplied; covariance row-major over
// (fx fy cx cy k1 k2), and its square-root diagonal as `sd`.
Json CalibrationToJson(const SelfCalibration& c) {
  Json out = Json::object();
  out["status"] = ToString(c.status);
  out["supplied"] = IntrinsicsJson(c.supplied);
  out["views_usable"] = c.views_usable;
  out["views_used"] = c.views_used;
  if (!c.ok() && c.status != SelfCalibrationStatus::kTooUncertain) return out;
  out["calibrated"] = IntrinsicsJson(c.camera);
  const char* names[6] = {"fx", "fy", "cx", "cy", "k1", "k2"};
  Json sd = Json::object(), covariance = Json::array();
  for (int r = 0; r < 6; ++r) {
    sd[names[r]] = Finite(std::sqrt(c.covariance(r, r)), "calibration sd");
    for (int k = 0; k < 6; ++k) covariance.push_back(Finite(c.covariance(r, k), "calibration covariance"));
  }
  out["sd"] = std::move(sd);
  out["covariance"] = std::move(covariance);
  out["points_used"] = c.points_used;
  out["points_dropped"] = c.points_dropped;
  out["rms_supplied_px"] = Finite(c.rms_supplied_px, "rms_supplied_px");
  out["rms_px"] = Finite(c.rms_px, "rms_px");
  out["sigma_px"] = Finite(c.sigma_px, "sigma_px");
  out["start"] = c.started_from_zhang ? "zhang" : "supplied";
  out["readout_s"] = Finite(c.readout_s, "readout_s");
  if (c.readout_estimated) out["readout_sd_s"] = Finite(c.readout_sd_s, "readout_sd_s");
  return out;
}

}  // namespace

Json EstimateToJson(const DetectionsHeader& header, const EstimatorOptions& options, const EstimateResult& result) {
  Json variant = Json::object();
  variant["name"] = VariantName(options);
  variant["keypoints"] = ToString(options.keypoints);
  variant["pnp"] = ToString(options.pnp);
  variant["pnp_used"] = ToString(result.pnp_used);  // ippe where ippe_square meets data-zone points
  variant["dbscan"] = options.use_dbscan;
  variant["correction"] = options.use_correction;
  variant["dbscan_eps"] = Finite(options.dbscan_eps, "dbscan_eps");
  variant["dbscan_min_pts"] = options.dbscan_min_pts;
  variant["min_sin_angle"] = Finite(options.min_sin_angle, "min_sin_angle");
  variant["min_baseline_m"] = Finite(options.min_baseline_m, "min_baseline_m");
  variant["position"] = ToString(options.position);
  variant["disambiguate_pose"] = options.disambiguate_pose;
  variant["refine_pose"] = options.refine_pose;
  variant["fuse_code_pose"] = options.fuse_code_pose;
  if (options.fuse_code_pose) variant["inventory_side_m"] = Finite(options.inventory_side_m, "inventory_side_m");
  variant["consensus"] = options.reprojection_consensus;
  variant["all_references"] = options.references.all_references;
  variant["site_map_references"] = options.references.site_map.size();
  variant["calibrate"] = options.self_calibrate;
  if (options.rolling_shutter) variant["rolling_shutter"] = true;  // absent: off
  if (options.reference_prior.enabled()) {
    const ReferencePrior& r = options.reference_prior;
    variant["reference_sd"] = {{"position_m", r.position_sd_m},
                               {"height_m", r.height_sd_m},
                               {"yaw_deg", r.yaw_sd_deg},
                               {"tilt_deg", r.tilt_sd_deg},
                               {"print_scale", r.print_scale_sd}};
  }

  int estimated = 0;
  for (const InventoryEstimate& e : result.inventory) estimated += e.status == InventoryStatus::kOk;
  Json summary = Json::object();
  summary["frames"] = result.frames.size();
  summary["frames_with_pose"] = result.frames_with_pose;
  summary["payloads_outside_schema"] = result.payloads_outside_schema;
  summary["duplicate_detections"] = result.duplicate_detections;
  if (result.mirrored_codes > 0) summary["mirrored_codes"] = result.mirrored_codes;  // absent: none
  summary["inventory_codes"] = result.inventory.size();
  summary["estimated"] = estimated;
  if (options.disambiguate_pose) {
    summary["frames_with_alternative"] = result.frames_with_alternative;
    summary["alternatives_chosen"] = result.alternatives_chosen;
  }
  if (result.pose_sigma_px > 0.0) summary["pose_sigma_px"] = Finite(result.pose_sigma_px, "pose_sigma_px");
  if (options.rolling_shutter) {
    summary["rolling_shutter_readout_s"] = Finite(result.rolling_shutter_readout_s, "rolling_shutter_readout_s");
    summary["rolling_shutter_readout_from"] = result.rolling_shutter_readout_from;
    if (result.rolling_shutter_readout_sd_s > 0.0) {
      summary["rolling_shutter_readout_sd_s"] =
          Finite(result.rolling_shutter_readout_sd_s, "rolling_shutter_readout_sd_s");
    }
  }

  Json frames = Json::array();
  for (const FrameEstimate& f : result.frames) {
    Json frame = Json::object();
    frame["frame"] = f.frame_index;
    frame["status"] = ToString(f.pose.status);
    if (f.pose.status == FramePoseStatus::kOk) {
      frame["ground"] = f.pose.ground_payload;
      frame["T_world_camera"] = FinitePose(f.pose.T_world_camera, "T_world_camera");
      frame["reprojection_rms_px"] = Finite(f.pose.rms_reprojection_px, "reprojection_rms_px");
      if (f.pose.references > 1) frame["references"] = f.pose.references;  // --all-references joined more codes
      if (f.pose.rolling_shutter.active()) {
        const RollingShutterMotion& m = f.pose.rolling_shutter;
        frame["camera_motion"] = {{"angular_velocity_rad_s", Vector(m.angular_velocity, "angular_velocity_rad_s")},
                                  {"linear_velocity_m_s", Vector(m.linear_velocity, "linear_velocity_m_s")}};
      }
      if (f.pose.has_alternative) {
        frame["T_world_camera_alternative"] =
            FinitePose(f.pose.T_world_camera_alternative, "T_world_camera_alternative");
        frame["reprojection_rms_alternative_px"] = Finite(f.pose.rms_alternative_px, "reprojection_rms_alternative_px");
        frame["alternative_chosen"] = f.pose.alternative_chosen;
      }
    } else if (f.pose.status == FramePoseStatus::kPnpFailed) {
      frame["pnp_status"] = ToString(f.pose.pnp_status);
    }
    if (f.outside_schema > 0) frame["payloads_outside_schema"] = f.outside_schema;
    if (f.mirrored > 0) frame["mirrored_codes"] = f.mirrored;
    Json codes = Json::array();
    for (const FrameCodeEstimate& c : f.codes) {
      Json code = Json::object();
      code["payload"] = c.payload;
      if (c.label != FrameCodeEstimate::kNoLabel) code["label"] = c.label;
      code["kept"] = c.kept;
      codes.push_back(std::move(code));
    }
    frame["inventory"] = std::move(codes);
    frames.push_back(std::move(frame));
  }

  Json inventory = Json::array();
  for (const InventoryEstimate& e : result.inventory) {
    Json item = Json::object();
    item["payload"] = e.payload;
    item["item"] = e.item;
    item["status"] = ToString(e.status);
    if (e.status == InventoryStatus::kOk) item["position"] = Vector(e.position, "position");
    if (e.status == InventoryStatus::kOk && e.has_covariance) {
      Json cov = Json::array();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) cov.push_back(Finite(e.covariance(r, c), "covariance_m2"));
      }
      item["covariance_m2"] = std::move(cov);
    }
    item["frames_seen"] = e.frames_seen;
    item["frames_counted"] = e.frames_counted;
    item["frames_used"] = e.frames_used;
    if (options.use_dbscan) item["clusters"] = e.clusters;
    item["pairs_used"] = e.pairs_used;
    inventory.push_back(std::move(item));
  }

  Json out = Json::object();
  if (result.calibration_attempted) out["calibration"] = CalibrationToJson(result.calibration);
  if (options.references.all_references) {
    Json references = Json::array();
    int rejected = 0;
    for (const ReferenceConsistency& c : result.reference_check) {
      rejected += c.status == ReferenceStatus::kInconsistent;
      references.push_back({{"payload", c.payload},
                            {"status", ToString(c.status)},
                            {"frames_seen", c.frames_seen},
                            {"frames_compared", c.frames_compared},
                            {"frames_disagreeing", c.frames_disagreeing},
                            {"frames_voted", c.frames_voted},
                            {"frames_outvoted", c.frames_outvoted},
                            {"median_offset_m", Finite(c.median_offset_m, "median_offset_m")}});
    }
    out["reference_check"] = std::move(references);
    summary["references_rejected"] = rejected;
  }
  out["format"] = kEstimateFormat;
  out["version"] = kEstimateVersion;
  out["source"] = header.source;
  out["segmenter"] = header.segmenter;
  out["variant"] = std::move(variant);
  out["summary"] = std::move(summary);
  out["inventory"] = std::move(inventory);
  out["frames"] = std::move(frames);
  return out;
}

Json TimingsToJson(const EstimateTimings& timings) {
  Json out = Json::object();
  out["pose_ms"] = timings.pose_ms;
  out["dbscan_ms"] = timings.dbscan_ms;
  out["triangulation_ms"] = timings.triangulation_ms;
  out["disambiguation_ms"] = timings.disambiguation_ms;
  out["refinement_ms"] = timings.refinement_ms;
  out["calibration_ms"] = timings.calibration_ms;
  out["back_half_ms"] = timings.total_ms;
  return out;
}

void WriteEstimateJson(const std::filesystem::path& path, const DetectionsHeader& header,
                       const EstimatorOptions& options, const EstimateResult& result, const Json& extra_timings) {
  Json doc = EstimateToJson(header, options, result);
  Json timings = TimingsToJson(result.timings);
  if (extra_timings.is_object()) {
    for (auto it = extra_timings.begin(); it != extra_timings.end(); ++it) timings[it.key()] = it.value();
  }
  doc["timings"] = std::move(timings);
  WriteJsonAtomic(path, doc);
}

std::vector<EstimatedPosition> ReadEstimatedPositions(const std::filesystem::path& path) {
  const std::string where = "estimate file '" + path.string() + "'";
  Json doc;
  try {
    doc = ReadJsonFile(path);
  } catch (const nlohmann::json::exception& e) {  // ReadJsonFile maps parse errors, not out_of_range
    throw InputError(where + ": not valid JSON (" + e.what() + ")");
  }
  // Compared as JSON: `value("format", "")` throws on a number (fuzz finding F9, as F4 was).
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != Json(kEstimateFormat)) {
    throw InputError(where + ": field 'format' is not '" + kEstimateFormat + "'");
  }
  auto inventory = doc.find("inventory");
  if (inventory == doc.end() || !inventory->is_array()) throw InputError(where + ": field 'inventory' is not an array");
  std::vector<EstimatedPosition> out;
  for (size_t i = 0; i < inventory->size(); ++i) {
    const Json& e = (*inventory)[i];
    const std::string field = "inventory[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("payload") || !e["payload"].is_string() || !e.contains("status") ||
        !e["status"].is_string()) {
      throw InputError(where + ": field '" + field + "' needs string 'payload' and 'status'");
    }
    EstimatedPosition p;
    p.payload = e["payload"].get<std::string>();
    p.status = e["status"].get<std::string>();
    if (p.status == "ok") {
      const Json& v = e.contains("position") ? e["position"] : Json();
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
        throw InputError(where + ": field '" + field + ".position' is not an [x, y, z] array");
      }
      p.position = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      if (e.contains("covariance_m2")) {
        const Json& c = e["covariance_m2"];
        bool ok = c.is_array() && c.size() == 9;
        for (size_t k = 0; ok && k < 9; ++k) ok = c[k].is_number();
        if (!ok)
          throw InputError(where + ": field '" + field + ".covariance_m2' is not a 9-number row-major 3x3 array");
        for (int r = 0; r < 3; ++r) {
          for (int col = 0; col < 3; ++col) p.covariance(r, col) = c[3 * r + col].get<double>();
        }
        if (!p.covariance.allFinite() || (p.covariance - p.covariance.transpose()).cwiseAbs().maxCoeff() >
                                             1e-9 * p.covariance.cwiseAbs().maxCoeff()) {
          throw InputError(where + ": field '" + field + ".covariance_m2' is not a finite symmetric matrix");
        }
        p.has_covariance = true;
      }
    }
    if (e.contains("frames_used") && e["frames_used"].is_number_integer()) p.frames_used = e["frames_used"].get<int>();
    if (e.contains("pairs_used") && e["pairs_used"].is_number_integer()) p.pairs_used = e["pairs_used"].get<int64_t>();
    out.push_back(std::move(p));
  }
  return out;
}

std::string EstimateSummary(const EstimateResult& result, size_t frames, const std::string& out) {
  int located = 0;
  for (const InventoryEstimate& code : result.inventory) located += code.status == InventoryStatus::kOk;
  std::string summary = std::to_string(frames) + " frames (" + std::to_string(result.frames_with_pose) +
                        " with a drone pose), " + std::to_string(result.inventory.size()) + " inventory codes, " +
                        std::to_string(located) + " located -> " + out;
  if (result.payloads_outside_schema > 0) {
    summary += "\n" + std::to_string(result.payloads_outside_schema) +
               " decoded payloads were outside the YS1 schema and ignored";
  }
  if (result.mirrored_codes > 0) {
    summary += "\n" + std::to_string(result.mirrored_codes) +
               " codes were read mirrored (a mirror or a flipped image) and not used";
  }
  for (const ReferenceConsistency& c : result.reference_check) {
    if (c.status != ReferenceStatus::kInconsistent && c.status != ReferenceStatus::kConflict) continue;
    char offset[32];
    std::snprintf(offset, sizeof offset, "%.3f", c.median_offset_m);
    summary += "\nreference " + c.payload + " disagrees with the others in " + std::to_string(c.frames_disagreeing) +
               " of " + std::to_string(c.frames_compared) + " shared frames (camera " + offset + " m off, median): " +
               (c.status == ReferenceStatus::kInconsistent ? "outvoted, not used" : "no majority, kept");
  }
  return summary;
}

}  // namespace yardstick
