#include "foothold/simulation/localisation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

double Yaw(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Matrix2d Rot2(double a) {
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

// A planar pose (x, y, yaw) with height z.
struct Planar {
  Eigen::Vector2d xy;
  double yaw, z;
};

Planar PlanarOf(const Eigen::Isometry3d& X) {
  return {X.translation().head<2>(), Yaw(X.rotation()), X.translation().z()};
}

}  // namespace

std::string_view LocalisationName(Localisation localisation) {
  return EnumName(kLocalisationNames, localisation).value_or("unknown");
}

Localisation ParseLocalisation(std::string_view text, std::string_view what) {
  if (const std::optional<Localisation> l = ParseEnum(kLocalisationNames, text)) return *l;
  throw InputError(std::string(what) + ": unknown localisation '" + std::string(text) +
                   "'; expected " + JoinEnumNames(kLocalisationNames));
}

void OdometryModel::Validate() const {
  const auto check = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw UsageError(std::string("odometry option ") + name + " must be finite and >= 0, got " +
                       std::to_string(v));
    }
  };
  check(scale_sigma, "scale_sigma");
  check(yaw_drift_sigma_deg_per_m, "yaw_drift_sigma_deg_per_m");
  check(noise_per_m, "noise_per_m");
  check(yaw_noise_deg_per_m, "yaw_noise_deg_per_m");
  check(z_noise_per_m, "z_noise_per_m");
  check(tilt_noise_deg, "tilt_noise_deg");
}

PoseCovariance OdometryModel::IncrementCovariance(double length_m) const {
  const double L = std::max(0.0, length_m);
  const double noise = noise_per_m * L;
  const double yaw_noise = yaw_noise_deg_per_m * kRadPerDeg * L;
  const double tilt = tilt_noise_deg * kRadPerDeg;
  PoseDelta variance;
  variance << noise * noise, noise * noise, std::pow(z_noise_per_m * L, 2), tilt * tilt,
      tilt * tilt, yaw_noise * yaw_noise;
  return variance.asDiagonal();
}

PoseFilterOptions OdometryModel::FilterOptions() const {
  PoseFilterOptions o;
  o.odometry_scale_sigma = scale_sigma;
  o.odometry_yaw_drift_sigma_rad_per_m = yaw_drift_sigma_deg_per_m * kRadPerDeg;
  return o;
}

Eigen::Isometry3d PlanarError::Transform() const {
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  E.translation() = t;
  return E;
}

PlanarError PlanarError::FromTransform(const Eigen::Isometry3d& E) {
  return {E.translation(), Yaw(E.rotation())};
}

Odometry::Odometry(const OdometryModel& model, std::uint64_t seed) : model_(model), rng_(seed) {
  model_.Validate();
  CanonicalNormal n(rng_);
  scale_ = model_.scale_sigma * n();
  yaw_drift_per_m_ = model_.yaw_drift_sigma_deg_per_m * kRadPerDeg * n();
}

void Odometry::Move(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  const Planar a = PlanarOf(from), b = PlanarOf(to);
  // 1. The true increment in the trunk's frame at `from`, and its length.
  const Eigen::Vector2d d_B = Rot2(-a.yaw) * (b.xy - a.xy);
  const double length = d_B.norm();
  // 2. The measured increment: scaled, turned by the yaw drift, with noise.
  CanonicalNormal n(rng_);
  const double dyaw_error =
      yaw_drift_per_m_ * length + model_.yaw_noise_deg_per_m * kRadPerDeg * length * n();
  Eigen::Vector2d d_measured = (1.0 + scale_) * (Rot2(dyaw_error) * d_B);
  d_measured += model_.noise_per_m * length * Eigen::Vector2d(n(), n());
  const double dz_measured = (b.z - a.z) + model_.z_noise_per_m * length * n();
  // 3. The belief at `from` plus the measured increment, and the new error against `to`.
  const Eigen::Vector2d belief_a = Rot2(error_.yaw_rad) * a.xy + error_.t.head<2>();
  const double belief_a_yaw = a.yaw + error_.yaw_rad;
  const Eigen::Vector2d belief_b = belief_a + Rot2(belief_a_yaw) * d_measured;
  const double belief_b_yaw = belief_a_yaw + (b.yaw - a.yaw) + dyaw_error;
  const double belief_b_z = a.z + error_.t.z() + dz_measured;
  error_.yaw_rad = belief_b_yaw - b.yaw;
  error_.t.head<2>() = belief_b - Rot2(error_.yaw_rad) * b.xy;
  error_.t.z() = belief_b_z - b.z;
}

}  // namespace foothold
