#include "foothold/robot/kinematics.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "foothold/robot/default_footholds.h"

namespace foothold {
namespace {

constexpr double kTol = 1e-12;

// Random joint angles uniformly inside Table 2.
JointAngles RandomInLimits(const RobotModel& m, std::mt19937& rng) {
  auto draw = [&](const JointRange& r) {
    return DegToRad(std::uniform_real_distribution<double>(r.min_deg, r.max_deg)(rng));
  };
  return JointAngles{draw(m.alpha_deg), draw(m.beta_deg), draw(m.gamma_deg)};
}

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << a.transpose() << " vs " << b.transpose();
}

TEST(DhTest, SingleRowIsRzTzTxRx) {
  // theta = 90 deg, d = 2, a = 3, alpha = 90 deg: origin (a cos theta, a sin theta, d) = (0, 3, 2),
  // rotation the standard DH matrix.
  const DhRow row{3.0, 2.0, DegToRad(90.0), DegToRad(90.0)};
  const Eigen::Isometry3d t = DhTransform(row);
  ExpectNear(t.translation(), Eigen::Vector3d(0.0, 3.0, 2.0), kTol);
  Eigen::Matrix3d expected;
  // [ct, -st ca, st sa; st, ct ca, -ct sa; 0, sa, ca]
  expected << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_NEAR((t.linear() - expected).norm(), 0.0, kTol);
}

TEST(DhTest, HipOfRightBackLegInDhFrame) {
  // The side-sway axis Z1 passes through (x0, y0) = (-b, a) per Table 3 (row 2's d = -a along
  // z1 = -y0), which is (X, Y) = (0, 0) of Eq. 1.
  const RobotModel m = RobotModel::Paper();
  const auto table = PaperDhTable(m, JointAngles{});
  Eigen::Isometry3d t = DhTransform(table[0]);
  const Eigen::Vector3d hip_0 = t * Eigen::Vector3d(0.0, 0.0, -m.a);
  ExpectNear(hip_0, Eigen::Vector3d(-m.b, m.a, 0.0), kTol);
  ExpectNear(DhBodyToBody(hip_0), HipPositionInBody(m, Leg::kRB), kTol);
}

TEST(FkTest, DhChainAgreesWithEq1ForRandomJoints) {
  const RobotModel m = RobotModel::Paper();
  std::mt19937 rng(20190101);
  for (int k = 0; k < 1000; ++k) {
    const JointAngles q = RandomInLimits(m, rng);
    const Eigen::Vector3d p0 = RightBackFootDh(m, q);
    // docs/ROBOT.md, "Frames": X = a - y0, Y = x0 + b, Z = z0.
    const Eigen::Vector3d from_dh(m.a - p0.y(), p0.x() + m.b, p0.z());
    ExpectNear(from_dh, FootInHipEq1(m, q), kTol);
    // And the body-frame route agrees with the mirrored hip frame of RB.
    ExpectNear(DhBodyToBody(p0), FootInBody(m, Leg::kRB, q), kTol);
  }
}

TEST(FkTest, SegmentsMatchDhFrameOrigins) {
  const RobotModel m = RobotModel::Paper();
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    const JointAngles q = RandomInLimits(m, rng);
    const auto table = PaperDhTable(m, q);
    const auto origins = DhFrameOrigins({table.begin(), table.end()});
    const LegSegments s = LegSegmentsInBody(m, Leg::kRB, q);
    ExpectNear(s.link_c_end, DhBodyToBody(origins[1]), kTol);
    ExpectNear(s.knee, DhBodyToBody(origins[2]), kTol);
    ExpectNear(s.foot, DhBodyToBody(origins[3]), kTol);
    ExpectNear(s.hip, HipPositionInBody(m, Leg::kRB), kTol);
    EXPECT_NEAR((s.link_c_end - s.hip).norm(), m.c, kTol);
    EXPECT_NEAR((s.knee - s.link_c_end).norm(), m.d, kTol);
    EXPECT_NEAR((s.foot - s.knee).norm(), m.e, kTol);
  }
}

