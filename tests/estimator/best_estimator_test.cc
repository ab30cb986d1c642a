// The estimator beyond the paper (docs/design/best-estimator.md): O(n) rays, pose disambiguation,
// pattern-point PnP, Ceres refinement, reprojection position and calibrated covariances.
// Pure math on synthetic data, seeded.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/error.h"
#include "core/marker_geometry.h"
#include "estimator/estimate_io.h"
#include "estimator/pose/pnp.h"
#include "estimator/pose/pose_ambiguity.h"
#include "estimator/pose/pose_refinement.h"
#include "estimator/position/ray_least_squares.h"
#include "estimator/position/triangulation.h"
#include "estimator/position_estimator.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

constexpr double kChi2_3dof_95 = 7.815;

std::vector<Ray> RaysAt(const Eigen::Vector3d& target, int n, double angle_noise, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const double a = -0.6 + 1.2 * i / std::max(1, n - 1);
    Ray ray;
    ray.origin = Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 1.3);
    Eigen::Vector3d d = (target - ray.origin).normalized();
    // Perturb perpendicular to d by angle_noise radians per axis.
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    d = (d + angle_noise * (g(rng) * u + g(rng) * v)).normalized();
    ray.direction = d;
    rays.push_back(ray);
  }
  return rays;
}

TEST(RayLeastSquaresTest, ExactOnExactRays) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  const RayLeastSquaresResult r = NearestPointToRays(RaysAt(target, 50, 0.0, rng));
  ASSERT_TRUE(r.valid);
  EXPECT_LT((r.position - target).norm(), 1e-12);
  EXPECT_LT(r.covariance.norm(), 1e-20);
}

TEST(RayLeastSquaresTest, AgreesWithPairwiseOnNoisyRays) {
  std::mt19937_64 rng(2);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  double ls = 0.0, pairwise = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Ray> rays = RaysAt(target, 100, 1e-3, rng);
    const RayLeastSquaresResult r = NearestPointToRays(rays);
    const TriangulationResult t = TriangulateRays(rays, {});
    ASSERT_TRUE(r.valid && t.valid);
    EXPECT_LT((r.position - t.position).norm(), 0.02);
    ls += (r.position - target).norm();
    pairwise += (t.position - target).norm();
  }
  EXPECT_LE(ls, 1.05 * pairwise);  // equal or better accuracy on average
}

TEST(RayLeastSquaresTest, DegenerateAndHuberAgainstOutliers) {
  std::vector<Ray> parallel(5);
  for (int i = 0; i < 5; ++i) parallel[i] = {Eigen::Vector3d(0, i, 0), Eigen::Vector3d::UnitX()};
  EXPECT_FALSE(NearestPointToRays(parallel).valid);
  EXPECT_FALSE(NearestPointToRays({}).valid);
  std::mt19937_64 rng(3);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  std::vector<Ray> rays = RaysAt(target, 60, 5e-4, rng);
  for (int i = 0; i < 6; ++i)
    rays[i * 10].direction = (rays[i * 10].direction + Eigen::Vector3d(0, 0.02, 0)).normalized();
  EXPECT_LT((NearestPointToRays(rays).position - target).norm(), 0.01);
  RayLeastSquaresOptions bad;
  bad.iterations = -1;
  EXPECT_THROW(NearestPointToRays(rays, bad), InputError);
}

// The covariance is calibrated: Monte Carlo over seeded noisy rays, the share of true errors
// inside the 95% ellipsoid lies in a band around 95%.
TEST(RayLeastSquaresTest, CovarianceCoverage) {
  std::mt19937_64 rng(4);
  const Eigen::Vector3d target(-2.2, 0.3, 0.8);
  int inside = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const RayLeastSquaresResult r = NearestPointToRays(RaysAt(target, 40, 2e-3, rng));
    ASSERT_TRUE(r.valid);
    const Eigen::Vector3d e = r.position - target;
    inside += e.dot(r.covariance.ldlt().solve(e)) <= kChi2_3dof_95;
  }
  const double share = static_cast<double>(inside) / trials;
  EXPECT_GT(share, 0.90);
  EXPECT_LT(share, 0.99);
}

// A camera over the ground code: both IPPE solutions and their reprojection errors.
struct Sequence {
  std::vector<PoseChoiceFrame> frames;
  std::vector<int> truth;  // index of the true pose
};

