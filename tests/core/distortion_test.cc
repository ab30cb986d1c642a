#include "core/distortion.h"

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "core/camera.h"

namespace yardstick {
namespace {

constexpr std::array<double, 5> kCoefficients = {-0.12, 0.03, 0.001, -0.0005, -0.004};

TEST(DistortionTest, ZeroCoefficientsLeaveThePointAlone) {
  double xd = 0.0, yd = 0.0;
  DistortNormalised<double>({0, 0, 0, 0, 0}, 0.31, -0.27, &xd, &yd);
  EXPECT_EQ(xd, 0.31);
  EXPECT_EQ(yd, -0.27);
}

TEST(DistortionTest, RadialAndTangentialTermsFollowOpenCv) {
  // r^2 = 0.25: radial only, (1 + k1 r^2) scales the point.
  double xd = 0.0, yd = 0.0;
  DistortNormalised<double>({-0.1, 0, 0, 0, 0}, 0.3, 0.4, &xd, &yd);
  EXPECT_NEAR(xd, 0.3 * 0.975, 1e-15);
  EXPECT_NEAR(yd, 0.4 * 0.975, 1e-15);
  // k2 and k3 multiply r^4 and r^6.
  DistortNormalised<double>({0, 0.2, 0, 0, 0.4}, 0.3, 0.4, &xd, &yd);
  EXPECT_NEAR(xd, 0.3 * (1 + 0.2 * 0.0625 + 0.4 * 0.015625), 1e-15);
  // p1: x + 2 p1 x y, y + p1 (r^2 + 2 y^2); p2: x + p2 (r^2 + 2 x^2), y + 2 p2 x y.
  DistortNormalised<double>({0, 0, 0.01, 0, 0}, 0.3, 0.4, &xd, &yd);
  EXPECT_NEAR(xd, 0.3 + 2 * 0.01 * 0.12, 1e-15);
  EXPECT_NEAR(yd, 0.4 + 0.01 * (0.25 + 0.32), 1e-15);
  DistortNormalised<double>({0, 0, 0, 0.01, 0}, 0.3, 0.4, &xd, &yd);
  EXPECT_NEAR(xd, 0.3 + 0.01 * (0.25 + 0.18), 1e-15);
  EXPECT_NEAR(yd, 0.4 + 2 * 0.01 * 0.12, 1e-15);
}

// CameraModel projects through the same polynomial, bit for bit.
TEST(DistortionTest, CameraModelUsesIt) {
  CameraModel camera;
  camera.distortion = kCoefficients;
  for (double x = -0.6; x <= 0.6; x += 0.2) {
    for (double y = -0.5; y <= 0.5; y += 0.25) {
      double xd = 0.0, yd = 0.0;
      DistortNormalised(kCoefficients, x, y, &xd, &yd);
      const Eigen::Vector2d d = camera.Distort({x, y});
      EXPECT_EQ(d.x(), xd);
      EXPECT_EQ(d.y(), yd);
    }
  }
}

// The Ceres cost functions see the double path's values exactly, and derivatives that match
// finite differences.
TEST(DistortionTest, JetsCarryTheDoubleValuesAndTheirDerivatives) {
  using Jet = ceres::Jet<double, 2>;
  const double x = 0.37, y = -0.21;
  double xd = 0.0, yd = 0.0;
  DistortNormalised(kCoefficients, x, y, &xd, &yd);
  Jet jx, jy;
  DistortNormalised(kCoefficients, Jet(x, 0), Jet(y, 1), &jx, &jy);
  EXPECT_EQ(jx.a, xd);
  EXPECT_EQ(jy.a, yd);
  const double h = 1e-7;
  double xp = 0.0, yp = 0.0, xm = 0.0, ym = 0.0;
  DistortNormalised(kCoefficients, x + h, y, &xp, &yp);
  DistortNormalised(kCoefficients, x - h, y, &xm, &ym);
  EXPECT_NEAR(jx.v[0], (xp - xm) / (2 * h), 1e-7);
  EXPECT_NEAR(jy.v[0], (yp - ym) / (2 * h), 1e-7);
  DistortNormalised(kCoefficients, x, y + h, &xp, &yp);
  DistortNormalised(kCoefficients, x, y - h, &xm, &ym);
  EXPECT_NEAR(jx.v[1], (xp - xm) / (2 * h), 1e-7);
  EXPECT_NEAR(jy.v[1], (yp - ym) / (2 * h), 1e-7);
}

}  // namespace
}  // namespace yardstick
