#pragma once

// A site map: the full world poses of reference codes by ground-code id, for codes on walls or
// racks whose payload cannot say their orientation (a ground payload holds a position and a
// yaw, face up). A ground code whose id is listed takes its pose and side from the map.
//
// File (JSON): {"format": "yardstick-site-map", "version": 1, "references": [
//   {"id": "W1", "side_m": 0.2, "T_world_marker": [[r00, r01, r02, x], ..., [0, 0, 0, 1]]}, ...]}
// The marker frame is docs/design/contract.md §3's: origin at the symbol centre, z out of the face.
// A run folder's markers.json is read as a site map too (its ground-kind markers, by the id in
// their payload), which is how a rendered scene's wall and rack references are surveyed.

#include <filesystem>
#include <map>
#include <string>

#include "core/payload.h"
#include "core/pose.h"

namespace yardstick {

struct SiteReference {
  Pose T_world_marker = Pose::Identity();
  double side_m = 0.2;
};
using SiteMap = std::map<std::string, SiteReference>;  // by ground-code id

// Throws InputError naming the file, the field and the value.
SiteMap ReadSiteMap(const std::filesystem::path& path);

// A ground code's world pose and symbol side: from the map when its id is listed, otherwise
// from its payload.
struct ReferencePose {
  Pose T_world_marker = Pose::Identity();
  double side_m = 0.2;
  bool from_site_map = false;
};
ReferencePose ReferencePoseOf(const GroundPayload& payload, const SiteMap& site_map);

}  // namespace yardstick
