#include "renderer/scene_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/payload.h"
#include "core/qr_symbol.h"
#include "core/rng.h"

namespace yardstick {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxSheetCellsPerFace = 1e6;  // code sheets one face of an object may hold

struct FaceFrame {
  Eigen::Vector3d centre;  // in the object frame
  Eigen::Vector3d u, v, normal;
};

FaceFrame FrameOf(const Eigen::Vector3d& s, Face face) {
  switch (face) {
    case Face::kPlusX:
      return {{s.x() / 2, 0, s.z() / 2}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
    case Face::kMinusX:
      return {
          {-s.x() / 2, 0, s.z() / 2}, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()};
    case Face::kPlusY:
      return {{0, s.y() / 2, s.z() / 2}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
    case Face::kMinusY:
      return {
          {0, -s.y() / 2, s.z() / 2}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY()};
    case Face::kTop:
      return {{0, 0, s.z()}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  }
  return {};
}

double FaceNormalAzimuth(Face face) {
  switch (face) {
    case Face::kPlusX:
      return 0.0;
    case Face::kMinusX:
      return std::numbers::pi;
    case Face::kPlusY:
      return std::numbers::pi / 2;
    case Face::kMinusY:
      return -std::numbers::pi / 2;
    case Face::kTop:
      return 0.0;
  }
  return 0.0;
}

[[noreturn]] void Bad(const std::string& field, double value, const std::string& why) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.15g", value);
  if (std::strtod(text, nullptr) != value) std::snprintf(text, sizeof(text), "%.17g", value);
  throw InputError("inventory." + field + " = " + text + ": " + why);
}

void CheckRange(const std::string& field, const Eigen::Vector2d& range, bool positive) {
  if (!std::isfinite(range[0]) || !std::isfinite(range[1])) Bad(field, range[0], "must be finite");
  if (positive && !(range[0] > 0.0)) Bad(field + "[0]", range[0], "must be positive");
  if (range[1] < range[0]) Bad(field + "[1]", range[1], "must not be below " + field + "[0]");
}

// Footprint of an object on the ground: an oriented rectangle.
struct Footprint {
  Eigen::Vector2d centre;
  Eigen::Vector2d axis[2];
  double half[2];
};

Footprint FootprintOf(const ObjectSpec& object, double inflate) {
  Footprint f;
  f.centre = object.T_world_object.translation().head<2>();
  const Eigen::Matrix3d r = object.T_world_object.linear();
  f.axis[0] = r.col(0).head<2>().normalized();
  f.axis[1] = r.col(1).head<2>().normalized();
  f.half[0] = object.size_m.x() / 2 + inflate;
  f.half[1] = object.size_m.y() / 2 + inflate;
  return f;
}

double ProjectedRadius(const Footprint& f, const Eigen::Vector2d& axis) {
  return f.half[0] * std::abs(f.axis[0].dot(axis)) + f.half[1] * std::abs(f.axis[1].dot(axis));
}

bool Overlap(const Footprint& a, const Footprint& b) {
  const Eigen::Vector2d d = b.centre - a.centre;
  for (const Footprint* f : {&a, &b}) {
    for (const Eigen::Vector2d& axis : f->axis) {
      if (std::abs(d.dot(axis)) > ProjectedRadius(a, axis) + ProjectedRadius(b, axis)) return false;
    }
  }
  return true;
}

// Distance from a point to the rectangle (0 inside).
double DistanceToFootprint(const Footprint& f, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - f.centre;
  double squared = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double excess = std::max(0.0, std::abs(d.dot(f.axis[i])) - f.half[i]);
    squared += excess * excess;
  }
  return std::sqrt(squared);
}

std::string ItemName(const std::string& prefix, int number) {
  char digits[16];
  std::snprintf(digits, sizeof(digits), "%03d", number);
  return prefix + digits;
}

}  // namespace

std::optional<Face> ParseFace(const std::string& text) {
  if (text == "+x") return Face::kPlusX;
  if (text == "-x") return Face::kMinusX;
  if (text == "+y") return Face::kPlusY;
  if (text == "-y") return Face::kMinusY;
  if (text == "top") return Face::kTop;
  return std::nullopt;
}

const char* FaceName(Face face) {
  switch (face) {
    case Face::kPlusX:
      return "+x";
    case Face::kMinusX:
      return "-x";
    case Face::kPlusY:
      return "+y";
    case Face::kMinusY:
      return "-y";
    case Face::kTop:
      return "top";
  }
  return "?";
}

Eigen::Vector2d FaceExtent(const Eigen::Vector3d& s, Face face) {
  switch (face) {
    case Face::kPlusX:
    case Face::kMinusX:
      return {s.y(), s.z()};
    case Face::kPlusY:
    case Face::kMinusY:
      return {s.x(), s.z()};
    case Face::kTop:
      return {s.x(), s.y()};
  }
  return {0, 0};
}

Pose FaceMarkerPose(const Eigen::Vector3d& size_m, Face face, const Eigen::Vector2d& offset_m) {
  const FaceFrame f = FrameOf(size_m, face);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = f.u;
  pose.linear().col(1) = f.v;
  pose.linear().col(2) = f.normal;
  pose.translation() = f.centre + offset_m.x() * f.u + offset_m.y() * f.v;
  return pose;
}

double SheetSide(double symbol_side_m, int modules) {
  return symbol_side_m * (modules + 2 * kQuietZoneModules) / modules;
}

bool CodeFitsOnFace(const Eigen::Vector3d& size_m, Face face, const Eigen::Vector2d& offset_m, double side_m,
                    int modules) {
  const Eigen::Vector2d extent = FaceExtent(size_m, face);
  const double half_sheet = SheetSide(side_m, modules) / 2;
  constexpr double kTolerance = 1e-9;
  return std::abs(offset_m.x()) + half_sheet <= extent.x() / 2 + kTolerance &&
         std::abs(offset_m.y()) + half_sheet <= extent.y() / 2 + kTolerance;
}

MarkerSpec InventoryMarker(const InventoryObject& object, const ObjectCode& code) {
  MarkerSpec marker;
  marker.id = code.id;
  marker.kind = MarkerKind::kInventory;
  marker.payload = code.payload;
  marker.side_m = code.side_m;
  marker.qr = code.qr;
  marker.T_world_marker = object.object.T_world_object * FaceMarkerPose(object.object.size_m, code.face, code.offset_m);
  return marker;
}

void LayoutSpec::Check() const {
  if (count < 0) Bad("count", count, "must not be negative");
  if (count > 10000) Bad("count", count, "must be at most 10000");
  if (codes < -1) Bad("codes", codes, "must not be negative");
  if (count > 0 && assets.empty()) throw InputError("inventory.assets: at least one asset is needed");
  if (region.shape == RegionShape::kRect) {
    CheckRange("region.x", region.x_range, false);
    CheckRange("region.y", region.y_range, false);
  } else {
    if (!(region.radius_range_m[0] >= 0.0)) Bad("region.radius_m[0]", region.radius_range_m[0], "must not be negative");
    CheckRange("region.radius_m", region.radius_range_m, false);
    CheckRange("region.azimuth_deg", region.azimuth_range_deg, false);
  }
  if (!(min_gap_m >= 0.0)) Bad("min_gap_m", min_gap_m, "must not be negative");
  CheckRange("width_range_m", width_range_m, true);
  CheckRange("depth_range_m", depth_range_m, true);
  CheckRange("height_range_m", height_range_m, true);
  CheckRange("yaw_range_deg", yaw_range_deg, false);
  if (!(code_side_m > 0.0)) Bad("code_side_m", code_side_m, "must be positive");
  if (!(code_gap_m >= 0.0)) Bad("code_gap_m", code_gap_m, "must not be negative");
  const int total_codes = codes < 0 ? count : codes;
  if (total_codes > 0 && count == 0) Bad("codes", total_codes, "needs count >= 1 objects to carry them");
  const std::string last_item = ItemName(item_prefix, first_item_number + std::max(0, total_codes - 1));
  try {
    if (total_codes > 0) FormatInventoryPayload({last_item});
  } catch (const InputError& e) {
    throw InputError("inventory.item_prefix = '" + item_prefix + "': items such as '" + last_item +
                     "' are outside the payload schema (" + e.what() + ")");
  }
}

namespace {

// Why one pass of the layout failed: the object it could not place.
struct LayoutFailure {
  int object = 0;  // 1-based
  int codes = 0;
  int tries = 0;
};

// One pass: objects placed one by one, each from its own stream of `layout_seed`. Returns
// false (and where it stuck) when an object finds no free spot in its tries.
bool TryLayout(const LayoutSpec& spec, uint64_t layout_seed, const std::vector<InventoryObject>& occupied,
               const std::vector<MarkerSpec>& keep_clear, std::vector<InventoryObject>* out, LayoutFailure* failure) {
  const int total_codes = spec.codes < 0 ? spec.count : spec.codes;
  const double sheet = SheetSide(spec.code_side_m, spec.code_qr.modules());
  const double pitch = sheet + spec.code_gap_m;
  std::vector<Footprint> placed;
  for (const InventoryObject& o : occupied) placed.push_back(FootprintOf(o.object, spec.min_gap_m / 2));

  std::vector<InventoryObject> objects;
  const int attempts_per_object = std::max(1, spec.max_attempts / std::max(1, spec.count));
  int next_item = spec.first_item_number;
  for (int k = 0; k < spec.count; ++k) {
    const int codes_here = total_codes / spec.count + (k < total_codes % spec.count ? 1 : 0);
    Rng rng = MakeItemRng(layout_seed, "layout", static_cast<uint64_t>(k));
    bool done = false;
    for (int attempt = 0; attempt < attempts_per_object && !done; ++attempt) {
      Eigen::Vector2d xy;
      double tier = rng.Uniform01();
      if (spec.region.shape == RegionShape::kRect) {
        xy = {rng.Uniform(spec.region.x_range[0], spec.region.x_range[1]),
              rng.Uniform(spec.region.y_range[0], spec.region.y_range[1])};
      } else {
        const double r0 = spec.region.radius_range_m[0], r1 = spec.region.radius_range_m[1];
        const double r = std::sqrt(rng.Uniform(r0 * r0, r1 * r1));
        // Object k stands in the k-th of `count` equal sectors of the azimuth range, so a ring
        // fills evenly instead of jamming as purely random placement does.
        const double a0 = spec.region.azimuth_range_deg[0], a1 = spec.region.azimuth_range_deg[1];
        const double sector = (a1 - a0) / spec.count;
        const double az = (a0 + sector * (k + rng.Uniform01())) * kDegToRad;
        xy = spec.region.centre + r * Eigen::Vector2d(std::cos(az), std::sin(az));
        tier = r1 > r0 ? (r - r0) / (r1 - r0) : 0.5;
      }
      Eigen::Vector3d size(rng.Uniform(spec.width_range_m[0], spec.width_range_m[1]),
                           rng.Uniform(spec.depth_range_m[0], spec.depth_range_m[1]), 0.0);
      const double height_u = spec.tiered ? std::clamp(tier + rng.Uniform(-0.15, 0.15), 0.0, 1.0) : rng.Uniform01();
      size.z() = spec.height_range_m[0] + height_u * (spec.height_range_m[1] - spec.height_range_m[0]);
      double yaw = rng.Uniform(spec.yaw_range_deg[0], spec.yaw_range_deg[1]) * kDegToRad;
      if (spec.face_towards) {
        const Eigen::Vector2d d = *spec.face_towards - xy;
        if (d.norm() > 1e-9) yaw += std::atan2(d.y(), d.x()) - FaceNormalAzimuth(spec.face);
      }
      const size_t asset = static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(spec.assets.size()) - 1));
      const double shade = rng.Uniform(-0.08, 0.08);

      InventoryObject candidate;
      ObjectSpec& object = candidate.object;
      char id[16];
      std::snprintf(id, sizeof(id), "OBJ%03d", k + 1);
      object.id = id;
      object.asset = spec.assets[asset];
      object.size_m = size;
      object.T_world_object = Pose::Identity();
      object.T_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      object.T_world_object.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
      object.colour_rgb = Eigen::Vector3d(0.65 + shade, 0.5 + shade, 0.35 + shade * 0.5);

      const Footprint footprint = FootprintOf(object, spec.min_gap_m / 2);
      bool free = true;
      for (const Footprint& other : placed) free = free && !Overlap(footprint, other);
      for (const MarkerSpec& m : keep_clear) {
        free = free && DistanceToFootprint(footprint, m.T_world_marker.translation().head<2>()) >
                           SheetSide(m.side_m, m.qr.modules()) * 0.7072;
      }
      if (!free) continue;

      // A grid of sheet cells on the face; the codes take random free cells.
      const Eigen::Vector2d extent = FaceExtent(size, spec.face);
      const double cols_real = std::floor((extent.x() - spec.code_gap_m) / pitch + 1e-9);
      const double rows_real = std::floor((extent.y() - spec.code_gap_m) / pitch + 1e-9);
      // An object kilometres wide (depth_range_m: [0.5, 2e10]) must not overflow the int casts.
      if (!(cols_real * rows_real <= kMaxSheetCellsPerFace)) {
        throw InputError("inventory object " + std::to_string(placed.size() + 1) + ": a face of " +
                         std::to_string(extent.x()) + " x " + std::to_string(extent.y()) + " m holds over " +
                         std::to_string(kMaxSheetCellsPerFace) + " code sheets: check its size ranges");
      }
      const int cols = static_cast<int>(cols_real);
      const int rows = static_cast<int>(rows_real);
      if (codes_here > 0 && (cols < 1 || rows < 1 || cols * rows < codes_here)) continue;  // too small: draw again
      std::vector<int> cells(static_cast<size_t>(std::max(0, cols * rows)));
      for (size_t c = 0; c < cells.size(); ++c) cells[c] = static_cast<int>(c);
      for (size_t c = 0; c + 1 < cells.size(); ++c) {
        std::swap(cells[c], cells[static_cast<size_t>(
                                rng.UniformInt(static_cast<int64_t>(c), static_cast<int64_t>(cells.size()) - 1))]);
      }
      cells.resize(static_cast<size_t>(codes_here));
      std::sort(cells.begin(), cells.end());
      for (int cell : cells) {
        const int row = cell / cols, col = cell % cols;
        ObjectCode code;
        code.payload = FormatInventoryPayload({ItemName(spec.item_prefix, next_item++)});
        code.face = spec.face;
        code.side_m = spec.code_side_m;
        code.qr = spec.code_qr;
        // Side faces: rows hang from the top edge (labels sit high, clear of a pallet base).
        const double v = spec.face == Face::kTop ? ((rows - 1) / 2.0 - row) * pitch
                                                 : extent.y() / 2 - spec.code_gap_m - sheet / 2 - row * pitch;
        code.offset_m = Eigen::Vector2d((col - (cols - 1) / 2.0) * pitch, v);
        candidate.codes.push_back(code);
      }
      placed.push_back(footprint);
      objects.push_back(std::move(candidate));
      done = true;
    }
    if (!done) {
      *failure = {k + 1, codes_here, attempts_per_object};
      return false;
    }
  }
  *out = std::move(objects);
  return true;
}

}  // namespace