TEST(FkTest, KnownPoseByHand) {
  // alpha = 0, beta = 90, gamma = 180: the leg hangs straight down, Z = -(c + d + e).
  const RobotModel m = RobotModel::Paper();
  ExpectNear(FootInHipEq1(m, JointAngles::FromDegrees(0, 90, 180)),
             Eigen::Vector3d(0.0, 0.0, -(m.c + m.d + m.e)), kTol);
  // alpha = 0, beta = 0, gamma = 90: thigh forward (X = d), shank down (r = c + e).
  ExpectNear(FootInHipEq1(m, JointAngles::FromDegrees(0, 0, 90)),
             Eigen::Vector3d(m.d, 0.0, -(m.c + m.e)), kTol);
}

TEST(MirrorTest, SameJointsGiveFeetSymmetricAboutBodyAxes) {
  const RobotModel m = RobotModel::Paper();
  std::mt19937 rng(42);
  for (int k = 0; k < 100; ++k) {
    const JointAngles q = RandomInLimits(m, rng);
    const Eigen::Vector3d rb = FootInBody(m, Leg::kRB, q);
    const Eigen::Vector3d lb = FootInBody(m, Leg::kLB, q);
    const Eigen::Vector3d rf = FootInBody(m, Leg::kRF, q);
    const Eigen::Vector3d lf = FootInBody(m, Leg::kLF, q);
    // Left/right mirror about the x axis (sagittal plane y = 0).
    ExpectNear(lb, Eigen::Vector3d(rb.x(), -rb.y(), rb.z()), kTol);
    ExpectNear(lf, Eigen::Vector3d(rf.x(), -rf.y(), rf.z()), kTol);
    // Front/back mirror about the y axis (frontal plane x = 0).
    ExpectNear(rf, Eigen::Vector3d(-rb.x(), rb.y(), rb.z()), kTol);
    ExpectNear(lf, Eigen::Vector3d(-lb.x(), lb.y(), lb.z()), kTol);
  }
}

TEST(MirrorTest, HipsAtTrunkCornersAndOutwardSideSway) {
  const RobotModel m = RobotModel::Paper();
  ExpectNear(HipPositionInBody(m, Leg::kLF), Eigen::Vector3d(m.a, m.b, 0), kTol);
  ExpectNear(HipPositionInBody(m, Leg::kRF), Eigen::Vector3d(m.a, -m.b, 0), kTol);
  ExpectNear(HipPositionInBody(m, Leg::kLB), Eigen::Vector3d(-m.a, m.b, 0), kTol);
  ExpectNear(HipPositionInBody(m, Leg::kRB), Eigen::Vector3d(-m.a, -m.b, 0), kTol);
  // Negative alpha moves every foot away from the body axis; the body is above the feet.
  const JointAngles q = JointAngles::FromDegrees(-20, 60, 110);
  for (Leg leg : kAllLegs) {
    const Eigen::Vector3d p = FootInBody(m, leg, q);
    EXPECT_GT(std::abs(p.y()), m.b) << LegName(leg);
    EXPECT_LT(p.z(), -0.3) << LegName(leg);
    ExpectNear(BodyToHip(m, leg, p), FootInHipEq1(m, q), kTol);
  }
  // Back knees point forward, front knees backward (beta = 60: thigh ahead of the hip joint).
  EXPECT_GT(LegSegmentsInBody(m, Leg::kRB, q).knee.x(), -m.a);
  EXPECT_LT(LegSegmentsInBody(m, Leg::kRF, q).knee.x(), m.a);
}

