// Fusing a registration with the prior of the initial pose (FusePoseWithPrior): the conversion of
// the registration's information to the pose list's convention, and the fusion, against analytic
// answers.
#include "foothold/perception/pose_fusion.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

struct PlanePoint {
  Eigen::Vector3d p, n;
};

// Points on three faces of a box around `centre` (every direction of the pose constrained).
std::vector<PlanePoint> BoxCorner(const Eigen::Vector3d& centre) {
  std::vector<PlanePoint> out;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d n = Eigen::Vector3d::Unit(a);
    const Eigen::Vector3d u = Eigen::Vector3d::Unit((a + 1) % 3);
    const Eigen::Vector3d v = Eigen::Vector3d::Unit((a + 2) % 3);
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        out.push_back({centre + 1.5 * n + (0.1 * i - 0.9) * u + (0.07 * j - 0.5) * v, n});
      }
    }
  }
  return out;
}

// The information the registration computes (rotation first, in units of scale_deg and scale_m)
// and the same in the pose list's convention (translation first, m and rad), each from the
// Jacobians of the point-to-plane residuals n . (p - q) under p -> Exp(w) (p - t) + t + dt.
void Informations(const std::vector<PlanePoint>& points, const Eigen::Vector3d& t,
                  const RegistrationOptions& o, PoseCovariance* scaled, PoseCovariance* physical) {
  scaled->setZero();
  physical->setZero();
  const double w = 1.0 / (o.residual_sigma_m * o.residual_sigma_m);
  for (const PlanePoint& q : points) {
    Eigen::Matrix<double, 6, 1> Js, Jp;
    Js << (q.p - t).cross(q.n) * DegToRad(o.scale_deg), q.n * o.scale_m;
    Jp << q.n, (q.p - t).cross(q.n);
    *scaled += w * Js * Js.transpose();
    *physical += w * Jp * Jp.transpose();
  }
}

RegistrationResult Accepted(const PoseCovariance& information_scaled, const Eigen::Isometry3d& X) {
  RegistrationResult r;
  r.accepted = true;
  r.X_W_C = X;
  r.information_matrix = information_scaled;
  return r;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& t, double roll_deg, double yaw_deg) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(DegToRad(roll_deg), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = t;
  return X;
}

TEST(PoseFusion, DeltaIsTheLeftPerturbationAboutTheCameraCentre) {
  const Eigen::Isometry3d X0 = Pose({5, -3, 1}, -120, 40);
  PoseDelta d;
  d << 0.01, -0.02, 0.03, 0.0, 0.0, DegToRad(2.0);
  const Eigen::Isometry3d X = ApplyPoseDelta(X0, d);
  EXPECT_TRUE(X.translation().isApprox(X0.translation() + d.head<3>(), 1e-15));
  EXPECT_TRUE(X.linear().isApprox(
      Eigen::AngleAxisd(DegToRad(2.0), Eigen::Vector3d::UnitZ()) * X0.linear(), 1e-15));
  EXPECT_TRUE(PoseDeltaBetween(X0, X).isApprox(d, 1e-12));
}

// The conversion: RegistrationResult's information (rotation first, scaled) against the
// information computed directly in m and rad, translation first, for two choices of units.
TEST(PoseFusion, InformationConvertsToTranslationFirstMetresAndRadians) {
  const Eigen::Vector3d t(0.3, -0.2, 0.6);
  for (const auto& [scale_m, scale_deg] : {std::pair{0.05, 3.0}, {0.1, 7.0}}) {
    RegistrationOptions o;
    o.scale_m = scale_m;
    o.scale_deg = scale_deg;
    PoseCovariance scaled, physical;
    Informations(BoxCorner(t), t, o, &scaled, &physical);
    ASSERT_GE(Eigen::SelfAdjointEigenSolver<PoseCovariance>(scaled).eigenvalues()(0),
              o.min_information);  // every direction kept
    const PoseCovariance I = RegistrationInformation(Accepted(scaled, Pose(t, 0, 0)), o);
    EXPECT_LE((I - physical).cwiseAbs().maxCoeff(), 1e-9 * physical.cwiseAbs().maxCoeff())
        << I << "\n\n"
        << physical;
  }
}

// Directions below min_information are dropped; a diagonal information maps element by element.
TEST(PoseFusion, InformationKeepsOnlyTheConstrainedDirections) {
  RegistrationOptions o;  // 5 cm, 3 deg, min_information 50
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << 1000, 10, 1000, 400, 1000, 49.9;  // rot x, y, z; trans x, y, z
  const PoseCovariance I =
      RegistrationInformation(Accepted(diagonal.asDiagonal(), Pose({0, 0, 0}, 0, 0)), o);
  const double sr = DegToRad(3.0), sm = 0.05;
  Eigen::Matrix<double, 6, 1> expected;  // trans x, y, z; rot x, y, z
  expected << 400 / (sm * sm), 1000 / (sm * sm), 0, 1000 / (sr * sr), 0, 1000 / (sr * sr);
  EXPECT_LE((I - PoseCovariance(expected.asDiagonal())).cwiseAbs().maxCoeff(), 1e-6);
}

