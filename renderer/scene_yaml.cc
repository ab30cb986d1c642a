#include "renderer/scene_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"
#include "renderer/scene_layout.h"
#include "renderer/scene_yaml_sections.h"
#include "renderer/trajectory.h"

namespace fs = std::filesystem;

namespace yardstick {

using scene_yaml::CodeSheetSpec;
using scene_yaml::ParseCamera;
using scene_yaml::ParseExplicitMarker;
using scene_yaml::ParseGround;
using scene_yaml::ParseGroundCode;
using scene_yaml::ParseLayout;
using scene_yaml::ParseLighting;
using scene_yaml::ParseObject;
using scene_yaml::ParseSensor;
using scene_yaml::ParseTrajectory;

fs::path BuiltInScenesDir() { return DataDir() / "scenes"; }

Scene ParseSceneYaml(const std::string& text, const fs::path& source, std::optional<uint64_t> seed) {
  const YAML::Node root = LoadYamlText(text, source);
  if (!root.IsDefined() || root.IsNull()) throw InputError(source.string() + ": the scene file is empty");
  YamlMapReader top(source, root, "", "scene");
  const fs::path scene_dir = source.has_parent_path() ? source.parent_path() : fs::path(".");

  Scene scene;
  scene.source_file = source;
  scene.name = top.String("name", source.stem().string());
  scene.seed = seed ? *seed : top.U64("seed", 0);
  if (seed) top.Get("seed");
  scene.layout_seed_fixed = top.Has("layout_seed");
  scene.layout_seed = scene.layout_seed_fixed ? top.U64("layout_seed", 0) : scene.seed;

  if (top.Has("camera")) {
    YamlMapReader c = top.Map("camera");
    ParseCamera(c, &scene);
  }
  try {
    scene.camera.Check();
  } catch (const InputError& e) {
    throw InputError(YamlWhere(source, top.Get("camera").Mark()) + ": " + e.what());
  }
  if (top.Has("lighting")) {
    YamlMapReader l = top.Map("lighting");
    ParseLighting(l, &scene.lighting);
  }
  if (top.Has("ground")) {
    YamlMapReader g = top.Map("ground");
    ParseGround(g, &scene.ground);
  }
  if (top.Has("sensor")) {
    YamlMapReader s = top.Map("sensor");
    ParseSensor(s, &scene.sensor);
  }
  CodeSheetSpec code_sheets;
  if (top.Has("code_sheets")) {
    YamlMapReader c = top.Map("code_sheets");
    code_sheets = scene_yaml::ParseCodeSheets(c);
  }

  std::vector<YAML::Node> marker_nodes;  // for duplicate messages, parallel to scene.markers
  const std::vector<YAML::Node> ground_codes = top.List("ground_codes");
  for (size_t i = 0; i < ground_codes.size(); ++i) {
    YamlMapReader g(source, ground_codes[i], IndexedField("ground_codes", i));
    scene.markers.push_back(ParseGroundCode(g, i));
    marker_nodes.push_back(ground_codes[i]);
  }
  const std::vector<YAML::Node> markers = top.List("markers");
  for (size_t i = 0; i < markers.size(); ++i) {
    YamlMapReader m(source, markers[i], IndexedField("markers", i));
    scene.markers.push_back(ParseExplicitMarker(m, i));
    marker_nodes.push_back(markers[i]);
  }

  std::vector<InventoryObject> objects;
  std::vector<YAML::Node> object_nodes;
  const std::vector<YAML::Node> object_list = top.List("objects");
  for (size_t i = 0; i < object_list.size(); ++i) {
    YamlMapReader o(source, object_list[i], IndexedField("objects", i));
    objects.push_back(ParseObject(o, i, scene_dir));
    for (size_t c = 0; c < objects.back().codes.size(); ++c) object_nodes.push_back(o.Get("codes")[c]);
  }
  if (top.Has("inventory")) {
    YamlMapReader g = top.Map("inventory");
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
      throw InputError(YamlWhere(source, inventory_node.Mark()) + ": " + e.what());
    }
    for (const InventoryObject& object : generated) {
      for (const ObjectCode& code : object.codes) scene_yaml::CheckPayloadFits(g, code.payload, code.qr);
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
  bool bends_given = false;
  std::map<std::string, size_t> ids, payloads;
  std::set<std::string> object_ids;
  for (size_t i = 0; i < scene.markers.size(); ++i) {
    MarkerSpec& m = scene.markers[i];
    m.mask_id = static_cast<int>(i) + 1;
    // A code given its own bend (markers[].bend_deg, as a resolved scene writes it) keeps it.
    const bool listed = i >= ground_codes.size() && i < ground_codes.size() + markers.size();
    const bool own_bend = listed && markers[i - ground_codes.size()]["bend_deg"].IsDefined();
    bends_given = bends_given || (own_bend && m.bend_deg > 0.0);
    if (code_sheets.enabled() && !own_bend) m.bend_deg = scene_yaml::DrawCodeBendDeg(code_sheets, scene.seed, i);
    if (!ids.emplace(m.id, i).second) top.Fail(marker_nodes[i], "id", "'" + m.id + "'", "marker ids must be unique");
    if (!payloads.emplace(m.payload, i).second)
      top.Fail(marker_nodes[i], "payload", "'" + m.payload + "'", "two markers carry the same payload");
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!object_ids.insert(scene.objects[i].id).second) {
      top.Fail(i < object_list.size() ? object_list[i] : root, IndexedField("objects", i) + ".id",
               "'" + scene.objects[i].id + "'", "object ids must be unique");
    }
  }
  // After the layout (which keeps clear of the codes' surveyed places); `markers` stay as given.
  SurveySpec survey;
  if (top.Has("survey")) {
    YamlMapReader s = top.Map("survey");
    survey = scene_yaml::ParseSurvey(s);
  }
  ApplySurvey(survey, scene.seed, scene.markers, ground_codes.size(), ground_codes.size() + markers.size());
  if (scene.markers.size() > 65535)
    throw InputError(source.string() + ": more than 65535 markers do not fit 16-bit masks");

  YamlMapReader t = top.Map("trajectory");
  const TrajectorySpec trajectory = ParseTrajectory(t);
  try {
    scene.trajectory = BuildTrajectoryKeyframes(trajectory, scene.layout_seed);
    scene.vibration = DrawVibration(trajectory, scene.layout_seed);
  } catch (const InputError& e) {
    throw InputError(YamlWhere(source, t.node().Mark()) + ": " + e.what());
  }
  const double duration = scene.trajectory.back().time_s - scene.trajectory.front().time_s;
  const bool surveyed_positions_given =
      std::any_of(scene.markers.begin(), scene.markers.end(), [](const MarkerSpec& m) { return m.surveyed_position; });
  for (FieldSource& source :
       scene_yaml::DrawnSources(survey, surveyed_positions_given, code_sheets, bends_given, trajectory))
    scene.drawn_sources.push_back(std::move(source));

  if (top.Has("frames")) {
    scene.frame_count = top.Int("frames", 0);
    if (scene.frame_count < 1)
      top.Fail(top.Get("frames"), "frames", std::to_string(scene.frame_count), "must be at least 1");
    if (scene.frame_count > kMaxSceneFrames) {
      top.Fail(top.Get("frames"), "frames", std::to_string(scene.frame_count),
               "must be at most " + std::to_string(kMaxSceneFrames));
    }
  } else {
    const double frames = std::floor(duration * scene.fps + 1e-9);
    if (!(frames <= kMaxSceneFrames)) {
      top.Fail(top.Get("trajectory"), "trajectory", YamlNumberText(duration) + " s",
               "at fps = " + YamlNumberText(scene.fps) + " gives " + YamlNumberText(frames) +
                   " frames, more than the " + std::to_string(kMaxSceneFrames) +
                   " a scene may have; shorten the flight or give frames");
    }
    scene.frame_count = std::max(1, static_cast<int>(frames));
  }
  top.Finish();
  return scene;
}

Scene LoadSceneFile(const fs::path& path, std::optional<uint64_t> seed) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError("scene file '" + path.string() + "' is a folder; give a scene file (YAML) inside it");
  // A regular file under the YAML cap: never /dev/zero, a FIFO or a 17 GB read.
  return ParseSceneYaml(ReadInputFile(path, InputKind::kYaml), path, seed);
}

}  // namespace yardstick