Sequence FlippedSequence() {
  // The true pose tilts smoothly; its mirror (the planar ambiguity) tilts the other way. Every
  // fifth frame the wrong one reprojects a hair better, as noise makes it in near-affine views.
  Sequence s;
  for (int f = 0; f < 60; ++f) {
    const double tilt = 0.3 + 0.004 * f;
    const Pose truth =
        Pose(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.01 * f, Eigen::Vector3d::UnitZ()));
    const Pose mirror = Pose(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(0.01 * f, Eigen::Vector3d::UnitZ()));
    PoseChoiceFrame frame;
    frame.frame_index = f;
    const bool wrong_first = f % 5 == 2;
    frame.T_world_camera = wrong_first ? std::vector<Pose>{mirror, truth} : std::vector<Pose>{truth, mirror};
    frame.rms_px = {0.30, 0.31};
    s.truth.push_back(wrong_first ? 1 : 0);
    s.frames.push_back(frame);
  }
  return s;
}

TEST(PoseAmbiguityTest, PicksTheTrueSolutionOnAFlippedSequence) {
  const Sequence s = FlippedSequence();
  const std::vector<int> chosen = ChoosePoseSolutions(s.frames, {});
  EXPECT_EQ(chosen, s.truth);
  // A clear reprojection difference wins over continuity.
  Sequence clear = FlippedSequence();
  clear.frames[10].rms_px = {0.3, 5.0};
  clear.frames[10].T_world_camera = {clear.frames[10].T_world_camera[1], clear.frames[10].T_world_camera[0]};
  EXPECT_EQ(ChoosePoseSolutions(clear.frames, {})[10], 0);
}

TEST(PoseAmbiguityTest, IppeGivesBothSolutions) {
  const CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.6, 0.4, 1.3), Eigen::Vector3d(-0.3, 0, 0));
  CodeDetection code;
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code));
  const Correspondences c = KeypointCorrespondences(code, KeypointSet::kDataZone, 0.2);
  const PnpCandidates candidates = SolveMarkerPoseCandidates(c.object, c.image, camera, PnpMethod::kIppe);
  ASSERT_EQ(candidates.status, PnpStatus::kOk);
  ASSERT_EQ(candidates.solutions.size(), 2u);
  const Pose truth = T_world_camera.inverse(Eigen::Isometry);
  EXPECT_LT(RotationAngle(candidates.solutions[0].T_camera_marker.linear(), truth.linear()), 1e-8);
  EXPECT_GT(RotationAngle(candidates.solutions[1].T_camera_marker.linear(), truth.linear()), 1e-3);
  EXPECT_LE(candidates.solutions[0].rms_reprojection_px, candidates.solutions[1].rms_reprojection_px);
}

// Pattern points of a 29-module symbol: the finder centres, rings and timing modules.
std::vector<Eigen::Vector2d> PatternModules() {
  std::vector<Eigen::Vector2d> m;
  for (const auto& [c, r] : std::vector<std::pair<double, double>>{{3, 3}, {25, 3}, {3, 25}}) {
    for (int dc = -3; dc <= 3; dc += 3) {
      for (int dr = -3; dr <= 3; dr += 3) m.emplace_back(c + dc, r + dr);
    }
  }
  for (int k = 8; k <= 20; k += 2) {
    m.emplace_back(k, 6);
    m.emplace_back(6, k);
  }
  return m;
}

void AddPatternPoints(const CameraModel& camera, const Pose& T_camera_marker, double side_m, double noise,
                      std::mt19937_64& rng, CodeDetection& code) {
  std::normal_distribution<double> g(0.0, 1.0);
  code.pattern_points.clear();
  for (const Eigen::Vector2d& m : PatternModules()) {
    PatternPoint p;
    p.module = m;
    p.pixel = camera.Project(T_camera_marker * ModuleCentreInMarker(side_m, m.x(), m.y())) +
              noise * Eigen::Vector2d(g(rng), g(rng));
    code.pattern_points.push_back(p);
  }
}

TEST(PatternPnpTest, ExactPatternPointsAndFallback) {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0, 0, 0};
  const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.6, 0.4, 1.3), Eigen::Vector3d(-0.3, 0, 0));
  const Pose truth = T_world_camera.inverse(Eigen::Isometry);
  CodeDetection code;
  ASSERT_TRUE(testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code));
  EXPECT_EQ(KeypointCorrespondences(code, KeypointSet::kPatterns, 0.2).object.size(), 4u);  // fallback: data zone
  std::mt19937_64 rng(5);
  AddPatternPoints(camera, truth, 0.2, 0.0, rng, code);
  const Correspondences c = KeypointCorrespondences(code, KeypointSet::kPatterns, 0.2);
  EXPECT_EQ(c.object.size(), 4 + PatternModules().size());  // data zone + pattern points
  const PnpResult r = SolveMarkerPose(c.object, c.image, camera, PnpMethod::kIppe);
  ASSERT_EQ(r.status, PnpStatus::kOk);
  EXPECT_LT((r.T_camera_marker.matrix() - truth.matrix()).norm(), 1e-9);
}

