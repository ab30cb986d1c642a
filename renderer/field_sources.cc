#include "renderer/field_sources.h"

#include <algorithm>
#include <array>
#include <string>

#include "core/yaml_reader.h"

namespace yardstick {
namespace {

std::string Num(double value) { return YamlNumberText(value); }

// The sources a scene's image settings turn on (the rest were drawn at load: Scene::drawn_sources).
std::vector<FieldSource> ImageSources(const Scene& scene) {
  std::vector<FieldSource> sources;
  const SensorSpec& sensor = scene.sensor;
  if (scene.rolling_shutter.enabled())
    sources.push_back({"rolling_shutter", "readout " + Num(1000.0 * scene.rolling_shutter.readout_s) + " ms"});
  if (sensor.video_compression()) {
    sources.push_back({"compression", sensor.video_codec + " at " + Num(sensor.video_bitrate_mbps) +
                                          " Mbit/s, keyframe every " + std::to_string(sensor.video_gop_frames) +
                                          " frames, preset " + sensor.video_preset});
  }
  if (scene.lighting.code_specular > 0.0) {
    sources.push_back({"glare", "laminate reflectance " + Num(scene.lighting.code_specular) + ", roughness " +
                                    Num(scene.lighting.code_roughness)});
  }
  if (sensor.enabled && sensor.auto_exposure)
    sources.push_back({"auto_exposure", "exposure from the light, within 1/2000 to 1/60 s"});
  if (sensor.enabled && sensor.focus_distance_m > 0.0) {
    sources.push_back({"defocus", "thin lens f/" + Num(sensor.f_number) + " focused at " +
                                      Num(sensor.focus_distance_m) + " m, pixel pitch " + Num(sensor.pixel_pitch_um) +
                                      " um"});
  } else if (sensor.enabled && sensor.defocus_sigma_px > 0.0) {
    sources.push_back({"defocus", "Gaussian blur, sigma " + Num(sensor.defocus_sigma_px) + " px"});
  }
  if (sensor.enabled && sensor.raw_noise()) {
    sources.push_back({"sensor_noise", "raw shot " + Num(sensor.raw_shot_noise) + ", read " +
                                           Num(sensor.raw_read_noise) + " (Brooks et al. 2019)"});
  }
  return sources;
}

}  // namespace

std::vector<FieldSource> FieldSources(const Scene& scene) {
  static constexpr std::array<const char*, 12> kOrder = {
      "calibration", "rolling_shutter", "compression", "reference_code", "inventory_survey", "code_curl",
      "glare",       "auto_exposure",   "defocus",     "vibration",      "hand_flown",       "sensor_noise"};
  std::vector<FieldSource> sources = scene.drawn_sources;
  for (FieldSource& source : ImageSources(scene)) sources.push_back(std::move(source));
  const auto rank = [](const FieldSource& s) {
    return std::find(kOrder.begin(), kOrder.end(), s.name) - kOrder.begin();
  };
  std::stable_sort(sources.begin(), sources.end(),
                   [&](const FieldSource& a, const FieldSource& b) { return rank(a) < rank(b); });
  return sources;
}

World MakeWorld(const Scene& scene, int frames) {
  return {.scene = scene.name,
          .scene_file = scene.source_file.string(),
          .seed = scene.seed,
          .frames = frames,
          .sensor = scene.sensor.enabled,
          .field_sources = FieldSources(scene)};
}

}  // namespace yardstick
