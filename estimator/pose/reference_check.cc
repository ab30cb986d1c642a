#include "estimator/pose/reference_check.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>

#include "core/option_error.h"
#include "core/parallel_for.h"

namespace yardstick {

void ReferenceCheckOptions::Check() const {
  if (min_frames_compared < 1) {
    throw OptionError("min_frames_compared", "= " + std::to_string(min_frames_compared) + ": must be at least 1");
  }
  for (const auto& [name, share] : {std::pair{"max_outvoted_share", max_outvoted_share},
                                    std::pair{"max_disagreeing_share", max_disagreeing_share}}) {
    if (!(share >= 0.0 && share < 1.0)) {
      throw OptionError(name, "= " + std::to_string(share) + ": must be a share in [0, 1)");
    }
  }
}

std::string_view ToString(ReferenceStatus status) {
  switch (status) {
    case ReferenceStatus::kUnchecked:
      return "unchecked";
    case ReferenceStatus::kConsistent:
      return "consistent";
    case ReferenceStatus::kInconsistent:
      return "inconsistent";
    case ReferenceStatus::kConflict:
      return "conflict";
  }
  return "?";
}

namespace {

// One frame's verdict on one of its reference codes.
struct FrameVote {
  std::string payload;
  bool compared = false;
  bool disagreeing = false;
  bool voted = false;
  bool outvoted = false;
  double offset_m = 0.0;
};

std::vector<FrameVote> VoteInFrame(const FrameDetections& frame, const ClassifiedCodes& codes,
                                   const CameraModel& camera, KeypointSet keypoints, PnpMethod method,
                                   const SiteMap& site_map) {
  struct Posed {
    std::string payload;
    Pose T_world_marker, T_world_camera;
  };
  if (codes.ground.size() < 2) {  // nothing to compare with: no PnP needed
    std::vector<FrameVote> alone;
    for (const ClassifiedCodes::Ground& ground : codes.ground) alone.push_back({frame.codes[ground.code].payload});
    return alone;
  }
  std::vector<Posed> posed;
  for (const ClassifiedCodes::Ground& ground : codes.ground) {
    const Pose T_world_marker = ReferencePoseOf(ground.payload, site_map).T_world_marker;
    const Correspondences points = OwnReferenceCorrespondences(frame, ground, camera, keypoints, method, site_map);
    Pose T_world_camera = Pose::Identity();
    if (CameraPoseFromReference(points, T_world_marker, camera, method, &T_world_camera)) {
      posed.push_back({frame.codes[ground.code].payload, T_world_marker, T_world_camera});
    }
  }
  const size_t n = posed.size();
  auto agree = [&](size_t a, size_t b) {
    const double range_m = (posed[a].T_world_camera.translation() - posed[a].T_world_marker.translation()).norm();
    return CameraPosesAgree(posed[a].T_world_camera, posed[b].T_world_camera, range_m);
  };
  std::vector<FrameVote> votes(n);
  for (size_t i = 0; i < n; ++i) {
    FrameVote& v = votes[i];
    v.payload = posed[i].payload;
    v.compared = n >= 2;
    v.voted = n >= 3;
    if (!v.compared) continue;
    bool agrees_with_any = false;
    v.offset_m = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      agrees_with_any = agrees_with_any || agree(i, j);
      v.offset_m =
          std::min(v.offset_m, (posed[i].T_world_camera.translation() - posed[j].T_world_camera.translation()).norm());
    }
    v.disagreeing = !agrees_with_any;
    // Outvoted: two others agree with each other (each judged from its own range).
    for (size_t j = 0; j < n && v.disagreeing && !v.outvoted; ++j) {
      for (size_t k = j + 1; k < n && !v.outvoted; ++k) {
        if (j != i && k != i && agree(j, k) && agree(k, j)) v.outvoted = true;
      }
    }
  }
  return votes;
}

}  // namespace

std::vector<ReferenceConsistency> CheckReferenceConsistency(const std::vector<FrameDetections>& frames,
                                                            const std::vector<ClassifiedCodes>& classified,
                                                            const CameraModel& camera, KeypointSet keypoints,
                                                            PnpMethod method, const SiteMap& site_map,
                                                            const ReferenceCheckOptions& options, int num_threads) {
  options.Check();
  const PnpMethod effective = EffectivePnpMethod(method, keypoints);
  std::vector<std::vector<FrameVote>> votes(frames.size());
  ParallelFor(frames.size(), num_threads, [&](size_t f) {
    votes[f] = VoteInFrame(frames[f], classified[f], camera, keypoints, effective, site_map);
  });
  std::map<std::string, ReferenceConsistency> by_payload;
  std::map<std::string, std::vector<double>> offsets;
  for (const std::vector<FrameVote>& frame_votes : votes) {  // in frame order: deterministic
    for (const FrameVote& v : frame_votes) {
      ReferenceConsistency& c = by_payload[v.payload];
      c.payload = v.payload;
      ++c.frames_seen;
      if (!v.compared) continue;
      ++c.frames_compared;
      c.frames_disagreeing += v.disagreeing;
      c.frames_voted += v.voted;
      c.frames_outvoted += v.outvoted;
      offsets[v.payload].push_back(v.offset_m);
    }
  }
  std::vector<ReferenceConsistency> out;
  for (auto& [payload, c] : by_payload) {
    std::vector<double>& o = offsets[payload];
    if (!o.empty()) {
      std::nth_element(o.begin(), o.begin() + o.size() / 2, o.end());
      c.median_offset_m = o[o.size() / 2];
    }
    if (c.frames_compared < options.min_frames_compared) {
      c.status = ReferenceStatus::kUnchecked;
    } else if (c.frames_voted >= options.min_frames_compared &&
               c.frames_outvoted > options.max_outvoted_share * c.frames_voted) {
      c.status = ReferenceStatus::kInconsistent;
    } else if (c.frames_disagreeing > options.max_disagreeing_share * c.frames_compared) {
      c.status = ReferenceStatus::kConflict;
    } else {
      c.status = ReferenceStatus::kConsistent;
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::set<std::string> RejectedReferences(const std::vector<ReferenceConsistency>& check) {
  std::set<std::string> rejected;
  for (const ReferenceConsistency& c : check) {
    if (c.status == ReferenceStatus::kInconsistent) rejected.insert(c.payload);
  }
  return rejected;
}

}  // namespace yardstick