TEST(StanceTest, DefaultStanceNeedsDesignAngles) {
  // docs/ROBOT.md, "Frames": body 0.62 m up (Section 6.2), feet at Eq. 4 -> alpha ~ +-11.4, beta ~
  // 53, gamma ~ 110 deg. With the mirrored hip frames every leg has alpha = -11.4 (outward).
  const RobotModel m = RobotModel::Paper();
  for (Leg leg : kAllLegs) {
    const IkResult ik = DefaultStanceIk(m, leg);
    ASSERT_TRUE(ik.ok()) << LegName(leg) << ": " << ik.failure;
    const JointAngles& q = *ik.joints;
    EXPECT_NEAR(RadToDeg(q.alpha_rad), -11.40, 0.01) << LegName(leg);
    // Left feet are 3 cm nearer the body middle than right feet (d_l < d_r): less hip angle.
    const double beta_expected = IsLeft(leg) ? 50.37 : 53.46;
    EXPECT_NEAR(RadToDeg(q.beta_rad), beta_expected, 0.01) << LegName(leg);
    EXPECT_NEAR(RadToDeg(q.gamma_rad), IsLeft(leg) ? 110.52 : 110.43, 0.01) << LegName(leg);
    EXPECT_TRUE(WithinLimits(m, q));
    // The stance foot is on the ground 0.62 m below the body.
    ExpectNear(FootInBody(m, leg, q), DefaultFootInBody(m, leg), 1e-9);
    EXPECT_NEAR(FootInBody(m, leg, q).z(), -0.62, 1e-9);
  }
}

TEST(IkTest, IkAfterFkReturnsTheJoints) {
  const RobotModel m = RobotModel::Paper();
  std::mt19937 rng(12345);
  int hyperextended = 0;
  for (int k = 0; k < 1000; ++k) {
    const JointAngles q = RandomInLimits(m, rng);
    const Eigen::Vector3d p = FootInHipEq1(m, q);
    const IkResult ik = SolveLegIkHip(m, p);
    ASSERT_TRUE(ik.ok()) << ik.failure;
    ASSERT_GE(ik.all_solutions.size(), 2u);
    // Every solution is exact.
    for (const JointAngles& s : ik.all_solutions) ExpectNear(FootInHipEq1(m, s), p, 1e-9);
    // The original joints are among the solutions.
    bool found = false;
    for (const JointAngles& s : ik.all_solutions) {
      found = found || (std::abs(s.alpha_rad - q.alpha_rad) < 1e-9 &&
                        std::abs(s.beta_rad - q.beta_rad) < 1e-9 &&
                        std::abs(s.gamma_rad - q.gamma_rad) < 1e-9);
    }
    EXPECT_TRUE(found);
    if (q.gamma_rad <= std::numbers::pi) {
      // The default choice (knee in [0, 180] deg) is the original.
      EXPECT_NEAR(ik.joints->alpha_rad, q.alpha_rad, 1e-9);
      EXPECT_NEAR(ik.joints->beta_rad, q.beta_rad, 1e-9);
      EXPECT_NEAR(ik.joints->gamma_rad, q.gamma_rad, 1e-9);
    } else {
      // Knee past straight (gamma in (180, 180.7252]): both knee branches are within Table 2.
      ++hyperextended;
      const IkResult near = SolveLegIkHip(m, p, q);
      ASSERT_TRUE(near.ok());
      EXPECT_NEAR(near.joints->gamma_rad, q.gamma_rad, 1e-9);
      EXPECT_NEAR(near.joints->beta_rad, q.beta_rad, 1e-9);
    }
  }
  EXPECT_GT(hyperextended, 0);  // the branch choice was exercised
}

TEST(IkTest, PosesOnTheLimitsAreSolved) {
  // The eight corners of Table 2: a pose exactly on a limit survives the FK/IK round trip.
  const RobotModel m = RobotModel::Paper();
  for (double a : {m.alpha_deg.min_deg, m.alpha_deg.max_deg}) {
    for (double b : {m.beta_deg.min_deg, m.beta_deg.max_deg}) {
      for (double g : {m.gamma_deg.min_deg, m.gamma_deg.max_deg}) {
        const JointAngles q = JointAngles::FromDegrees(a, b, g);
        const IkResult ik = SolveLegIkHip(m, FootInHipEq1(m, q), q);
        ASSERT_TRUE(ik.ok()) << a << " " << b << " " << g << ": " << ik.failure;
        EXPECT_NEAR(ik.joints->alpha_rad, q.alpha_rad, 1e-9);
        EXPECT_NEAR(ik.joints->beta_rad, q.beta_rad, 1e-9);
        EXPECT_NEAR(ik.joints->gamma_rad, q.gamma_rad, 1e-9);
      }
    }
  }
}

