#include "app/option_flags.h"

#include <iterator>

namespace yardstick {
namespace {

constexpr FieldFlag kFieldFlags[] = {
    {"generate", "image_size", "--size"},
    {"generate", "codes_min", "--codes-per-image (minimum)"},
    {"generate", "codes_max", "--codes-per-image (maximum)"},
    {"generate", "min_side_px", "--min-side"},
    {"generate", "specs", "--versions / --ec-levels"},
    {"generate", "max_side_fraction", "--max-side-fraction"},
    {"generate", "hard_negative_rate", "--hard-negatives"},
    {"generate", "occlusion_rate", "--occlusion"},
    {"generate", "dirt_rate", "--dirt"},
    {"generate", "photometric_strength", "--photometric"},
    {"generate", "split_counts[train]", "--split (train)"},
    {"generate", "split_counts[val]", "--split (val)"},
    {"generate", "split_counts[test]", "--split (test)"},
    {"generate", "split_counts (total)", "--count"},
    {"generate", "jobs", "--jobs"},
    {"generate", "out", "--out"},
    {"estimate", "jobs", "--jobs"},
    {"estimate", "num_threads", "--jobs"},
    {"estimate", "dbscan_eps", "--dbscan-eps"},
    {"estimate", "dbscan_min_pts", "--dbscan-min-pts"},
    {"estimate", "inventory_side_m", "--inventory-side"},
    {"estimate", "fuse_code_pose", "--fuse-code-pose"},
    {"estimate", "reprojection_consensus", "--consensus"},
    {"estimate", "calibration_max_views", "--calibration-views"},
    {"estimate", "rolling_shutter", "--rolling-shutter"},
    {"estimate", "rolling_shutter_readout_s", "--readout"},
    {"train", "dataset", "--dataset"},
    {"train", "out", "--out"},
    {"train", "arch", "--arch"},
    {"train", "epochs", "--epochs"},
    {"train", "steps", "--steps"},
    {"train", "width", "--width"},
    {"train", "depth", "--depth"},
    {"train", "seed", "--seed"},
    {"train", "threads", "--threads"},
    {"eval ablation", "jobs", "--jobs"},
    {"eval ablation", "pnp", "--pnp"},
    {"eval ablation", "dbscan_eps", "--dbscan-eps"},
    {"eval ablation", "dbscan_min_pts", "--dbscan-min-pts"},
    {"sweep", "shards", "--shards"},
    {"sweep", "jobs", "--jobs"},
    {"eval segmentation", "jobs", "--jobs"},
    {"eval segmentation", "stride", "--stride"},
    {"eval segmentation", "min_side_px", "--min-side"},
};

}  // namespace

const FieldFlag* FieldFlagsBegin() { return std::begin(kFieldFlags); }
const FieldFlag* FieldFlagsEnd() { return std::end(kFieldFlags); }

std::optional<std::string> FlagOfField(std::string_view command, std::string_view field) {
  for (const FieldFlag& entry : kFieldFlags) {
    if (command == entry.command && field == entry.field) return std::string(entry.flag);
  }
  return std::nullopt;
}

}  // namespace yardstick
