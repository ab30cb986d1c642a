#include "eval/run_truth.h"

#include "core/error.h"
#include "core/json_io.h"

namespace fs = std::filesystem;

namespace yardstick {

std::vector<TruthMarker> ReadRunTruth(const fs::path& run_dir) {
  const fs::path path = run_dir / "markers.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("--run '" + run_dir.string() + "': markers.json is missing");
  const Json json = ReadJsonFile(path);
  if (!json.contains("markers") || !json["markers"].is_array()) {
    throw InputError("'" + path.string() + "': field 'markers' is missing or not a list");
  }
  std::vector<TruthMarker> markers;
  for (size_t i = 0; i < json["markers"].size(); ++i) {
    const Json& m = json["markers"][i];
    const std::string where = "'" + path.string() + "' markers[" + std::to_string(i) + "]";
    for (const char* field : {"id", "kind", "payload", "side", "T_world_marker"}) {
      if (!m.contains(field)) throw InputError(where + ": field '" + field + "' is missing");
    }
    if (!m["id"].is_string() || !m["payload"].is_string() || !m["kind"].is_string() || !m["side"].is_number()) {
      throw InputError(where + ": id, kind and payload must be strings and side a number");
    }
    TruthMarker marker;
    marker.id = m["id"].get<std::string>();
    const std::string kind = m["kind"].get<std::string>();
    if (kind != "ground" && kind != "inventory")
      throw InputError(where + ": kind = '" + kind + "' must be ground or inventory");
    marker.ground = kind == "ground";
    marker.payload = m["payload"].get<std::string>();
    marker.side_m = m["side"].get<double>();
    marker.T_world_marker = PoseFromJson(m["T_world_marker"], where + " T_world_marker");
    markers.push_back(std::move(marker));
  }
  return markers;
}

}  // namespace yardstick
