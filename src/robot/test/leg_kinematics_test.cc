// One robot model: the paper's numbers, a model file and the paper's robot read from its URDF
// (data/robots/paper.urdf) answer the same kinematic questions through one LegKinematics, and
// every kind's quick reachability test agrees with its inverse kinematics.

#include "foothold/robot/leg_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/urdf_robot.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

RobotModel PaperFromUrdf() {
  return LoadRobotModel(ShippedRobotsDir() + "/paper.urdf");
}

// The paper's robot from a model file: its numbers written out and read back.
RobotModel PaperFromModelFile() {
  const std::string path = testing::ScratchPath("paper_model.json");
  SaveRobotModelJson(RobotModel::Paper(), path);
  return LoadRobotModel(path);
}

TEST(LegKinematics, EveryModelHasLegsAndOnlyAUrdfRobotHasItsUrdf) {
  const RobotModel paper = RobotModel::Paper();
  EXPECT_EQ(paper.kinematics, Eq1LegKinematics());  // one shared instance of Eq. 1's legs
  EXPECT_EQ(paper.kinematics->Source(), "the paper's kinematics (Eq. 1)");
  EXPECT_TRUE(paper.kinematics->HasEq1HipFrames());
  EXPECT_EQ(paper.kinematics->Urdf(), nullptr);
  EXPECT_EQ(PaperFromModelFile().kinematics, Eq1LegKinematics());
  const RobotModel urdf = PaperFromUrdf();
  ASSERT_NE(urdf.kinematics->Urdf(), nullptr);
  EXPECT_FALSE(urdf.kinematics->HasEq1HipFrames());
  EXPECT_EQ(urdf.kinematics->Source(), "the URDF '" + ShippedRobotsDir() + "/paper.urdf'");
}

TEST(LegKinematics, TheModelFileGivesTheSameNumbersAsThePapersTables) {
  const RobotModel paper = RobotModel::Paper(), file = PaperFromModelFile();
  EXPECT_EQ(file.a, paper.a);
  EXPECT_EQ(file.e, paper.e);
  EXPECT_EQ(file.gamma_deg.max_deg, paper.gamma_deg.max_deg);
  EXPECT_EQ(file.delta_b, paper.delta_b);
  for (Leg leg : kAllLegs) {
    const JointAngles q = JointAngles::FromDegrees(-10.0, 50.0, 110.0);
    EXPECT_EQ(FootInBody(file, leg, q), FootInBody(paper, leg, q));
  }
}

// The paper's numbers and paper.urdf: the same hips, limits, default footholds, foot links and
// default stance; the foot sphere of the URDF is fixed in the foot link, so the foot points
// agree in the stance the URDF was written for.
TEST(LegKinematics, ThePapersTablesAndItsUrdfAnswerAlike) {
  const RobotModel paper = RobotModel::Paper(), urdf = PaperFromUrdf();
  std::mt19937 rng(24);
  for (Leg leg : kAllLegs) {
    EXPECT_LT((HipPositionInBody(urdf, leg) - HipPositionInBody(paper, leg)).norm(), 1e-12);
    EXPECT_LT((DefaultFootholdOffset(urdf, leg) - DefaultFootholdOffset(paper, leg)).norm(), 1e-12);
    const auto paper_ranges = JointRanges(paper, leg), urdf_ranges = JointRanges(urdf, leg);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(urdf_ranges[k].min_deg, paper_ranges[k].min_deg, 1e-9) << LegName(leg) << k;
      EXPECT_NEAR(urdf_ranges[k].max_deg, paper_ranges[k].max_deg, 1e-9) << LegName(leg) << k;
    }
    const IkResult stance_paper = DefaultStanceIk(paper, leg),
                   stance_urdf = DefaultStanceIk(urdf, leg);
    ASSERT_TRUE(stance_paper.ok() && stance_urdf.ok()) << LegName(leg);
    EXPECT_LT((FootInBody(urdf, leg, *stance_urdf.joints) - DefaultFootInBody(paper, leg)).norm(),
              1e-9);
    for (int i = 0; i < 200; ++i) {
      const JointAngles q =
          JointAngles::FromDegrees(std::uniform_real_distribution<double>(-40.0, 30.0)(rng),
                                   std::uniform_real_distribution<double>(15.0, 120.0)(rng),
                                   std::uniform_real_distribution<double>(82.0, 180.0)(rng));
      // The foot link's origin of paper.urdf is Eq. 1's foot point at every joint angle.
      EXPECT_LT((FootLinkInBody(urdf, leg, q) - FootLinkInBody(paper, leg, q)).norm(), 1e-12);
      EXPECT_EQ(WithinLimits(urdf, leg, q), WithinLimits(paper, leg, q));
    }
  }
  EXPECT_NEAR(MaxLegCapsuleRadius(urdf), MaxLegCapsuleRadius(paper), 1e-12);
}

