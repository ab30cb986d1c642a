#include "estimator/pose/pose_ambiguity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "estimator/pose/pnp.h"

namespace yardstick {

void PoseAmbiguityOptions::Check() const {
  if (!(pixel_sigma_px > 0.0)) throw InputError("pose ambiguity: pixel_sigma_px must be positive");
  if (!(rotation_sigma_rad > 0.0)) throw InputError("pose ambiguity: rotation_sigma_rad must be positive");
  if (!(max_link_cost > 0.0)) throw InputError("pose ambiguity: max_link_cost must be positive");
}

std::vector<int> ChoosePoseSolutions(const std::vector<PoseChoiceFrame>& frames, const PoseAmbiguityOptions& options) {
  options.Check();
  std::vector<int> choice(frames.size(), 0);
  // The posed frames, in sequence order.
  std::vector<int> posed;
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    if (!frames[i].T_world_camera.empty()) posed.push_back(i);
  }
  if (posed.empty()) return choice;
  const double inf = std::numeric_limits<double>::infinity();
  const double s2 = 2.0 * options.pixel_sigma_px * options.pixel_sigma_px;
  auto unary = [&](const PoseChoiceFrame& f, int k) {
    const double best = f.rms_px[0];
    return f.correspondences * (f.rms_px[k] * f.rms_px[k] - best * best) / s2;
  };
  const size_t m = posed.size();
  std::vector<std::array<double, 2>> cost(m, {inf, inf});
  std::vector<std::array<int, 2>> back(m, {0, 0});
  {
    const PoseChoiceFrame& f = frames[posed[0]];
    for (int k = 0; k < static_cast<int>(f.T_world_camera.size()) && k < 2; ++k) cost[0][k] = unary(f, k);
  }
  for (size_t j = 1; j < m; ++j) {
    const PoseChoiceFrame& prev = frames[posed[j - 1]];
    const PoseChoiceFrame& cur = frames[posed[j]];
    const double gap = std::max(1, cur.frame_index - prev.frame_index);
    const double sigma2 = options.rotation_sigma_rad * options.rotation_sigma_rad * gap;
    for (int k = 0; k < static_cast<int>(cur.T_world_camera.size()) && k < 2; ++k) {
      double best = inf;
      int arg = 0;
      for (int p = 0; p < static_cast<int>(prev.T_world_camera.size()) && p < 2; ++p) {
        if (!std::isfinite(cost[j - 1][p])) continue;
        const double angle = RotationAngle(prev.T_world_camera[p].linear(), cur.T_world_camera[k].linear());
        const double link = std::min(angle * angle / (2.0 * sigma2), options.max_link_cost);
        const double total = cost[j - 1][p] + link;
        if (total < best) {  // strict: ties keep the lower index
          best = total;
          arg = p;
        }
      }
      cost[j][k] = best + unary(cur, k);
      back[j][k] = arg;
    }
  }
  int state = (std::isfinite(cost[m - 1][1]) && cost[m - 1][1] < cost[m - 1][0]) ? 1 : 0;
  for (size_t j = m; j-- > 0;) {
    choice[posed[j]] = state;
    state = back[j][state];
  }
  return choice;
}

}  // namespace yardstick
