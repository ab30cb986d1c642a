#include "renderer/setup_bias.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "core/rng.h"
#include "renderer/scene_layout.h"

namespace yardstick {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The lowest world z of a face-up sheet of side `sheet_side_m` centred on the pose.
double LowestSheetZ(const Pose& T_world_marker, double sheet_side_m) {
  const double h = sheet_side_m / 2;
  double lowest = std::numeric_limits<double>::infinity();
  for (const double u : {-h, h}) {
    for (const double v : {-h, h}) lowest = std::min(lowest, (T_world_marker * Eigen::Vector3d(u, v, 0.0)).z());
  }
  return lowest;
}

}  // namespace

bool CalibrationErrorSpec::enabled() const {
  return focal_rel_sd > 0.0 || aspect_rel_sd > 0.0 || principal_point_px_sd > 0.0 || k1_sd > 0.0 || k2_sd > 0.0;
}

CalibrationDraw DrawCalibrationError(const CalibrationErrorSpec& spec, uint64_t seed) {
  Rng rng = MakeItemRng(seed, "calibration", 0);
  CalibrationDraw draw;
  draw.focal_rel = spec.focal_rel_sd * rng.Normal();
  draw.aspect_rel = spec.aspect_rel_sd * rng.Normal();
  draw.cx_px = spec.principal_point_px_sd * rng.Normal();
  draw.cy_px = spec.principal_point_px_sd * rng.Normal();
  draw.k1 = spec.k1_sd * rng.Normal();
  draw.k2 = spec.k2_sd * rng.Normal();
  return draw;
}

CameraModel CalibratedCamera(const CameraModel& truth, const CalibrationDraw& draw) {
  CameraModel calibrated = truth;
  calibrated.fx = truth.fx * (1.0 + draw.focal_rel);
  calibrated.fy = truth.fy * (1.0 + draw.focal_rel) * (1.0 + draw.aspect_rel);
  calibrated.cx = truth.cx + draw.cx_px;
  calibrated.cy = truth.cy + draw.cy_px;
  calibrated.distortion[0] = truth.distortion[0] + draw.k1;
  calibrated.distortion[1] = truth.distortion[1] + draw.k2;
  return calibrated;
}

bool SurveySpec::enabled() const {
  return ground_position_sd_m > 0.0 || ground_height_sd_m > 0.0 || ground_yaw_sd_deg > 0.0 ||
         ground_tilt_sd_deg > 0.0 || print_scale_sd > 0.0 || inventory_position_sd_m > 0.0;
}

GroundPlacementDraw DrawGroundPlacement(const SurveySpec& spec, uint64_t seed, size_t marker_index) {
  Rng rng = MakeItemRng(seed, "survey", marker_index);
  GroundPlacementDraw draw;
  draw.offset_m.x() = spec.ground_position_sd_m * rng.Normal();
  draw.offset_m.y() = spec.ground_position_sd_m * rng.Normal();
  draw.offset_m.z() = spec.ground_height_sd_m * rng.Normal();
  draw.yaw_rad = spec.ground_yaw_sd_deg * kDegToRad * rng.Normal();
  draw.tilt_axis_rad = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  draw.tilt_rad = spec.ground_tilt_sd_deg * kDegToRad * rng.Normal();
  return draw;
}

Pose TrueGroundPose(const Pose& surveyed, double sheet_side_m, const GroundPlacementDraw& draw) {
  const Eigen::Vector3d tilt_axis(std::cos(draw.tilt_axis_rad), std::sin(draw.tilt_axis_rad), 0.0);
  Pose truth = surveyed;
  truth.linear() =
      (Eigen::AngleAxisd(draw.tilt_rad, tilt_axis) * Eigen::AngleAxisd(draw.yaw_rad, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix() *
      surveyed.linear();
  truth.translation() = surveyed.translation() + draw.offset_m;
  if (LowestSheetZ(surveyed, sheet_side_m) >= 0.0) {
    const double lowest = LowestSheetZ(truth, sheet_side_m);
    if (lowest < 0.0) truth.translation().z() -= lowest;
  }
  return truth;
}

double DrawPrintScaleError(const SurveySpec& spec, uint64_t seed) {
  Rng rng = MakeItemRng(seed, "print_scale", 0);
  return spec.print_scale_sd * rng.Normal();
}

Eigen::Vector3d SurveyedPosition(const SurveySpec& spec, uint64_t seed, size_t marker_index,
                                 const Eigen::Vector3d& true_position_m) {
  Rng rng = MakeItemRng(seed, "survey", marker_index);
  Eigen::Vector3d surveyed = true_position_m;
  for (int axis = 0; axis < 3; ++axis) surveyed[axis] += spec.inventory_position_sd_m * rng.Normal();
  return surveyed;
}

void ApplySurvey(const SurveySpec& spec, uint64_t seed, std::vector<MarkerSpec>& markers, size_t as_given_begin,
                 size_t as_given_end) {
  if (!spec.enabled()) return;
  const double scale = 1.0 + DrawPrintScaleError(spec, seed);
  for (size_t i = 0; i < markers.size(); ++i) {
    if (i >= as_given_begin && i < as_given_end) continue;
    MarkerSpec& marker = markers[i];
    marker.side_m *= scale;
    if (marker.kind == MarkerKind::kGround) {
      marker.T_world_marker = TrueGroundPose(marker.T_world_marker, SheetSide(marker.side_m, marker.qr.modules()),
                                             DrawGroundPlacement(spec, seed, i));
    } else {
      marker.surveyed_position = SurveyedPosition(spec, seed, i, marker.T_world_marker.translation());
    }
  }
}

}  // namespace yardstick
