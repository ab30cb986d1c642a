#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "renderer/scene_yaml.h"

namespace yardstick {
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
  if (scene.rolling_shutter.enabled()) {  // absent for a global shutter: paper_yard's bytes stay
    out << YAML::Key << "readout_s" << YAML::Value << Shortest(scene.rolling_shutter.readout_s);
    out << YAML::Key << "readout_bands" << YAML::Value << scene.rolling_shutter.bands;
  }
  if (scene.calibrated_camera) {  // as drawn from calibration_error; absent without one
    const CameraModel& k = *scene.calibrated_camera;
    out << YAML::Key << "calibrated" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "fx" << YAML::Value << Shortest(k.fx) << YAML::Key << "fy" << YAML::Value << Shortest(k.fy);
    out << YAML::Key << "cx" << YAML::Value << Shortest(k.cx) << YAML::Key << "cy" << YAML::Value << Shortest(k.cy);
    out << YAML::Key << "distortion" << YAML::Value;
    EmitVector(out, k.distortion.data(), 5);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  const LightingSpec& l = scene.lighting;
  out << YAML::Key << "lighting" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "sun_direction" << YAML::Value;
  EmitVector(out, l.sun_direction_world.data(), 3);
  out << YAML::Key << "sun_intensity" << YAML::Value << Shortest(l.sun_intensity);
  out << YAML::Key << "ambient" << YAML::Value << Shortest(l.ambient);
  out << YAML::Key << "shadows" << YAML::Value << l.shadows;
  if (l.code_specular > 0.0) {  // absent for matte codes: paper_yard's bytes stay
    out << YAML::Key << "code_specular" << YAML::Value << Shortest(l.code_specular);
    out << YAML::Key << "code_roughness" << YAML::Value << Shortest(l.code_roughness);
  }
  out << YAML::EndMap;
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
  if (s.video_codec != "none") {  // absent for lossless frames: paper_yard's bytes stay
    out << YAML::Key << "video_codec" << YAML::Value << s.video_codec;
    out << YAML::Key << "video_bitrate_mbps" << YAML::Value << Shortest(s.video_bitrate_mbps);
    out << YAML::Key << "video_gop_frames" << YAML::Value << s.video_gop_frames;
    out << YAML::Key << "video_preset" << YAML::Value << s.video_preset;
  }
  out << YAML::Key << "defocus_sigma_px" << YAML::Value << Shortest(s.defocus_sigma_px);
  // The field sensor, only when on (paper_yard's bytes stay).
  if (s.raw_noise()) {
    out << YAML::Key << "raw_shot_noise" << YAML::Value << Shortest(s.raw_shot_noise);
    out << YAML::Key << "raw_read_noise" << YAML::Value << Shortest(s.raw_read_noise);
  }
  if (s.focus_distance_m > 0.0 || s.auto_exposure) {
    if (s.focus_distance_m > 0.0) out << YAML::Key << "focus_distance_m" << YAML::Value << Shortest(s.focus_distance_m);
    out << YAML::Key << "f_number" << YAML::Value << Shortest(s.f_number);
    out << YAML::Key << "pixel_pitch_um" << YAML::Value << Shortest(s.pixel_pitch_um);
  }
  if (s.auto_exposure) out << YAML::Key << "auto_exposure" << YAML::Value << true;
  out << YAML::EndMap;
  // Markers with full poses (inventory codes included), then the objects without codes.
  out << YAML::Key << "markers" << YAML::Value << YAML::BeginSeq;
  for (const MarkerSpec& m : scene.markers) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << m.id;
    out << YAML::Key << "kind" << YAML::Value << (m.kind == MarkerKind::kGround ? "ground" : "inventory");
    out << YAML::Key << "payload" << YAML::Value << YAML::DoubleQuoted << m.payload;
    out << YAML::Key << "side_m" << YAML::Value << Shortest(m.side_m);
    if (m.qr != QrSpec{}) {  // the paper's 3-H stays implicit, so paper runs keep their bytes
      out << YAML::Key << "version" << YAML::Value << m.qr.version;
      out << YAML::Key << "ec_level" << YAML::Value << QrEcLevelName(m.qr.ec_level);
    }
    if (m.surveyed_position) {  // as drawn from the survey; absent without one
      out << YAML::Key << "surveyed_position" << YAML::Value;
      EmitVector(out, m.surveyed_position->data(), 3);
    }
    out << YAML::Key << "T_world_marker" << YAML::Value;
    EmitMatrix(out, m.T_world_marker);
    if (m.bend_deg != 0.0) out << YAML::Key << "bend_deg" << YAML::Value << Shortest(m.bend_deg);  // as drawn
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
  out << YAML::EndSeq;
  if (!scene.vibration.empty()) {  // the drawn gimbal vibration; absent when off (paper_yard's bytes stay)
    out << YAML::Key << "vibration" << YAML::Value << YAML::BeginSeq;
    for (const VibrationComponent& v : scene.vibration) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "axis" << YAML::Value << v.axis;
      out << YAML::Key << "amplitude_rad" << YAML::Value << Shortest(v.amplitude_rad);
      out << YAML::Key << "frequency_hz" << YAML::Value << Shortest(v.frequency_hz);
      out << YAML::Key << "phase_rad" << YAML::Value << Shortest(v.phase_rad) << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace yardstick
