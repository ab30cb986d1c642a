#pragma once

// The planar-pose ambiguity: IPPE gives two poses for a planar target, and in near-affine
// views (a small code, far away or seen head-on) the wrong one can reproject as well as the
// right one. Each frame's choice is made jointly over the flight by dynamic programming
// (Viterbi over two states per frame): the cost of a sequence is each chosen pose's
// reprojection cost plus the rotation change between consecutive posed frames, so a choice
// follows its neighbours where the pixels cannot tell.

#include <vector>

#include "core/pose.h"

namespace yardstick {

struct PoseAmbiguityOptions {
  // Pixel noise for the reprojection cost n (rms_k^2 - rms_best^2) / (2 sigma^2).
  double pixel_sigma_px = 1.0;
  // Expected rotation change between consecutive frames (standard deviation, radians per
  // frame; a gap of g frames allows sqrt(g) times more).
  double rotation_sigma_rad = 0.035;  // 2 degrees
  // Caps one link's cost so that a single bad frame cannot drag its neighbours over.
  double max_link_cost = 50.0;
  void Check() const;  // throws InputError naming the field
};

struct PoseChoiceFrame {
  int frame_index = 0;               // for gaps between posed frames
  std::vector<Pose> T_world_camera;  // 0 (no pose), 1 or 2 candidates
  std::vector<double> rms_px;        // per candidate
  int correspondences = 4;
};

// Per frame, the index of the chosen candidate (0 where there is at most one). Deterministic:
// ties keep candidate 0 (the better reprojection).
std::vector<int> ChoosePoseSolutions(const std::vector<PoseChoiceFrame>& frames, const PoseAmbiguityOptions& options);

}  // namespace yardstick