TEST(IkTest, FkAfterIkReturnsTheFoot) {
  const RobotModel m = RobotModel::Paper();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), uy(-0.3, 0.2), uz(-0.7, -0.3);
  int solved = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    const IkResult ik = SolveLegIkHip(m, p);
    if (!ik.ok()) {
      EXPECT_FALSE(ik.failure.empty());
      EXPECT_NE(ik.failure_kind, IkFailure::kNone);
      continue;
    }
    ++solved;
    EXPECT_TRUE(WithinLimits(m, *ik.joints));
    ExpectNear(FootInHipEq1(m, *ik.joints), p, 1e-9);
  }
  EXPECT_GT(solved, 300);
}

TEST(IkTest, OutOfReach) {
  const RobotModel m = RobotModel::Paper();
  const IkResult ik = SolveLegIkHip(m, Eigen::Vector3d(0.0, 0.0, -0.80));
  EXPECT_FALSE(ik.ok());
  EXPECT_EQ(ik.failure_kind, IkFailure::kOutOfReach);
  EXPECT_TRUE(ik.all_solutions.empty());
  EXPECT_NE(ik.failure.find("out of reach"), std::string::npos) << ik.failure;
  EXPECT_NE(ik.failure.find("0.7509"), std::string::npos) << ik.failure;  // c + d + e
  // Just inside the straight leg: reachable.
  EXPECT_TRUE(SolveLegIkHip(m, Eigen::Vector3d(0.0, 0.0, -(m.MaxReach() - 1e-6))).ok());
}

TEST(IkTest, TooCloseAndSingular) {
  RobotModel m = RobotModel::Paper();
  // Paper model: a foot 1 cm below the hip joint is too close for the leg below the Z1 axis
  // (|d - e| = 0.0457 m), and only the out-of-limit branch above the axis solves Eq. 1.
  const IkResult close = SolveLegIkHip(m, Eigen::Vector3d(0.0, 0.0, -(m.c + 0.01)));
  EXPECT_FALSE(close.ok());
  EXPECT_EQ(close.failure_kind, IkFailure::kJointLimits);
  EXPECT_NE(close.failure.find("180.0000 deg outside [-42.6426, 31.0461]"), std::string::npos)
      << close.failure;
  // With a short rod c both branches are within |d - e| of the hip joint.
  m.c = 0.01;
  const IkResult too_close = SolveLegIkHip(m, Eigen::Vector3d(0.0, 0.0, -0.011));
  EXPECT_FALSE(too_close.ok());
  EXPECT_EQ(too_close.failure_kind, IkFailure::kTooClose);
  EXPECT_TRUE(too_close.all_solutions.empty());
  EXPECT_NE(too_close.failure.find("too close"), std::string::npos) << too_close.failure;
  const IkResult axis = SolveLegIkHip(RobotModel::Paper(), Eigen::Vector3d(0.2, 0.0, 0.0));
  EXPECT_EQ(axis.failure_kind, IkFailure::kSingular);
  EXPECT_NE(axis.failure.find("side-sway axis"), std::string::npos);
}

TEST(IkTest, OutOfLimitNamesTheJoint) {
  const RobotModel m = RobotModel::Paper();
  // alpha = +40 deg (beyond 31.0461) with a comfortable leg.
  const Eigen::Vector3d p = FootInHipEq1(m, JointAngles::FromDegrees(40, 60, 110));
  const IkResult ik = SolveLegIkHip(m, p);
  EXPECT_FALSE(ik.ok());
  EXPECT_EQ(ik.failure_kind, IkFailure::kJointLimits);
  EXPECT_FALSE(ik.all_solutions.empty());
  EXPECT_NE(ik.failure.find("alpha = 40.0000 deg outside [-42.6426, 31.0461]"), std::string::npos)
      << ik.failure;
  // Knee bent beyond its range: gamma = 60 deg < 81.5307.
  const IkResult knee = SolveLegIkHip(m, FootInHipEq1(m, JointAngles::FromDegrees(0, 60, 60)));
  EXPECT_EQ(knee.failure_kind, IkFailure::kJointLimits);
  EXPECT_NE(knee.failure.find("gamma = 60.0000 deg"), std::string::npos) << knee.failure;
}

