// A robot from its URDF alone: the proposed stance against its rule (each foot under its
// hip-flexion axis at kStanceReachFraction of the longest reach, the knee as the limits allow),
// the same kinematics as with a stance file, the stance file written and read back, the
// lopsided-stance warning, the links skipped, and one clear error for a leg that cannot stand.

#include "foothold/robot/stance_proposal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/robot_summary.h"
#include "foothold/robot/urdf_robot.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ShippedUrdf(const std::string& name) {
  return (std::filesystem::path(ShippedRobotsDir()) / (name + ".urdf")).string();
}

// The text with the first `from` replaced by `to` (the test's edit must apply).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The rule, checked on the proposal: the foot sphere's centre straight under the hip-flexion
// joint's point (x; y keeps the chain's offset along the axis), at 0.8 of the longest reach.
void ExpectFeetUnderHips(const UrdfRobot& robot) {
  for (Leg leg : kAllLegs) {
    SCOPED_TRACE(LegName(leg));
    const SerialLeg& chain = robot.leg(leg).chain;
    const JointAngles& q = chain.nominal();
    EXPECT_TRUE(chain.WithinLimits(q));
    const Eigen::Vector3d foot = chain.Foot(q);
    const Eigen::Vector3d hip = chain.joints()[1].point_B;
    EXPECT_NEAR(foot.x(), hip.x(), 1e-9);
    EXPECT_LT(foot.z(), hip.z());
  }
}

TEST(StanceProposal, Go1FromItsUrdfAloneHasTheSameKinematics) {
  const UrdfRobot bare = ReadUrdfRobotWithoutStance(ShippedUrdf("go1"));
  const UrdfRobot shipped =
      ReadUrdfRobot((std::filesystem::path(ShippedRobotsDir()) / "go1.stance.yaml").string());
  EXPECT_TRUE(bare.stance_proposed);
  EXPECT_TRUE(bare.stance_path.empty());
  ASSERT_EQ(bare.stance_notes.size(), 4u);
  const JointAngles q = JointAngles::FromDegrees(5.0, 40.0, -80.0);
  for (Leg leg : kAllLegs) {
    EXPECT_EQ(bare.leg(leg).foot_link, shipped.leg(leg).foot_link);
    EXPECT_LT((bare.leg(leg).link_chain.Foot(q) - shipped.leg(leg).link_chain.Foot(q)).norm(),
              1e-15);
  }
  EXPECT_DOUBLE_EQ(bare.foot_radius_m, shipped.foot_radius_m);
  ExpectFeetUnderHips(bare);
  // Go1's calf joint bends one way only: every knee points backwards, towards the body's centre
  // for the front legs and away from it for the hind legs.
  const StanceProposal p = ProposeStance(bare, "go1");
  EXPECT_TRUE(p.legs[LegIndex(Leg::kLF)].knee_inward);
  EXPECT_FALSE(p.legs[LegIndex(Leg::kLB)].knee_inward);
  EXPECT_FALSE(p.legs[LegIndex(Leg::kLF)].knee_choice);
  // Thigh and calf are both 0.213 m, the calf's limit -50.88 deg: the longest reach is
  // 2 * 0.213 * cos(50.88 deg / 2) = 0.38474 m, the depth 0.8 of it.
  EXPECT_NEAR(p.legs[0].longest_reach_m, 2.0 * 0.213 * std::cos(DegToRad(50.8786) / 2.0), 2e-4);
  EXPECT_NEAR(p.legs[0].depth_m, kStanceReachFraction * p.legs[0].longest_reach_m, 1e-12);
  EXPECT_NEAR(bare.body_height_m, p.legs[0].depth_m + bare.foot_radius_m, 1e-9);
}

TEST(StanceProposal, AnymalKneesPointInwardWhenEitherWayIsAllowed) {
  const UrdfRobot bare = ReadUrdfRobotWithoutStance(ShippedUrdf("anymal_c"));
  ExpectFeetUnderHips(bare);
  const StanceProposal p = ProposeStance(bare, "anymal_c");
  for (Leg leg : kAllLegs) {
    EXPECT_TRUE(p.legs[LegIndex(leg)].knee_inward) << LegName(leg);
    EXPECT_TRUE(p.legs[LegIndex(leg)].knee_choice) << LegName(leg);
  }
  // Mirrored front and hind legs: mirrored angles, a symmetric stance, no warning.
  const JointAngles f = bare.leg(Leg::kLF).chain.nominal();
  const JointAngles h = bare.leg(Leg::kLB).chain.nominal();
  EXPECT_NEAR(f.beta_rad, -h.beta_rad, 1e-9);
  EXPECT_NEAR(f.gamma_rad, -h.gamma_rad, 1e-9);
  EXPECT_TRUE(bare.warnings.empty()) << bare.warnings.front();
}

