#include "estimator/pose/site_map.h"

#include <cmath>

#include "core/error.h"
#include "core/json_io.h"
#include "core/run_folder.h"

namespace yardstick {

namespace {

// A run folder's markers.json: its ground-kind markers, with the poses the renderer drew.
SiteMap FromMarkersJson(const Json& root, const std::string& where) {
  SiteMap map;
  const std::vector<MarkerRecord> markers = MarkersFromJson(root, where);
  for (size_t i = 0; i < markers.size(); ++i) {
    const MarkerRecord& m = markers[i];
    const std::string field = where + ": markers[" + std::to_string(i) + "]";
    if (!m.ground) continue;
    const PayloadParseResult parsed = ParsePayload(m.payload);
    if (!parsed.payload || parsed.payload->kind != PayloadKind::kGround) {
      throw InputError(field + ".payload: not a ground payload: " + parsed.error);
    }
    SiteReference reference;
    reference.side_m = m.side_m;
    reference.T_world_marker = m.T_world_marker;
    if (!map.emplace(parsed.payload->ground.id, reference).second) {
      throw InputError(field + ".payload: ground id '" + parsed.payload->ground.id + "' is listed twice");
    }
  }
  return map;
}

}  // namespace

SiteMap ReadSiteMap(const std::filesystem::path& path) {
  const Json root = ReadJsonFile(path);
  const std::string where = path.string();
  if (root.is_object() && !root.contains("format") && root.contains("markers") && root["markers"].is_array()) {
    return FromMarkersJson(root, where);
  }
  if (!root.is_object() || !root.contains("format") || root["format"] != "yardstick-site-map") {
    throw InputError(where + ": format: expected \"yardstick-site-map\"");
  }
  if (!root.contains("references") || !root["references"].is_array()) {
    throw InputError(where + ": references: expected an array");
  }
  SiteMap map;
  for (size_t i = 0; i < root["references"].size(); ++i) {
    const Json& r = root["references"][i];
    const std::string field = where + ": references[" + std::to_string(i) + "]";
    if (!r.is_object() || !r.contains("id") || !r["id"].is_string()) throw InputError(field + ".id: expected a string");
    const std::string id = r["id"].get<std::string>();
    GroundPayload probe;
    probe.id = id;
    try {
      FormatGroundPayload(probe);  // validates the id as the payload schema does
    } catch (const InputError&) {
      throw InputError(field + ".id: '" + id + "' is not a ground-code id (1-6 of 0-9A-Z)");
    }
    SiteReference reference;
    if (!r.contains("side_m") || !r["side_m"].is_number() || !(r["side_m"].get<double>() > 0.0) ||
        !std::isfinite(r["side_m"].get<double>())) {
      throw InputError(field + ".side_m: expected a positive number of metres");
    }
    reference.side_m = r["side_m"].get<double>();
    if (!r.contains("T_world_marker")) throw InputError(field + ".T_world_marker: missing");
    reference.T_world_marker = PoseFromJson(r["T_world_marker"], field + ".T_world_marker");
    if (!map.emplace(id, reference).second) throw InputError(field + ".id: '" + id + "' is listed twice");
  }
  return map;
}

ReferencePose ReferencePoseOf(const GroundPayload& payload, const SiteMap& site_map) {
  ReferencePose out;
  const auto found = site_map.find(payload.id);
  if (found != site_map.end()) {
    out.T_world_marker = found->second.T_world_marker;
    out.side_m = found->second.side_m;
    out.from_site_map = true;
    return out;
  }
  out.T_world_marker = GroundMarkerPose(payload);
  out.side_m = payload.side_mm / 1000.0;
  return out;
}

}  // namespace yardstick
