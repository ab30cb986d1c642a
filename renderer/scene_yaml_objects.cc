#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/payload.h"
#include "renderer/scene_yaml.h"
#include "renderer/scene_yaml_sections.h"

namespace fs = std::filesystem;

namespace yardstick::scene_yaml {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

fs::path ResolveAsset(YamlMapReader& reader, const std::string& key, const fs::path& scene_dir) {
  const YAML::Node node = reader.Require(key);
  const std::string name = reader.Convert<std::string>(node, reader.Field(key), "an asset name or path");
  std::vector<fs::path> candidates;
  const fs::path as_path(name);
  if (name.find('/') == std::string::npos && !as_path.has_extension()) {
    candidates.push_back(scene_dir / "assets" / (name + ".obj"));
    std::error_code ec;
    if (!fs::is_regular_file(candidates.back(), ec)) {
      try {
        candidates.push_back(BuiltInScenesDir() / "assets" / (name + ".obj"));
      } catch (const InputError&) {
        // No data folder beside this executable (a test, a tool): only the scene's own assets.
      }
    }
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

std::string InventoryPayloadOf(YamlMapReader& r) {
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

Face FaceOf(YamlMapReader& r, const std::string& key, Face fallback) {
  if (!r.Has(key)) return fallback;
  const std::string text = r.RequiredString(key);
  const std::optional<Face> face = ParseFace(text);
  if (!face) r.Fail(r.Get(key), r.Field(key), "'" + text + "'", "expected one of +x, -x, +y, -y, top");
  return *face;
}

}  // namespace

InventoryObject ParseObject(YamlMapReader& o, size_t index, const fs::path& scene_dir) {
  InventoryObject result;
  ObjectSpec& object = result.object;
  char id[16];
  std::snprintf(id, sizeof(id), "OBJ%03zu", index + 1);
  object.id = o.String("id", id);
  object.asset = ResolveAsset(o, "asset", scene_dir);
  object.size_m = o.RequiredVec<3>("size_m");
  for (int i = 0; i < 3; ++i) {
    if (!(object.size_m[i] > 0.0))
      o.Fail(o.Get("size_m"), IndexedField(o.Field("size_m"), static_cast<size_t>(i)), YamlNumberText(object.size_m[i]),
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
    YamlMapReader c(o.file(), codes[i], IndexedField(o.Field("codes"), i));
    ObjectCode code;
    code.id = c.String("id", "");
    code.payload = InventoryPayloadOf(c);
    code.face = FaceOf(c, "face", Face::kPlusX);
    code.offset_m = c.Vec<2>("offset_m", Eigen::Vector2d::Zero());
    code.side_m = c.Positive("side_m", 0.2);
    code.qr = ParseQrSpec(c);
    CheckPayloadFits(c, code.payload, code.qr);
    if (!CodeFitsOnFace(object.size_m, code.face, code.offset_m, code.side_m, code.qr.modules())) {
      c.Fail(codes[i], c.Field("side_m"), YamlNumberText(code.side_m),
             std::string("the sheet (quiet zone included) does not fit on face ") + FaceName(code.face) +
                 " of the object at offset_m");
    }
    c.Finish();
    result.codes.push_back(code);
  }
  o.Finish();
  return result;
}

LayoutSpec ParseLayout(YamlMapReader& g, const fs::path& scene_dir) {
  LayoutSpec spec;
  spec.count = g.Int("count", 0);
  if (spec.count < 0) g.Fail(g.Get("count"), g.Field("count"), std::to_string(spec.count), "must not be negative");
  spec.codes = g.Int("codes", spec.count);
  if (spec.codes < 0) g.Fail(g.Get("codes"), g.Field("codes"), std::to_string(spec.codes), "must not be negative");
  const YAML::Node assets = g.Require("assets");
  if (!assets.IsSequence() || assets.size() == 0)
    g.Fail(assets, g.Field("assets"), YamlValueText(assets), "expected a list of asset names or paths");
  {
    // Resolve each entry through a one-key map so the messages name the entry.
    for (size_t i = 0; i < assets.size(); ++i) {
      YAML::Node wrapper(YAML::NodeType::Map);
      wrapper["asset"] = assets[i];
      YamlMapReader a(g.file(), wrapper, IndexedField(g.Field("assets"), i));
      try {
        spec.assets.push_back(ResolveAsset(a, "asset", scene_dir));
      } catch (const InputError& e) {
        std::string message = e.what();
        const std::string generic = YamlWhere(g.file(), wrapper.Mark());
        if (message.rfind(generic, 0) == 0)
          message = YamlWhere(g.file(), assets[i].Mark()) + message.substr(generic.size());
        throw InputError(message);
      }
    }
  }
  if (g.Has("region")) {
    YamlMapReader r = g.Map("region");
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
        r.Fail(r.Get("radius_m"), r.Field("radius_m") + "[0]", YamlNumberText(spec.region.radius_range_m[0]),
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
  spec.code_qr = ParseQrSpec(g);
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
    throw InputError(YamlWhere(g.file(), g.node().Mark()) + ": " + e.what());
  }
  return spec;
}

}  // namespace yardstick::scene_yaml