// Ceres refinement in raw pixels reduces the pose error of IPPE on noisy projections.
TEST(PoseRefinementTest, ReducesPoseErrorOnNoisyProjections) {
  CameraModel camera = CameraModel::FromFieldOfView(1440, 1440, 70.0);
  camera.distortion = {-0.05, 0.01, 0, 0, 0};
  std::mt19937_64 rng(6);
  double before = 0.0, after = 0.0;
  int inside = 0, trials = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double a = trial * 0.1;
    const Pose T_world_camera = testing::LookAt(Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 1.3),
                                                Eigen::Vector3d(-1.6 * std::cos(a), -1.6 * std::sin(a), 0));
    const Pose truth = T_world_camera.inverse(Eigen::Isometry);
    CodeDetection code;
    if (!testing::ProjectMarker(camera, T_world_camera, Pose::Identity(), 0.2, code)) continue;
    AddPatternPoints(camera, truth, 0.2, 0.3, rng, code);
    code.quad = {code.pattern_points[0].pixel, code.pattern_points[1].pixel, code.pattern_points[2].pixel,
                 code.pattern_points[3].pixel};  // only pattern points matter here
    std::vector<Eigen::Vector3d> object;
    std::vector<Eigen::Vector2d> image;
    for (const PatternPoint& p : code.pattern_points) {
      object.push_back(ModuleCentreInMarker(0.2, p.module.x(), p.module.y()));
      image.push_back(p.pixel);
    }
    // IPPE on undistorted pixels, then Ceres on raw ones.
    const PnpResult ippe = SolveMarkerPose(object, image, camera, PnpMethod::kIppe);
    ASSERT_EQ(ippe.status, PnpStatus::kOk);
    const PoseRefinement refined = RefineMarkerPose(object, image, camera, ippe.T_camera_marker, {});
    ASSERT_TRUE(refined.ok);
    const Eigen::Vector3d p_truth = CameraPositionInMarker(truth);
    before += (CameraPositionInMarker(ippe.T_camera_marker) - p_truth).norm();
    after += (CameraPositionInMarker(refined.T_camera_marker) - p_truth).norm();
    // The covariance (scaled by the known noise) covers the translation error.
    const Matrix6d cov = 0.09 * refined.information_inverse;
    const Eigen::Vector3d dt = refined.T_camera_marker.translation() - truth.translation();
    inside += dt.dot(cov.block<3, 3>(3, 3).ldlt().solve(dt)) <= kChi2_3dof_95;
    ++trials;
  }
  ASSERT_GT(trials, 40);
  EXPECT_LT(after, before);
  EXPECT_GT(static_cast<double>(inside) / trials, 0.85);
}

// The back half with every switch on a noisy synthetic flight: accurate, and the reported
// covariance covers the true error (Monte Carlo over seeds, 3 codes each).
TEST(BestEstimatorTest, AccurateAndCalibratedOnSyntheticFlights) {
  int inside = 0, located = 0;
  double error_best = 0.0, error_paper = 0.0;
  for (uint32_t seed = 1; seed <= 25; ++seed) {
    testing::SyntheticScene scene;
    scene.camera.distortion = {-0.05, 0.01, 0, 0, 0};
    scene.T_world_camera = testing::OrbitPoses(60, 0.8, 1.3, -45.0, 90.0, 1.6);
    scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)},
                       {"YS1:I:B", Eigen::Vector3d(-2.0, 0.6, 0.4)},
                       {"YS1:I:C", Eigen::Vector3d(-2.3, -0.5, 1.2)}};
    scene.pixel_noise = 0.3;
    scene.seed = seed;
    const DetectionsHeader header = testing::SyntheticHeader(scene);
    const auto frames = testing::SyntheticDetections(scene);
    EstimatorOptions paper;
    paper.keypoints = KeypointSet::kDataZone;
    EstimatorOptions best = paper;
    ApplyMethodPreset("best", best);
    const EstimateResult rp = EstimatePositions(header, frames, paper);
    const EstimateResult rb = EstimatePositions(header, frames, best);
    ASSERT_EQ(rb.inventory.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const testing::SyntheticInventory& truth = scene.inventory[i];
      ASSERT_EQ(rb.inventory[i].payload, truth.payload);
      if (rb.inventory[i].status != InventoryStatus::kOk || rp.inventory[i].status != InventoryStatus::kOk) continue;
      ASSERT_TRUE(rb.inventory[i].has_covariance);
      const Eigen::Vector3d e = rb.inventory[i].position - truth.position;
      inside += e.dot(rb.inventory[i].covariance.ldlt().solve(e)) <= kChi2_3dof_95;
      ++located;
      error_best += e.norm();
      error_paper += (rp.inventory[i].position - truth.position).norm();
    }
  }
  ASSERT_GT(located, 60);
  EXPECT_LT(error_best, error_paper);
  const double share = static_cast<double>(inside) / located;
  EXPECT_GT(share, 0.85) << share;
  EXPECT_LE(share, 1.0);
}

