#pragma once

// The flight-level check of several reference codes (--all-references): a code whose payload
// (or site-map entry) is wrong — misplaced, turned, bent — puts the camera somewhere else than
// the others do, in every frame it shares with them. The per-frame agreement gate
// (drone_pose.h, CameraPosesAgree) keeps it out of the others' PnP, but it cannot tell which of
// two disagreeing codes is wrong, and a frame whose largest code is the wrong one is posed from
// it. Over the flight a majority can: a code outvoted in most of the frames it shares with two
// or more others that agree with each other is rejected (EstimatorOptions: its frames are posed
// from the others, or not at all), and reported.

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera.h"
#include "estimator/detection.h"
#include "estimator/pose/drone_pose.h"

namespace yardstick {

struct ReferenceCheckOptions {
  int min_frames_compared = 5;         // fewer shared (or voted) frames: no verdict on that count
  double max_outvoted_share = 0.5;     // outvoted in more of its voted frames: kInconsistent
  double max_disagreeing_share = 0.5;  // else disagreeing with all others in more of its compared ones: kConflict
  void Check() const;                  // throws OptionError naming the field
};

enum class ReferenceStatus {
  kUnchecked,     // seen alone, or with others in fewer than min_frames_compared frames
  kConsistent,    // agrees with the others
  kInconsistent,  // outvoted by others that agree with each other: rejected
  kConflict,      // disagrees with the others, but no majority tells which is wrong (e.g. two codes)
};
std::string_view ToString(ReferenceStatus status);

struct ReferenceConsistency {
  std::string payload;
  ReferenceStatus status = ReferenceStatus::kUnchecked;
  // Frames it was decoded in, alone or with others (in frames with others, those in which its
  // PnP alone succeeded: a code whose PnP fails gives no verdict).
  int frames_seen = 0;
  int frames_compared = 0;     // frames in which its PnP and another reference's succeeded
  int frames_disagreeing = 0;  // ... in which it agreed with none of the others
  int frames_voted = 0;        // frames in which two or more others' PnP succeeded too
  int frames_outvoted = 0;     // ... in which it agreed with none of them, and two of them with each other
  // Median over the compared frames of the distance from the camera position it gives to the
  // nearest one another code gives (metres): how far off it puts the camera.
  double median_offset_m = 0.0;
};

// One entry per ground payload seen, sorted by payload text. Deterministic; the frames are
// independent (PnP per code and frame), so it runs on `num_threads` (0 = all cores).
std::vector<ReferenceConsistency> CheckReferenceConsistency(const std::vector<FrameDetections>& frames,
                                                            const std::vector<ClassifiedCodes>& classified,
                                                            const CameraModel& camera, KeypointSet keypoints,
                                                            PnpMethod method, const SiteMap& site_map,
                                                            const ReferenceCheckOptions& options, int num_threads = 0);

// The payloads of the kInconsistent entries.
std::set<std::string> RejectedReferences(const std::vector<ReferenceConsistency>& check);

}  // namespace yardstick
