#include "estimator/detections_io.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

double Finite(double v, const char* field) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("detections: non-finite ") + field);
  return v;
}

Json PointToJson(const Eigen::Vector2d& p, const char* field) {
  return Json::array({Finite(p.x(), field), Finite(p.y(), field)});
}

Json PointsToJson(const std::array<Eigen::Vector2d, 4>& points, const char* field) {
  Json out = Json::array();
  for (const Eigen::Vector2d& p : points) out.push_back(PointToJson(p, field));
  return out;
}

// [[c, r, x, y], ...]: module coordinates, then the pixel.
Json PatternPointsToJson(const std::vector<PatternPoint>& points) {
  Json out = Json::array();
  for (const PatternPoint& p : points) {
    out.push_back(Json::array({Finite(p.module.x(), "pattern_points"), Finite(p.module.y(), "pattern_points"),
                               Finite(p.pixel.x(), "pattern_points"), Finite(p.pixel.y(), "pattern_points")}));
  }
  return out;
}

// Module coordinates of a pattern point lie on the symbol or its quiet zone.
constexpr double kMinModuleCoordinate = -kQuietZoneModules - 0.5;
double MaxModuleCoordinate(int version) { return 17 + 4 * version + kQuietZoneModules - 0.5; }

// Field access that names the place of a malformed entry.
class Reader {
 public:
  explicit Reader(const std::string& where) : where_(where) {}
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(where_ + ": field '" + field + "' " + what);
  }
  const Json& Field(const Json& object, const char* name, const std::string& path) const {
    if (!object.is_object()) Fail(path, "is not an object");
    auto it = object.find(name);
    if (it == object.end()) Fail(Join(path, name), "is missing");
    return *it;
  }
  double Number(const Json& v, const std::string& field) const {
    if (!v.is_number()) Fail(field, "is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(field, "is not finite");
    return d;
  }
  int64_t Integer(const Json& v, const std::string& field, int64_t lo, int64_t hi) const {
    if (!v.is_number_integer()) Fail(field, "is not an integer");
    const int64_t i = v.get<int64_t>();
    if (i < lo || i > hi)
      Fail(field, "= " + std::to_string(i) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return i;
  }
  std::string String(const Json& v, const std::string& field) const {
    if (!v.is_string()) Fail(field, "is not a string");
    return v.get<std::string>();
  }
  Eigen::Vector2d Point(const Json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 2) Fail(field, "is not an [x, y] pair");
    return {Number(v[0], field + "[0]"), Number(v[1], field + "[1]")};
  }
  std::array<Eigen::Vector2d, 4> Points4(const Json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 4) Fail(field, "does not hold 4 points");
    std::array<Eigen::Vector2d, 4> out;
    for (int i = 0; i < 4; ++i) out[i] = Point(v[i], field + "[" + std::to_string(i) + "]");
    return out;
  }
  std::vector<PatternPoint> PatternPoints(const Json& v, const std::string& field, int version) const {
    if (!v.is_array()) Fail(field, "is not an array of [c, r, x, y]");
    std::vector<PatternPoint> out;
    out.reserve(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string item = field + "[" + std::to_string(i) + "]";
      const Json& e = v[i];
      if (!e.is_array() || e.size() != 4) Fail(item, "is not a [c, r, x, y] quadruple");
      PatternPoint p;
      p.module = {Number(e[0], item + "[0]"), Number(e[1], item + "[1]")};
      for (int k = 0; k < 2; ++k) {
        if (p.module[k] < kMinModuleCoordinate || p.module[k] > MaxModuleCoordinate(version)) {
          Fail(item + "[" + std::to_string(k) + "]",
               "= " + std::to_string(p.module[k]) + " is not a module coordinate of the symbol or its quiet zone");
        }
      }
      p.pixel = {Number(e[2], item + "[2]"), Number(e[3], item + "[3]")};
      out.push_back(p);
    }
    return out;
  }
  static std::string Join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }

 private:
  std::string where_;
};

}  // namespace