// ClassifyReach says 1 only where the inverse kinematics succeed and 0 only where they fail,
// for the paper's closed form and for a URDF robot's legs, over feet near and beyond the reach.
TEST(LegKinematics, TheQuickReachabilityTestAgreesWithTheInverseKinematics) {
  for (const RobotModel& model : {RobotModel::Paper(), PaperFromUrdf(), LoadRobotModel("go1")}) {
    const BodyPose2 pose{Eigen::Vector2d(1.0, 0.5), DegToRad(20.0)};
    const double body_z_W = model.body_height_m;
    for (Leg leg : kAllLegs) {
      const Eigen::Vector2d c = DefaultFoothold(model, pose, leg);
      const double span = 1.5 * model.body_height_m;
      const int n = 21;
      Eigen::ArrayXd x(n * n * 3), y(n * n * 3), z(n * n * 3);
      int k = 0;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          for (const double h : {0.0, 0.3 * body_z_W, -0.3 * body_z_W}) {
            x[k] = c.x() + span * (i - n / 2) / (n / 2);
            y[k] = c.y() + span * (j - n / 2) / (n / 2);
            z[k++] = h;
          }
        }
      }
      std::vector<signed char> reach(static_cast<std::size_t>(x.size()));
      ClassifyReach(model, leg, pose, body_z_W, x, y, z, reach.data());
      int certain = 0, reachable = 0;
      for (Eigen::Index q = 0; q < x.size(); ++q) {
        const signed char r = reach[static_cast<std::size_t>(q)];
        if (r < 0) continue;
        ++certain;
        const bool ok =
            LegIkWorld(model, leg, pose, body_z_W, Eigen::Vector3d(x[q], y[q], z[q])).ok();
        EXPECT_EQ(r == 1, ok) << model.kinematics->Source() << " " << LegName(leg) << " foot "
                              << x[q] << ", " << y[q] << ", " << z[q];
        reachable += ok ? 1 : 0;
      }
      // The test decides nearly every foot and finds both answers.
      EXPECT_GT(certain, static_cast<int>(0.9 * static_cast<double>(x.size())));
      EXPECT_GT(reachable, 0);
      EXPECT_LT(reachable, certain);
    }
  }
}

TEST(LegKinematics, TheHipFrameOfEq1IsRefusedForAUrdfRobotNamingIt) {
  const RobotModel urdf = PaperFromUrdf();
  try {
    FootInHipEq1(urdf, JointAngles{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "FootInHipEq1: the hip frame of Eq. 1 belongs to the paper's kinematics, but the "
              "robot was read from the URDF '" +
                  ShippedRobotsDir() + "/paper.urdf' (use the body frame)");
  }
  EXPECT_THROW(BodyToHip(urdf, Leg::kLF, Eigen::Vector3d::Zero()), InputError);
  EXPECT_NO_THROW(BodyToHip(RobotModel::Paper(), Leg::kLF, Eigen::Vector3d::Zero()));
}

}  // namespace
}  // namespace foothold
