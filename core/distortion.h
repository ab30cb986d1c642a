#pragma once

// OpenCV's radial-tangential distortion (k1 k2 p1 p2 k3) written once for any scalar type, so
// CameraModel (double) and the Ceres cost functions (ceres::Jet) share one polynomial, as
// COLMAP's sensor/models.h does. Header-only: the Jet instantiations live in the estimator.

#include <array>

namespace yardstick {

// Normalised image coordinates (x, y) = (X/Z, Y/Z) to distorted normalised coordinates.
// `coefficients` are k1 k2 p1 p2 k3. The order of operations is fixed: CameraModel::Project,
// the refinements and every stored frame depend on these exact bits. Constants enter as T(...)
// so a Jet sees the same values the double path computes (2 * p1 is formed in double).
template <typename T>
void DistortNormalised(const std::array<double, 5>& coefficients, const T& x, const T& y, T* x_distorted,
                       T* y_distorted) {
  const auto& [k1, k2, p1, p2, k3] = coefficients;
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (T(k1) + r2 * (T(k2) + r2 * T(k3)));
  *x_distorted = x * radial + T(2.0 * p1) * x * y + T(p2) * (r2 + T(2.0) * x * x);
  *y_distorted = y * radial + T(p1) * (r2 + T(2.0) * y * y) + T(2.0 * p2) * x * y;
}

}  // namespace yardstick