Json DetectionsHeaderToJson(const DetectionsHeader& header) {
  const CameraModel& c = header.camera;
  Json camera = Json::object();
  camera["image_width"] = c.width;
  camera["image_height"] = c.height;
  camera["camera_matrix"] =
      Json::array({Json::array({Finite(c.fx, "fx"), 0.0, Finite(c.cx, "cx")}),
                   Json::array({0.0, Finite(c.fy, "fy"), Finite(c.cy, "cy")}), Json::array({0.0, 0.0, 1.0})});
  Json distortion = Json::array();
  for (double d : c.distortion) distortion.push_back(Finite(d, "distortion"));
  camera["distortion_coefficients"] = distortion;
  Json out = Json::object();
  out["format"] = kDetectionsFormat;
  out["version"] = kDetectionsVersion;
  out["camera"] = camera;
  out["source"] = header.source;
  out["segmenter"] = header.segmenter;
  return out;
}

Json FrameDetectionsToJson(const FrameDetections& frame) {
  Json codes = Json::array();
  for (const CodeDetection& code : frame.codes) {
    Json c = Json::object();
    c["payload"] = code.payload;
    c["quad"] = PointsToJson(code.quad, "quad");
    c["datazone"] = PointsToJson(code.datazone, "datazone");
    c["centre"] = PointToJson(code.centre, "centre");
    c["pattern_points"] = PatternPointsToJson(code.pattern_points);
    // Written only when not the paper's 3 / H, so files of version-3 flights keep their bytes.
    if (code.version != 3) c["version"] = code.version;
    if (code.mirrored) c["mirrored"] = true;
    if (code.ec_level != "H") c["ec_level"] = code.ec_level;
    codes.push_back(std::move(c));
  }
  Json out = Json::object();
  out["frame"] = frame.frame_index;
  out["timestamp_s"] = Finite(frame.timestamp_s, "timestamp_s");
  out["candidates"] = frame.candidates;
  out["codes"] = std::move(codes);
  return out;
}

