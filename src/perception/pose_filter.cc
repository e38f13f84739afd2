#include "foothold/perception/pose_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/statistics.h"

namespace foothold {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Every |a_ij - a_ji| at most 1e-9 of the largest |a_ij|.
bool IsSymmetric(const Matrix6d& A) {
  return (A - A.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * A.cwiseAbs().maxCoeff();
}

// Finite, symmetric and no eigenvalue below -1e-12 of the largest |a_ij|.
bool IsPositiveSemiDefinite(const Matrix6d& A) {
  return A.allFinite() && IsSymmetric(A) &&
         Eigen::SelfAdjointEigenSolver<Matrix6d>(A).eigenvalues()(0) >=
             -1e-12 * A.cwiseAbs().maxCoeff();
}

// The delta of the camera pose X_W_C = X_W_B X_B_C caused by the delta of X_W_B: the same
// rotation, and the translation of the camera's origin c by the rotation about B's origin b.
Matrix6d CameraDeltaFromBody(const Eigen::Vector3d& b_W, const Eigen::Vector3d& c_W) {
  Matrix6d T = Matrix6d::Identity();
  T.topRightCorner<3, 3>() = -Skew(c_W - b_W);
  return T;
}

// The registration's scaled, rotation-first coordinates of a [dt; w] delta.
Matrix6d ScaledFromDelta(const RegistrationOptions& options) {
  Matrix6d S = Matrix6d::Zero();
  S.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity() / DegToRad(options.scale_deg);
  S.bottomLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / options.scale_m;
  return S;
}

}  // namespace

void PoseFilterOptions::Validate() const {
  if (!(gate_probability > 0.0 && gate_probability < 1.0)) {
    throw UsageError("pose filter option gate_probability must lie in (0, 1), got " +
                     std::to_string(gate_probability));
  }
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"odometry_scale_sigma", odometry_scale_sigma},
        {"odometry_yaw_drift_sigma_rad_per_m", odometry_yaw_drift_sigma_rad_per_m}}) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw UsageError(std::string("pose filter option ") + name +
                       " must be finite and >= 0, got " + std::to_string(v));
    }
  }
}

PoseFilter::PoseFilter(const Eigen::Isometry3d& X_W_B, const PoseCovariance& covariance,
                       const PoseFilterOptions& options)
    : options_(options), X_W_B_(X_W_B), P_(State::Zero()) {
  options_.Validate();
  P_.topLeftCorner<6, 6>() = covariance;
  P_(6, 6) = options_.odometry_scale_sigma * options_.odometry_scale_sigma;
  P_(7, 7) =
      options_.odometry_yaw_drift_sigma_rad_per_m * options_.odometry_yaw_drift_sigma_rad_per_m;
  if (!X_W_B.matrix().allFinite()) throw InputError("pose filter: the initial pose is not finite");
  if (!IsPositiveSemiDefinite(covariance)) {
    throw InputError(
        "pose filter: the initial pose's covariance is not symmetric positive semi-definite and "
        "finite");
  }
}