uint64_t LayoutRestartSeed(uint64_t layout_seed, int restart) {
  return restart == 0 ? layout_seed : ItemSeed(layout_seed, "layout_restart", static_cast<uint64_t>(restart));
}

std::vector<InventoryObject> GenerateLayout(const LayoutSpec& spec, uint64_t layout_seed,
                                            const std::vector<InventoryObject>& occupied,
                                            const std::vector<MarkerSpec>& keep_clear) {
  spec.Check();
  // Placing one by one can paint itself into a corner (early objects leave no room for the
  // last); a whole new pass from a derived seed gets out of it. Pass 0 is the layout seed
  // itself, so every yard that lays out in one pass stays as it was.
  std::vector<InventoryObject> objects;
  LayoutFailure failure;
  int passes = 0;
  for (int restart = 0; restart <= kLayoutRestarts; ++restart) {
    ++passes;
    if (TryLayout(spec, LayoutRestartSeed(layout_seed, restart), occupied, keep_clear, &objects, &failure))
      return objects;
    // The first object failed with nothing of this pass placed: the region has no room for it
    // whatever the earlier objects did, and another pass only repeats the search (fuzz finding
    // F7: a ground code covering the region spent 33 passes, 3 s, to say so).
    if (failure.object == 1) break;
  }
  throw InputError("inventory: the scene is too crowded for its region: object " + std::to_string(failure.object) +
                   " of count = " + std::to_string(spec.count) + " (with its " + std::to_string(failure.codes) +
                   " codes) found no free place in " + std::to_string(failure.tries) + " tries, " +
                   (passes == 1 ? std::string("with no other object placed yet")
                                : "in each of " + std::to_string(passes) + " whole layouts") +
                   "; enlarge inventory.region, reduce inventory.count or inventory.min_gap_m, or enlarge the faces");
}

}  // namespace yardstick
