#include "core/run_folder.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <unordered_set>

#include "core/error.h"
#include "core/image_list.h"
#include "core/input_file.h"
#include "core/json_fields.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

const char* KindName(bool ground) { return ground ? "ground" : "inventory"; }

bool GroundFromKind(const Json& object, const std::string& prefix) {
  const std::string kind = StringField(object, "kind", prefix);
  if (kind != "ground" && kind != "inventory") ThrowWrongValue(prefix + "kind", kind, "\"ground\" or \"inventory\"");
  return kind == "ground";
}

int MaskIdField(const Json& object, const std::string& prefix) {
  const int64_t mask_id = IntegerField(object, "mask_id", prefix);
  if (mask_id < 1 || mask_id > 65535) ThrowWrongValue(prefix + "mask_id", mask_id, "1 to 65535 (a 16-bit mask value)");
  return static_cast<int>(mask_id);
}

Json PointsJson(const std::array<Eigen::Vector2d, 4>& points) {
  Json list = Json::array();
  for (const Eigen::Vector2d& p : points) list.push_back({p.x(), p.y()});
  return list;
}

Json PointsJson(const std::array<Eigen::Vector3d, 4>& points) {
  Json list = Json::array();
  for (const Eigen::Vector3d& p : points) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

Eigen::Vector2d PixelField(const Json& object, const char* key, const std::string& prefix) {
  const Json& value = RequireField(object, key, prefix);
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number() ||
      !std::isfinite(value[0].get<double>()) || !std::isfinite(value[1].get<double>())) {
    ThrowWrongValue(prefix + key, value, "[x, y] of finite numbers");
  }
  return {value[0].get<double>(), value[1].get<double>()};
}

std::string QuotedPath(const fs::path& path) {
  std::string quoted = "'";
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

// Existence only: the readers' CheckInputFile refuses a FIFO or device by name, and a cap.
void RequireFile(const fs::path& path, const fs::path& root) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw InputError("run folder '" + root.string() + "': " + path.filename().string() + " is missing");
  }
}

}  // namespace

std::string IndexedFileName(int index, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d%s", index, extension);
  return name;
}

fs::path RunFolderPaths::frame_image(int index, FrameFormat format) const {
  return frames_dir() / IndexedFileName(index, format == FrameFormat::kPng ? ".png" : ".jpg");
}

fs::path RunFolderPaths::mask(int index) const { return masks_dir() / IndexedFileName(index, ".png"); }

fs::path RunFolderPaths::depth(int index) const { return depth_dir() / IndexedFileName(index, ".exr"); }

// ---- markers.json -------------------------------------------------------------------------

Json MarkersFileJson(const std::vector<MarkerRecord>& markers) {
  Json list = Json::array();
  for (const MarkerRecord& m : markers) {
    list.push_back({{"id", m.id},
                    {"kind", KindName(m.ground)},
                    {"payload", m.payload},
                    {"side", m.side_m},
                    {"mask_id", m.mask_id},
                    {"T_world_marker", PoseToJson(m.T_world_marker)},
                    {"quad", PointsJson(m.quad_world)},
                    {"datazone", PointsJson(m.datazone_world)}});
    if (m.surveyed_position) {
      const Eigen::Vector3d& p = *m.surveyed_position;
      list.back()["surveyed_position"] = {p.x(), p.y(), p.z()};
    }
    // Only where it differs from the file's default, so paper runs keep their bytes.
    if (m.qr != QrSpec{}) {
      list.back()["qr"] = {
          {"version", m.qr.version}, {"ec_level", QrEcLevelName(m.qr.ec_level)}, {"modules", m.qr.modules()}};
    }
  }
  return {{"qr", {{"version", 3}, {"ec_level", "H"}, {"modules", 29}, {"quiet_zone_modules", 4}}},
          {"units", "metres; side is the 29-module symbol without its quiet zone"},
          {"markers", list}};
}