void PoseFilter::Predict(const Eigen::Isometry3d& X_Bold_Bnew,
                         const PoseCovariance& increment_covariance) {
  if (!X_Bold_Bnew.matrix().allFinite()) {
    throw InputError("pose filter: the odometry increment is not finite");
  }
  if (!IsPositiveSemiDefinite(increment_covariance)) {
    throw InputError(
        "pose filter: the odometry increment's covariance is not symmetric positive "
        "semi-definite and finite");
  }
  // 1. The increment corrected by the biases: the translation unscaled, the yaw drift undone.
  Eigen::Isometry3d increment = X_Bold_Bnew;
  increment.translation() /= 1.0 + scale_;
  const double length_m = increment.translation().norm();
  increment.linear() =
      X_Bold_Bnew.linear() * Eigen::AngleAxisd(-yaw_drift_ * length_m, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d X_new = X_W_B_ * increment;
  // 2. The Jacobians. A rotation w of the old pose about its origin moves the new origin by
  // w x (t_new - t_old); the scale moves it along the increment; the yaw drift turns the new
  // pose about its own z.
  State F = State::Identity();
  const Eigen::Vector3d step_W = X_new.translation() - X_W_B_.translation();
  F.block<3, 3>(0, 3) = -Skew(step_W);
  F.block<3, 1>(0, 6) = -step_W / (1.0 + scale_);
  F.block<3, 1>(3, 7) = -length_m * (X_new.linear() * Eigen::Vector3d::UnitZ());
  // The increment's error in the new body's axes, turned into the world's.
  Eigen::Matrix<double, 8, 6> G = Eigen::Matrix<double, 8, 6>::Zero();
  G.block<3, 3>(0, 0) = X_new.linear();
  G.block<3, 3>(3, 3) = X_new.linear();
  P_ = F * P_ * F.transpose() + G * increment_covariance * G.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  for (StateClone& c : clones_) c.C = F * c.C;
  X_W_B_ = X_new;
}

int PoseFilter::Clone() {
  clones_.push_back({X_W_B_.translation(), P_, P_});
  return first_clone_ + static_cast<int>(clones_.size()) - 1;
}

void PoseFilter::ForgetClonesBefore(int first) {
  const int drop = std::clamp(first - first_clone_, 0, static_cast<int>(clones_.size()));
  clones_.erase(clones_.begin(), clones_.begin() + drop);
  first_clone_ += drop;
}

Eigen::Matrix3d PoseFilter::RelativePositionCovariance(int clone,
                                                       const Eigen::Vector3d& p_W) const {
  const int k = clone - first_clone_;
  if (k < 0 || k >= static_cast<int>(clones_.size())) {
    throw UsageError("pose filter: no clone " + std::to_string(clone));
  }
  const StateClone& c = clones_[static_cast<std::size_t>(k)];
  // The point's error: through the clone's pose minus through the belief now.
  Eigen::Matrix<double, 3, 16> J = Eigen::Matrix<double, 3, 16>::Zero();
  J.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
  J.block<3, 3>(0, 3) = Skew(p_W - X_W_B_.translation());
  J.block<3, 3>(0, 8) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(0, 11) = -Skew(p_W - c.t_W);
  Eigen::Matrix<double, 16, 16> joint;
  joint << P_, c.C, c.C.transpose(), c.P;
  return J * joint * J.transpose();
}

PoseFilterUpdate PoseFilter::Update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z,
                                    const Eigen::MatrixXd& noise) {
  PoseFilterUpdate u;
  u.directions = static_cast<int>(H.rows());
  if (u.directions < 1 || u.directions > 6 || H.cols() != 6 || z.size() != H.rows() ||
      noise.rows() != H.rows() || noise.cols() != H.rows()) {
    throw UsageError(
        "pose filter: a measurement needs H of k x 6 (k = 1 to 6), z of k and noise "
        "of k x k");
  }
  if (!H.allFinite() || !z.allFinite() || !noise.allFinite()) {
    u.reason = "the measurement is not finite";
    return u;
  }
  // 1. The innovation's covariance and the gate (the measurement sees the pose only).
  Eigen::MatrixXd Hx = Eigen::MatrixXd::Zero(H.rows(), 8);
  Hx.leftCols<6>() = H;
  const Eigen::MatrixXd S = Hx * P_ * Hx.transpose() + noise;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) {
    u.reason = "the innovation's covariance is not positive definite";
    return u;
  }
  u.mahalanobis2 = z.dot(llt.solve(z));
  u.gate = ChiSquareQuantile(options_.gate_probability, u.directions);
  if (!(u.mahalanobis2 <= u.gate)) {
    std::ostringstream s;
    s << "inconsistent with the belief: squared Mahalanobis distance " << u.mahalanobis2 << " over "
      << u.directions << " directions, gate " << u.gate;
    u.reason = s.str();
    return u;
  }
  // 2. The gain, the correction and the covariance (Joseph form: stays symmetric and positive).
  const Eigen::MatrixXd K = llt.solve(Hx * P_).transpose();
  const Eigen::VectorXd dx = K * z;
  u.correction = dx.head<6>();
  const State I_KH = State::Identity() - K * Hx;
  P_ = I_KH * P_ * I_KH.transpose() + K * noise * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  for (StateClone& c : clones_) c.C = I_KH * c.C;
  X_W_B_ = ApplyPoseDelta(X_W_B_, u.correction);
  scale_ += dx(6);
  yaw_drift_ += dx(7);
  u.accepted = true;
  return u;
}