TEST(BestEstimatorTest, PresetsAndParsing) {
  EstimatorOptions o;
  ApplyMethodPreset("best", o);
  EXPECT_EQ(o.position, PositionMethod::kReprojection);
  EXPECT_TRUE(o.disambiguate_pose && o.refine_pose);
  EXPECT_EQ(o.keypoints, KeypointSet::kPatterns);
  ApplyMethodPreset("paper", o);
  EXPECT_EQ(o.position, PositionMethod::kPairwise);
  EXPECT_FALSE(o.disambiguate_pose || o.refine_pose);
  EXPECT_THROW(ApplyMethodPreset("magic", o), InputError);
  EXPECT_THROW(ParsePositionMethod("midpoint"), InputError);
  EXPECT_EQ(ParseKeypointSet("patterns"), KeypointSet::kPatterns);
}

TEST(BestEstimatorTest, EstimateJsonRoundTripWithCovariance) {
  testing::SyntheticScene scene;
  scene.T_world_camera = testing::OrbitPoses(40, 0.8, 1.3, -45.0, 90.0, 1.6);
  scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.0, 0.8)}};
  scene.pixel_noise = 0.3;
  const DetectionsHeader header = testing::SyntheticHeader(scene);
  const auto frames = testing::SyntheticDetections(scene);
  EstimatorOptions options;
  options.position = PositionMethod::kRays;
  const EstimateResult result = EstimatePositions(header, frames, options);
  ASSERT_TRUE(result.inventory.at(0).has_covariance);
  const std::string path = ::testing::TempDir() + "best_estimator_roundtrip_" + std::to_string(::getpid()) + ".json";
  WriteEstimateJson(path, header, options, result);
  const std::vector<EstimatedPosition> read = ReadEstimatedPositions(path);
  ASSERT_EQ(read.size(), 1u);
  ASSERT_TRUE(read[0].has_covariance);
  EXPECT_EQ(read[0].covariance, result.inventory[0].covariance);  // 17 significant digits
  EXPECT_EQ(read[0].position, result.inventory[0].position);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace yardstick

namespace yardstick {
namespace {

// A code seen in a few frames over a short arc: the rays barely converge, so depth is poorly
// determined; the code's own PnP distance (its side known) pins it down.
TEST(BestEstimatorTest, OwnCodePoseFixesShortBaselines) {
  double fused = 0.0, rays_only = 0.0;
  int located = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    testing::SyntheticScene scene;
    scene.T_world_camera = testing::OrbitPoses(6, 0.8, 1.3, -3.0, 6.0, 1.6);
    scene.inventory = {{"YS1:I:A", Eigen::Vector3d(-2.2, 0.1, 0.8)}};
    scene.pixel_noise = 0.1;
    scene.seed = seed;
    const DetectionsHeader header = testing::SyntheticHeader(scene);
    const auto frames = testing::SyntheticDetections(scene);
    EstimatorOptions options;
    ApplyMethodPreset("best", options);
    options.keypoints = KeypointSet::kDataZone;
    options.inventory_side_m = testing::kInventorySideM;
    const EstimateResult with = EstimatePositions(header, frames, options);
    options.fuse_code_pose = false;
    const EstimateResult without = EstimatePositions(header, frames, options);
    if (with.inventory[0].status != InventoryStatus::kOk || without.inventory[0].status != InventoryStatus::kOk)
      continue;
    fused += (with.inventory[0].position - scene.inventory[0].position).norm();
    rays_only += (without.inventory[0].position - scene.inventory[0].position).norm();
    ++located;
  }
  ASSERT_GE(located, 8);
  EXPECT_LT(fused, 0.5 * rays_only) << fused / located << " vs " << rays_only / located << " m";
}

TEST(BestEstimatorTest, OwnCodePoseOptionsAreChecked) {
  EstimatorOptions options;
  options.fuse_code_pose = true;  // with the paper's pairwise position: refused
  EXPECT_THROW(options.Check(), InputError);
  options.position = PositionMethod::kReprojection;
  EXPECT_NO_THROW(options.Check());
  options.inventory_side_m = 0.0;
  EXPECT_THROW(options.Check(), InputError);
  options.inventory_side_m = 0.2;
  options.position = PositionMethod::kPairwise;
  options.fuse_code_pose = false;
  options.reprojection_consensus = true;  // also needs the reprojection position
  EXPECT_THROW(options.Check(), InputError);
  ApplyMethodPreset("best", options);
  EXPECT_TRUE(options.fuse_code_pose && options.reprojection_consensus && options.references.all_references);
  ApplyMethodPreset("paper", options);
  EXPECT_FALSE(options.fuse_code_pose || options.reprojection_consensus || options.references.all_references);
}

}  // namespace
}  // namespace yardstick