DetectionsHeader DetectionsHeaderFromJson(const Json& json, const std::string& where) {
  const Reader r(where);
  if (!json.is_object()) r.Fail("(header)", "is not a JSON object");
  if (r.String(r.Field(json, "format", ""), "format") != kDetectionsFormat) {
    r.Fail("format", "is not '" + std::string(kDetectionsFormat) + "'");
  }
  r.Integer(r.Field(json, "version", ""), "version", kDetectionsVersion, kDetectionsVersion);
  DetectionsHeader header;
  const Json& camera = r.Field(json, "camera", "");
  CameraModel& c = header.camera;
  c.width = static_cast<int>(r.Integer(r.Field(camera, "image_width", "camera"), "camera.image_width", 1, 16384));
  c.height = static_cast<int>(r.Integer(r.Field(camera, "image_height", "camera"), "camera.image_height", 1, 16384));
  const Json& k = r.Field(camera, "camera_matrix", "camera");
  if (!k.is_array() || k.size() != 3 || !k[0].is_array() || k[0].size() != 3 || !k[1].is_array() || k[1].size() != 3 ||
      !k[2].is_array() || k[2].size() != 3) {
    r.Fail("camera.camera_matrix", "is not a 3x3 array");
  }
  c.fx = r.Number(k[0][0], "camera.camera_matrix[0][0]");
  c.cx = r.Number(k[0][2], "camera.camera_matrix[0][2]");
  c.fy = r.Number(k[1][1], "camera.camera_matrix[1][1]");
  c.cy = r.Number(k[1][2], "camera.camera_matrix[1][2]");
  const Json& d = r.Field(camera, "distortion_coefficients", "camera");
  if (!d.is_array() || d.size() != 5)
    r.Fail("camera.distortion_coefficients", "does not hold 5 numbers (k1 k2 p1 p2 k3)");
  for (int i = 0; i < 5; ++i)
    c.distortion[i] = r.Number(d[i], "camera.distortion_coefficients[" + std::to_string(i) + "]");
  try {
    c.Check();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  header.source = r.String(r.Field(json, "source", ""), "source");
  header.segmenter = r.String(r.Field(json, "segmenter", ""), "segmenter");
  return header;
}

FrameDetections FrameDetectionsFromJson(const Json& json, const std::string& where) {
  const Reader r(where);
  if (!json.is_object()) r.Fail("(frame)", "is not a JSON object");
  FrameDetections frame;
  frame.frame_index = static_cast<int>(r.Integer(r.Field(json, "frame", ""), "frame", 0, 2147483647));
  frame.timestamp_s = r.Number(r.Field(json, "timestamp_s", ""), "timestamp_s");
  frame.candidates = static_cast<int>(r.Integer(r.Field(json, "candidates", ""), "candidates", 0, 2147483647));
  const Json& codes = r.Field(json, "codes", "");
  if (!codes.is_array()) r.Fail("codes", "is not an array");
  for (size_t i = 0; i < codes.size(); ++i) {
    const std::string path = "codes[" + std::to_string(i) + "]";
    const Json& c = codes[i];
    CodeDetection code;
    // The payload is kept as decoded, even outside the schema: the back half counts those.
    code.payload = r.String(r.Field(c, "payload", path), path + ".payload");
    code.quad = r.Points4(r.Field(c, "quad", path), path + ".quad");
    code.datazone = r.Points4(r.Field(c, "datazone", path), path + ".datazone");
    code.centre = r.Point(r.Field(c, "centre", path), path + ".centre");
    if (const auto it = c.find("version"); it != c.end()) {
      code.version = static_cast<int>(r.Integer(*it, path + ".version", 1, 40));
    }
    // Optional: files written before pattern points existed have none.
    if (const auto it = c.find("pattern_points"); it != c.end()) {
      code.pattern_points = r.PatternPoints(*it, path + ".pattern_points", code.version);
    }
    if (const auto it = c.find("mirrored"); it != c.end()) {
      if (!it->is_boolean()) r.Fail(path + ".mirrored", "is not true or false");
      code.mirrored = it->get<bool>();
    }
    if (const auto it = c.find("ec_level"); it != c.end()) {
      code.ec_level = r.String(*it, path + ".ec_level");
      if (code.ec_level != "L" && code.ec_level != "M" && code.ec_level != "Q" && code.ec_level != "H") {
        r.Fail(path + ".ec_level", "= '" + code.ec_level + "': expected L, M, Q or H");
      }
    }
    frame.codes.push_back(std::move(code));
  }
  return frame;
}

std::string FormatDetections(const DetectionsHeader& header, const std::vector<FrameDetections>& frames) {
  std::string text = DumpJson(DetectionsHeaderToJson(header), -1);
  for (const FrameDetections& frame : frames) text += DumpJson(FrameDetectionsToJson(frame), -1);
  return text;
}

void WriteDetectionsFile(const std::filesystem::path& path, const DetectionsHeader& header,
                         const std::vector<FrameDetections>& frames) {
  WriteFileAtomic(path, FormatDetections(header, frames));
}

DetectionsFile ReadDetectionsFile(const std::filesystem::path& path) {
  CheckInputFile(path, kMaxJsonLinesBytes, "detections file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read detections file '" + path.string() + "'");
  DetectionsFile file;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  int previous_frame = -1;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = "detections file '" + path.string() + "' line " + std::to_string(line_number);
    if (line.empty() || line.find_first_not_of(" \t\r") == std::string::npos) {
      throw InputError(where + ": empty line");
    }
    Json json;
    try {
      json = Json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(where + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range: a number beyond double
      throw InputError(where + ": not valid JSON (" + e.what() + ")");
    }
    if (!have_header) {
      file.header = DetectionsHeaderFromJson(json, where);
      have_header = true;
      continue;
    }
    FrameDetections frame = FrameDetectionsFromJson(json, where);
    if (frame.frame_index <= previous_frame) {
      throw InputError(where + ": field 'frame' = " + std::to_string(frame.frame_index) +
                       " is not greater than the previous frame's " + std::to_string(previous_frame));
    }
    previous_frame = frame.frame_index;
    file.frames.push_back(std::move(frame));
  }
  if (in.bad()) throw InputError("cannot read detections file '" + path.string() + "'");
  if (!have_header) throw InputError("detections file '" + path.string() + "' is empty: line 1 must be the header");
  return file;
}

}  // namespace yardstick