TEST(WorldTest, WorldIkRoundTripWithHeading) {
  const RobotModel m = RobotModel::Paper();
  const BodyPose2 pose{Eigen::Vector2d(1.5, 1.43), DegToRad(37.0)};
  const double body_z = 0.72;
  std::mt19937 rng(5);
  for (Leg leg : kAllLegs) {
    for (int k = 0; k < 50; ++k) {
      const JointAngles q = RandomInLimits(m, rng);
      if (q.gamma_rad > std::numbers::pi) continue;
      const Eigen::Vector3d p_W = FootInWorld(m, leg, pose, body_z, q);
      const IkResult ik = LegIkWorld(m, leg, pose, body_z, p_W);
      ASSERT_TRUE(ik.ok()) << ik.failure;
      EXPECT_NEAR(ik.joints->alpha_rad, q.alpha_rad, 1e-9);
      EXPECT_NEAR(ik.joints->beta_rad, q.beta_rad, 1e-9);
      EXPECT_NEAR(ik.joints->gamma_rad, q.gamma_rad, 1e-9);
      const LegSegments s = LegSegmentsInWorld(m, leg, pose, body_z, q);
      ExpectNear(s.foot, p_W, 1e-12);
      ExpectNear(s.hip, HipPositionInWorld(m, leg, pose, body_z), 1e-12);
    }
  }
  // Default footholds on flat ground at z = body_z - 0.62 are reachable at any heading.
  const auto feet = DefaultFootholds(m, pose);
  for (Leg leg : kAllLegs) {
    const Eigen::Vector2d f = feet[LegIndex(leg)];
    const IkResult ik =
        LegIkWorld(m, leg, pose, body_z, Eigen::Vector3d(f.x(), f.y(), body_z - m.body_height_m));
    ASSERT_TRUE(ik.ok()) << ik.failure;
    EXPECT_NEAR(RadToDeg(ik.joints->alpha_rad), -11.40, 0.01);
  }
  // The front-left hip is ahead and left of the centre along the heading.
  const Eigen::Vector3d hip_lf = HipPositionInWorld(m, Leg::kLF, pose, body_z);
  const Eigen::Vector2d rel = hip_lf.head<2>() - pose.p_W_center;
  EXPECT_NEAR(rel.dot(pose.direction()), m.a, 1e-12);
  EXPECT_NEAR(rel.dot(pose.left()), m.b, 1e-12);
  EXPECT_NEAR(hip_lf.z(), body_z, 1e-12);
}

TEST(WorldTest, StepDownTenCentimetresIsTight) {
  // docs/ROBOT.md, "Frames": a foot stepping 10 cm down with the body kept 0.62 m high nearly
  // straightens the leg; at the default foothold it is still reachable, 10 cm further out it is
  // not.
  const RobotModel m = RobotModel::Paper();
  const Eigen::Vector3d down = DefaultFootInBody(m, Leg::kRF) - Eigen::Vector3d(0, 0, 0.10);
  const IkResult ik = LegIkBody(m, Leg::kRF, down);
  ASSERT_TRUE(ik.ok()) << ik.failure;
  EXPECT_GT(RadToDeg(ik.joints->gamma_rad), 150.0);
  const IkResult far = LegIkBody(m, Leg::kRF, down + Eigen::Vector3d(0.15, -0.10, 0.0));
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.failure_kind, IkFailure::kOutOfReach);
}

}  // namespace
}  // namespace foothold