std::vector<MarkerRecord> MarkersFromJson(const Json& root, const std::string& file) {
  const std::string top = "'" + file + "': ";
  const Json& list = RequireField(root, "markers", top);
  if (!list.is_array()) ThrowWrongValue(top + "markers", list, "a list");
  std::vector<MarkerRecord> markers;
  std::unordered_set<std::string> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const Json& m = list[i];
    const std::string prefix = top + "markers[" + std::to_string(i) + "].";
    MarkerRecord marker;
    marker.id = StringField(m, "id", prefix);
    if (!ids.insert(marker.id).second) ThrowWrongValue(prefix + "id", marker.id, "an id no other marker has");
    marker.ground = GroundFromKind(m, prefix);
    marker.payload = StringField(m, "payload", prefix);
    marker.side_m = NumberField(m, "side", prefix);
    if (!(marker.side_m > 0.0)) ThrowWrongValue(prefix + "side", m["side"], "a positive number of metres");
    marker.mask_id = MaskIdField(m, prefix);
    marker.T_world_marker = PoseFromJson(RequireField(m, "T_world_marker", prefix), prefix + "T_world_marker");
    marker.quad_world = PointsField<3>(m, "quad", prefix);
    marker.datazone_world = PointsField<3>(m, "datazone", prefix);
    if (m.contains("surveyed_position")) {
      const Json& p = m["surveyed_position"];
      if (marker.ground || !p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number()) {
        ThrowWrongValue(prefix + "surveyed_position", p, "[x, y, z] of numbers, on inventory codes only");
      }
      marker.surveyed_position = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      if (!marker.surveyed_position->allFinite()) ThrowWrongValue(prefix + "surveyed_position", p, "finite numbers");
    }
    if (m.contains("qr")) {
      const Json& qr = m["qr"];
      if (!qr.is_object()) ThrowWrongValue(prefix + "qr", qr, "an object {version, ec_level}");
      const int64_t version = IntegerField(qr, "version", prefix + "qr.");
      if (version < kQrMinVersion || version > kQrMaxVersion)
        ThrowWrongValue(prefix + "qr.version", version, "a QR version in 1-40");
      marker.qr.version = static_cast<int>(version);
      const std::string level = StringField(qr, "ec_level", prefix + "qr.");
      const std::optional<QrEcLevel> parsed = ParseQrEcLevel(level);
      if (!parsed) ThrowWrongValue(prefix + "qr.ec_level", level, "one of L, M, Q, H");
      marker.qr.ec_level = *parsed;
    }
    markers.push_back(std::move(marker));
  }
  return markers;
}

// ---- frames.jsonl -------------------------------------------------------------------------

Json FrameRecordJson(const FrameRecord& record) {
  Json list = Json::array();
  for (const FrameMarkerRecord& m : record.markers) {
    Json entry = {{"id", m.id},
                  {"mask_id", m.mask_id},
                  {"kind", KindName(m.ground)},
                  {"quad", PointsJson(m.quad)},
                  {"datazone", PointsJson(m.datazone)},
                  {"centre", {m.centre.x(), m.centre.y()}},
                  {"in_image", m.in_image},
                  {"side_px", m.side_px},
                  {"distance_m", m.distance_m},
                  {"viewing_angle_deg", m.viewing_angle_deg}};
    if (m.visible_pixels) entry["visible_pixels"] = *m.visible_pixels;
    entry["visible_fraction"] = m.visible_fraction ? Json(*m.visible_fraction) : Json(nullptr);
    list.push_back(entry);
  }
  return {{"frame", record.frame}, {"timestamp", record.timestamp_s}, {"markers", list}};
}

FrameRecord FrameRecordFromJson(const Json& line, const std::string& where) {
  const std::string top = where + ": ";
  FrameRecord record;
  const int64_t frame = IntegerField(line, "frame", top);
  if (frame < 0 || frame > std::numeric_limits<int>::max()) ThrowWrongValue(top + "frame", frame, "a frame index >= 0");
  record.frame = static_cast<int>(frame);
  record.timestamp_s = NumberField(line, "timestamp", top);
  const Json& list = RequireField(line, "markers", top);
  if (!list.is_array()) ThrowWrongValue(top + "markers", list, "a list");
  for (size_t k = 0; k < list.size(); ++k) {
    const Json& m = list[k];
    const std::string at = top + "markers[" + std::to_string(k) + "].";
    FrameMarkerRecord marker;
    marker.id = StringField(m, "id", at);
    marker.mask_id = MaskIdField(m, at);
    marker.ground = GroundFromKind(m, at);
    marker.quad = PointsField<2>(m, "quad", at);
    marker.datazone = PointsField<2>(m, "datazone", at);
    marker.centre = PixelField(m, "centre", at);
    marker.in_image = BoolField(m, "in_image", at);
    marker.side_px = NumberField(m, "side_px", at);
    marker.distance_m = NumberField(m, "distance_m", at);
    marker.viewing_angle_deg = NumberField(m, "viewing_angle_deg", at);
    if (m.contains("visible_pixels")) {
      const int64_t pixels = IntegerField(m, "visible_pixels", at);
      if (pixels < 0 || pixels > 1 << 28) ThrowWrongValue(at + "visible_pixels", pixels, "a pixel count");
      marker.visible_pixels = static_cast<int>(pixels);
    }
    if (!RequireField(m, "visible_fraction", at).is_null()) {
      marker.visible_fraction = NumberField(m, "visible_fraction", at);
    }
    record.markers.push_back(std::move(marker));
  }
  return record;
}

