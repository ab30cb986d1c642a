#include <string>

#include "core/error.h"
#include "renderer/scene_yaml_sections.h"
#include "renderer/setup_bias.h"

namespace yardstick::scene_yaml {

void ParseCalibration(YamlMapReader& c, Scene* scene) {
  const bool has_error = c.Has("calibration_error");
  const bool has_explicit = c.Has("calibrated");
  if (has_error && has_explicit) {
    c.Fail(c.Get("calibrated"), c.Field("calibrated"), "",
           "give either calibration_error (drawn) or calibrated (explicit), not both");
  }
  const CameraModel& truth = scene->camera;
  CameraModel calibrated = truth;
  YAML::Node at;
  std::string field;
  if (has_error) {
    YamlMapReader e = c.Map("calibration_error");
    CalibrationErrorSpec spec;
    spec.focal_rel_sd = e.NonNegative("focal_rel_sd", spec.focal_rel_sd);
    spec.aspect_rel_sd = e.NonNegative("aspect_rel_sd", spec.aspect_rel_sd);
    spec.principal_point_px_sd = e.NonNegative("principal_point_px_sd", spec.principal_point_px_sd);
    spec.k1_sd = e.NonNegative("k1_sd", spec.k1_sd);
    spec.k2_sd = e.NonNegative("k2_sd", spec.k2_sd);
    e.Finish();
    if (!spec.enabled()) return;  // all zero: the user's camera is the true one
    calibrated = CalibratedCamera(truth, DrawCalibrationError(spec, scene->seed));
    scene->drawn_sources.push_back(CalibrationSource(spec));
    at = e.node();
    field = c.Field("calibration_error");
  } else if (has_explicit) {
    YamlMapReader k = c.Map("calibrated");
    for (const char* key : {"fx", "fy", "cx", "cy"}) k.Require(key);
    calibrated.fx = k.Positive("fx", truth.fx);
    calibrated.fy = k.Positive("fy", truth.fy);
    calibrated.cx = k.RequiredDouble("cx");
    calibrated.cy = k.RequiredDouble("cy");
    calibrated.distortion = {0, 0, 0, 0, 0};
    if (k.Has("distortion")) {
      const YAML::Node d = k.Get("distortion");
      if (!d.IsSequence() || (d.size() != 4 && d.size() != 5))
        k.Fail(d, k.Field("distortion"), YamlValueText(d), "expected [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
      for (size_t i = 0; i < d.size(); ++i)
        calibrated.distortion[i] = k.Number(d[i], IndexedField(k.Field("distortion"), i));
    }
    k.Finish();
    scene->drawn_sources.push_back(GivenCalibrationSource());
    at = k.node();
    field = c.Field("calibrated");
  } else {
    return;
  }
  try {
    calibrated.Check();
  } catch (const InputError& e) {
    c.Fail(at, field, "", std::string("the calibrated camera is impossible: ") + e.what());
  }
  scene->calibrated_camera = calibrated;
}

SurveySpec ParseSurvey(YamlMapReader& s) {
  SurveySpec spec;
  spec.ground_position_sd_m = s.NonNegative("ground_position_sd_m", spec.ground_position_sd_m);
  spec.ground_height_sd_m = s.NonNegative("ground_height_sd_m", spec.ground_height_sd_m);
  spec.ground_yaw_sd_deg = s.NonNegative("ground_yaw_sd_deg", spec.ground_yaw_sd_deg);
  spec.ground_tilt_sd_deg = s.NonNegative("ground_tilt_sd_deg", spec.ground_tilt_sd_deg);
  spec.print_scale_sd = s.NonNegative("print_scale_sd", spec.print_scale_sd);
  if (spec.print_scale_sd > 0.2) {
    s.Fail(s.Get("print_scale_sd"), s.Field("print_scale_sd"), YamlNumberText(spec.print_scale_sd),
           "must lie in [0, 0.2] (a relative size error; 0.01 is 1%)");
  }
  spec.inventory_position_sd_m = s.NonNegative("inventory_position_sd_m", spec.inventory_position_sd_m);
  s.Finish();
  return spec;
}

}  // namespace yardstick::scene_yaml
