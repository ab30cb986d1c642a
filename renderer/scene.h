#pragma once

// The scene model: a scene file resolved into plain data (camera, markers, objects, lights,
// trajectory, sensor settings). Ground truth and tests use it without a GL context; the
// GL backends (renderer/gl, frame_renderer.h) only draw it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/pose.h"
#include "core/qr_symbol.h"
#include "core/world.h"  // FieldSource

namespace yardstick {

enum class MarkerKind { kGround, kInventory };

// A printed QR code (the paper's version 3-H unless `qr` says otherwise) with its 4-module white
// quiet zone.
struct MarkerSpec {
  std::string id;  // unique in the scene, e.g. "G0", "I017"
  MarkerKind kind = MarkerKind::kInventory;
  // An inventory code's centre as tape-measured under a survey error (docs/field-model.md §4);
  // unset without one. T_world_marker stays the truth.
  std::optional<Eigen::Vector3d> surveyed_position;
  std::string payload;                     // schema of docs/design/contract.md §3
  double side_m = 0.2;                     // the symbol without its quiet zone
  QrSpec qr;                               // version and EC level it is printed at
  Pose T_world_marker = Pose::Identity();  // marker frame of docs/design/contract.md §3
  int mask_id = 0;                         // >= 1, its value in the 16-bit instance masks
  // The sheet bent about its y axis through this angle (core/bent_sheet.h); 0 = flat.
  double bend_deg = 0.0;
};

// A mesh from scenes/assets placed in the world. The asset is scaled so that its axis-aligned
// bounding box is `size_m` (x, y, z), with its base centre at the object frame's origin.
struct ObjectSpec {
  std::string id;
  std::filesystem::path asset;  // resolved path of an OBJ / glTF / PLY file
  Eigen::Vector3d size_m = Eigen::Vector3d(0.6, 0.4, 0.4);
  Pose T_world_object = Pose::Identity();
  Eigen::Vector3d colour_rgb = Eigen::Vector3d(0.65, 0.5, 0.35);  // used when the asset has no texture
};

struct LightingSpec {
  Eigen::Vector3d sun_direction_world = Eigen::Vector3d(0.3, 0.2, -1.0).normalized();  // direction light travels
  double sun_intensity = 0.8;
  double ambient = 0.35;
  bool shadows = true;
  // Laminated code sheets (the marker shader's GGX sun highlight and sky reflection): the
  // laminate's reflectance at normal incidence (0 = matte paper, no specular at all) and its
  // GGX roughness alpha.
  double code_specular = 0.0;
  double code_roughness = 0.05;
};

struct GroundSpec {
  double half_extent_m = 30.0;       // the floor is a square of this half size around the origin
  std::string texture = "concrete";  // "concrete" | "asphalt" (procedural) or a file path
  double texture_tile_m = 2.0;
};

// Each effect is a scene parameter so a sweep can vary it; `enabled = false` (`--sensor off`)
// renders the ideal image. Lens distortion is not here: it belongs to the camera model.
struct SensorSpec {
  bool enabled = true;
  double exposure_s = 1.0 / 250.0;  // motion blur integrates the true motion over this window
  int motion_blur_subframes = 1;    // 1 = no blur
  double noise_sigma = 2.0;         // additive Gaussian, 8-bit levels
  double shot_noise = 0.0;          // signal-dependent noise scale
  double gain = 1.0;
  double exposure_jitter = 0.0;  // per-frame relative brightness change (SD)
  double vignetting = 0.0;       // relative darkening at the image corners
  int jpeg_quality = 0;          // 0 = lossless; else JPEG round trip at this quality
  // Video compression (docs/field-model.md §3): the frames go through an H.264 / H.265 encoder
  // in order and the estimator reads them decoded. "none" = lossless frames.
  std::string video_codec = "none";  // none | h264 | h265
  double video_bitrate_mbps = 20.0;  // the rate control's target
  int video_gop_frames = 30;         // keyframe interval
  std::string video_preset = "medium";
  bool video_compression() const { return enabled && video_codec != "none"; }
  double defocus_sigma_px = 0.0;
  // The field sensor (docs/field-model.md sections 6 and 7); each off at its default.
  // Shot and read noise in linear raw space (Brooks et al. 2019): a raw value x in [0, 1] of
  // full scale gets variance raw_read_noise + raw_shot_noise * x (their lambda_read, lambda_shot).
  double raw_shot_noise = 0.0;
  double raw_read_noise = 0.0;
  // Thin-lens defocus from the depth render: focus_distance_m = 0 is off; focal length (mm)
  // = fx * pixel_pitch_um / 1000.
  double focus_distance_m = 0.0;
  double f_number = 2.8;
  double pixel_pitch_um = 4.3;
  // exposure_s from the scene's light (sun_intensity + ambient) within [1/2000, 1/60] s.
  bool auto_exposure = false;
  bool raw_noise() const { return raw_shot_noise > 0.0 || raw_read_noise > 0.0; }
};

// A rolling shutter (`camera.readout_s`, `camera.readout_bands`; docs/field-model.md §2): row r
// (0 = top) of an H-row image is exposed around t_frame + (r / (H - 1) - 0.5) readout_s, so the
// centre row sees the frame time (groundtruth.txt's pose). readout_s = 0 is a global shutter.
struct RollingShutterSpec {
  double readout_s = 0.0;  // first row's exposure to the last row's, in [0, 1 / fps]
  int bands = 0;           // row bands, each drawn at its own pose; 0 = each row within 0.1 ms
  bool enabled() const { return readout_s > 0.0; }
  // Seconds from the frame time to row `row`'s exposure centre (fractional rows allowed).
  double RowOffsetS(double row, int height) const { return height > 1 ? (row / (height - 1) - 0.5) * readout_s : 0.0; }
};

// One sinusoid of the camera's vibration (gimbal jitter): a rotation of amplitude_rad about
// the camera's own axis `axis` (0 x, 1 y, 2 z), evaluated at query time on top of the keyframes.
struct VibrationComponent {
  int axis = 0;
  double amplitude_rad = 0.0;
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
};

// T_world_camera over time. Keyframes are interpolated (positions by Catmull-Rom, rotations
// by slerp), so motion blur sub-frames and timestamps can be queried at any time.
struct TrajectoryKeyframe {
  double time_s = 0.0;
  Pose T_world_camera = Pose::Identity();
};

struct Scene {
  std::string name;
  std::filesystem::path source_file;
  // `render --seed`: seeds the sensor model, and the layout and flight jitter unless the scene
  // file fixes `layout_seed` itself (then layout_seed_fixed is true).
  uint64_t seed = 0;
  uint64_t layout_seed = 0;
  bool layout_seed_fixed = false;
  CameraModel camera;
  RollingShutterSpec rolling_shutter;
  double fps = 30.0;
  // The camera as the user calibrated it (docs/field-model.md §1): camera.yaml, what the
  // estimator is told; `camera` is the true one that films (camera_true.yaml). Unset: the same.
  std::optional<CameraModel> calibrated_camera;
  const CameraModel& calibrated() const { return calibrated_camera ? *calibrated_camera : camera; }
  int frame_count = 0;  // frames in the full flight
  std::vector<MarkerSpec> markers;
  std::vector<ObjectSpec> objects;
  LightingSpec lighting;
  GroundSpec ground;
  SensorSpec sensor;
  std::vector<TrajectoryKeyframe> trajectory;
  std::vector<VibrationComponent> vibration;  // empty: no vibration
  // The sources drawn once when the scene was loaded (calibration, survey, curl, flight), with
  // the settings they were drawn from; FieldSources (renderer/field_sources.h) adds the rest.
  std::vector<FieldSource> drawn_sources;
};

}  // namespace yardstick