// ---- the reader ---------------------------------------------------------------------------

CameraModel RunFolder::ReadCamera() const {
  RequireFile(paths_.camera_yaml(), root());
  return ReadCameraYaml(paths_.camera_yaml());
}

CameraModel RunFolder::ReadCameraTrue() const {
  std::error_code ec;
  if (!fs::exists(paths_.camera_true_yaml(), ec)) return ReadCamera();
  return ReadCameraYaml(paths_.camera_true_yaml());
}

std::vector<MarkerRecord> RunFolder::ReadMarkers() const {
  const fs::path path = paths_.markers_json();
  RequireFile(path, root());
  return MarkersFromJson(ReadJsonFile(path), path.string());
}

std::vector<FrameRecord> RunFolder::ReadFrameRecords() const {
  const fs::path path = paths_.frames_jsonl();
  RequireFile(path, root());
  CheckInputFile(path, InputKind::kJsonLines);
  const std::string file = QuotedPath(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + file);
  std::vector<FrameRecord> records;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file + " line " + std::to_string(line_number);
    Json json;
    try {
      json = Json::parse(line);
    } catch (const Json::exception& e) {
      throw InputError(where + " is not valid JSON: " + e.what());
    }
    records.push_back(FrameRecordFromJson(json, where));
  }
  if (in.bad()) throw InputError("cannot read " + file);
  return records;
}

std::vector<TumPose> RunFolder::ReadTruthTrajectory() const {
  const fs::path path = paths_.groundtruth_txt();
  RequireFile(path, root());
  CheckInputFile(path, InputKind::kTrajectory);
  std::vector<TumPose> poses = ReadTumFile(path);
  // Frame i's truth is line i: a short file would leave the last frames without a pose.
  const size_t frames = FrameImages().size();
  if (poses.size() < frames) {
    throw InputError(QuotedPath(path) + " holds " + std::to_string(poses.size()) + " poses but " +
                     QuotedPath(paths_.frames_dir()) + " holds " + std::to_string(frames) +
                     " frames: one pose a frame is needed");
  }
  return poses;
}

std::vector<TumPose> RunFolder::ReadTruthTrajectoryIfAny() const {
  std::error_code ec;
  if (!fs::exists(paths_.groundtruth_txt(), ec)) return {};
  return ReadTruthTrajectory();
}

std::vector<fs::path> RunFolder::FrameImages() const {
  const fs::path dir = paths_.frames_dir();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  std::vector<fs::path> frames = ListImageFiles(dir);
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string expected = IndexedFileName(static_cast<int>(i), "");
    if (frames[i].stem() == expected) continue;
    // Sorted names: the first that is not frame i shows frame i missing, a duplicate or a stray.
    if (i > 0 && frames[i].stem() == frames[i - 1].stem()) {
      throw InputError(QuotedPath(dir) + " holds frame " + frames[i].stem().string() +
                       " twice: " + QuotedPath(frames[i - 1]) + " and " + QuotedPath(frames[i]));
    }
    throw InputError(QuotedPath(dir) + ": frame " + QuotedPath(dir / (expected + frames[i].extension().string())) +
                     " is missing (next is " + QuotedPath(frames[i].filename()) +
                     "); frames are numbered 000000 to N-1 without a gap");
  }
  return frames;
}

double RunFolder::ReadFrameRate() const {
  std::error_code ec;
  if (!fs::is_regular_file(paths_.manifest_json(), ec)) return 30.0;
  const Json manifest = ReadJsonFile(paths_.manifest_json());
  if (manifest.contains("fps") && manifest["fps"].is_number()) return manifest["fps"].get<double>();
  return 30.0;
}

std::optional<World> RunFolder::ReadWorld() const {
  std::error_code ec;
  if (!fs::is_regular_file(paths_.manifest_json(), ec)) return std::nullopt;
  const Json manifest = ReadJsonFile(paths_.manifest_json());
  if (!manifest.is_object() || !manifest.contains("world")) return std::nullopt;
  return WorldFromJson(manifest["world"], QuotedPath(paths_.manifest_json()) + ": world.");
}

fs::path RunFolder::FrameImage(int index) const {
  const fs::path png = paths_.frame_image(index, FrameFormat::kPng);
  std::error_code ec;
  return fs::is_regular_file(png, ec) ? png : paths_.frame_image(index, FrameFormat::kJpg);
}

}  // namespace yardstick
