#include "estimator/position/reference_prior.h"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/option_error.h"

namespace yardstick {

bool ReferencePrior::enabled() const {
  return position_sd_m > 0.0 || height_sd_m > 0.0 || yaw_sd_deg > 0.0 || tilt_sd_deg > 0.0 || print_scale_sd > 0.0;
}

void ReferencePrior::Check() const {
  auto check = [](const char* field, double v, double max) {
    if (!(v >= 0.0) || !(v <= max)) {
      throw OptionError(field, "= " + std::to_string(v) + ": must lie in [0, " + std::to_string(max) + "]");
    }
  };
  check("position_sd_m", position_sd_m, 10.0);
  check("height_sd_m", height_sd_m, 10.0);
  check("yaw_sd_deg", yaw_sd_deg, 180.0);
  check("tilt_sd_deg", tilt_sd_deg, 90.0);
  check("print_scale_sd", print_scale_sd, 0.5);
}

ReferencePrior TypicalReferencePrior() {
  ReferencePrior prior;
  prior.position_sd_m = 0.005;
  prior.height_sd_m = 0.002;
  prior.yaw_sd_deg = 1.0;
  prior.tilt_sd_deg = 0.3;
  prior.print_scale_sd = 0.01;
  return prior;
}

ReferencePrior ParseReferencePrior(std::string_view text) {
  std::vector<double> values;
  std::stringstream in{std::string(text)};
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) {
      throw InputError("--reference-sd: '" + item + "' in '" + std::string(text) + "' is not a number");
    }
    values.push_back(v);
  }
  if (values.size() != 5) {
    throw InputError("--reference-sd: '" + std::string(text) +
                     "' needs 5 numbers: POS_M,HEIGHT_M,YAW_DEG,TILT_DEG,PRINT_SCALE");
  }
  ReferencePrior prior;
  prior.position_sd_m = values[0];
  prior.height_sd_m = values[1];
  prior.yaw_sd_deg = values[2];
  prior.tilt_sd_deg = values[3];
  prior.print_scale_sd = values[4];
  try {
    prior.Check();
  } catch (const OptionError& e) {
    throw InputError("--reference-sd: " + std::string(e.what()));
  }
  return prior;
}

Eigen::Matrix3d ReferencePriorCovariance(const ReferencePrior& prior, const Eigen::Vector3d& d) {
  constexpr double kRad = std::numbers::pi / 180.0;
  const double yaw = prior.yaw_sd_deg * kRad;
  // A tilt of sd s about a uniformly random horizontal axis: s^2 / 2 about each of x and y.
  const double tilt2 = 0.5 * std::pow(prior.tilt_sd_deg * kRad, 2);
  const Eigen::Vector3d yaw_motion = Eigen::Vector3d::UnitZ().cross(d);
  const Eigen::Vector3d tilt_x = Eigen::Vector3d::UnitX().cross(d), tilt_y = Eigen::Vector3d::UnitY().cross(d);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  covariance.diagonal() << prior.position_sd_m * prior.position_sd_m, prior.position_sd_m * prior.position_sd_m,
      prior.height_sd_m * prior.height_sd_m;
  covariance += yaw * yaw * yaw_motion * yaw_motion.transpose();
  covariance += tilt2 * (tilt_x * tilt_x.transpose() + tilt_y * tilt_y.transpose());
  // A code printed 1 + s too large is seen 1 + s too close: every offset shrinks by 1 / (1 + s).
  covariance += prior.print_scale_sd * prior.print_scale_sd * d * d.transpose();
  return covariance;
}

}  // namespace yardstick
