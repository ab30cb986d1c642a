#pragma once

// The sections of a scene file, each parsed by its own function (scene_yaml_*.cc); the top
// level (scene_yaml.cc) calls them in order. Internal to renderer/.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/yaml_reader.h"
#include "renderer/scene.h"
#include "renderer/scene_layout.h"
#include "renderer/setup_bias.h"
#include "renderer/trajectory.h"

namespace yardstick::scene_yaml {

// `camera`: size, fps (into scene->fps), intrinsics by hfov_deg or fx/fy, distortion.
void ParseCamera(YamlMapReader& c, Scene* scene);
void ParseLighting(YamlMapReader& l, LightingSpec* lighting);
void ParseGround(YamlMapReader& g, GroundSpec* ground);
void ParseSensor(YamlMapReader& s, SensorSpec* sensor);

// `code_sheets`: each code's bend (MarkerSpec::bend_deg) is |bend_deg + bend_sd_deg N(0, 1)|,
// at most kMaxBendDeg, drawn per code from MakeItemRng(render seed, "code_bend", marker index).
inline constexpr double kMaxBendDeg = 90.0;
struct CodeSheetSpec {
  double bend_deg = 0.0;
  double bend_sd_deg = 0.0;
  bool enabled() const { return bend_deg > 0.0 || bend_sd_deg > 0.0; }
};
CodeSheetSpec ParseCodeSheets(YamlMapReader& c);
double DrawCodeBendDeg(const CodeSheetSpec& sheets, uint64_t seed, size_t marker_index);

// A code's `version` (1-40) and `ec_level` (L, M, Q or H) under `r`, `fallback`'s where absent.
QrSpec ParseQrSpec(YamlMapReader& r, const QrSpec& fallback = {});
// Fails at `r`'s `version` (or the map itself) when `payload` does not fit `spec`, naming both.
void CheckPayloadFits(YamlMapReader& r, const std::string& payload, const QrSpec& spec);

// `ground_codes[index]`: the payload and the pose from each other.
MarkerSpec ParseGroundCode(YamlMapReader& g, size_t index);
// `markers[index]`: a marker given in full (kind, payload, T_world_marker).
MarkerSpec ParseExplicitMarker(YamlMapReader& m, size_t index);

// `objects[index]` with its codes; assets resolve against `scene_dir` (BuiltInScenesDir()).
InventoryObject ParseObject(YamlMapReader& o, size_t index, const std::filesystem::path& scene_dir);
// `inventory`: the generated layout's parameters.
LayoutSpec ParseLayout(YamlMapReader& g, const std::filesystem::path& scene_dir);

// `trajectory`: any of the five types, checked (spec.Check()).
TrajectorySpec ParseTrajectory(YamlMapReader& t);

// `camera.calibration_error` (drawn from the render seed) or `camera.calibrated` (explicit, as a
// resolved scene writes it) into scene->calibrated_camera; call after the true camera is parsed.
void ParseCalibration(YamlMapReader& c, Scene* scene);
// `survey`: the placement, print and tape-measure errors (renderer/setup_bias.h).
SurveySpec ParseSurvey(YamlMapReader& s);

// Scene::drawn_sources in words (scene_yaml_field_sources.cc): the calibration's, and the rest's
// once the whole file is parsed; "given" where a resolved scene lists the drawn values instead.
FieldSource CalibrationSource(const CalibrationErrorSpec& spec);
FieldSource GivenCalibrationSource();
std::vector<FieldSource> DrawnSources(const SurveySpec& survey, bool surveyed_positions_given,
                                      const CodeSheetSpec& code_sheets, bool bends_given,
                                      const TrajectorySpec& trajectory);

}  // namespace yardstick::scene_yaml