TEST(StanceProposal, TheStanceFileWrittenReadsBackToTheSameRobot) {
  const std::string urdf = ShippedUrdf("anymal_c");
  const UrdfRobot bare = ReadUrdfRobotWithoutStance(urdf);
  const std::string text = StanceFileText(bare, urdf);
  const UrdfRobot read = ParseUrdfRobot(text, Slurp(urdf), "proposal.stance.yaml", urdf);
  EXPECT_FALSE(read.stance_proposed);
  for (Leg leg : kAllLegs) {
    const JointAngles a = bare.leg(leg).chain.nominal(), b = read.leg(leg).chain.nominal();
    // Written with 4 decimals of a degree.
    EXPECT_NEAR(RadToDeg(a.beta_rad), RadToDeg(b.beta_rad), 5e-5);
    EXPECT_NEAR(RadToDeg(a.gamma_rad), RadToDeg(b.gamma_rad), 5e-5);
  }
  EXPECT_NEAR(read.body_height_m, bare.body_height_m, 1e-5);
}

TEST(StanceProposal, OneJointListForMirroredLegsIsWarnedAboutAsLopsided) {
  const std::string urdf = ShippedUrdf("anymal_c");
  const UrdfRobot r =
      ParseUrdfRobot("urdf: anymal_c.urdf\nnominal_joints_deg: [0.0, 22.9183, -45.8366]\n",
                     Slurp(urdf), "one.stance.yaml", urdf);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("lopsided"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("one joint list"), std::string::npos) << r.warnings[0];
  const UrdfRobot shipped =
      ReadUrdfRobot((std::filesystem::path(ShippedRobotsDir()) / "anymal_c.stance.yaml").string());
  EXPECT_TRUE(shipped.warnings.empty());
}

TEST(StanceProposal, ALegThatCannotStandIsOneErrorNamingItsJoints) {
  const std::string urdf = ShippedUrdf("go1");
  // FL's thigh held pointing up and back: its foot cannot come under its hip.
  std::string text = Slurp(urdf);
  const std::size_t joint = text.find("<joint name=\"FL_thigh_joint\"");
  ASSERT_NE(joint, std::string::npos);
  const std::size_t limit = text.find("<limit", joint);
  const std::size_t end = text.find("/>", limit);
  text.replace(limit, end + 2 - limit,
               "<limit effort=\"23.7\" lower=\"2.0\" upper=\"2.1\" velocity=\"30\"/>");
  const std::string e = ErrorOf([&] { ParseUrdfRobotWithoutStance(text, "stiff.urdf"); });
  EXPECT_NE(e.find("URDF 'stiff.urdf': leg LF"), std::string::npos) << e;
  EXPECT_NE(e.find("FL_thigh_joint"), std::string::npos) << e;
  EXPECT_NE(e.find("within its limits"), std::string::npos) << e;
}

TEST(StanceProposal, FeetWithMeshesOnlyNameTheFootLink) {
  std::string text = Slurp(ShippedUrdf("go1"));
  // Every foot sphere becomes a mesh.
  for (std::size_t at = text.find("<sphere"); at != std::string::npos;
       at = text.find("<sphere", at)) {
    const std::size_t end = text.find("/>", at);
    text.replace(at, end + 2 - at, "<mesh filename=\"foot.stl\"/>");
  }
  const std::string e = ErrorOf([&] { ParseUrdfRobotWithoutStance(text, "meshes.urdf"); });
  EXPECT_NE(e.find("URDF 'meshes.urdf': foot link '"), std::string::npos) << e;
  EXPECT_NE(e.find("no sphere collision"), std::string::npos) << e;
}

TEST(StanceProposal, ALinkOffTheLegsIsListedAsSkipped) {
  const std::string urdf = ShippedUrdf("go1");
  const std::string text =
      Replaced(Slurp(urdf), "</robot>",
               "<link name=\"head\"/><joint name=\"head_joint\" type=\"revolute\"><parent "
               "link=\"trunk\"/><child link=\"head\"/><axis xyz=\"0 0 1\"/><limit effort=\"1\" "
               "lower=\"-1\" upper=\"1\" velocity=\"1\"/></joint></robot>");
  const UrdfRobot r = ParseUrdfRobot(Slurp(urdf.substr(0, urdf.size() - 5) + ".stance.yaml"), text,
                                     "go1.stance.yaml", urdf);
  ASSERT_EQ(r.skipped_links.size(), 1u);
  EXPECT_EQ(r.skipped_links[0], "link 'head': moves with joint 'head_joint', not a leg's");
  const RobotModel model = LoadRobotModel("go1");
  const auto j = RobotSummaryJson(model);
  EXPECT_EQ(j["kinematics"], "urdf");
  EXPECT_EQ(j["legs"]["LF"]["foot_link"], "FL_foot");
  EXPECT_EQ(j["legs"]["LF"]["joints"][2]["name"], "FL_calf_joint");
  EXPECT_NEAR(j["legs"]["LF"]["joints"][2]["min_deg"].get<double>(), -161.4599, 1e-3);
  EXPECT_NEAR(j["mass_kg"].get<double>(), 13.1, 0.05);
}

}  // namespace
}  // namespace foothold
