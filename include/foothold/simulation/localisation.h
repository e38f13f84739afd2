#pragma once
/// @file
/// Where the walking robot believes it is (docs/LOCALISATION.md). Section 6.2 of the paper: "The
/// TOF camera is the only sensor to construct the map and position it on the map." The belief
/// differs from the truth by a planar error E (belief = E * truth: a rotation by yaw about z,
/// then a translation); roll and pitch come from the trunk's inertial sensor and are taken as
/// exact.

#include <Eigen/Geometry>
#include <cstdint>
#include <string_view>

#include "foothold/base/enum_names.h"
#include "foothold/base/random.h"
#include "foothold/perception/pose_filter.h"

namespace foothold {

/// How the walk localises the robot.
enum class Localisation {
  kTruth,     ///< The simulator's true trunk pose (perfect localisation).
  kOdometry,  ///< The gait's motion with seeded drift (OdometryModel), never corrected.
  kCamera,    ///< Odometry as the prior, corrected by registering every camera frame to the map.
};

/// The names of the Localisation values, one per value, in the order messages list them.
inline constexpr EnumNameTable<Localisation, 3> kLocalisationNames{
    {{Localisation::kTruth, "truth"},
     {Localisation::kOdometry, "odometry"},
     {Localisation::kCamera, "camera"}}};

/// "truth", "odometry" or "camera".
std::string_view LocalisationName(Localisation localisation);
/// Parses "truth", "odometry" or "camera"; InputError naming `what` otherwise.
Localisation ParseLocalisation(std::string_view text, std::string_view what);

/// The drift of leg odometry (ours, docs/LOCALISATION.md; the paper gives none). Per trial a
/// scale error of the distance walked and a yaw drift per metre are drawn once; every increment
/// adds random noise in proportion to its length.
struct OdometryModel {
  double scale_sigma{0.03};               ///< Scale error of the distance walked, 1 sigma: 3 %.
  double yaw_drift_sigma_deg_per_m{2.0};  ///< Yaw drift per metre walked, 1 sigma [deg / m].
  double noise_per_m{0.01};         ///< Translation noise per axis per metre walked, 1 sigma [m/m].
  double yaw_noise_deg_per_m{0.5};  ///< Yaw noise per metre walked, 1 sigma [deg / m].
  double z_noise_per_m{0.005};      ///< Height noise per metre walked, 1 sigma [m / m].
  /// Roll and pitch change as the inertial sensor measures them; the filter lets them move by this
  /// much per increment, 1 sigma [deg], and the gravity update holds them.
  double tilt_noise_deg{0.1};
  /// Throws InputError naming the field for a negative or non-finite value.
  void Validate() const;
  /// The covariance of one measured increment of `length_m` [m] in the trunk's frame at its end
  /// (PoseFilter::Predict's convention: x, y, z, rotation about x, y, z): the random noise, in
  /// proportion to the length, and tilt_noise_deg on roll and pitch. The systematic parts (scale,
  /// yaw drift) are the filter's bias states (FilterOptions).
  PoseCovariance IncrementCovariance(double length_m) const;
  /// The filter that estimates the scale and the yaw drift with the pose, with this model's
  /// sigmas as their priors.
  PoseFilterOptions FilterOptions() const;
};

/// The inertial sensor's roll and pitch, 1 sigma [deg]: the walk takes them as exact; the filter
/// fuses them with this small deviation so that its covariance stays honest.
inline constexpr double kGravitySigmaDeg = 0.05;

/// The belief's planar error: belief = Transform() * truth.
struct PlanarError {
  Eigen::Vector3d t{Eigen::Vector3d::Zero()};  ///< Translation [m].
  double yaw_rad{0.0};                         ///< Rotation about z [rad].
  Eigen::Isometry3d Transform() const;
  /// The planar part of E (its translation and the rotation's yaw).
  static PlanarError FromTransform(const Eigen::Isometry3d& E);
};

/// Leg odometry with the drift of OdometryModel, seeded.
class Odometry {
 public:
  Odometry(const OdometryModel& model, std::uint64_t seed);
  /// The trunk moved (truth) from X_W_B `from` to `to`: the belief adds the measured increment.
  void Move(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to);
  /// The belief's error now.
  const PlanarError& error() const { return error_; }
  /// A correction (the camera's registration): the belief's error becomes `error`.
  void Correct(const PlanarError& error) { error_ = error; }

 private:
  OdometryModel model_;
  DeterministicRandom rng_;
  double scale_{0.0};            // drawn once
  double yaw_drift_per_m_{0.0};  // drawn once [rad / m]
  PlanarError error_;
};

}  // namespace foothold