// A registration that fixes only the height (a floor) and a prior whose x and z are correlated:
// the fusion is the Kalman update of a measurement of z with variance 1 / I_zz.
TEST(PoseFusion, HeightOfAFloorFusesAsAKalmanUpdate) {
  RegistrationOptions o;
  PoseCovariance scaled = PoseCovariance::Zero();
  scaled(5, 5) = 400;  // translation z: 400 / 0.05^2 = 160000 m^-2, sigma 2.5 mm
  const Eigen::Isometry3d X0 = Pose({1, 2, 0.6}, -120, 30);
  Eigen::Isometry3d X_reg = X0;
  X_reg.translation() += Eigen::Vector3d(0.03, 0.0, 0.01);  // the x part carries no information
  PoseCovariance prior = PoseCovariance::Zero();
  prior.diagonal() << 1e-4, 1e-4, 1e-4, 3e-4, 3e-4, 3e-4;
  prior(0, 2) = prior(2, 0) = 5e-5;
  PoseCovariance P;
  const Eigen::Isometry3d X = FusePoseWithPrior(Accepted(scaled, X_reg), X0, prior, o, &P);
  const double R = 1.0 / 160000.0;
  const Eigen::Matrix<double, 6, 1> gain = prior.col(2) / (prior(2, 2) + R);
  const Eigen::Vector3d moved = X.translation() - X0.translation();
  EXPECT_NEAR(moved.x(), gain(0) * 0.01, 1e-12);  // 4.7 mm through the correlation
  EXPECT_NEAR(moved.y(), 0.0, 1e-15);
  EXPECT_NEAR(moved.z(), gain(2) * 0.01, 1e-12);  // 9.41 mm of the 10
  EXPECT_TRUE(X.linear().isApprox(X0.linear(), 1e-14));
  const PoseCovariance expected = prior - gain * prior.row(2);
  EXPECT_LE((P - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(P, P.transpose());
  EXPECT_NO_THROW(RequireCovariance(P, "fused"));
}

// Equal information in the yaw: the fused pose turns half way, about the camera centre (its
// position far from the origin does not move).
TEST(PoseFusion, YawFusesHalfWayAboutTheCameraCentre) {
  RegistrationOptions o;
  PoseCovariance scaled = PoseCovariance::Zero();
  scaled(2, 2) = 900;  // rotation about z: sigma = 3 deg / 30 = 0.1 deg
  const Eigen::Isometry3d X0 = Pose({5, -3, 1}, -123, -90);
  const Eigen::Isometry3d X_reg = ApplyPoseDelta(X0, PoseDelta::Unit(5) * DegToRad(0.4));
  PoseCovariance prior = PoseCovariance::Identity() * 1e-4;
  prior(5, 5) = DegToRad(0.1) * DegToRad(0.1);
  PoseCovariance P;
  const Eigen::Isometry3d X = FusePoseWithPrior(Accepted(scaled, X_reg), X0, prior, o, &P);
  EXPECT_TRUE(PoseDeltaBetween(X0, X).isApprox(PoseDelta::Unit(5) * DegToRad(0.2), 1e-9));
  EXPECT_LE((X.translation() - X0.translation()).norm(), 1e-15);
  EXPECT_NEAR(P(5, 5), 0.5 * prior(5, 5), 1e-12 * prior(5, 5));
  EXPECT_DOUBLE_EQ(P(0, 0), 1e-4);
}

TEST(PoseFusion, RejectedRegistrationLeavesThePrior) {
  RegistrationResult r = Accepted(PoseCovariance::Identity() * 1e4, Pose({1, 0, 0}, 0, 10));
  r.accepted = false;
  const Eigen::Isometry3d X0 = Pose({0, 0, 1}, 0, 0);
  PoseCovariance prior = PoseCovariance::Identity() * 2e-4;
  PoseCovariance P;
  const Eigen::Isometry3d X = FusePoseWithPrior(r, X0, prior, RegistrationOptions{}, &P);
  EXPECT_TRUE(X.isApprox(X0, 0.0));
  EXPECT_EQ(P, prior);
  EXPECT_TRUE(RegistrationInformation(r, RegistrationOptions{}).isZero(0.0));
  prior(1, 1) = -1.0;
  EXPECT_THROW(FusePoseWithPrior(r, X0, prior, RegistrationOptions{}, &P), InputError);
}

// With a real registration: a camera 1 m above a floor, started 2 cm and 1.5 cm off in x and z.
// The floor fixes z, roll and pitch; the fusion moves z by the Kalman share of the registration's
// correction and keeps x, y and the yaw (and their variances) at the prior.
TEST(PoseFusion, FloorRegistrationFusesOnlyWhatItConstrains) {
  std::vector<Eigen::Vector3d> floor;
  for (int i = -50; i <= 50; ++i) {
    for (int j = -50; j <= 50; ++j) floor.push_back({0.01 * i, 0.01 * j, 0.0});
  }
  RegistrationTarget target;
  target.Add(floor);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // looking down
  truth.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  std::vector<Eigen::Vector3d> points_C;
  for (const Eigen::Vector3d& p : floor) points_C.push_back(truth.inverse() * p);
  Eigen::Isometry3d X0 = truth;
  X0.translation() += Eigen::Vector3d(0.02, 0.0, 0.015);
  const RegistrationResult r = RegisterFrame(target, points_C, X0);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_EQ(r.free_directions, 3);
  const PoseCovariance prior = PoseCovariance::Identity() * 1e-4;
  PoseCovariance P;
  const Eigen::Isometry3d X = FusePoseWithPrior(r, X0, prior, RegistrationOptions{}, &P);
  const PoseCovariance I = RegistrationInformation(r, RegistrationOptions{});
  const double share = I(2, 2) / (I(2, 2) + 1e4);
  EXPECT_NEAR(X.translation().z(), X0.translation().z() - share * 0.015, 1e-6);
  EXPECT_NEAR(X.translation().x(), X0.translation().x(), 1e-9);
  EXPECT_NEAR(X.translation().y(), X0.translation().y(), 1e-9);
  EXPECT_NEAR(P(0, 0), 1e-4, 1e-12);
  EXPECT_NEAR(P(5, 5), 1e-4, 1e-12);
  EXPECT_LT(P(2, 2), 0.1 * 1e-4);
}

}  // namespace
}  // namespace foothold
