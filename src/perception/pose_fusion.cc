#include "foothold/perception/pose_fusion.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "foothold/base/geometry.h"
#include "foothold/perception/pose_filter.h"

namespace foothold {

PoseDelta PoseDeltaBetween(const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X) {
  const Eigen::AngleAxisd w(X.linear() * X0.linear().transpose());
  PoseDelta delta;
  delta << X.translation() - X0.translation(), w.angle() * w.axis();
  return delta;
}

Eigen::Isometry3d ApplyPoseDelta(const Eigen::Isometry3d& X0, const PoseDelta& delta) {
  const Eigen::Vector3d w = delta.tail<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d R = angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                        : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * X0.linear();
  X.translation() = X0.translation() + delta.head<3>();
  return X;
}

PoseCovariance RegistrationInformation(const RegistrationResult& registration,
                                       const RegistrationOptions& options) {
  options.Validate();
  if (!registration.accepted) return PoseCovariance::Zero();
  // The registration as PoseFilter measures it, about the camera's own origin (B = C).
  Eigen::MatrixXd H, noise;
  RegistrationMeasurement(registration, registration.X_W_C, Eigen::Isometry3d::Identity(), options,
                          &H, &noise);
  PoseCovariance information = PoseCovariance::Zero();
  for (int k = 0; k < H.rows(); ++k) {
    information += H.row(k).transpose() * H.row(k) / noise(k, k);
  }
  return 0.5 * (information + information.transpose());
}

Eigen::Isometry3d FusePoseWithPrior(const RegistrationResult& registration,
                                    const Eigen::Isometry3d& X_initial,
                                    const PoseCovariance& covariance_initial,
                                    const RegistrationOptions& options,
                                    PoseCovariance* covariance_out) {
  RequireCovariance(covariance_initial, "the initial pose's covariance");
  if (!registration.accepted) {
    options.Validate();
    if (covariance_out != nullptr) *covariance_out = covariance_initial;
    return X_initial;
  }
  const PoseCovariance I = RegistrationInformation(registration, options);
  const PoseCovariance prior =
      Eigen::LLT<PoseCovariance>(covariance_initial).solve(PoseCovariance::Identity());
  const Eigen::LLT<PoseCovariance> posterior(0.5 * (prior + prior.transpose()) + I);
  PoseCovariance P = posterior.solve(PoseCovariance::Identity());
  P = 0.5 * (P + P.transpose());
  if (covariance_out != nullptr) *covariance_out = P;
  const PoseDelta delta = PoseDeltaBetween(X_initial, registration.X_W_C);
  return ApplyPoseDelta(X_initial, posterior.solve(I * delta));
}

}  // namespace foothold
