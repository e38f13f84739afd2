// Robots read from a URDF: the legs found and named, forward kinematics against an independent
// product of the URDF's joint transforms, inverse kinematics round trips, the Jacobian, the
// stance, and one clear error for every broken description.

#include "foothold/robot/urdf_robot.h"

#include <gtest/gtest.h>
#include <tinyxml.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/paper_urdf.h"
#include "foothold/robot/robot_model.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using testing::ScratchPath;

std::string RobotsDir() {
  return ShippedRobotsDir();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// An independent forward kinematics: the URDF read with TinyXML, each joint's origin (xyz, then
// roll-pitch-yaw about fixed axes) and its turn about its axis multiplied from the root link to
// the foot link. Shares nothing with the library's chain code.
class ReferenceFk {
 public:
  explicit ReferenceFk(const std::string& urdf_path) {
    doc_.LoadFile(urdf_path.c_str());
    for (TiXmlElement* j = doc_.RootElement()->FirstChildElement("joint"); j != nullptr;
         j = j->NextSiblingElement("joint")) {
      const std::string child = j->FirstChildElement("child")->Attribute("link");
      joint_of_child_[child] = j;
    }
  }

  // The foot link's origin in the root frame, the movable joints taking q in order from the root.
  Eigen::Vector3d Foot(const std::string& foot_link, const std::vector<double>& q) const {
    std::vector<const TiXmlElement*> chain;
    for (std::string link = foot_link; joint_of_child_.count(link);) {
      const TiXmlElement* j = joint_of_child_.at(link);
      chain.insert(chain.begin(), j);
      link = j->FirstChildElement("parent")->Attribute("link");
    }
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    std::size_t k = 0;
    for (const TiXmlElement* j : chain) {
      const TiXmlElement* origin = j->FirstChildElement("origin");
      const Eigen::Vector3d xyz = Triple(origin, "xyz"), rpy = Triple(origin, "rpy");
      Eigen::Isometry3d o = Eigen::Isometry3d::Identity();
      o.translation() = xyz;
      o.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      t = t * o;
      if (std::string(j->Attribute("type")) != "fixed") {
        const Eigen::Vector3d axis = Triple(j->FirstChildElement("axis"), "xyz").normalized();
        Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
        r.linear() = Eigen::AngleAxisd(q.at(k++), axis).toRotationMatrix();
        t = t * r;
      }
    }
    EXPECT_EQ(k, q.size());
    return t.translation();
  }

 private:
  static Eigen::Vector3d Triple(const TiXmlElement* e, const char* name) {
    Eigen::Vector3d v(0, 0, 0);
    if (e == nullptr || e->Attribute(name) == nullptr) return v;
    std::istringstream in(e->Attribute(name));
    in >> v.x() >> v.y() >> v.z();
    return v;
  }
  TiXmlDocument doc_;
  std::map<std::string, const TiXmlElement*> joint_of_child_;
};

JointAngles RandomJoints(const SerialLeg& leg, std::mt19937& rng) {
  double q[3];
  for (int k = 0; k < 3; ++k) {
    // Within the range, and within one turn for the wide ones (ANYmal's HFE spans 3 turns).
    const JointRange& r = leg.joints()[k].range_deg;
    const double lo = std::max(r.min_deg, -180.0), hi = std::min(r.max_deg, 180.0);
    q[k] = DegToRad(std::uniform_real_distribution<double>(lo, hi)(rng));
  }
  return JointAngles{q[0], q[1], q[2]};
}

struct Named {
  const char* robot;
  const char* urdf;
  std::array<const char*, 4> feet;  // LF, RF, LB, RB
};
const Named kRobots[] = {
    {"go1", "go1.urdf", {"FL_foot", "FR_foot", "RL_foot", "RR_foot"}},
    {"anymal_c", "anymal_c.urdf", {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"}},
};

TEST(UrdfRobot, ShippedRobotsNameTheirLegsByCorner) {
  for (const Named& n : kRobots) {
    const RobotModel model = LoadRobotModel(n.robot);
    ASSERT_NE(model.kinematics->Urdf(), nullptr);
    for (Leg leg : kAllLegs) {
      EXPECT_EQ(model.kinematics->Urdf()->leg(leg).foot_link, n.feet[LegIndex(leg)]) << n.robot;
      const Eigen::Vector3d hip = HipPositionInBody(model, leg);
      EXPECT_EQ(hip.x() > 0, IsFront(leg)) << n.robot;
      EXPECT_EQ(hip.y() > 0, IsLeft(leg)) << n.robot;
      EXPECT_TRUE(model.kinematics->Urdf()->leg(leg).chain.closed_form()) << n.robot;
    }
    EXPECT_THROW(RobotModelToJsonString(model), InputError);  // its files describe it
  }
}

TEST(UrdfRobot, FeetFoundWithoutNamesAreTheSame) {
  for (const Named& n : kRobots) {
    const std::string base = ScratchPath(std::string("found_") + n.robot);
    std::ofstream(base + ".urdf") << Slurp(RobotsDir() + "/" + n.urdf);
    std::ofstream(base + ".stance.yaml") << "urdf: found_" << n.robot
                                         << ".urdf\nnominal_joints_deg: [0, 40, -80]\n"
                                            "body_height: 0.3\n";
    const UrdfRobot robot = ReadUrdfRobot(base + ".stance.yaml");
    for (Leg leg : kAllLegs) EXPECT_EQ(robot.leg(leg).foot_link, n.feet[LegIndex(leg)]);
  }
}

TEST(UrdfRobot, ForwardKinematicsEqualsAnIndependentProductOfTheJointTransforms) {
  for (const Named& n : kRobots) {
    const RobotModel model = LoadRobotModel(n.robot);
    const ReferenceFk reference(RobotsDir() + "/" + n.urdf);
    std::mt19937 rng(2019);
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      for (Leg leg : kAllLegs) {
        const UrdfLeg& l = model.kinematics->Urdf()->leg(leg);
        const JointAngles q = RandomJoints(l.chain, rng);
        const Eigen::Vector3d expected =
            reference.Foot(l.foot_link, {q.alpha_rad, q.beta_rad, q.gamma_rad});
        worst = std::max(worst, (l.link_chain.Foot(q) - expected).norm());
      }
    }
    EXPECT_LT(worst, 1e-12) << n.robot;
  }
}

TEST(UrdfRobot, InverseKinematicsRoundTripsOverTheJointRanges) {
  for (const Named& n : kRobots) {
    const RobotModel model = LoadRobotModel(n.robot);
    std::mt19937 rng(7);
    int solved = 0;
    for (int i = 0; i < 500; ++i) {
      for (Leg leg : kAllLegs) {
        const SerialLeg& chain = model.kinematics->Urdf()->leg(leg).chain;
        const JointAngles q = RandomJoints(chain, rng);
        const Eigen::Vector3d foot = chain.Foot(q);
        const IkResult ik = chain.SolveIk(foot, q);
        if (!ik.ok()) {
          ADD_FAILURE() << n.robot << " " << LegName(leg) << ": " << ik.failure;
          continue;
        }
        EXPECT_LT((chain.Foot(*ik.joints) - foot).norm(), 1e-9);
        // The reference is a solution itself, so the nearest one is it.
        EXPECT_NEAR(std::remainder(ik.joints->alpha_rad - q.alpha_rad, 2 * M_PI), 0.0, 1e-7);
        EXPECT_NEAR(std::remainder(ik.joints->beta_rad - q.beta_rad, 2 * M_PI), 0.0, 1e-7);
        EXPECT_NEAR(std::remainder(ik.joints->gamma_rad - q.gamma_rad, 2 * M_PI), 0.0, 1e-7);
        ++solved;
      }
    }
    EXPECT_EQ(solved, 2000) << n.robot;
  }
}

TEST(UrdfRobot, TheNumericSolverAgreesWithTheClosedForm) {
  const RobotModel model = LoadRobotModel("anymal_c");
  std::mt19937 rng(11);
  for (int i = 0; i < 100; ++i) {
    const SerialLeg& chain = model.kinematics->Urdf()->leg(Leg::kLF).chain;
    const JointAngles q = RandomJoints(chain, rng);
    const Eigen::Vector3d foot = chain.Foot(q);
    const IkResult numeric = chain.SolveIkNumeric(foot, q);
    ASSERT_FALSE(numeric.all_solutions.empty());
    for (const JointAngles& s : numeric.all_solutions) {
      EXPECT_LT((chain.Foot(s) - foot).norm(), 1e-8);
    }
  }
}

TEST(UrdfRobot, JacobianMatchesFiniteDifferences) {
  const RobotModel model = LoadRobotModel("go1");
  const SerialLeg& chain = model.kinematics->Urdf()->leg(Leg::kRB).chain;
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const JointAngles q = RandomJoints(chain, rng);
    const Eigen::Matrix3d jac = chain.Jacobian(q);
    constexpr double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      JointAngles plus = q, minus = q;
      double* p[3] = {&plus.alpha_rad, &plus.beta_rad, &plus.gamma_rad};
      double* m[3] = {&minus.alpha_rad, &minus.beta_rad, &minus.gamma_rad};
      *p[k] += h;
      *m[k] -= h;
      const Eigen::Vector3d fd = (chain.Foot(plus) - chain.Foot(minus)) / (2 * h);
      EXPECT_LT((jac.col(k) - fd).norm(), 1e-8);
    }
  }
}

