// Self-calibration from the flight's planar codes (estimator/calibration/self_calibration.h), on
// synthetic pattern points: no images.
#include "estimator/calibration/self_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/bent_sheet.h"
#include "core/marker_geometry.h"
#include "core/option_error.h"
#include "estimator/pose/pnp.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

CameraModel TrueCamera() {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0, 0, 0};
  return camera;
}

// The user's calibration: 3% off in focal length, 12 px off in the principal point, k1 off.
CameraModel SuppliedCamera() {
  CameraModel camera = TrueCamera();
  camera.fx *= 1.03;
  camera.fy *= 1.025;
  camera.cx += 12.0;
  camera.cy -= 9.0;
  camera.distortion[0] = -0.035;
  camera.distortion[1] = 0.0;
  return camera;
}

struct Flight {
  bool ground_only = false;  // the floor code alone
  double noise_px = 0.15;
  uint64_t seed = 7;
  int frames = 300;
  bool jitter = true;      // a hand-flown orbit: height and heading noise per frame
  double bend_deg = 0.0;   // every upright code's sheet curled so (core/bent_sheet.h)
  double readout_s = 0.0;  // rolling shutter: each point seen at its row's time
};

// paper_field's flight (a full orbit at 0.8 m, 1.3 m up, 30 fps) past its ground code and,
// unless ground_only, ten upright inventory codes on a 2.2 m ring facing the orbit: one view
// per code and frame in which all its pattern points are in the image, projected by the true
// camera with Gaussian noise. Each view carries the camera's motion from the neighbour frames'
// true poses, as the estimator gives it from theirs.
std::vector<CalibrationView> OrbitViews(const Flight& flight) {
  const CameraModel truth = TrueCamera();
  std::mt19937_64 rng(flight.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Pose> T_world_marker = {Pose::Identity()};
  if (!flight.ground_only) {
    for (int k = 0; k < 10; ++k) {
      const double a = 2.0 * M_PI * k / 10.0 + 0.2;
      T_world_marker.push_back(
          testing::InventoryMarkerPose(Eigen::Vector3d(2.2 * std::cos(a), 2.2 * std::sin(a), 0.5 + 0.07 * k)));
    }
  }
  std::vector<Pose> orbit = testing::OrbitPoses(flight.frames, 0.8, 1.3, 0.0, 360.0 * flight.frames / 300.0, 1.6);
  if (flight.jitter) {
    for (Pose& T : orbit) {
      T.translation().z() += 0.05 * gauss(rng);
      T.linear() = Eigen::AngleAxisd(0.02 * gauss(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
    }
  }
  const double dt = 1.0 / 30.0;
  std::vector<CalibrationView> views;
  for (int f = 0; f < flight.frames; ++f) {
    const Pose& T_world_camera = orbit[f];
    const Pose& before = orbit[std::max(f - 1, 0)];
    const Pose& after = orbit[std::min(f + 1, flight.frames - 1)];
    const double span = dt * (std::min(f + 1, flight.frames - 1) - std::max(f - 1, 0));
    const Eigen::AngleAxisd turn(Eigen::Matrix3d(before.linear().transpose() * after.linear()));
    const Eigen::Vector3d angular = turn.angle() * turn.axis() / span;
    const Eigen::Vector3d linear_world = (after.translation() - before.translation()) / span;
    for (size_t m = 0; m < T_world_marker.size(); ++m) {
      CodeDetection code;
      if (!testing::ProjectMarker(truth, T_world_camera, T_world_marker[m], 0.2, code)) continue;
      const Pose T_camera_marker = T_world_camera.inverse(Eigen::Isometry) * T_world_marker[m];
      if (T_camera_marker.linear().col(2).dot(T_camera_marker.translation()) > 0.0) continue;  // seen from behind
      const double bend = m == 0 ? 0.0 : flight.bend_deg;
      CalibrationView view;
      view.frame_index = f;
      view.sheet = static_cast<int>(m);
      view.angular_velocity = angular;
      view.linear_velocity = T_world_camera.linear().transpose() * linear_world;
      for (const Eigen::Vector2d& module : testing::PatternModules()) {
        const Eigen::Vector3d flat = ModuleCentreInMarker(0.2, module.x(), module.y());
        const Eigen::Vector3d p_world = T_world_marker[m] * BendMarkerPoint(flat, 0.2, bend);
        // The camera at the row's time (fixed point: the row depends on where the point lands).
        Eigen::Vector2d pixel = truth.Project(T_world_camera.inverse(Eigen::Isometry) * p_world);
        for (int k = 0; k < 4 && flight.readout_s > 0.0; ++k) {
          const double t = flight.readout_s * (pixel.y() / (truth.height - 1) - 0.5);
          Pose at = T_world_camera;
          if (angular.norm() > 0.0) {
            at.linear() = T_world_camera.linear() *
                          Eigen::AngleAxisd(t * angular.norm(), angular.normalized()).toRotationMatrix();
          }
          at.translation() += t * linear_world;
          pixel = truth.Project(at.inverse(Eigen::Isometry) * p_world);
        }
        view.object.push_back(flat);
        view.image.push_back(pixel + flight.noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
      }
      views.push_back(std::move(view));
    }
  }
  return views;
}

std::vector<CalibrationView> OrbitViews(bool ground_only, double noise_px, uint64_t seed, int frames = 300) {
  Flight flight;
  flight.ground_only = ground_only;
  flight.noise_px = noise_px;
  flight.seed = seed;
  flight.frames = frames;
  return OrbitViews(flight);
}

// The acceptance of issue 16 on synthetic detections: from a camera 3% off, fx within 0.3%
// and the principal point within 3 sigma of its reported covariance.
TEST(SelfCalibrationTest, RecoversIntrinsicsFromAnOrbitPastUprightAndFloorCodes) {
  const std::vector<CalibrationView> views = OrbitViews(false, 0.15, 7);
  ASSERT_GT(views.size(), 400u);
  const SelfCalibration calibration = SelfCalibrate(views, SuppliedCamera(), {});
  ASSERT_TRUE(calibration.ok()) << ToString(calibration.status);
  const CameraModel truth = TrueCamera();
  EXPECT_LT(std::abs(calibration.camera.fx / truth.fx - 1.0), 0.003);
  EXPECT_LT(std::abs(calibration.camera.fy / truth.fy - 1.0), 0.003);
  const Vector6d error = IntrinsicsVector(calibration.camera) - IntrinsicsVector(truth);
  for (int k = 0; k < 6; ++k) {
    const double sd = std::sqrt(calibration.covariance(k, k));
    EXPECT_GT(sd, 0.0) << k;
    EXPECT_LT(std::abs(error[k]), 3.0 * sd) << "parameter " << k << " error " << error[k] << " sd " << sd;
  }
  // The fit explains the data down to its noise. The supplied camera, its poses refined, fits
  // almost as well (a small target's poses absorb most of a focal error): what separates the
  // two is the many views together, not any one of them.
  EXPECT_NEAR(calibration.rms_px, 0.15 * std::sqrt(2.0), 0.02);
  EXPECT_LT(calibration.rms_px, calibration.rms_supplied_px);
  EXPECT_LE(calibration.views_used, SelfCalibrationOptions{}.max_views);
}

// Over independent flights the reported covariance is calibrated: the principal point's
// normalised errors have about unit spread (Monte Carlo, 10 flights).
TEST(SelfCalibrationTest, PrincipalPointCovarianceMatchesMonteCarloScatter) {
  const CameraModel truth = TrueCamera();
  double sum_z2 = 0.0;
  int n = 0, inside = 0;
  SelfCalibrationOptions options;
  options.max_views = 250;
  options.max_focal_sd_rel = 1.0;  // the covariance is under test, not the verdict
  for (uint64_t seed = 20; seed < 30; ++seed) {
    const SelfCalibration c = SelfCalibrate(OrbitViews(false, 0.3, seed, 300), SuppliedCamera(), options);
    ASSERT_TRUE(c.ok());
    for (int k : {2, 3}) {
      const double z = (IntrinsicsVector(c.camera)[k] - IntrinsicsVector(truth)[k]) / std::sqrt(c.covariance(k, k));
      sum_z2 += z * z;
      inside += std::abs(z) < 3.0;
      ++n;
    }
  }
  // With independent pixel noise the 1.5x scale makes the z-scores narrower than unit, never wider.
  EXPECT_LT(sum_z2 / n, 1.5);
  EXPECT_GT(sum_z2 / n, 0.2);
  EXPECT_GE(inside, n - 1);
}

// An orbit at constant height sees the floor code always from the same elevation: all its
// views' planes are parallel in the camera frame, which is Sturm and Maybank's degenerate case
// for planar calibration. The covariance must say so (far wider than with the upright codes).
TEST(SelfCalibrationTest, FloorCodeAloneIsNearlyDegenerateAndTheCovarianceSaysSo) {
  const SelfCalibration floor_only = SelfCalibrate(OrbitViews(true, 0.15, 7), SuppliedCamera(), {});
  const SelfCalibration all = SelfCalibrate(OrbitViews(false, 0.15, 7), SuppliedCamera(), {});
  ASSERT_TRUE(all.ok());
  if (floor_only.ok() || floor_only.status == SelfCalibrationStatus::kTooUncertain) {
    EXPECT_GT(std::sqrt(floor_only.covariance(0, 0)), 3.0 * std::sqrt(all.covariance(0, 0)));
    EXPECT_FALSE(floor_only.ok());  // and too uncertain to be used
  } else {
    EXPECT_EQ(floor_only.status, SelfCalibrationStatus::kIllConditioned);
  }
}

TEST(SelfCalibrationTest, ZhangClosedFormOnNoiseFreePinholeViews) {
  std::vector<CalibrationView> views = OrbitViews(false, 0.0, 3, 60);
  // Zhang ignores distortion: project again through a distortion-free camera.
  CameraModel pinhole = TrueCamera();
  pinhole.distortion = {0, 0, 0, 0, 0};
  for (CalibrationView& v : views) {
    const PnpResult pose = SolveMarkerPose(v.object, v.image, TrueCamera(), PnpMethod::kIppe);  // exact
    ASSERT_EQ(pose.status, PnpStatus::kOk);
    for (size_t i = 0; i < v.object.size(); ++i) v.image[i] = pinhole.Project(pose.T_camera_marker * v.object[i]);
  }
  CameraModel estimate = SuppliedCamera();
  ASSERT_TRUE(ZhangIntrinsics(views, &estimate));
  EXPECT_NEAR(estimate.fx / pinhole.fx, 1.0, 1e-3);
  EXPECT_NEAR(estimate.fy / pinhole.fy, 1.0, 1e-3);
  EXPECT_NEAR(estimate.cx, pinhole.cx, 1.0);
  EXPECT_NEAR(estimate.cy, pinhole.cy, 1.0);
}

TEST(SelfCalibrationTest, TooFewOrTooSparseViewsKeepTheSuppliedCamera) {
  std::vector<CalibrationView> views = OrbitViews(false, 0.15, 7, 1);
  ASSERT_LT(views.size(), 8u);
  SelfCalibration c = SelfCalibrate(views, SuppliedCamera(), {});
  EXPECT_EQ(c.status, SelfCalibrationStatus::kTooFewViews);
  EXPECT_EQ(c.camera.fx, SuppliedCamera().fx);
  // Data-zone views (4 points each) cannot calibrate.
  views = OrbitViews(false, 0.15, 7, 60);
  for (CalibrationView& v : views) {
    v.object.resize(4);
    v.image.resize(4);
  }
  c = SelfCalibrate(views, SuppliedCamera(), {});
  EXPECT_EQ(c.status, SelfCalibrationStatus::kTooFewViews);
  EXPECT_EQ(c.views_usable, 0);
}

TEST(SelfCalibrationTest, OutliersAreDroppedAndDoNotSpoilTheCalibration) {
  std::vector<CalibrationView> views = OrbitViews(false, 0.15, 9, 120);
  SelfCalibrationOptions options;
  options.max_views = 0;  // every view, so every corrupted point is in
  const SelfCalibration clean = SelfCalibrate(views, SuppliedCamera(), options);
  ASSERT_TRUE(clean.ok());
  std::mt19937_64 rng(4);
  int corrupted = 0;
  for (size_t v = 0; v < views.size(); v += 7) {
    views[v].image[rng() % views[v].image.size()] += Eigen::Vector2d(6.0, -5.0);
    ++corrupted;
  }
  const SelfCalibration c = SelfCalibrate(views, SuppliedCamera(), options);
  ASSERT_TRUE(c.ok());
  EXPECT_GE(c.points_dropped, corrupted);
  EXPECT_LT(c.points_dropped, corrupted + 20);
  // As good as the clean data: every parameter within 3 sigma of the truth.
  const Vector6d error = IntrinsicsVector(c.camera) - IntrinsicsVector(TrueCamera());
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(error[k]), 3.0 * std::sqrt(clean.covariance(k, k))) << k;
}

// Curled labels (every upright code bent 4 degrees towards its face, as paper_field's sheets):
// a flat-target calibration is biased; with each sheet's curvature estimated it is not.
TEST(SelfCalibrationTest, SheetCurlIsEstimatedAndNoLongerBiasesTheIntrinsics) {
  Flight flight;
  flight.bend_deg = 4.0;
  const std::vector<CalibrationView> views = OrbitViews(flight);
  const CameraModel truth = TrueCamera();
  SelfCalibrationOptions flat;
  flat.estimate_sheet_bend = false;
  const SelfCalibration with_curl = SelfCalibrate(views, SuppliedCamera(), {});
  const SelfCalibration without = SelfCalibrate(views, SuppliedCamera(), flat);
  ASSERT_TRUE(with_curl.ok());
  ASSERT_TRUE(without.ok());
  // Normalised errors: with the curl modelled every parameter lies within 3 sigma of the truth;
  // without it the calibration is confidently wrong somewhere.
  double worst_with = 0.0, worst_without = 0.0;
  const Vector6d e_with = IntrinsicsVector(with_curl.camera) - IntrinsicsVector(truth);
  const Vector6d e_without = IntrinsicsVector(without.camera) - IntrinsicsVector(truth);
  for (int k = 0; k < 6; ++k) {
    worst_with = std::max(worst_with, std::abs(e_with[k]) / std::sqrt(with_curl.covariance(k, k)));
    worst_without = std::max(worst_without, std::abs(e_without[k]) / std::sqrt(without.covariance(k, k)));
  }
  EXPECT_LT(worst_with, 3.0);
  EXPECT_GT(worst_without, 3.0);
  // Each upright sheet's curvature: bend_deg over the sheet's width, 1/m (the floor code is flat).
  const double curvature = 4.0 * M_PI / 180.0 / SheetWidthM(0.2);
  ASSERT_EQ(with_curl.sheet_curvature_per_m.size(), 11u);
  for (int sheet = 1; sheet < 11; ++sheet) {
    EXPECT_NEAR(with_curl.sheet_curvature_per_m[sheet], curvature, 0.25 * curvature) << sheet;
  }
  EXPECT_NEAR(with_curl.sheet_curvature_per_m[0], 0.0, 0.25 * curvature);
}

// A rolling shutter (27 ms, paper_field's) on an orbit: the readout is estimated from the
// views' motion, and the intrinsics are recovered; held at 0 they are biased.
TEST(SelfCalibrationTest, RollingShutterReadoutIsEstimatedFromTheFlightsMotion) {
  Flight flight;
  flight.readout_s = 0.027;
  flight.jitter = false;
  flight.frames = 200;
  const std::vector<CalibrationView> views = OrbitViews(flight);
  const CameraModel truth = TrueCamera();
  const SelfCalibration rs = SelfCalibrate(views, SuppliedCamera(), {});
  SelfCalibrationOptions global;
  global.estimate_readout = false;
  const SelfCalibration held = SelfCalibrate(views, SuppliedCamera(), global);
  ASSERT_TRUE(rs.ok());
  ASSERT_TRUE(held.ok());
  EXPECT_TRUE(rs.readout_estimated);
  EXPECT_FALSE(held.readout_estimated);
  EXPECT_GT(rs.readout_sd_s, 0.0);
  EXPECT_LT(std::abs(rs.readout_s - 0.027), std::max(3.0 * rs.readout_sd_s, 0.05 * 0.027));
  const Vector6d error_rs = IntrinsicsVector(rs.camera) - IntrinsicsVector(truth);
  const Vector6d error_held = IntrinsicsVector(held.camera) - IntrinsicsVector(truth);
  EXPECT_LT(std::abs(error_rs[0]) / truth.fx, 0.003);
  // The principal point is where an unmodelled shutter shows most (the rows shear sideways).
  EXPECT_LT(error_rs.segment<2>(2).norm(), 0.5 * error_held.segment<2>(2).norm());
  EXPECT_GT(held.rms_px, rs.rms_px);
}

// A short flight (60 frames, a fifth of the orbit) cannot calibrate fx to 0.5 %: the result is
// reported but the supplied camera is kept; allowed any uncertainty it is used.
TEST(SelfCalibrationTest, AShortFlightsUncertainCalibrationKeepsTheSuppliedCamera) {
  const std::vector<CalibrationView> views = OrbitViews(false, 0.15, 7, 60);
  const SelfCalibration c = SelfCalibrate(views, SuppliedCamera(), {});
  EXPECT_EQ(c.status, SelfCalibrationStatus::kTooUncertain);
  EXPECT_FALSE(c.ok());
  EXPECT_GT(std::sqrt(c.covariance(0, 0)), 0.005 * c.camera.fx);
  SelfCalibrationOptions lenient;
  lenient.max_focal_sd_rel = 1.0;
  const SelfCalibration used = SelfCalibrate(views, SuppliedCamera(), lenient);
  EXPECT_TRUE(used.ok());
  EXPECT_EQ(used.camera.fx, c.camera.fx);  // the same solve, only the verdict differs
}

TEST(SelfCalibrationTest, CheckNamesTheBadField) {
  SelfCalibrationOptions options;
  options.huber_px = 0.0;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "huber_px");
  }
  options = {};
  options.max_views = 3;
  EXPECT_THROW(options.Check(), OptionError);
  options = {};
  options.min_points_per_view = 4;
  EXPECT_THROW(options.Check(), OptionError);
}

}  // namespace
}  // namespace yardstick
