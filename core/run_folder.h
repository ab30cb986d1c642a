#pragma once

// The run folder of docs/reference/run-folder.md (docs/design/contract.md §4) in one place: where each file
// lies, the plain records of markers.json and frames.jsonl with their JSON both ways, and a
// reader. The renderer's RunFolderWriter writes through these functions, so the writer and every
// reader share the keys. camera.yaml is core/camera.h's format, groundtruth.txt core/pose.h's
// TUM lines.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/json_io.h"
#include "core/pose.h"
#include "core/qr_symbol.h"
#include "core/world.h"

namespace yardstick {

enum class FrameFormat { kPng, kJpg };

// "000042.png": the name of frame `index`'s file under frames/, masks/ and depth/.
std::string IndexedFileName(int index, const char* extension);

// Where each file of a run folder lies. A generated split (docs/design/generator.md) shares the
// masks/NNNNNN.png layout, so the oracle segmenter reads both through mask().
class RunFolderPaths {
 public:
  explicit RunFolderPaths(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path frames_dir() const { return root_ / "frames"; }
  std::filesystem::path masks_dir() const { return root_ / "masks"; }
  std::filesystem::path depth_dir() const { return root_ / "depth"; }
  std::filesystem::path frame_image(int index, FrameFormat format) const;  // frames/NNNNNN.{png,jpg}
  std::filesystem::path mask(int index) const;                             // masks/NNNNNN.png, 16-bit ids
  std::filesystem::path depth(int index) const;                            // depth/NNNNNN.exr
  std::filesystem::path video() const { return root_ / "video.mp4"; }
  std::filesystem::path camera_yaml() const { return root_ / "camera.yaml"; }  // as calibrated
  std::filesystem::path camera_true_yaml() const { return root_ / "camera_true.yaml"; }
  std::filesystem::path groundtruth_txt() const { return root_ / "groundtruth.txt"; }
  std::filesystem::path frames_jsonl() const { return root_ / "frames.jsonl"; }
  std::filesystem::path markers_json() const { return root_ / "markers.json"; }
  std::filesystem::path scene_yaml() const { return root_ / "scene.yaml"; }
  std::filesystem::path manifest_json() const { return root_ / "manifest.json"; }

 private:
  std::filesystem::path root_;
};

// One entry of markers.json's "markers": a printed code as the renderer placed it.
struct MarkerRecord {
  std::string id;
  bool ground = false;  // kind: "ground" or "inventory"
  std::string payload;
  double side_m = 0.0;  // "side": the symbol without its quiet zone
  // Its own "qr" object where it is not printed as the file's "qr" (version 3-H).
  QrSpec qr;
  int mask_id = 0;                                // its value in masks/NNNNNN.png
  Pose T_world_marker = Pose::Identity();         // its origin is the symbol centre
  std::array<Eigen::Vector3d, 4> quad_world;      // "quad": symbol corners TL, TR, BR, BL (metres)
  std::array<Eigen::Vector3d, 4> datazone_world;  // "datazone": TL, TR, BL finder and alignment centres
  // "surveyed_position": an inventory code's tape-measured centre, in runs with a survey error
  // (docs/field-model.md §4); T_world_marker stays the truth.
  std::optional<Eigen::Vector3d> surveyed_position;
};

// One marker of a frames.jsonl line: the projection of a MarkerRecord by that frame's pose.
struct FrameMarkerRecord {
  std::string id;
  int mask_id = 0;
  bool ground = false;
  std::array<Eigen::Vector2d, 4> quad;      // distorted pixels, OpenCV convention
  std::array<Eigen::Vector2d, 4> datazone;  // distorted pixels
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  bool in_image = false;
  double side_px = 0.0;
  double distance_m = 0.0;
  double viewing_angle_deg = 0.0;
  // Present when the frame was rendered with a mask (always, from `render`); the file writes a
  // missing visible_fraction as null and leaves visible_pixels out.
  std::optional<int> visible_pixels;
  std::optional<double> visible_fraction;
};

// Line i+1 of frames.jsonl.
struct FrameRecord {
  int frame = 0;
  double timestamp_s = 0.0;
  std::vector<FrameMarkerRecord> markers;
};

// markers.json as a whole: the QR constants, a note on units and every marker.
Json MarkersFileJson(const std::vector<MarkerRecord>& markers);
// Throws InputError naming `file`, the marker, the field and the value.
std::vector<MarkerRecord> MarkersFromJson(const Json& root, const std::string& file);

Json FrameRecordJson(const FrameRecord& record);
// `where` names the file and line ("'run/frames.jsonl' line 7") in messages.
FrameRecord FrameRecordFromJson(const Json& line, const std::string& where);

// Reads a run folder's files, each when asked. A missing or malformed file throws InputError
// naming the file, the line or field, and the value.
class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path root) : paths_(std::move(root)) {}

  const RunFolderPaths& paths() const { return paths_; }
  const std::filesystem::path& root() const { return paths_.root(); }

  // camera.yaml: the camera as the user calibrated it, what the estimator reads.
  CameraModel ReadCamera() const;
  // camera_true.yaml, the camera that filmed (what ground truth projects with); camera.yaml in
  // run folders without one (made before calibration errors existed: the two were the same).
  CameraModel ReadCameraTrue() const;
  std::vector<MarkerRecord> ReadMarkers() const;
  std::vector<FrameRecord> ReadFrameRecords() const;  // in file order; blank lines skipped
  // Throws when it holds fewer poses than frames/ holds frames (naming both counts).
  std::vector<TumPose> ReadTruthTrajectory() const;
  // Empty when there is no groundtruth.txt (a folder of real video); a malformed or short one
  // still throws.
  std::vector<TumPose> ReadTruthTrajectoryIfAny() const;
  // The frames under frames/, in order: they must be named 000000..N-1 without a gap (a missing
  // frame would renumber the later ones), one image file each; InputError naming the first
  // missing or stray file. Empty when there is no frames/ folder.
  std::vector<std::filesystem::path> FrameImages() const;
  // manifest.json's "fps" when it holds one, else 30. (`render` writes none, so readers of the
  // frames have always timed them at 30 fps; the true rate is in scene.yaml and groundtruth.txt.)
  double ReadFrameRate() const;
  // manifest.json's "world" (core/world.h); unset without a manifest or a world in it (real
  // video, older runs). A malformed world throws.
  std::optional<World> ReadWorld() const;
  // The image of frame `index`: frames/NNNNNN.png when it exists, else frames/NNNNNN.jpg.
  std::filesystem::path FrameImage(int index) const;

 private:
  RunFolderPaths paths_;
};

}  // namespace yardstick