TEST(UrdfRobot, UnreachableTargetsSayWhy) {
  const RobotModel model = LoadRobotModel("go1");
  const SerialLeg& chain = model.kinematics->Urdf()->leg(Leg::kLF).chain;
  const IkResult far = chain.SolveIk(Eigen::Vector3d(0.19, 0.13, -1.0));
  EXPECT_EQ(far.failure_kind, IkFailure::kOutOfReach);
  EXPECT_NE(far.failure.find("out of reach"), std::string::npos) << far.failure;
  // Straight down at full stretch needs the calf at 0 deg, outside [-161.5, -50.9] deg.
  const IkResult straight =
      chain.SolveIk(chain.Foot(JointAngles{0.0, 0.0, 0.0}) + Eigen::Vector3d(0, 0, 1e-4));
  EXPECT_EQ(straight.failure_kind, IkFailure::kJointLimits) << straight.failure;
  EXPECT_NE(straight.failure.find("FL_calf_joint"), std::string::npos) << straight.failure;
}

TEST(UrdfRobot, TheStanceGivesBodyHeightDefaultFootholdsAndTheKneeBranch) {
  const RobotModel model = LoadRobotModel("go1");
  // Thigh 51.5662 deg and calf -103.1324 deg put the foot straight under the thigh joint, at
  // 2 x 0.213 cos(51.5662 deg) = 0.2648 m, and the foot sphere's radius 0.02 m lower.
  EXPECT_NEAR(model.body_height_m, 2 * 0.213 * std::cos(DegToRad(51.5662)) + 0.02, 1e-9);
  EXPECT_NEAR(model.foot_radius_m, 0.02, 1e-15);
  const Eigen::Vector2d lf = DefaultFootholdOffset(model, Leg::kLF);
  EXPECT_NEAR(lf.x(), 0.1881, 1e-6);
  EXPECT_NEAR(lf.y(), 0.04675 + 0.08, 1e-9);
  // The default stance's inverse kinematics keeps the nominal (knee-backward) branch.
  for (Leg leg : kAllLegs) {
    const IkResult ik = DefaultStanceIk(model, leg);
    ASSERT_TRUE(ik.ok()) << ik.failure;
    EXPECT_NEAR(RadToDeg(ik.joints->gamma_rad), -103.1324, 1e-6);
  }
  EXPECT_NEAR(model.a, 0.3762 / 2, 1e-12);
  EXPECT_NEAR(model.b, 0.0935 / 2, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The paper's robot as a URDF.

TEST(PaperUrdf, TheShippedFilesAreTheGeneratedOnes) {
  EXPECT_EQ(Slurp(RobotsDir() + "/paper.urdf"), PaperUrdf(RobotModel::Paper()));
  EXPECT_EQ(Slurp(RobotsDir() + "/paper.stance.yaml"),
            PaperStance(RobotModel::Paper(), "paper.urdf"));
}

TEST(PaperUrdf, GivesEq1AndTable6) {
  const RobotModel paper = RobotModel::Paper();
  const RobotModel urdf = LoadRobotModel(RobotsDir() + "/paper.urdf");
  ASSERT_NE(urdf.kinematics->Urdf(), nullptr);
  // Eq. 1 (as FootInBody of the paper's kinematics) at 1,000 seeded joint sets per leg.
  std::mt19937 rng(2019);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    for (Leg leg : kAllLegs) {
      const SerialLeg& chain = urdf.kinematics->Urdf()->leg(leg).link_chain;
      const JointAngles q = RandomJoints(chain, rng);
      worst = std::max(worst, (chain.Foot(q) - FootInBody(paper, leg, q)).norm());
      // The limits are Table 2's.
      EXPECT_EQ(chain.WithinLimits(q), WithinLimits(paper, q));
    }
  }
  EXPECT_LT(worst, 1e-12);
  // Table 6: the default footholds at O_c = (1.50, 1.43), heading 0.
  const BodyPose2 pose{Eigen::Vector2d(1.50, 1.43), 0.0};
  const Eigen::Vector2d table6[4] = {{1.98, 1.73}, {2.01, 1.13}, {1.02, 1.73}, {0.99, 1.13}};
  for (Leg leg : kAllLegs) {
    EXPECT_LT((DefaultFoothold(urdf, pose, leg) - table6[LegIndex(leg)]).norm(), 1e-12);
    // The stance is the paper's, on the same knee branch.
    const IkResult a = DefaultStanceIk(urdf, leg), b = DefaultStanceIk(paper, leg);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NEAR(a.joints->gamma_rad, b.joints->gamma_rad, 1e-9);
    EXPECT_NEAR(a.joints->beta_rad, b.joints->beta_rad, 1e-9);
  }
  EXPECT_EQ(urdf.body_height_m, 0.62);
  EXPECT_EQ(urdf.foot_radius_m, 0.03);
  EXPECT_NEAR(urdf.a, paper.a, 1e-15);
  EXPECT_NEAR(urdf.b, paper.b, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Bad input: one sentence naming the file and the element.

std::string ErrorOf(const std::string& urdf_text, const std::string& stance_extra = "") {
  std::ofstream(ScratchPath("r.urdf")) << urdf_text;
  std::ofstream(ScratchPath("r.stance.yaml")) << "urdf: r.urdf\nnominal_joints_deg: [0, 45, -90]\n"
                                              << stance_extra;
  try {
    LoadRobotModel(ScratchPath("r.urdf"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Go1With(const std::string& from, const std::string& to) {
  std::string text = Slurp(RobotsDir() + "/go1.urdf");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// A small quadruped of `legs` legs (at most 6 corners), each hip-thigh-calf with a foot sphere.
std::string SmallRobot(int legs) {
  const char* corners[6] = {"0.2 0.1 0",   "0.2 -0.1 0", "-0.2 0.1 0",
                            "-0.2 -0.1 0", "0.0 0.1 0",  "0.0 -0.1 0"};
  std::ostringstream x;
  x << "<robot name='small'><link name='t'><collision><geometry><box size='0.5 0.2 0.1'/>"
       "</geometry></collision></link>\n";
  const auto joint = [&](int leg, int k, const char* parent, const char* child, const char* xyz,
                         const char* axis) {
    x << "<joint name='l" << leg << "_" << k << "' type='revolute'><parent link='l" << leg << parent
      << "'/><child link='l" << leg << child << "'/><origin xyz='" << xyz << "'/><axis xyz='"
      << axis << "'/><limit lower='-3' upper='3' effort='1' velocity='1'/>"
      << "</joint>\n<link name='l" << leg << child << "'/>\n";
  };
  for (int leg = 0; leg < legs; ++leg) {
    x << "<joint name='l" << leg << "_0' type='fixed'><parent link='t'/><child link='l" << leg
      << "_base'/><origin xyz='" << corners[leg] << "'/></joint>\n<link name='l" << leg
      << "_base'/>\n";
    joint(leg, 1, "_base", "_h", "0 0 0", "1 0 0");
    joint(leg, 2, "_h", "_t", "0 0 0", "0 1 0");
    joint(leg, 3, "_t", "_s", "0 0 -0.2", "0 1 0");
    x << "<joint name='l" << leg << "_f' type='fixed'><parent link='l" << leg
      << "_s'/><child link='l" << leg << "_foot'/><origin xyz='0 0 -0.2'/></joint>\n<link name='l"
      << leg << "_foot'><collision><geometry><sphere radius='0.02'/></geometry></collision>"
      << "</link>\n";
  }
  x << "</robot>\n";
  return x.str();
}

std::string CoaxialHipAndThigh() {
  std::string text = SmallRobot(4);
  const std::string from = "<child link='l0_t'/><origin xyz='0 0 0'/><axis xyz='0 1 0'/>";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, from.size(),
                      "<child link='l0_t'/><origin xyz='0 0 0'/><axis xyz='1 0 0'/>");
}

TEST(UrdfRobotBadInput, OtherThanFourLegsIsOneError) {
  EXPECT_EQ(ErrorOf(SmallRobot(4)), "");
  EXPECT_NE(ErrorOf(SmallRobot(3)).find("found 3 legs (feet: l0_foot, l1_foot, l2_foot)"),
            std::string::npos)
      << ErrorOf(SmallRobot(3));
  EXPECT_NE(ErrorOf(SmallRobot(6)).find("found 6 legs"), std::string::npos);
}

TEST(UrdfRobotBadInput, EveryBrokenDescriptionIsOneSentenceNamingTheElement) {
  const struct {
    std::string urdf, stance, expected;
  } cases[] = {
      {"<robot name='x'><link name='a'>", "", "not XML"},
      {"this is not a robot", "", "not XML"},
      {Go1With("<parent link=\"FR_thigh\"/>", "<parent link=\"FR_thigh_gone\"/>"), "",
       "not a valid URDF"},
      {Go1With("<limit effort=\"35.55\" lower=\"-2.818\" upper=\"-0.888\" velocity=\"20.06\"/>",
               ""),
       "", "not a valid URDF"},
      // The calf's child made the thigh: the thigh is the child of two joints (a fuzzer's find:
      // urdfdom kept such loops alive forever).
      {Go1With("<parent link=\"FR_thigh\"/>\n    <child link=\"FR_calf\"/>",
               "<parent link=\"FR_thigh\"/>\n    <child link=\"FR_hip\"/>"),
       "", "link 'FR_hip' is the child of two joints ('FR_hip_joint' and 'FR_calf_joint')"},
      // The hip hung from its own calf: a loop with one parent per link.
      {Go1With("<parent link=\"trunk\"/>\n    <child link=\"FR_hip\"/>",
               "<parent link=\"FR_calf\"/>\n    <child link=\"FR_hip\"/>"),
       "", "the joints form a loop through link"},
      {Go1With("<joint name=\"FR_hip_joint\" type=\"revolute\">",
               "<joint name=\"FR_hip_joint\" type=\"fixed\">"),
       "", "has 2 movable joints"},
      {Slurp(RobotsDir() + "/go1.urdf"),
       "feet: {LF: FL_calf, RF: FR_foot, LB: RL_foot, RB: RR_foot}\n",
       "foot link 'FL_calf' is not a leaf"},
      {Slurp(RobotsDir() + "/go1.urdf"),
       "feet: {LF: FL_foot, RF: FR_foot, LB: RL_foot, XX: RR_foot}\n", "unknown leg 'XX'"},
      {Slurp(RobotsDir() + "/go1.urdf"),
       "feet: {LF: FL_foot, RF: FR_foot, LB: RL_foot, RB: nope}\n", "no link 'nope'"},
      {Slurp(RobotsDir() + "/go1.urdf"),
       "feet: {LF: FR_foot, RF: FL_foot, LB: RL_foot, RB: RR_foot}\n", "lies at the RF corner"},
      {Slurp(RobotsDir() + "/go1.urdf"), "wheels: 4\n", "unknown key 'wheels'"},
      // The calf joint moved onto the thigh joint's axis (a fuzzer's find): two joints about one
      // line cannot place a foot in 3D.
      {Go1With("<origin rpy=\"0 0 0\" xyz=\"0 0 -0.213\"/>",
               "<origin rpy=\"0 0 0\" xyz=\"0 0 0\"/>"),
       "", "is degenerate: the two joints turn about one line"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: {stride: 0.1, speed: 2}\n",
       "gait: unknown key 'speed' (expected stride, swing_height"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: {stride: -0.1}\n",
       "gait.stride: expected a length in (0, 5] m, got -0.1"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: {servo_kp: 2e7}\n",
       "gait.servo_kp: expected a number in (0, 1e+06], got 2e+07"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: {max_torque: .nan}\n",
       "gait.max_torque: expected a number in (0, 1e+06], got nan"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: [1, 2]\n", "gait: expected a mapping of gait keys"},
      {Slurp(RobotsDir() + "/go1.urdf"), "gait: {stride: fast}\n", "unexpected YAML structure"},
      // Joint limits: finite, lower < upper, inside [-720, 720] deg (kMaxUrdfJointAngleDeg).
      {Go1With("lower=\"-2.818\" upper=\"-0.888\"", "lower=\"-1e308\" upper=\"1e308\""), "",
       "joint 'FR_calf_joint' has the limits lower -1e+308, upper 1e+308 rad (-inf, inf deg); a "
       "revolute joint needs min < max inside [-720, 720] deg"},
      {Go1With("lower=\"-2.818\" upper=\"-0.888\"", "lower=\"-100\" upper=\"100\""), "",
       "joint 'FR_calf_joint' has the limits lower -100, upper 100 rad (-5729.58, 5729.58 deg)"},
      {Go1With("lower=\"-2.818\" upper=\"-0.888\"", "lower=\"-0.888\" upper=\"-2.818\""), "",
       "joint 'FR_calf_joint' has the limits lower -0.888, upper -2.818 rad"},
      // Lengths: every origin and each leg's lengths within 5 m (kMaxRobotLengthM).
      {Go1With("<origin rpy=\"0 0 0\" xyz=\"0 0 -0.213\"/>",
               "<origin rpy=\"0 0 0\" xyz=\"0 0 -1e6\"/>"),
       "",
       "the origin of joint 'FR_calf_joint' lies at (0, 0, -1e+06) m from its frame; foothold "
       "reads robots whose origins are finite and within 5 m"},
      // Masses and inertias as a physics engine takes them.
      {Go1With("<mass value=\"5.204\"/>", "<mass value=\"-1\"/>"), "",
       "link 'trunk' has the mass -1 kg; a mass is a finite number >= 0"},
      {Go1With("ixx=\"0.0168128557\"", "ixx=\"-0.0168128557\""), "",
       "link 'trunk' has the inertia ixx -0.0168129, iyy"},
      // Coaxial joints 1 and 2 (both about x through one point): one joint in effect.
      {CoaxialHipAndThigh(), "",
       "the leg of joints 'l0_1' and 'l0_2' is degenerate: the two joints turn about one line"},
      // Unterminated constructs the XML parser would read past the end of the text to close.
      {Slurp(RobotsDir() + "/go1.urdf") + "<!-- no end", "",
       "not XML (the text ends inside a comment begun at line"},
      {"<robot name='x'>\n<link name='a\n", "",
       "not XML (the text ends inside an attribute value begun at line 2)"},
  };
  for (const auto& c : cases) {
    const std::string message = ErrorOf(c.urdf, c.stance);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.expected << " | " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_TRUE(message.find("r.urdf") != std::string::npos ||
                message.find("r.stance.yaml") != std::string::npos)
        << message;
  }
}

TEST(UrdfRobot, TheGaitKeysOfTheStanceFileAreKept) {
  std::ofstream(ScratchPath("g.urdf")) << Slurp(RobotsDir() + "/go1.urdf");
  std::ofstream(ScratchPath("g.stance.yaml"))
      << "urdf: g.urdf\nnominal_joints_deg: [0, 45, -90]\ngait: {stride: 0.12, servo_kp: 250}\n";
  const RobotModel model = LoadRobotModel(ScratchPath("g.urdf"));
  EXPECT_DOUBLE_EQ(*model.kinematics->Urdf()->gait.stride_m, 0.12);
  EXPECT_DOUBLE_EQ(*model.kinematics->Urdf()->gait.servo_kp_Nm_per_rad, 250.0);
  EXPECT_FALSE(model.kinematics->Urdf()->gait.swing_height_m.has_value());
  // The shipped robots give no gait key: every number is the rule's (docs/SIMULATION.md, "The gait
  // keys"), and their joints' URDF effort limits apply.
  for (const char* name : {"go1", "anymal_c"}) {
    const RobotModel shipped = LoadRobotModel(name);  // keeps the robot its gait belongs to
    const UrdfGait& g = shipped.kinematics->Urdf()->gait;
    for (const auto& v : {g.stride_m, g.swing_height_m, g.min_swing_height_m, g.stability_margin_m,
                          g.max_raise_m, g.touchdown_force_N, g.servo_kp_Nm_per_rad,
                          g.servo_damping_Nms_per_rad, g.armature_kgm2}) {
      EXPECT_FALSE(v.has_value()) << name;
    }
    EXPECT_FALSE(g.max_torque_Nm.has_value()) << name;
    for (const Leg leg : kAllLegs) {
      for (const LegJoint& j : shipped.kinematics->Urdf()->leg(leg).chain.joints()) {
        EXPECT_GT(j.effort_Nm, 0.0) << name << " " << j.name;
      }
    }
  }
}

TEST(UrdfRobotBadInput, AUrdfWithoutAStanceFileSaysWhatIsMissing) {
  std::ofstream(ScratchPath("alone.urdf")) << Slurp(RobotsDir() + "/go1.urdf");
  try {
    LoadRobotModel(ScratchPath("alone.urdf"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alone.stance.yaml"), std::string::npos) << e.what();
  }
}

TEST(UrdfRobotBadInput, AStanceFileWithANullUrdfNamesTheKey) {
  for (const char* value : {"~", "null", "''", "[a.urdf]"}) {
    std::ofstream(ScratchPath("n.stance.yaml"))
        << "urdf: " << value << "\nnominal_joints_deg: [0, 45, -90]\n";
    try {
      LoadRobotModel(ScratchPath("n.stance.yaml"));
      ADD_FAILURE() << value;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("n.stance.yaml': urdf: expected the URDF's file name, got "),
                std::string::npos)
          << message;
    }
  }
}

TEST(UrdfRobotBadInput, AUrdfThatDoesNotExistIsNotFound) {
  const std::string path = ScratchPath("no_such_robot.urdf");
  try {
    LoadRobotModel(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "URDF '" + path + "': not found");
  }
}

// ---------------------------------------------------------------------------------------------
// The XML nesting scanner: the depth the XML parser reaches, before it runs.

std::string Nested(int levels, const std::string& open = "<a>", const std::string& close = "</a>") {
  std::string text;
  for (int k = 0; k < levels; ++k) text += open;
  for (int k = 0; k < levels; ++k) text += close;
  return text;
}

TEST(XmlNesting, CountsTheLevelsExactly) {
  EXPECT_EQ(ScanXmlNesting("").depth, 0);
  EXPECT_EQ(ScanXmlNesting("<a/>").depth, 1);
  EXPECT_EQ(ScanXmlNesting("<a><b/><c><d/></c></a>").depth, 3);  // a self-closing tag is a level
  for (int levels : {1, 5, 99, 100, 101, 1000}) {
    const XmlNesting n = ScanXmlNesting(Nested(levels));
    EXPECT_EQ(n.depth, levels);
    EXPECT_EQ(n.too_deep_line, levels > kMaxUrdfDepth ? 1 : 0);
    EXPECT_EQ(n.unterminated, "");
  }
  // Siblings do not nest; a second top-level element starts again from level 1.
  EXPECT_EQ(ScanXmlNesting("<r><a></a><a></a><a><b/></a></r><s><t></t></s>").depth, 3);
  EXPECT_EQ(ScanXmlNesting("<r></r>\n <s><t><u/></t></s>").depth, 3);
}

TEST(XmlNesting, AttributeValuesHoldAnyText) {
  // A value holding "/>" or ">" does not end the tag (the probe's 50,000-level input).
  EXPECT_EQ(ScanXmlNesting(Nested(150, "<a b=\"/>\">")).depth, 150);
  EXPECT_EQ(ScanXmlNesting(Nested(150, "<a b='>' c=\"'/>'\" >")).depth, 150);
  EXPECT_EQ(ScanXmlNesting("<a b='<c><d><e>'><f/></a>").depth, 2);
  EXPECT_EQ(ScanXmlNesting("<a b = \"x\"\n  c='y'/>").depth, 1);
}

TEST(XmlNesting, CommentsCdataDeclarationsAndInstructionsAreNotElements) {
  const std::string deep = Nested(200);
  EXPECT_EQ(ScanXmlNesting("<r><!-- " + deep + " --></r>").depth, 1);
  EXPECT_EQ(ScanXmlNesting("<r><![CDATA[" + deep + "]]></r>").depth, 1);
  EXPECT_EQ(ScanXmlNesting("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE robot>"
                           "<?stylesheet href='x'?><r><a/></r>")
                .depth,
            2);
  // A comment may hold "--" runs and '>' before its end; CDATA may hold "]]" and '>'.
  EXPECT_EQ(ScanXmlNesting("<r><!-- a -> b --- <c> --><b/></r>").depth, 2);
  EXPECT_EQ(ScanXmlNesting("<r><![CDATA[ ]] > <c> ]]><b/></r>").depth, 2);
  // Text after the root element ends the document for the parser.
  EXPECT_EQ(ScanXmlNesting("<r/> text " + deep).depth, 1);
}

TEST(XmlNesting, StopsWhereTheParserStops) {
  // An end tag that does not close the open element: the parser stops there.
  EXPECT_EQ(ScanXmlNesting("<r></x>" + Nested(200)).depth, 1);
  // The parser reads up to the first NUL byte.
  EXPECT_EQ(ScanXmlNesting(std::string("<r/>\0", 5) + Nested(200)).depth, 1);
  // Constructs the parser would close past the end of the text.
  for (const char* text : {"<r><!-- ", "<r><![CDATA[ ]]", "<r a='x", "<?xml version='1.0'"}) {
    EXPECT_NE(ScanXmlNesting(text).unterminated, "") << text;
    EXPECT_EQ(ScanXmlNesting(text).unterminated_line, 1) << text;
  }
}

// The depth of TinyXML's tree, walked without recursion.
int TreeDepth(const TiXmlNode* root) {
  int deepest = 0;
  std::vector<std::pair<const TiXmlNode*, int>> todo{{root, 0}};
  while (!todo.empty()) {
    const auto [node, depth] = todo.back();
    todo.pop_back();
    for (const TiXmlNode* c = node->FirstChild(); c != nullptr; c = c->NextSibling()) {
      const int d = depth + (c->ToElement() != nullptr ? 1 : 0);
      deepest = std::max(deepest, d);
      todo.emplace_back(c, d);
    }
  }
  return deepest;
}

TEST(XmlNesting, AgreesWithTheXmlParserOnRandomMarkup) {
  // Random text of the tokens that matter to the parser: the scan is never shallower than the
  // tree the parser builds (every element it starts stays in its tree), and equal when it parses
  // the text without error.
  const std::vector<std::string> tokens = {"<a>",
                                           "</a>",
                                           "<b>",
                                           "</b>",
                                           "<a/>",
                                           "<a ",
                                           "b=",
                                           "\"",
                                           "'",
                                           ">",
                                           "/>",
                                           "/",
                                           " ",
                                           "\n",
                                           "<",
                                           "<!--",
                                           "-->",
                                           "<![CDATA[",
                                           "]]>",
                                           "<?xml",
                                           "?>",
                                           "<?pi",
                                           "<!DOCTYPE r",
                                           "[",
                                           "]",
                                           "x",
                                           "&",
                                           "&#x41;",
                                           "&#x",
                                           ";",
                                           "&lt;",
                                           "\xef\xbb\xbf",
                                           "\xe0",
                                           "\xc3\xa9",
                                           "encoding='UTF-8'",
                                           "version='1.0'",
                                           "=",
                                           "</",
                                           "<_c>",
                                           "</_c>"};
  std::mt19937 rng(2024);
  int parsed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    const int n = std::uniform_int_distribution<int>(1, 40)(rng);
    for (int k = 0; k < n; ++k) {
      text += tokens[std::uniform_int_distribution<std::size_t>(0, tokens.size() - 1)(rng)];
    }
    const XmlNesting scan = ScanXmlNesting(text);
    if (!scan.unterminated.empty()) continue;  // refused before the parser runs
    TiXmlDocument doc;
    doc.Parse(text.c_str());
    const int tree = TreeDepth(&doc);
    EXPECT_GE(scan.depth, tree) << text;
    if (!doc.Error()) {
      EXPECT_EQ(scan.depth, tree) << text;
      ++parsed;
    }
  }
  EXPECT_GT(parsed, 1000);
}

TEST(UrdfRobotBadInput, DeepNestingIsRefusedBeforeTheXmlParserRuns) {
  // Go1 is <robot> plus 99 levels: 100 in all, the limit; one more is refused.
  const std::string go1 = Slurp(RobotsDir() + "/go1.urdf");
  const auto with = [&](const std::string& inside) {
    std::string text = go1;
    return text.insert(text.rfind("</robot>"), inside);
  };
  EXPECT_EQ(ErrorOf(with(Nested(99))), "");
  EXPECT_EQ(ErrorOf(with("<!-- " + Nested(500) + " -->")), "");
  EXPECT_EQ(ErrorOf(with("<x><![CDATA[" + Nested(500) + "]]></x>")), "");
  EXPECT_NE(
      ErrorOf(with(Nested(100)))
          .find("r.urdf': not a URDF (elements nested 101 levels deep, deeper than the limit of "
                "100 levels, from line "),
      std::string::npos)
      << ErrorOf(with(Nested(100)));
  // The probe's input: 50,000 levels whose attribute values hold "/>", refused at once.
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ErrorOf(with(Nested(50000, "<a b=\"/>\">")));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(message.find("not a URDF (elements nested 50001 levels deep, deeper than the limit "
                         "of 100 levels"),
            std::string::npos)
      << message;
  EXPECT_LT(seconds, 1.0);
}

}  // namespace
}  // namespace foothold
