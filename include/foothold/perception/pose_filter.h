#pragma once
/// @file
/// The robot's belief of its pose, fused from odometry and the camera's registrations: an
/// extended Kalman filter on SE(3) (docs/LOCALISATION.md, "The filter"). Section 6.2 of the paper:
/// "The TOF camera is the only sensor to construct the map and position it on the map"; the
/// paper gives no method. A registration constrains only some directions of the pose (a floor
/// fixes the height and the two tilts, a riser adds the position across it and the yaw): the
/// filter fuses it in those directions with its information, after a Mahalanobis gate, and keeps
/// the odometry's prediction in the others.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "foothold/io/frame_poses.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/pose_fusion.h"

namespace foothold {

// PoseCovariance, RequireCovariance (the pose list's convention: [dt; dw], translation first,
// applied on the left about the pose's own origin) and PoseDelta, ApplyPoseDelta,
// PoseDeltaBetween come from io/frame_poses.h and perception/pose_fusion.h.

/// Options of the filter. Not from the paper (ours, docs/LOCALISATION.md).
struct PoseFilterOptions {
  /// A measurement is refused when its innovation's squared Mahalanobis distance exceeds the
  /// chi-square quantile of this probability for its number of directions: 0.999, so a
  /// consistent measurement is refused once in a thousand.
  double gate_probability{0.999};
  /// The odometry's systematic errors, estimated with the pose when their 1-sigma priors are
  /// positive (0: not estimated): a scale error of the distance walked (a measured increment is
  /// (1 + scale) times the true one) and a yaw drift per metre walked [rad / m]. Both are
  /// constants of the walk (no process noise); the registrations make them observable.
  double odometry_scale_sigma{0.0};
  double odometry_yaw_drift_sigma_rad_per_m{0.0};
  /// Throws UsageError naming the bad option.
  void Validate() const;
};

/// What one measurement did to the belief.
struct PoseFilterUpdate {
  bool accepted{false};
  int directions{0};         ///< Directions the measurement constrained (0 to 6).
  double mahalanobis2{0.0};  ///< Squared Mahalanobis distance of its innovation.
  double gate{0.0};          ///< The gate: ChiSquareQuantile(gate_probability, directions).
  PoseDelta correction{PoseDelta::Zero()};  ///< The change of the belief, [dt; w].
  std::string reason;  ///< Why it was refused (one sentence), empty when accepted.
};

/// An extended Kalman filter of one pose X_W_B (the trunk, or any frame the caller tracks) with
/// its PoseCovariance.
class PoseFilter {
 public:
  /// Starts at X_W_B with `covariance`, symmetric positive semi-definite (a zero matrix: the pose
  /// that defines the map frame). Throws InputError/UsageError for bad input.
  PoseFilter(const Eigen::Isometry3d& X_W_B, const PoseCovariance& covariance,
             const PoseFilterOptions& options = {});

  /// Odometry: the pose moved by the measured increment X_Bold_Bnew, whose covariance
  /// `increment_covariance` is over the same six directions in the NEW body frame (the increment's
  /// error applied on the right: X_new = X_old X_Bold_Bnew (Exp(w) , dt) in B's axes). With the
  /// odometry's biases estimated, the increment is first corrected by them: its translation
  /// divided by (1 + scale), its rotation turned back by the yaw drift times its length. Throws
  /// InputError for a non-finite increment or a covariance that is not symmetric positive
  /// semi-definite.
  void Predict(const Eigen::Isometry3d& X_Bold_Bnew, const PoseCovariance& increment_covariance);

  /// A camera frame's registration. `r` registered the camera pose X_W_C (r.X_W_C) from the
  /// initial guess pose() * X_B_C; its information (r.information_matrix, `options`' units) is
  /// used in the directions it constrains (eigenvalue at least options.min_information). A
  /// rejected registration or one that constrains nothing changes nothing (accepted false).
  PoseFilterUpdate UpdateWithRegistration(const RegistrationResult& r,
                                          const Eigen::Isometry3d& X_B_C,
                                          const RegistrationOptions& options);

  /// A direct measurement of the whole pose with its covariance (e.g. a motion-capture fix, or the
  /// robot's own estimate).
  PoseFilterUpdate UpdateWithPose(const Eigen::Isometry3d& X_W_B_measured,
                                  const PoseCovariance& covariance);

  /// A measurement of roll and pitch from an inertial sensor (gravity), each with standard
  /// deviation `sigma_rad`: R's gravity direction R^T z is measured.
  PoseFilterUpdate UpdateWithGravity(const Eigen::Vector3d& gravity_up_in_B, double sigma_rad);

  /// The measurement z = H delta + v, v ~ N(0, noise), of the true pose's delta from the belief:
  /// gated, then fused (Joseph form). H is k x 6, k from 1 to 6.
  PoseFilterUpdate Update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z,
                          const Eigen::MatrixXd& noise);

  /// Remembers the belief now (a clone of the state) and returns its number, 0, 1, ...: the
  /// filter then keeps the cross-covariance between the belief and every clone through every
  /// prediction and update, so that RelativePositionCovariance is exact to first order.
  int Clone();
  /// Forgets the clones before `first` (their numbers stay unused).
  void ForgetClonesBefore(int first);
  /// The covariance of where the point p_W, placed by the clone `clone`'s pose (e.g. a map point
  /// measured then), lies relative to the belief now [m^2], 3 x 3 in world axes: Var(J_k d_k -
  /// J_now d_now) with J = [I, -[p - t]x] for each pose's delta d. UsageError for a forgotten or
  /// unknown clone.
  Eigen::Matrix3d RelativePositionCovariance(int clone, const Eigen::Vector3d& p_W) const;

  const Eigen::Isometry3d& pose() const { return X_W_B_; }
  /// The pose's covariance (the block of the pose in the filter's state).
  PoseCovariance covariance() const { return P_.topLeftCorner<6, 6>(); }
  /// The estimated odometry biases (0 unless estimated) and their standard deviations.
  double odometry_scale() const { return scale_; }
  double odometry_yaw_drift_rad_per_m() const { return yaw_drift_; }
  double odometry_scale_sigma() const { return std::sqrt(P_(6, 6)); }
  double odometry_yaw_drift_sigma_rad_per_m() const { return std::sqrt(P_(7, 7)); }

 private:
  using State = Eigen::Matrix<double, 8, 8>;  // pose [dt; w], scale, yaw drift
  struct StateClone {
    Eigen::Vector3d t_W;  // the pose's origin then
    State P;              // the state's covariance then
    State C;              // Cov(state now, state then)
  };
  PoseFilterOptions options_;
  std::vector<StateClone> clones_;
  int first_clone_{0};  // the number of clones_[0]
  Eigen::Isometry3d X_W_B_;
  double scale_{0.0};
  double yaw_drift_{0.0};
  State P_;
};

/// The information of a registration in PoseCovariance's directions, about the origin of the
/// tracked frame B (camera pose X_W_C = X_W_B X_B_C): its constrained eigen-directions as rows of
/// *H (k x 6) with their eigenvalues' inverse as the measurement noise (k x k, diagonal), so that
/// H delta_B predicts the registration's correction in scaled units. k = 0 when none is
/// constrained.
void RegistrationMeasurement(const RegistrationResult& r, const Eigen::Isometry3d& X_W_B,
                             const Eigen::Isometry3d& X_B_C, const RegistrationOptions& options,
                             Eigen::MatrixXd* H, Eigen::MatrixXd* noise);

}  // namespace foothold
