#include "foothold/perception/pose_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

Eigen::Isometry3d Pose(double x, double y, double z, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

PoseCovariance Diagonal(double t_sigma, double r_sigma) {
  PoseDelta d;
  d << Eigen::Vector3d::Constant(t_sigma * t_sigma), Eigen::Vector3d::Constant(r_sigma * r_sigma);
  return d.asDiagonal();
}

TEST(PoseFilter, DeltaRoundTrips) {
  const Eigen::Isometry3d a = Pose(1, 2, 3, 0.3);
  PoseDelta d;
  d << 0.1, -0.2, 0.05, 0.02, -0.03, 0.4;
  const Eigen::Isometry3d b = ApplyPoseDelta(a, d);
  EXPECT_NEAR((PoseDeltaBetween(a, b) - d).norm(), 0.0, 1e-12);
  // The rotation is about the pose's own origin: the origin moves by dt only.
  EXPECT_NEAR((b.translation() - a.translation() - d.head<3>()).norm(), 0.0, 1e-15);
}

TEST(PoseFilter, YawUncertaintyBecomesSidewaysUncertaintyAlongTheWay) {
  const double s = DegToRad(2.0);
  PoseCovariance P = PoseCovariance::Zero();
  P(5, 5) = s * s;
  PoseFilter f(Pose(0, 0, 0, 0), P);
  f.Predict(Pose(2.0, 0, 0, 0), PoseCovariance::Zero());
  // Walking 2 m along x with yaw sigma s: y sigma 2 s, fully correlated with the yaw.
  EXPECT_NEAR(f.covariance()(1, 1), 4 * s * s, 1e-15);
  EXPECT_NEAR(f.covariance()(1, 5), 2 * s * s, 1e-15);
  EXPECT_NEAR(f.covariance()(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(f.pose().translation().x(), 2.0, 1e-15);
}

TEST(PoseFilter, IncrementNoiseIsTurnedIntoTheWorld) {
  PoseFilter f(Pose(0, 0, 0, M_PI / 2), PoseCovariance::Zero());
  PoseCovariance Q = PoseCovariance::Zero();
  Q(0, 0) = 1e-4;  // along the body's x, which is the world's y
  f.Predict(Eigen::Isometry3d::Identity(), Q);
  EXPECT_NEAR(f.covariance()(1, 1), 1e-4, 1e-18);
  EXPECT_NEAR(f.covariance()(0, 0), 0.0, 1e-18);
}

TEST(PoseFilter, PoseMeasurementIsTheWeightedMean) {
  PoseFilter f(Pose(0, 0, 0, 0), Diagonal(0.03, 0.01));
  const PoseFilterUpdate u = f.UpdateWithPose(Pose(0.04, 0, 0, 0), Diagonal(0.04, 0.01));
  ASSERT_TRUE(u.accepted) << u.reason;
  // Prior variance 9e-4, measurement 16e-4: weight 9 / 25 on the measurement.
  EXPECT_NEAR(f.pose().translation().x(), 0.04 * 9.0 / 25.0, 1e-12);
  EXPECT_NEAR(f.covariance()(0, 0), 9e-4 * 16e-4 / 25e-4, 1e-12);
  EXPECT_NEAR(f.covariance()(1, 1), 9e-4 * 16e-4 / 25e-4, 1e-12);
  EXPECT_EQ(u.directions, 6);
}

TEST(PoseFilter, GateRefusesAnOutlierAndChangesNothing) {
  PoseFilter f(Pose(0, 0, 0, 0), Diagonal(0.01, 0.01));
  const Eigen::Isometry3d before = f.pose();
  const PoseFilterUpdate u = f.UpdateWithPose(Pose(0.2, 0, 0, 0), Diagonal(0.01, 0.01));
  EXPECT_FALSE(u.accepted);
  // 0.2 m over sqrt(2) cm: (0.2 / 0.01)^2 / 2 = 200 against the 6-direction gate 22.46.
  EXPECT_NEAR(u.mahalanobis2, 200.0, 1e-9);
  EXPECT_NEAR(u.gate, 22.458, 1e-3);
  EXPECT_NE(u.reason.find("Mahalanobis"), std::string::npos);
  EXPECT_TRUE(f.pose().isApprox(before));
}

TEST(PoseFilter, GravityFixesRollAndPitchOnly) {
  PoseFilter f(Pose(0, 0, 0, 0.5), Diagonal(0.01, DegToRad(5)));
  // The truth is rolled by 2 deg: its up vector in B is R_true^T z.
  const Eigen::Matrix3d R_true = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(DegToRad(2.0), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(f.UpdateWithGravity(R_true.transpose() * Eigen::Vector3d::UnitZ(), 1e-4).accepted);
  }
  const Eigen::Vector3d up_belief = f.pose().linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((up_belief - R_true.transpose() * Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-5);
  // The yaw's variance is untouched.
  EXPECT_NEAR(f.covariance()(5, 5), std::pow(DegToRad(5), 2), 1e-12);
}

// A registration that constrains the camera's height only (a floor seen straight down):
// information L along the scaled z translation.
RegistrationResult HeightOnlyRegistration(const Eigen::Isometry3d& X_W_C, double L) {
  RegistrationResult r;
  r.accepted = true;
  r.X_W_C = X_W_C;
  r.information_matrix.setZero();
  r.information_matrix(5, 5) = L;
  r.information_matrix(3, 3) = 1.0;  // x: below the threshold
  return r;
}

TEST(PoseFilter, RegistrationMovesOnlyTheDirectionsItConstrains) {
  const RegistrationOptions o;  // 5 cm scale, min_information 50
  // The camera above the body's origin: a height change of either is the same.
  const Eigen::Isometry3d X_B_C = Pose(0, 0, 0.1, 0);
  PoseFilter f(Pose(1, 0, 0.5, 0), Diagonal(0.02, DegToRad(1)));
  // The registration puts the camera 1 cm lower and 5 cm further in x (x unconstrained).
  Eigen::Isometry3d X_W_C = f.pose() * X_B_C;
  X_W_C.translation() += Eigen::Vector3d(0.05, 0, -0.01);
  // L = 100 in units of 5 cm: sigma 5 mm.
  const PoseFilterUpdate u = f.UpdateWithRegistration(HeightOnlyRegistration(X_W_C, 100), X_B_C, o);
  ASSERT_TRUE(u.accepted) << u.reason;
  EXPECT_EQ(u.directions, 1);
  // Prior z variance 4e-4, measurement 0.25e-4: z moves by -0.01 * 4 / 4.25.
  EXPECT_NEAR(f.pose().translation().z(), 0.5 - 0.01 * 4.0 / 4.25, 1e-9);
  EXPECT_NEAR(f.pose().translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(f.covariance()(2, 2), 4e-4 * 0.25e-4 / 4.25e-4, 1e-12);
  EXPECT_NEAR(f.covariance()(0, 0), 4e-4, 1e-12);
}

TEST(PoseFilter, RegistrationOfARotationActsThroughTheLeverArm) {
  const RegistrationOptions o;
  // The camera 1 m ahead of the body's origin; the registration constrains the camera's yaw
  // only, and turns it by 1 deg about the camera's centre.
  const Eigen::Isometry3d X_B_C = Pose(1, 0, 0, 0);
  PoseFilter f(Pose(0, 0, 0, 0), Diagonal(1e-6, DegToRad(3)));
  Eigen::Isometry3d X_W_C = f.pose() * X_B_C;
  X_W_C.linear() = Eigen::AngleAxisd(DegToRad(1), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  RegistrationResult r;
  r.accepted = true;
  r.X_W_C = X_W_C;
  r.information_matrix.setZero();
  r.information_matrix(2, 2) = 1e6;  // the camera's yaw, exactly
  ASSERT_TRUE(f.UpdateWithRegistration(r, X_B_C, o).accepted);
  // The body's position is nearly certain: its yaw follows the camera's.
  EXPECT_NEAR(Eigen::AngleAxisd(f.pose().linear()).angle(), DegToRad(1), 1e-5);
  EXPECT_NEAR(f.pose().translation().norm(), 0.0, 1e-5);
}

TEST(PoseFilter, CloneGivesTheCovarianceOfTheWayInBetween) {
  PoseFilter f(Pose(0, 0, 0, 0), Diagonal(0.05, DegToRad(2)));
  PoseCovariance Q = PoseCovariance::Zero();
  Q(0, 0) = 1e-4;
  Q(1, 1) = 4e-4;
  for (int k = 0; k < 3; ++k) f.Predict(Pose(0.1, 0, 0, 0), Q);
  const int clone = f.Clone();
  for (int k = 0; k < 5; ++k) f.Predict(Pose(0.1, 0, 0, 0), Q);
  // The robot's own position now relative to where the clone put it: the clone's yaw error
  // moves both alike and cancels; what is left is the five increments' noise ...
  const Eigen::Vector3d here = f.pose().translation();
  const Eigen::Matrix3d C = f.RelativePositionCovariance(clone, here);
  EXPECT_NEAR(C(0, 0), 5e-4, 1e-12);
  EXPECT_NEAR(C(1, 1), 20e-4, 1e-12);
  // ... while the absolute covariance holds the large initial uncertainty.
  EXPECT_GT(f.covariance()(1, 1), 0.05 * 0.05);
  // An update that fixes the belief's position absolutely leaves the relative uncertainty of
  // what the clone measured as large as the clone's own.
  f.UpdateWithPose(f.pose(), Diagonal(1e-5, 1e-5));
  EXPECT_GT(f.RelativePositionCovariance(clone, here)(0, 0), 0.04 * 0.04);
  f.ForgetClonesBefore(clone + 1);
  EXPECT_THROW(f.RelativePositionCovariance(clone, here), UsageError);
}

TEST(PoseFilter, RefusesBadInput) {
  PoseCovariance P = Diagonal(0.01, 0.01);
  P(0, 1) = 1e-3;  // not symmetric
  EXPECT_THROW(PoseFilter(Pose(0, 0, 0, 0), P), InputError);
  PoseCovariance N = Diagonal(0.01, 0.01);
  N(2, 2) = -1e-4;
  EXPECT_THROW(RequireCovariance(N, "f"), InputError);
  PoseFilter f(Pose(0, 0, 0, 0), Diagonal(0.01, 0.01));
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = NAN;
  EXPECT_THROW(f.Predict(nan, PoseCovariance::Zero()), InputError);
  EXPECT_THROW(f.Predict(Eigen::Isometry3d::Identity(), N), InputError);
  RegistrationResult rejected;
  EXPECT_FALSE(f.UpdateWithRegistration(rejected, Eigen::Isometry3d::Identity(), {}).accepted);
}

}  // namespace
}  // namespace foothold
