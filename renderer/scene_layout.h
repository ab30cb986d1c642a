#pragma once

// Where inventory objects stand and where their codes sit: codes on a chosen face of an
// object (the face of its bounding box), and the seeded generation of a yard of objects
// (count, region, size and height ranges, yaw range). Pure functions; no GL.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "renderer/scene.h"

namespace yardstick {

// A face of an object's bounding box in the object frame (base centre at the origin, z up).
enum class Face { kPlusX, kMinusX, kPlusY, kMinusY, kTop };
std::optional<Face> ParseFace(const std::string& text);  // "+x" "-x" "+y" "-y" "top"
const char* FaceName(Face face);

// Width and height of a face (for side faces: horizontal extent and the object's height; for
// the top: object x and y extent). Face coordinates (u right, v up) have their origin at the
// face centre; seen from outside, u runs to the right and v up (for the top face, v along +y
// of the object, u along +x).
Eigen::Vector2d FaceExtent(const Eigen::Vector3d& size_m, Face face);

// T_object_marker of a code lying on `face` with its centre at `offset_m` (u, v) from the face
// centre: marker z is the face's outward normal, marker y is face v (up on side faces).
Pose FaceMarkerPose(const Eigen::Vector3d& size_m, Face face, const Eigen::Vector2d& offset_m);

// Side of the printed sheet of a `modules`-module symbol: the symbol and its quiet zone (4
// modules each side).
double SheetSide(double symbol_side_m, int modules = kQrModules);

// True when the sheet of a code (quiet zone included) lies inside the face.
bool CodeFitsOnFace(const Eigen::Vector3d& size_m, Face face, const Eigen::Vector2d& offset_m, double side_m,
                    int modules = kQrModules);

// One inventory code on an object, as the scene file gives it.
struct ObjectCode {
  std::string id;       // empty: assigned I001, I002, ... in scene order
  std::string payload;  // full payload "YS1:I:<item>"
  Face face = Face::kPlusX;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  double side_m = 0.2;
  QrSpec qr;
};

struct InventoryObject {
  ObjectSpec object;
  std::vector<ObjectCode> codes;
};

enum class RegionShape { kRect, kAnnulus };

struct RegionSpec {
  RegionShape shape = RegionShape::kRect;
  Eigen::Vector2d x_range = Eigen::Vector2d(-5, 5), y_range = Eigen::Vector2d(-5, 5);  // kRect
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();                                    // kAnnulus
  Eigen::Vector2d radius_range_m = Eigen::Vector2d(2, 4);
  Eigen::Vector2d azimuth_range_deg = Eigen::Vector2d(0, 360);
};

// A generated yard: `count` objects drawn in `region` without overlapping (footprints kept
// `min_gap_m` apart and clear of the ground codes), `codes` inventory codes spread over them
// (object k gets floor or ceil of codes/count), each code on `face` at a free cell of a grid
// on that face. Object yaw is drawn from yaw_range_deg; with face_towards, relative to the
// yaw that turns `face` towards that point.
struct LayoutSpec {
  int count = 0;
  int codes = -1;                             // -1: one per object
  std::vector<std::filesystem::path> assets;  // drawn uniformly per object
  RegionSpec region;
  double min_gap_m = 0.15;
  Eigen::Vector2d width_range_m = Eigen::Vector2d(0.5, 0.8);   // object x extent
  Eigen::Vector2d depth_range_m = Eigen::Vector2d(0.4, 0.6);   // object y extent
  Eigen::Vector2d height_range_m = Eigen::Vector2d(0.4, 1.2);  // object z extent
  // Heights grow with distance from the region's centre (annulus) when tiered: taller objects
  // stand behind lower ones, so a camera inside the ring sees every face.
  bool tiered = false;
  Eigen::Vector2d yaw_range_deg = Eigen::Vector2d(0, 360);
  std::optional<Eigen::Vector2d> face_towards;
  Face face = Face::kPlusX;
  double code_side_m = 0.2;
  QrSpec code_qr;            // "version", "ec_level"
  double code_gap_m = 0.04;  // between neighbouring sheets on a face
  std::string item_prefix = "ITEM-";
  int first_item_number = 1;
  int max_attempts = 20000;

  // Throws InputError naming the first bad field as `inventory.<field>`.
  void Check() const;
};

// Whole layouts tried after the first fails, before the scene is called too crowded.
inline constexpr int kLayoutRestarts = 32;

// The seed of layout pass `restart`: the layout seed itself for pass 0, then derived ones.
uint64_t LayoutRestartSeed(uint64_t layout_seed, int restart);

// Draws the yard from MakeItemRng(LayoutRestartSeed(layout_seed, r), "layout", k): pass r = 0
// first, and when an object finds no free place in its tries, the whole yard again from pass
// r + 1 (up to kLayoutRestarts). `occupied` objects (placed explicitly) and `keep_clear`
// markers (ground codes) are avoided. Throws InputError ("too crowded for its region") when
// no pass places every object.
std::vector<InventoryObject> GenerateLayout(const LayoutSpec& spec, uint64_t layout_seed,
                                            const std::vector<InventoryObject>& occupied,
                                            const std::vector<MarkerSpec>& keep_clear);

// The inventory markers of placed objects: T_world_marker = T_world_object * FaceMarkerPose.
MarkerSpec InventoryMarker(const InventoryObject& object, const ObjectCode& code);

}  // namespace yardstick
