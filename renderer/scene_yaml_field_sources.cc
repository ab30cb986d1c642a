// The drawn sources of a scene in words (Scene::drawn_sources): what a report prints as the
// world a result was measured in (docs/field-model.md). Settings are the scene file's, so five
// flights of one scene share one description.

#include <string>

#include "core/yaml_reader.h"
#include "renderer/scene_yaml_sections.h"

namespace yardstick::scene_yaml {
namespace {

std::string Num(double value) { return YamlNumberText(value); }
std::string Percent(double fraction) { return YamlNumberText(100.0 * fraction) + " %"; }

}  // namespace

FieldSource CalibrationSource(const CalibrationErrorSpec& spec) {
  return {"calibration", "drawn per flight, SD: focal " + Percent(spec.focal_rel_sd) + ", aspect " +
                             Percent(spec.aspect_rel_sd) + ", principal point " + Num(spec.principal_point_px_sd) +
                             " px, k1 " + Num(spec.k1_sd) + ", k2 " + Num(spec.k2_sd)};
}

FieldSource GivenCalibrationSource() { return {"calibration", "camera.yaml given (camera.calibrated)"}; }

std::vector<FieldSource> DrawnSources(const SurveySpec& survey, bool surveyed_positions_given,
                                      const CodeSheetSpec& code_sheets, bool bends_given,
                                      const TrajectorySpec& trajectory) {
  std::vector<FieldSource> sources;
  const bool ground_off = survey.ground_position_sd_m > 0.0 || survey.ground_height_sd_m > 0.0 ||
                          survey.ground_yaw_sd_deg > 0.0 || survey.ground_tilt_sd_deg > 0.0;
  if (ground_off || survey.print_scale_sd > 0.0) {
    sources.push_back(
        {"reference_code", "drawn per flight, SD: ground code position " + Num(1000.0 * survey.ground_position_sd_m) +
                               " mm, height " + Num(1000.0 * survey.ground_height_sd_m) + " mm, yaw " +
                               Num(survey.ground_yaw_sd_deg) + " deg, tilt " + Num(survey.ground_tilt_sd_deg) +
                               " deg; print scale " + Percent(survey.print_scale_sd)});
  }
  if (survey.inventory_position_sd_m > 0.0) {
    sources.push_back({"inventory_survey",
                       "tape-measured centres, SD " + Num(1000.0 * survey.inventory_position_sd_m) + " mm per axis"});
  } else if (surveyed_positions_given) {
    sources.push_back({"inventory_survey", "surveyed positions given (markers[].surveyed_position)"});
  }
  if (code_sheets.enabled()) {
    sources.push_back({"code_curl", "bend " + Num(code_sheets.bend_deg) + " deg, SD " + Num(code_sheets.bend_sd_deg) +
                                        " deg, per code"});
  } else if (bends_given) {
    sources.push_back({"code_curl", "bends given per code (markers[].bend_deg)"});
  }
  const JitterSpec& jitter = trajectory.jitter;
  if (jitter.vibration_deg > 0.0) {
    sources.push_back({"vibration", Num(jitter.vibration_deg) + " deg RMS near " + Num(jitter.vibration_hz) + " Hz"});
  } else if (!trajectory.vibration.empty()) {
    sources.push_back({"vibration", std::to_string(trajectory.vibration.size()) + " components given"});
  }
  if (jitter.hand_flown()) {
    sources.push_back({"hand_flown", "speed SD " + Percent(jitter.speed_noise) + ", altitude SD " +
                                         Num(jitter.altitude_noise_m) + " m"});
  }
  return sources;
}

}  // namespace yardstick::scene_yaml