PoseFilterUpdate PoseFilter::UpdateWithRegistration(const RegistrationResult& r,
                                                    const Eigen::Isometry3d& X_B_C,
                                                    const RegistrationOptions& options) {
  PoseFilterUpdate u;
  if (!r.accepted) {
    u.reason = "the registration was rejected: " + r.reason;
    return u;
  }
  Eigen::MatrixXd H, noise;
  RegistrationMeasurement(r, X_W_B_, X_B_C, options, &H, &noise);
  if (H.rows() == 0) {
    u.reason = "the registration constrains no direction";
    return u;
  }
  // The registration's correction of the camera pose, in its scaled coordinates; H maps the
  // body's delta to the same coordinates.
  const Eigen::Isometry3d X_W_C_guess = X_W_B_ * X_B_C;
  const PoseDelta d_C = PoseDeltaBetween(X_W_C_guess, r.X_W_C);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information_matrix);
  Eigen::MatrixXd V(6, H.rows());
  for (int k = 0, row = 0; k < 6; ++k) {
    if (eig.eigenvalues()(k) >= options.min_information) V.col(row++) = eig.eigenvectors().col(k);
  }
  const Eigen::VectorXd z = V.transpose() * (ScaledFromDelta(options) * d_C);
  return Update(H, z, noise);
}

PoseFilterUpdate PoseFilter::UpdateWithPose(const Eigen::Isometry3d& X_W_B_measured,
                                            const PoseCovariance& covariance) {
  RequireCovariance(covariance, "pose filter: pose measurement");
  if (!X_W_B_measured.matrix().allFinite()) {
    throw InputError("pose filter: the pose measurement is not finite");
  }
  return Update(Eigen::MatrixXd::Identity(6, 6), PoseDeltaBetween(X_W_B_, X_W_B_measured),
                covariance);
}

PoseFilterUpdate PoseFilter::UpdateWithGravity(const Eigen::Vector3d& gravity_up_in_B,
                                               double sigma_rad) {
  if (!gravity_up_in_B.allFinite() || gravity_up_in_B.norm() < 1e-9 ||
      !(std::isfinite(sigma_rad) && sigma_rad > 0.0)) {
    throw InputError(
        "pose filter: the gravity measurement needs a finite non-zero direction and a "
        "positive sigma");
  }
  // R u_B = Exp(-w) e_z = e_z + e_z x w: its x and y measure -w_y and w_x.
  const Eigen::Vector3d up_W = X_W_B_.linear() * gravity_up_in_B.normalized();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 6);
  H(0, 4) = -1.0;
  H(1, 3) = 1.0;
  return Update(H, up_W.head<2>(), sigma_rad * sigma_rad * Eigen::MatrixXd::Identity(2, 2));
}

void RegistrationMeasurement(const RegistrationResult& r, const Eigen::Isometry3d& X_W_B,
                             const Eigen::Isometry3d& X_B_C, const RegistrationOptions& options,
                             Eigen::MatrixXd* H, Eigen::MatrixXd* noise) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information_matrix);
  const Matrix6d M = ScaledFromDelta(options) *
                     CameraDeltaFromBody(X_W_B.translation(), (X_W_B * X_B_C).translation());
  int k = 0;
  for (int i = 0; i < 6; ++i) k += eig.eigenvalues()(i) >= options.min_information ? 1 : 0;
  H->resize(k, 6);
  *noise = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0, row = 0; i < 6; ++i) {
    const double l = eig.eigenvalues()(i);
    if (!(l >= options.min_information)) continue;
    H->row(row) = eig.eigenvectors().col(i).transpose() * M;
    (*noise)(row, row) = 1.0 / l;
    ++row;
  }
}

}  // namespace foothold
