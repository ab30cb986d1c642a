#include "renderer/scene_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/payload.h"
#include "renderer/scene_layout.h"
#include "renderer/trajectory.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string FormatDouble(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.15g", v);
  if (std::strtod(text, nullptr) != v) std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::string Where(const fs::path& file, const YAML::Mark& mark) {
  std::string where = file.string();
  if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return where;
}

std::string ValueText(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(empty)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "(a list)";
  return "(a map)";
}

// A map node of the scene file whose keys are checked: every key read is marked, Finish()
// rejects the rest. Fields are named by their path ("camera.width").
class MapReader {
 public:
  MapReader(const fs::path& file, const YAML::Node& node, std::string path)
      : file_(file), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) Fail(node_, path_.empty() ? "scene" : path_, ValueText(node_), "expected a map of fields");
  }

  std::string Field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const fs::path& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field, const std::string& value,
                         const std::string& why) const {
    const YAML::Mark mark = at.IsDefined() ? at.Mark() : node_.Mark();
    std::string message = Where(file_, mark) + ": " + field;
    if (!value.empty()) message += " = " + value;
    throw InputError(message + ": " + why);
  }

  bool Has(const std::string& key) {
    used_.insert(key);
    const YAML::Node child = node_[key];
    return child.IsDefined() && !child.IsNull();
  }

  YAML::Node Get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }

  YAML::Node Require(const std::string& key) {
    if (!Has(key))
      Fail(node_, Field(key), "", "missing field (required in '" + (path_.empty() ? "scene" : path_) + "')");
    return Get(key);
  }

  MapReader Map(const std::string& key) { return MapReader(file_, Require(key), Field(key)); }

  template <typename T>
  T Convert(const YAML::Node& value, const std::string& field, const char* type_name) const {
    if (!value.IsScalar()) Fail(value, field, ValueText(value), std::string("expected ") + type_name);
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      Fail(value, field, ValueText(value), std::string("expected ") + type_name);
    }
  }

  double Number(const YAML::Node& value, const std::string& field) const {
    const double v = Convert<double>(value, field, "a number");
    if (!std::isfinite(v)) Fail(value, field, ValueText(value), "expected a finite number");
    return v;
  }

  double Double(const std::string& key, double fallback) { return Has(key) ? Number(Get(key), Field(key)) : fallback; }
  double RequiredDouble(const std::string& key) { return Number(Require(key), Field(key)); }
  double Positive(const std::string& key, double fallback) {
    const double v = Double(key, fallback);
    if (!(v > 0.0)) Fail(Get(key), Field(key), FormatDouble(v), "must be positive");
    return v;
  }
  double NonNegative(const std::string& key, double fallback) {
    const double v = Double(key, fallback);
    if (!(v >= 0.0)) Fail(Get(key), Field(key), FormatDouble(v), "must not be negative");
    return v;
  }
  int Int(const std::string& key, int fallback) {
    return Has(key) ? Convert<int>(Get(key), Field(key), "an integer") : fallback;
  }
  uint64_t U64(const std::string& key, uint64_t fallback) {
    if (!Has(key)) return fallback;
    const YAML::Node v = Get(key);
    if (v.IsScalar() && !v.Scalar().empty() && v.Scalar()[0] == '-')
      Fail(v, Field(key), ValueText(v), "expected a non-negative integer");
    return Convert<uint64_t>(v, Field(key), "a non-negative integer");
  }
  bool Bool(const std::string& key, bool fallback) {
    return Has(key) ? Convert<bool>(Get(key), Field(key), "true or false") : fallback;
  }
  std::string String(const std::string& key, const std::string& fallback) {
    return Has(key) ? Convert<std::string>(Get(key), Field(key), "a string") : fallback;
  }
  std::string RequiredString(const std::string& key) {
    return Convert<std::string>(Require(key), Field(key), "a string");
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& value, const std::string& field) const {
    if (!value.IsSequence() || value.size() != N) {
      Fail(value, field, ValueText(value), "expected a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(value[i], field + "[" + std::to_string(i) + "]");
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> Vec(const std::string& key, const Eigen::Matrix<double, N, 1>& fallback) {
    return Has(key) ? Vector<N>(Get(key), Field(key)) : fallback;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> RequiredVec(const std::string& key) {
    return Vector<N>(Require(key), Field(key));
  }
  // [lo, hi] with lo <= hi.
  Eigen::Vector2d Range(const std::string& key, const Eigen::Vector2d& fallback) {
    const Eigen::Vector2d r = Vec<2>(key, fallback);
    if (r[1] < r[0])
      Fail(Get(key), Field(key), "[" + FormatDouble(r[0]) + ", " + FormatDouble(r[1]) + "]",
           "expected [low, high] with low <= high");
    return r;
  }
  Eigen::Vector2d PositiveRange(const std::string& key, const Eigen::Vector2d& fallback) {
    const Eigen::Vector2d r = Range(key, fallback);
    if (!(r[0] > 0.0)) Fail(Get(key), Field(key) + "[0]", FormatDouble(r[0]), "must be positive");
    return r;
  }

  Pose Matrix(const YAML::Node& value, const std::string& field) const {
    if (!value.IsSequence() || value.size() != 4)
      Fail(value, field, ValueText(value), "expected a 4x4 row-major matrix (4 lists of 4 numbers)");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) m.row(r) = Vector<4>(value[r], field + "[" + std::to_string(r) + "]").transpose();
    const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
    if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-6 || rot.determinant() < 0 ||
        (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
      Fail(value, field, "", "not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
    }
    Pose pose = Pose::Identity();
    pose.linear() = rot;
    pose.translation() = m.topRightCorner<3, 1>();
    return pose;
  }

  std::vector<YAML::Node> List(const std::string& key) {
    std::vector<YAML::Node> items;
    if (!Has(key)) return items;
    const YAML::Node list = Get(key);
    if (!list.IsSequence()) Fail(list, Field(key), ValueText(list), "expected a list");
    for (size_t i = 0; i < list.size(); ++i) items.push_back(list[i]);
    return items;
  }

  void Finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
      if (!used_.count(key)) Fail(it->first, Field(key), "", "unknown key");
    }
  }

 private:
  const fs::path& file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

std::string Indexed(const std::string& field, size_t i) { return field + "[" + std::to_string(i) + "]"; }

fs::path ResolveAsset(MapReader& reader, const std::string& key, const fs::path& scene_dir) {
  const YAML::Node node = reader.Require(key);
  const std::string name = reader.Convert<std::string>(node, reader.Field(key), "an asset name or path");
  std::vector<fs::path> candidates;
  const fs::path as_path(name);
  if (name.find('/') == std::string::npos && !as_path.has_extension()) {
    candidates.push_back(scene_dir / "assets" / (name + ".obj"));
    candidates.push_back(BuiltInScenesDir() / "assets" / (name + ".obj"));
  } else {
    candidates.push_back(as_path.is_absolute() ? as_path : scene_dir / as_path);
  }
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec);
  }
  std::string tried;
  for (const fs::path& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  reader.Fail(node, reader.Field(key), "'" + name + "'", "asset not found (looked for " + tried + ")");
}

void ParseCamera(MapReader& c, Scene* scene) {
  CameraModel& camera = scene->camera;
  camera.width = c.Int("width", 1440);
  camera.height = c.Int("height", 1440);
  if (camera.width <= 0 || camera.width > 16384)
    c.Fail(c.Get("width"), c.Field("width"), std::to_string(camera.width), "must lie in [1, 16384]");
  if (camera.height <= 0 || camera.height > 16384)
    c.Fail(c.Get("height"), c.Field("height"), std::to_string(camera.height), "must lie in [1, 16384]");
  scene->fps = c.Positive("fps", 30.0);
  const bool has_fov = c.Has("hfov_deg");
  const bool has_f = c.Has("fx");
  if (has_fov && has_f) c.Fail(c.Get("fx"), c.Field("fx"), "", "give either hfov_deg or fx/fy, not both");
  if (has_fov) {
    const double fov = c.RequiredDouble("hfov_deg");
    if (!(fov > 0.0 && fov < 179.0))
      c.Fail(c.Get("hfov_deg"), c.Field("hfov_deg"), FormatDouble(fov), "must lie in (0, 179) degrees");
    const CameraModel fov_camera = CameraModel::FromFieldOfView(camera.width, camera.height, fov);
    camera.fx = fov_camera.fx;
    camera.fy = fov_camera.fy;
  } else {
    camera.fx = c.Positive("fx", CameraModel::FromFieldOfView(camera.width, camera.height, 70.0).fx);
    camera.fy = c.Positive("fy", camera.fx);
  }
  if (!has_f && c.Has("fy")) c.Fail(c.Get("fy"), c.Field("fy"), "", "fy needs fx");
  camera.cx = c.Double("cx", (camera.width - 1) / 2.0);
  camera.cy = c.Double("cy", (camera.height - 1) / 2.0);
  if (c.Has("distortion")) {
    const YAML::Node d = c.Get("distortion");
    if (!d.IsSequence() || (d.size() != 4 && d.size() != 5))
      c.Fail(d, c.Field("distortion"), ValueText(d), "expected [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
    camera.distortion = {0, 0, 0, 0, 0};
    for (size_t i = 0; i < d.size(); ++i) camera.distortion[i] = c.Number(d[i], Indexed(c.Field("distortion"), i));
  }
  c.Finish();
}

void ParseLighting(MapReader& l, LightingSpec* lighting) {
  if (l.Has("sun_direction")) {
    const Eigen::Vector3d d = l.Vec<3>("sun_direction", lighting->sun_direction_world);
    if (d.norm() < 1e-9)
      l.Fail(l.Get("sun_direction"), l.Field("sun_direction"), "[0, 0, 0]", "must not be the zero vector");
    lighting->sun_direction_world = d.normalized();
  }
  lighting->sun_intensity = l.NonNegative("sun_intensity", lighting->sun_intensity);
  lighting->ambient = l.NonNegative("ambient", lighting->ambient);
  lighting->shadows = l.Bool("shadows", lighting->shadows);
  l.Finish();
}

void ParseGround(MapReader& g, GroundSpec* ground) {
  ground->half_extent_m = g.Positive("half_extent_m", ground->half_extent_m);
  ground->texture = g.String("texture", ground->texture);
  ground->texture_tile_m = g.Positive("texture_tile_m", ground->texture_tile_m);
  g.Finish();
}

void ParseSensor(MapReader& s, SensorSpec* sensor) {
  sensor->enabled = s.Bool("enabled", sensor->enabled);
  sensor->exposure_s = s.NonNegative("exposure_s", sensor->exposure_s);
  sensor->motion_blur_subframes = s.Int("motion_blur_subframes", sensor->motion_blur_subframes);
  if (sensor->motion_blur_subframes < 1 || sensor->motion_blur_subframes > 64) {
    s.Fail(s.Get("motion_blur_subframes"), s.Field("motion_blur_subframes"),
           std::to_string(sensor->motion_blur_subframes), "must lie in [1, 64]");
  }
  sensor->noise_sigma = s.NonNegative("noise_sigma", sensor->noise_sigma);
  sensor->shot_noise = s.NonNegative("shot_noise", sensor->shot_noise);
  sensor->gain = s.Positive("gain", sensor->gain);
  sensor->exposure_jitter = s.NonNegative("exposure_jitter", sensor->exposure_jitter);
  sensor->vignetting = s.NonNegative("vignetting", sensor->vignetting);
  if (sensor->vignetting > 1.0)
    s.Fail(s.Get("vignetting"), s.Field("vignetting"), FormatDouble(sensor->vignetting), "must lie in [0, 1]");
  sensor->jpeg_quality = s.Int("jpeg_quality", sensor->jpeg_quality);
  if (sensor->jpeg_quality < 0 || sensor->jpeg_quality > 100) {
    s.Fail(s.Get("jpeg_quality"), s.Field("jpeg_quality"), std::to_string(sensor->jpeg_quality),
           "must lie in [0, 100] (0 = lossless)");
  }
  sensor->defocus_sigma_px = s.NonNegative("defocus_sigma_px", sensor->defocus_sigma_px);
  s.Finish();
}

// Ground codes: the payload is built from the pose, and the pose is the payload's (position
// in whole millimetres, yaw in whole degrees), so what the code says is exactly true.
MarkerSpec ParseGroundCode(MapReader& g, size_t index) {
  GroundPayload payload;
  payload.id = g.String("code_id", std::to_string(index));
  const Eigen::Vector3d position = g.Vec<3>("position", Eigen::Vector3d::Zero());
  payload.x_mm = std::llround(position.x() * 1000.0);
  payload.y_mm = std::llround(position.y() * 1000.0);
  payload.z_mm = std::llround(position.z() * 1000.0);
  const double yaw = g.Double("yaw_deg", 0.0);
  payload.yaw_deg = static_cast<int>(((std::lround(yaw) % 360) + 360) % 360);
  const double side = g.Positive("side_m", 0.2);
  payload.side_mm = static_cast<int>(std::lround(side * 1000.0));
  MarkerSpec marker;
  marker.kind = MarkerKind::kGround;
  marker.id = g.String("id", "G" + std::to_string(index));
  try {
    marker.payload = FormatGroundPayload(payload);
  } catch (const InputError& e) {
    g.Fail(g.node(), g.Field("code_id"), "'" + payload.id + "'", e.what());
  }
  if (g.Has("payload")) {
    const std::string given = g.RequiredString("payload");
    if (given != marker.payload) {
      g.Fail(g.Get("payload"), g.Field("payload"), "'" + given + "'",
             "does not match the code's pose, which gives '" + marker.payload + "'");
    }
  }
  marker.side_m = payload.side_mm / 1000.0;
  marker.T_world_marker = GroundMarkerPose(payload);
  g.Finish();
  return marker;
}

std::string InventoryPayloadOf(MapReader& r) {
  const bool has_item = r.Has("item");
  const bool has_payload = r.Has("payload");
  if (has_item == has_payload) r.Fail(r.node(), r.Field("item"), "", "give exactly one of item or payload");
  if (has_item) {
    const std::string item = r.RequiredString("item");
    try {
      return FormatInventoryPayload({item});
    } catch (const InputError& e) {
      r.Fail(r.Get("item"), r.Field("item"), "'" + item + "'", e.what());
    }
  }
  const std::string text = r.RequiredString("payload");
  const PayloadParseResult parsed = ParsePayload(text);
  if (!parsed.payload) r.Fail(r.Get("payload"), r.Field("payload"), "'" + text + "'", parsed.error);
  if (parsed.payload->kind != PayloadKind::kInventory)
    r.Fail(r.Get("payload"), r.Field("payload"), "'" + text + "'",
           "an object's code must be an inventory payload (YS1:I:<item>)");
  return text;
}

Face FaceOf(MapReader& r, const std::string& key, Face fallback) {
  if (!r.Has(key)) return fallback;
  const std::string text = r.RequiredString(key);
  const std::optional<Face> face = ParseFace(text);
  if (!face) r.Fail(r.Get(key), r.Field(key), "'" + text + "'", "expected one of +x, -x, +y, -y, top");
  return *face;
}

InventoryObject ParseObject(MapReader& o, size_t index, const fs::path& scene_dir) {
  InventoryObject result;
  ObjectSpec& object = result.object;
  char id[16];
  std::snprintf(id, sizeof(id), "OBJ%03zu", index + 1);
  object.id = o.String("id", id);
  object.asset = ResolveAsset(o, "asset", scene_dir);
  object.size_m = o.RequiredVec<3>("size_m");
  for (int i = 0; i < 3; ++i) {
    if (!(object.size_m[i] > 0.0))
      o.Fail(o.Get("size_m"), Indexed(o.Field("size_m"), static_cast<size_t>(i)), FormatDouble(object.size_m[i]),
             "sizes must be positive");
  }
  const Eigen::Vector3d position = o.Vec<3>("position", Eigen::Vector3d::Zero());
  const double yaw = o.Double("yaw_deg", 0.0);
  if (o.Has("T_world_object")) {
    if (o.Has("position") || o.Has("yaw_deg"))
      o.Fail(o.Get("T_world_object"), o.Field("T_world_object"), "",
             "give T_world_object or position/yaw_deg, not both");
    object.T_world_object = o.Matrix(o.Get("T_world_object"), o.Field("T_world_object"));
  } else {
    object.T_world_object = Pose::Identity();
    object.T_world_object.linear() = Eigen::AngleAxisd(yaw * kDegToRad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    object.T_world_object.translation() = position;
  }
  object.colour_rgb = o.Vec<3>("colour", object.colour_rgb);
  const std::vector<YAML::Node> codes = o.List("codes");
  for (size_t i = 0; i < codes.size(); ++i) {
    MapReader c(o.file(), codes[i], Indexed(o.Field("codes"), i));
    ObjectCode code;
    code.id = c.String("id", "");
    code.payload = InventoryPayloadOf(c);
    code.face = FaceOf(c, "face", Face::kPlusX);
    code.offset_m = c.Vec<2>("offset_m", Eigen::Vector2d::Zero());
    code.side_m = c.Positive("side_m", 0.2);
    if (!CodeFitsOnFace(object.size_m, code.face, code.offset_m, code.side_m)) {
      c.Fail(codes[i], c.Field("side_m"), FormatDouble(code.side_m),
             std::string("the sheet (quiet zone included) does not fit on face ") + FaceName(code.face) +
                 " of the object at offset_m");
    }
    c.Finish();
    result.codes.push_back(code);
  }
  o.Finish();
  return result;
}

LayoutSpec ParseLayout(MapReader& g, const fs::path& scene_dir) {
  LayoutSpec spec;
  spec.count = g.Int("count", 0);
  if (spec.count < 0) g.Fail(g.Get("count"), g.Field("count"), std::to_string(spec.count), "must not be negative");
  spec.codes = g.Int("codes", spec.count);
  if (spec.codes < 0) g.Fail(g.Get("codes"), g.Field("codes"), std::to_string(spec.codes), "must not be negative");
  const YAML::Node assets = g.Require("assets");
  if (!assets.IsSequence() || assets.size() == 0)
    g.Fail(assets, g.Field("assets"), ValueText(assets), "expected a list of asset names or paths");
  {
    // Resolve each entry through a one-key map so the messages name the entry.
    for (size_t i = 0; i < assets.size(); ++i) {
      YAML::Node wrapper(YAML::NodeType::Map);
      wrapper["asset"] = assets[i];
      MapReader a(g.file(), wrapper, Indexed(g.Field("assets"), i));
      try {
        spec.assets.push_back(ResolveAsset(a, "asset", scene_dir));
      } catch (const InputError& e) {
        std::string message = e.what();
        const std::string generic = Where(g.file(), wrapper.Mark());
        if (message.rfind(generic, 0) == 0)
          message = Where(g.file(), assets[i].Mark()) + message.substr(generic.size());
        throw InputError(message);
      }
    }
  }
  if (g.Has("region")) {
    MapReader r = g.Map("region");
    const std::string shape = r.String("shape", "rect");
    if (shape == "rect") {
      spec.region.shape = RegionShape::kRect;
      spec.region.x_range = r.Range("x", spec.region.x_range);
      spec.region.y_range = r.Range("y", spec.region.y_range);
    } else if (shape == "annulus") {
      spec.region.shape = RegionShape::kAnnulus;
      spec.region.centre = r.Vec<2>("centre", spec.region.centre);
      spec.region.radius_range_m = r.Range("radius_m", spec.region.radius_range_m);
      if (!(spec.region.radius_range_m[0] >= 0.0))
        r.Fail(r.Get("radius_m"), r.Field("radius_m") + "[0]", FormatDouble(spec.region.radius_range_m[0]),
               "must not be negative");
      spec.region.azimuth_range_deg = r.Range("azimuth_deg", spec.region.azimuth_range_deg);
    } else {
      r.Fail(r.Get("shape"), r.Field("shape"), "'" + shape + "'", "expected rect or annulus");
    }
    r.Finish();
  }
  spec.min_gap_m = g.NonNegative("min_gap_m", spec.min_gap_m);
  spec.width_range_m = g.PositiveRange("width_range_m", spec.width_range_m);
  spec.depth_range_m = g.PositiveRange("depth_range_m", spec.depth_range_m);
  spec.height_range_m = g.PositiveRange("height_range_m", spec.height_range_m);
  spec.tiered = g.Bool("tiered", spec.tiered);
  spec.yaw_range_deg = g.Range("yaw_range_deg", spec.yaw_range_deg);
  if (g.Has("face_towards")) spec.face_towards = g.RequiredVec<2>("face_towards");
  spec.face = FaceOf(g, "face", spec.face);
  spec.code_side_m = g.Positive("code_side_m", spec.code_side_m);
  spec.code_gap_m = g.NonNegative("code_gap_m", spec.code_gap_m);
  spec.item_prefix = g.String("item_prefix", spec.item_prefix);
  spec.first_item_number = g.Int("first_item_number", spec.first_item_number);
  if (spec.first_item_number < 0)
    g.Fail(g.Get("first_item_number"), g.Field("first_item_number"), std::to_string(spec.first_item_number),
           "must not be negative");
  g.Finish();
  try {
    spec.Check();
  } catch (const InputError& e) {
    throw InputError(Where(g.file(), g.node().Mark()) + ": " + e.what());
  }
  return spec;
}

AimSpec ParseAim(MapReader& r) {
  AimSpec aim;
  if (r.Has("look_at")) {
    aim.look_at = r.RequiredVec<3>("look_at");
    if (r.Has("yaw_deg") || r.Has("pitch_deg"))
      r.Fail(r.Get("look_at"), r.Field("look_at"), "", "give look_at or yaw_deg/pitch_deg, not both");
  }
  if (r.Has("yaw_deg")) aim.yaw_deg = r.RequiredDouble("yaw_deg");
  aim.pitch_deg = r.Double("pitch_deg", 0.0);
  if (aim.pitch_deg < -90.0 || aim.pitch_deg > 90.0)
    r.Fail(r.Get("pitch_deg"), r.Field("pitch_deg"), FormatDouble(aim.pitch_deg), "must lie in [-90, 90]");
  return aim;
}

TrajectorySpec ParseTrajectory(MapReader& t) {
  TrajectorySpec spec;
  const std::string type = t.RequiredString("type");
  static const std::map<std::string, TrajectoryType> kTypes = {{"keyframes", TrajectoryType::kKeyframes},
                                                               {"waypoints", TrajectoryType::kWaypoints},
                                                               {"line", TrajectoryType::kLine},
                                                               {"orbit", TrajectoryType::kOrbit},
                                                               {"lawnmower", TrajectoryType::kLawnmower}};
  const auto found = kTypes.find(type);
  if (found == kTypes.end())
    t.Fail(t.Get("type"), t.Field("type"), "'" + type + "'", "expected keyframes, waypoints, line, orbit or lawnmower");
  spec.type = found->second;
  spec.keyframe_rate_hz = t.Positive("keyframe_rate_hz", spec.keyframe_rate_hz);
  if (t.Has("jitter")) {
    MapReader j = t.Map("jitter");
    spec.jitter.hover_wobble_m = j.NonNegative("hover_wobble_m", 0.0);
    spec.jitter.wobble_hz = j.NonNegative("wobble_hz", spec.jitter.wobble_hz);
    spec.jitter.yaw_noise_deg = j.NonNegative("yaw_noise_deg", 0.0);
    j.Finish();
  }
  const auto timing = [&] {
    spec.speed_mps = t.NonNegative("speed_mps", 0.0);
    spec.duration_s = t.NonNegative("duration_s", 0.0);
    if (!(spec.speed_mps > 0.0) && !(spec.duration_s > 0.0))
      t.Fail(t.node(), t.Field("speed_mps"), "", "give speed_mps or duration_s (positive)");
  };
  switch (spec.type) {
    case TrajectoryType::kKeyframes: {
      const std::vector<YAML::Node> keys = t.List("keyframes");
      if (keys.empty())
        t.Fail(t.node(), t.Field("keyframes"), "",
               "missing field (a list of {t, T_world_camera} or {t, position, look_at})");
      for (size_t i = 0; i < keys.size(); ++i) {
        MapReader k(t.file(), keys[i], Indexed(t.Field("keyframes"), i));
        TrajectoryKeyframe key;
        key.time_s = k.RequiredDouble("t");
        if (i > 0 && !(key.time_s > spec.keyframes.back().time_s))
          k.Fail(k.Get("t"), k.Field("t"), FormatDouble(key.time_s), "keyframe times must increase strictly");
        if (k.Has("T_world_camera")) {
          key.T_world_camera = k.Matrix(k.Get("T_world_camera"), k.Field("T_world_camera"));
        } else {
          const Eigen::Vector3d position = k.RequiredVec<3>("position");
          const Eigen::Vector3d target = k.RequiredVec<3>("look_at");
          if ((target - position).norm() < 1e-9) k.Fail(k.Get("look_at"), k.Field("look_at"), "", "equals position");
          key.T_world_camera = LookAtPose(position, target);
        }
        k.Finish();
        spec.keyframes.push_back(key);
      }
      break;
    }
    case TrajectoryType::kWaypoints: {
      const std::vector<YAML::Node> points = t.List("waypoints");
      if (points.empty()) t.Fail(t.node(), t.Field("waypoints"), "", "missing field (a list of waypoints)");
      for (size_t i = 0; i < points.size(); ++i) {
        MapReader w(t.file(), points[i], Indexed(t.Field("waypoints"), i));
        WaypointSpec waypoint;
        waypoint.position = w.RequiredVec<3>("position");
        waypoint.aim = ParseAim(w);
        if (waypoint.aim.look_at && (*waypoint.aim.look_at - waypoint.position).norm() < 1e-9)
          w.Fail(w.Get("look_at"), w.Field("look_at"), "", "equals position");
        waypoint.speed_mps = w.Positive("speed_mps", 1.0);
        waypoint.hover_s = w.NonNegative("hover_s", 0.0);
        w.Finish();
        spec.waypoints.push_back(waypoint);
      }
      break;
    }
    case TrajectoryType::kLine:
      spec.from = t.RequiredVec<3>("from");
      spec.to = t.RequiredVec<3>("to");
      spec.aim = ParseAim(t);
      timing();
      break;
    case TrajectoryType::kOrbit:
      spec.centre = t.Vec<2>("centre", spec.centre);
      spec.radius_m = t.NonNegative("radius_m", spec.radius_m);
      spec.altitude_m = t.RequiredDouble("altitude_m");
      spec.start_deg = t.Double("start_deg", spec.start_deg);
      spec.sweep_deg = t.Double("sweep_deg", spec.sweep_deg);
      if (t.Has("look_at")) spec.aim.look_at = t.RequiredVec<3>("look_at");
      spec.look_across_m = t.Double("look_across_m", 0.0);
      spec.look_at_height_m = t.Double("look_at_height_m", 0.0);
      timing();
      break;
    case TrajectoryType::kLawnmower:
      spec.x_range = t.Range("x_range", spec.x_range);
      spec.y_range = t.Range("y_range", spec.y_range);
      spec.lane_spacing_m = t.Positive("lane_spacing_m", spec.lane_spacing_m);
      spec.altitude_m = t.RequiredDouble("altitude_m");
      spec.aim = ParseAim(t);
      if (!t.Has("pitch_deg") && !spec.aim.look_at) spec.aim.pitch_deg = -90.0;
      timing();
      break;
  }
  t.Finish();
  try {
    spec.Check();
  } catch (const InputError& e) {
    throw InputError(Where(t.file(), t.node().Mark()) + ": " + e.what());
  }
  return spec;
}

MarkerSpec ParseExplicitMarker(MapReader& m, size_t index) {
  MarkerSpec marker;
  char id[16];
  std::snprintf(id, sizeof(id), "M%03zu", index + 1);
  marker.id = m.String("id", id);
  const std::string kind = m.RequiredString("kind");
  if (kind == "ground") {
    marker.kind = MarkerKind::kGround;
  } else if (kind == "inventory") {
    marker.kind = MarkerKind::kInventory;
  } else {
    m.Fail(m.Get("kind"), m.Field("kind"), "'" + kind + "'", "expected ground or inventory");
  }
  marker.payload = m.RequiredString("payload");
  const PayloadParseResult parsed = ParsePayload(marker.payload);
  if (!parsed.payload) m.Fail(m.Get("payload"), m.Field("payload"), "'" + marker.payload + "'", parsed.error);
  if ((parsed.payload->kind == PayloadKind::kGround) != (marker.kind == MarkerKind::kGround)) {
    m.Fail(m.Get("payload"), m.Field("payload"), "'" + marker.payload + "'", "does not match kind " + kind);
  }
  marker.side_m = m.Positive("side_m", 0.2);
  marker.T_world_marker = m.Matrix(m.Require("T_world_marker"), m.Field("T_world_marker"));
  m.Finish();
  return marker;
}

}  // namespace

fs::path BuiltInScenesDir() { return fs::path(YARDSTICK_SCENES_DIR); }

Scene ParseSceneYaml(const std::string& text, const fs::path& source, std::optional<uint64_t> seed) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(Where(source, e.mark) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source.string() + ": cannot parse YAML: " + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(source.string() + ": the scene file is empty");
  MapReader top(source, root, "");
  const fs::path scene_dir = source.has_parent_path() ? source.parent_path() : fs::path(".");

  Scene scene;
  scene.source_file = source;
  scene.name = top.String("name", source.stem().string());
  scene.seed = seed ? *seed : top.U64("seed", 0);
  if (seed) top.Get("seed");
  scene.layout_seed_fixed = top.Has("layout_seed");
  scene.layout_seed = scene.layout_seed_fixed ? top.U64("layout_seed", 0) : scene.seed;

  if (top.Has("camera")) {
    MapReader c = top.Map("camera");
    ParseCamera(c, &scene);
  }
  try {
    scene.camera.Check();
  } catch (const InputError& e) {
    throw InputError(Where(source, top.Get("camera").Mark()) + ": " + e.what());
  }
  if (top.Has("lighting")) {
    MapReader l = top.Map("lighting");
    ParseLighting(l, &scene.lighting);
  }
  if (top.Has("ground")) {
    MapReader g = top.Map("ground");
    ParseGround(g, &scene.ground);
  }
  if (top.Has("sensor")) {
    MapReader s = top.Map("sensor");
    ParseSensor(s, &scene.sensor);
  }

  std::vector<YAML::Node> marker_nodes;  // for duplicate messages, parallel to scene.markers
  const std::vector<YAML::Node> ground_codes = top.List("ground_codes");
  for (size_t i = 0; i < ground_codes.size(); ++i) {
    MapReader g(source, ground_codes[i], Indexed("ground_codes", i));
    scene.markers.push_back(ParseGroundCode(g, i));
    marker_nodes.push_back(ground_codes[i]);
  }
  const std::vector<YAML::Node> markers = top.List("markers");
  for (size_t i = 0; i < markers.size(); ++i) {
    MapReader m(source, markers[i], Indexed("markers", i));
    scene.markers.push_back(ParseExplicitMarker(m, i));
    marker_nodes.push_back(markers[i]);
  }

  std::vector<InventoryObject> objects;
  std::vector<YAML::Node> object_nodes;
  const std::vector<YAML::Node> object_list = top.List("objects");
  for (size_t i = 0; i < object_list.size(); ++i) {
    MapReader o(source, object_list[i], Indexed("objects", i));
    objects.push_back(ParseObject(o, i, scene_dir));
    for (size_t c = 0; c < objects.back().codes.size(); ++c) object_nodes.push_back(o.Get("codes")[c]);
  }
  if (top.Has("inventory")) {
    MapReader g = top.Map("inventory");
    const YAML::Node inventory_node = g.node();
    const LayoutSpec layout = ParseLayout(g, scene_dir);
    std::vector<MarkerSpec> ground;
    for (const MarkerSpec& m : scene.markers) {
      if (m.kind == MarkerKind::kGround) ground.push_back(m);
    }
    std::vector<InventoryObject> generated;
    try {
      generated = GenerateLayout(layout, scene.layout_seed, objects, ground);
    } catch (const InputError& e) {
      throw InputError(Where(source, inventory_node.Mark()) + ": " + e.what());
    }
    const size_t offset = objects.size();
    for (size_t k = 0; k < generated.size(); ++k) {
      char id[16];
      std::snprintf(id, sizeof(id), "OBJ%03zu", offset + k + 1);
      generated[k].object.id = id;
      for (size_t c = 0; c < generated[k].codes.size(); ++c) object_nodes.push_back(inventory_node);
      objects.push_back(std::move(generated[k]));
    }
  }
  int inventory_index = 0;
  for (const InventoryObject& object : objects) {
    scene.objects.push_back(object.object);
    for (const ObjectCode& code : object.codes) {
      MarkerSpec marker = InventoryMarker(object, code);
      if (marker.id.empty()) {
        char id[16];
        std::snprintf(id, sizeof(id), "I%03d", ++inventory_index);
        marker.id = id;
      }
      scene.markers.push_back(marker);
    }
  }
  marker_nodes.insert(marker_nodes.end(), object_nodes.begin(), object_nodes.end());
  std::map<std::string, size_t> ids, payloads;
  std::set<std::string> object_ids;
  for (size_t i = 0; i < scene.markers.size(); ++i) {
    MarkerSpec& m = scene.markers[i];
    m.mask_id = static_cast<int>(i) + 1;
    if (!ids.emplace(m.id, i).second) top.Fail(marker_nodes[i], "id", "'" + m.id + "'", "marker ids must be unique");
    if (!payloads.emplace(m.payload, i).second)
      top.Fail(marker_nodes[i], "payload", "'" + m.payload + "'", "two markers carry the same payload");
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!object_ids.insert(scene.objects[i].id).second) {
      top.Fail(i < object_list.size() ? object_list[i] : root, Indexed("objects", i) + ".id",
               "'" + scene.objects[i].id + "'", "object ids must be unique");
    }
  }
  if (scene.markers.size() > 65535)
    throw InputError(source.string() + ": more than 65535 markers do not fit 16-bit masks");

  MapReader t = top.Map("trajectory");
  const TrajectorySpec trajectory = ParseTrajectory(t);
  scene.trajectory = BuildTrajectoryKeyframes(trajectory, scene.layout_seed);
  const double duration = scene.trajectory.back().time_s - scene.trajectory.front().time_s;

  if (top.Has("frames")) {
    scene.frame_count = top.Int("frames", 0);
    if (scene.frame_count < 1)
      top.Fail(top.Get("frames"), "frames", std::to_string(scene.frame_count), "must be at least 1");
  } else {
    scene.frame_count = std::max(1, static_cast<int>(std::floor(duration * scene.fps + 1e-9)));
  }
  top.Finish();
  return scene;
}

Scene LoadSceneFile(const fs::path& path, std::optional<uint64_t> seed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read scene file '" + path.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  return ParseSceneYaml(text.str(), path, seed);
}

namespace {

// The shortest text that reads back to the same double (0.2, not 0.20000000000000001).
std::string Shortest(double v) {
  char text[64];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

void EmitVector(YAML::Emitter& out, const double* v, int n) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) out << Shortest(v[i]);
  out << YAML::EndSeq;
}

void EmitMatrix(YAML::Emitter& out, const Pose& pose) {
  const Eigen::Matrix4d m = pose.matrix();
  out << YAML::Flow << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 4; ++c) out << Shortest(m(r, c));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string ResolvedSceneYaml(const Scene& scene) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "Resolved scene: every generated object, code and keyframe written out; loads into the same scene.");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << scene.name;
  out << YAML::Key << "seed" << YAML::Value << scene.seed;
  out << YAML::Key << "layout_seed" << YAML::Value << scene.layout_seed;
  out << YAML::Key << "frames" << YAML::Value << scene.frame_count;
  const CameraModel& c = scene.camera;
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << c.width << YAML::Key << "height" << YAML::Value << c.height;
  out << YAML::Key << "fps" << YAML::Value << Shortest(scene.fps);
  out << YAML::Key << "fx" << YAML::Value << Shortest(c.fx) << YAML::Key << "fy" << YAML::Value << Shortest(c.fy);
  out << YAML::Key << "cx" << YAML::Value << Shortest(c.cx) << YAML::Key << "cy" << YAML::Value << Shortest(c.cy);
  out << YAML::Key << "distortion" << YAML::Value;
  EmitVector(out, c.distortion.data(), 5);
  out << YAML::EndMap;
  const LightingSpec& l = scene.lighting;
  out << YAML::Key << "lighting" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "sun_direction" << YAML::Value;
  EmitVector(out, l.sun_direction_world.data(), 3);
  out << YAML::Key << "sun_intensity" << YAML::Value << Shortest(l.sun_intensity);
  out << YAML::Key << "ambient" << YAML::Value << Shortest(l.ambient);
  out << YAML::Key << "shadows" << YAML::Value << l.shadows << YAML::EndMap;
  const GroundSpec& g = scene.ground;
  out << YAML::Key << "ground" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "half_extent_m" << YAML::Value << Shortest(g.half_extent_m);
  out << YAML::Key << "texture" << YAML::Value << g.texture;
  out << YAML::Key << "texture_tile_m" << YAML::Value << Shortest(g.texture_tile_m) << YAML::EndMap;
  const SensorSpec& s = scene.sensor;
  out << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "enabled" << YAML::Value << s.enabled;
  out << YAML::Key << "exposure_s" << YAML::Value << Shortest(s.exposure_s);
  out << YAML::Key << "motion_blur_subframes" << YAML::Value << s.motion_blur_subframes;
  out << YAML::Key << "noise_sigma" << YAML::Value << Shortest(s.noise_sigma);
  out << YAML::Key << "shot_noise" << YAML::Value << Shortest(s.shot_noise);
  out << YAML::Key << "gain" << YAML::Value << Shortest(s.gain);
  out << YAML::Key << "exposure_jitter" << YAML::Value << Shortest(s.exposure_jitter);
  out << YAML::Key << "vignetting" << YAML::Value << Shortest(s.vignetting);
  out << YAML::Key << "jpeg_quality" << YAML::Value << s.jpeg_quality;
  out << YAML::Key << "defocus_sigma_px" << YAML::Value << Shortest(s.defocus_sigma_px) << YAML::EndMap;
  // Markers with full poses (inventory codes included), then the objects without codes.
  out << YAML::Key << "markers" << YAML::Value << YAML::BeginSeq;
  for (const MarkerSpec& m : scene.markers) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << m.id;
    out << YAML::Key << "kind" << YAML::Value << (m.kind == MarkerKind::kGround ? "ground" : "inventory");
    out << YAML::Key << "payload" << YAML::Value << YAML::DoubleQuoted << m.payload;
    out << YAML::Key << "side_m" << YAML::Value << Shortest(m.side_m);
    out << YAML::Key << "T_world_marker" << YAML::Value;
    EmitMatrix(out, m.T_world_marker);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const ObjectSpec& o : scene.objects) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << o.id;
    out << YAML::Key << "asset" << YAML::Value << o.asset.string();
    out << YAML::Key << "size_m" << YAML::Value;
    EmitVector(out, o.size_m.data(), 3);
    out << YAML::Key << "T_world_object" << YAML::Value;
    EmitMatrix(out, o.T_world_object);
    out << YAML::Key << "colour" << YAML::Value;
    EmitVector(out, o.colour_rgb.data(), 3);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "type" << YAML::Value << "keyframes";
  out << YAML::Key << "keyframes" << YAML::Value << YAML::BeginSeq;
  for (const TrajectoryKeyframe& k : scene.trajectory) {
    out << YAML::BeginMap << YAML::Key << "t" << YAML::Value << Shortest(k.time_s);
    out << YAML::Key << "T_world_camera" << YAML::Value;
    EmitMatrix(out, k.T_world_camera);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace yardstick
