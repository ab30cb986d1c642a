#include "eval/score.h"
#include "tests/eval/truth_marker.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

namespace yardstick {
namespace {

using testing::Marker;

TEST(ScoreTest, OneSamplePerInventoryCode) {
  const std::vector<TruthMarker> truth = {
      Marker("G0", true, "YS1:G:0:+0:+0:+0:0:200", {0, 0, 0}), Marker("I0", false, "YS1:I:A", {1, 2, 0.5}),
      Marker("I1", false, "YS1:I:B", {3, 0, 1}), Marker("I2", false, "YS1:I:C", {0, 4, 1})};
  const auto at = [](const char* payload, const char* status, Eigen::Vector3d p) {
    EstimatedPosition e;
    e.payload = payload;
    e.status = status;
    e.position = p;
    return e;
  };
  const std::vector<EstimatedPosition> estimate = {at("YS1:I:A", "ok", {1, 2, 0.8}), at("YS1:I:B", "ok", {3, 0.4, 1}),
                                                   at("YS1:I:C", "no_cluster", {9, 9, 9}),
                                                   at("YS1:I:Z", "ok", {0, 0, 0})};
  const ScoreReport report = ScoreEstimate(truth, estimate);
  ASSERT_EQ(report.codes.size(), 3u);
  EXPECT_NEAR(*report.codes[0].error_m, 0.3, 1e-12);
  EXPECT_NEAR(*report.codes[1].error_m, 0.4, 1e-12);
  EXPECT_FALSE(report.codes[2].error_m.has_value());
  EXPECT_EQ(report.codes[2].status, "no_cluster");
  EXPECT_EQ(report.unknown_payloads, 1);
  EXPECT_EQ(report.errors.count, 2);
  EXPECT_NEAR(report.errors.mean, 0.35, 1e-12);
  EXPECT_NEAR(report.errors.sd, std::sqrt(0.005), 1e-12);
}

TEST(ScoreTest, CodesMissingFromTheEstimateAreNotSeen) {
  const ScoreReport report = ScoreEstimate({Marker("I0", false, "YS1:I:A", {1, 0, 0})}, {});
  ASSERT_EQ(report.codes.size(), 1u);
  EXPECT_EQ(report.codes[0].status, "not_seen");
  EXPECT_EQ(report.errors.count, 0);
}

TEST(ScoreTest, Quantiles) {
  const ErrorStats stats = ComputeErrorStats({4, 1, 3, 2, 5});
  EXPECT_DOUBLE_EQ(stats.median, 3);
  EXPECT_DOUBLE_EQ(stats.max, 5);
  EXPECT_NEAR(stats.p90, 4.6, 1e-12);
}

TEST(ScoreTest, MahalanobisOfTheTrueErrorUnderTheCovariance) {
  const std::vector<TruthMarker> truth = {Marker("I0", false, "YS1:I:A", {1, 2, 0.5}),
                                          Marker("I1", false, "YS1:I:B", {3, 0, 1})};
  EstimatedPosition a;
  a.payload = "YS1:I:A";
  a.status = "ok";
  a.position = Eigen::Vector3d(1.002, 2, 0.5);  // 2 mm off along x
  a.has_covariance = true;
  a.covariance = Eigen::Vector3d(1e-6, 4e-6, 9e-6).asDiagonal();  // sigma_x = 1 mm
  EstimatedPosition b;
  b.payload = "YS1:I:B";
  b.status = "ok";
  b.position = Eigen::Vector3d(3, 0, 1);
  const ScoreReport report = ScoreEstimate(truth, {a, b});
  ASSERT_TRUE(report.codes[0].mahalanobis2.has_value());
  EXPECT_NEAR(*report.codes[0].mahalanobis2, 4.0, 1e-9);
  EXPECT_LE(*report.codes[0].mahalanobis2, kChiSquare3Dof95);
  EXPECT_FALSE(report.codes[1].mahalanobis2.has_value());  // no covariance
}

}  // namespace
}  // namespace yardstick

namespace yardstick {
namespace {

// A reference code 1 degree off its payload's yaw and printed 1% too large: a code 2 m out along
// x is floored where a perfect estimator would put it, about 2 m x 0.0175 sideways and 2 cm in.
TEST(ScoreTest, ReferenceFloorOfASurveyedCodeOffItsPayload) {
  TruthMarker ground = testing::Marker("G0", true, "YS1:G:0:+0:+0:+0:0:200", {0, 0, 0});
  ground.T_world_marker.linear() = Eigen::AngleAxisd(M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ground.side_m = 0.202;
  const TruthMarker code = testing::Marker("I0", false, "YS1:I:A", {2, 0, 0});
  EstimatedPosition e;
  e.payload = "YS1:I:A";
  e.status = "ok";
  e.position = {2, 0.01, 0};
  const ScoreReport report = ScoreEstimate({ground, code}, {e});
  ASSERT_TRUE(report.codes[0].reference_floor_m.has_value());
  const Eigen::Vector3d floored(2.0 * std::cos(M_PI / 180.0) / 1.01, -2.0 * std::sin(M_PI / 180.0) / 1.01, 0.0);
  EXPECT_NEAR(*report.codes[0].reference_floor_m, (floored - Eigen::Vector3d(2, 0, 0)).norm(), 1e-9);
  ASSERT_TRUE(report.reference_floor.has_value());
  EXPECT_EQ(report.reference_floor->count, 1);
  EXPECT_NE(ScoreTable(report).find("reference floor"), std::string::npos);
  EXPECT_TRUE(ScoreReportJson(report).contains("reference_floor_m"));
  // A reference exactly where its payload says has no floor.
  const ScoreReport exact =
      ScoreEstimate({testing::Marker("G0", true, "YS1:G:0:+0:+0:+0:0:200", {0, 0, 0}), code}, {e});
  EXPECT_FALSE(exact.codes[0].reference_floor_m.has_value());
  EXPECT_FALSE(exact.reference_floor.has_value());
}

}  // namespace
}  // namespace yardstick
