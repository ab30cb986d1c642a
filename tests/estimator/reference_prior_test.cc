// The reference code's survey and print tolerances as a covariance prior
// (estimator/position/reference_prior.h).
#include "estimator/position/reference_prior.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/error.h"

namespace yardstick {
namespace {

// Monte Carlo against the exact effect: a reference code truly at T (position, yaw, tilt about
// a random horizontal axis) and printed 1 + s too large, surveyed at the origin, flat and true
// to size, makes a perfect estimator place a code at p where S(1 / (1 + s)) T^-1 p is.
TEST(ReferencePriorTest, MatchesTheExactEffectOfDrawnSurveyErrors) {
  const ReferencePrior prior = TypicalReferencePrior();
  const Eigen::Vector3d p(2.1, -0.7, 1.1);  // a code on a rack 2.2 m away
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> azimuth(0.0, 2.0 * M_PI);
  constexpr double kRad = M_PI / 180.0;
  const int n = 20000;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double a = azimuth(rng);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        (Eigen::AngleAxisd(prior.yaw_sd_deg * kRad * gauss(rng), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(prior.tilt_sd_deg * kRad * gauss(rng), Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)))
            .toRotationMatrix();
    T.translation() << prior.position_sd_m * gauss(rng), prior.position_sd_m * gauss(rng),
        prior.height_sd_m * gauss(rng);
    const double s = prior.print_scale_sd * gauss(rng);
    const Eigen::Vector3d estimate = (T.inverse() * p) / (1.0 + s);
    const Eigen::Vector3d e = estimate - p;
    sample += e * e.transpose() / n;
  }
  const Eigen::Matrix3d model = ReferencePriorCovariance(prior, p);
  // Same size (trace within 5%) and same shape (each entry within 10% of the largest).
  EXPECT_NEAR(model.trace() / sample.trace(), 1.0, 0.05);
  EXPECT_LT((model - sample).cwiseAbs().maxCoeff(), 0.1 * sample.cwiseAbs().maxCoeff());
}

TEST(ReferencePriorTest, NoToleranceNoCovariance) {
  const ReferencePrior none;
  EXPECT_FALSE(none.enabled());
  EXPECT_EQ(ReferencePriorCovariance(none, Eigen::Vector3d(2, 1, 1)), Eigen::Matrix3d::Zero());
  // At the reference code itself only its position tolerance remains.
  const Eigen::Matrix3d at_code = ReferencePriorCovariance(TypicalReferencePrior(), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(at_code(0, 0), 0.005 * 0.005);
  EXPECT_DOUBLE_EQ(at_code(2, 2), 0.002 * 0.002);
}

TEST(ReferencePriorTest, ParseNamesTheFlagAndTheItem) {
  const ReferencePrior p = ParseReferencePrior("0.005,0.002,1,0.3,0.01");
  EXPECT_DOUBLE_EQ(p.yaw_sd_deg, 1.0);
  EXPECT_DOUBLE_EQ(p.print_scale_sd, 0.01);
  EXPECT_FALSE(ParseReferencePrior("0,0,0,0,0").enabled());
  for (const char* bad : {"0.005,0.002,1,0.3", "0.005,x,1,0.3,0.01", "0.005,,1,0.3,0.01", "0.005,0.002,1,0.3,-1"}) {
    try {
      ParseReferencePrior(bad);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--reference-sd"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace yardstick
