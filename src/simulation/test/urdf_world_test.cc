// The simulated robot of a URDF (robot_mjcf.h, "URDF robots"): Go1 and ANYmal C compile, weigh
// what their URDFs say, place their feet where the library's kinematics does, and stand.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "../world_mujoco.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/urdf_robot.h"
#include "foothold/simulation/world.h"

namespace foothold {
namespace {

double UrdfMassKg(const RobotModel& model) {
  double mass = 0.0;
  for (const LinkInertia& li : model.kinematics->Urdf()->inertias) mass += li.mass_kg;
  return mass;
}

class UrdfWorld : public ::testing::TestWithParam<const char*> {};

TEST_P(UrdfWorld, CompilesWithTheUrdfsMass) {
  const RobotModel model = LoadRobotModel(GetParam());
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  EXPECT_NEAR(world.RobotMassKg(), UrdfMassKg(model), 1e-9 * UrdfMassKg(model));
  // Go1's links weigh 13.1005 kg in its URDF.
  if (std::string(GetParam()) == "go1") {
    EXPECT_NEAR(world.RobotMassKg(), 13.100528, 1e-9);
  }
  // The inertials are the URDF's, not computed from the collision geoms.
  EXPECT_NE(world.mjcf().find("fullinertia"), std::string::npos);
}

TEST_P(UrdfWorld, AtQpos0EveryFootSiteIsTheDefaultStanceFoot) {
  const RobotModel model = LoadRobotModel(GetParam());
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  const mjModel* m = internal::WorldMujoco::Model(world);
  const mjData* d = internal::WorldMujoco::Data(world);
  const BodyPose2 origin{{0.0, 0.0}, 0.0};
  for (const Leg leg : kAllLegs) {
    const IkResult stance = DefaultStanceIk(model, leg);
    ASSERT_TRUE(stance.ok()) << stance.failure;
    const Eigen::Vector3d expected =
        FootInWorld(model, leg, origin, model.body_height_m, *stance.joints);
    const int site = mj_name2id(m, mjOBJ_SITE, (std::string(LegName(leg)) + "_foot").c_str());
    ASSERT_GE(site, 0);
    const Eigen::Vector3d at(d->site_xpos[3 * site], d->site_xpos[3 * site + 1],
                             d->site_xpos[3 * site + 2]);
    EXPECT_LT((at - expected).norm(), 1e-9) << LegName(leg);
    EXPECT_LT((world.FootPosition(leg) - expected).norm(), 1e-9) << LegName(leg);
    // The default stance puts the feet on the ground under a level trunk at body height.
    EXPECT_NEAR(expected.z(), 0.0, 1e-6) << LegName(leg);
  }
}

TEST_P(UrdfWorld, FootPositionIsTheLibrarysForwardKinematicsAtAnyJointAngles) {
  const RobotModel model = LoadRobotModel(GetParam());
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    LegJointArray q{};
    for (const Leg leg : kAllLegs) {
      const std::array<JointRange, 3> r = JointRanges(model, leg);
      auto in = [&](const JointRange& j) {
        return DegToRad(j.min_deg + (j.max_deg - j.min_deg) * u01(rng));
      };
      q[LegIndex(leg)] = {in(r[0]), in(r[1]), in(r[2])};
    }
    const BodyPose2 pose{{u01(rng), u01(rng)}, 6.0 * u01(rng) - 3.0};
    const double z = 0.3 + 0.3 * u01(rng);
    world.SetBasePose(LevelBasePose(pose, z));
    world.SetJointPositions(q);
    for (const Leg leg : kAllLegs) {
      const Eigen::Vector3d expected = FootInWorld(model, leg, pose, z, q[LegIndex(leg)]);
      EXPECT_LT((world.FootPosition(leg) - expected).norm(), 1e-9)
          << LegName(leg) << " trial " << trial;
    }
  }
}

TEST_P(UrdfWorld, StandsForOneSecondOnFlatGround) {
  const RobotModel model = LoadRobotModel(GetParam());
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  double worst_dz = 0.0, worst_tilt_deg = 0.0;
  const int steps = static_cast<int>(std::lround(1.0 / world.options().timestep_s));
  for (int s = 0; s < steps; ++s) {
    ASSERT_TRUE(world.Step()) << world.last_warning();
    const Eigen::Isometry3d X = world.BasePose();
    worst_dz = std::max(worst_dz, std::abs(X.translation().z() - model.body_height_m));
    worst_tilt_deg =
        std::max(worst_tilt_deg, RadToDeg(std::acos(std::clamp(X.rotation()(2, 2), -1.0, 1.0))));
  }
  std::printf("%s: worst dz %.4f m, tilt %.3f deg, final z %.4f m of %.4f m\n", GetParam(),
              worst_dz, worst_tilt_deg, world.BasePose().translation().z(), model.body_height_m);
  EXPECT_LT(worst_dz, 0.03);
  EXPECT_LT(worst_tilt_deg, 1.0);
  const auto feet = world.FeetInContact();
  for (int l = 0; l < 4; ++l) EXPECT_TRUE(feet[l]) << LegName(kAllLegs[l]);
  EXPECT_FALSE(world.AnyNonFootContact());
}

INSTANTIATE_TEST_SUITE_P(Shipped, UrdfWorld, ::testing::Values("go1", "anymal_c"));

TEST(UrdfWorldJoints, AJointRangeIsTheUrdfs) {
  const RobotModel model = LoadRobotModel("go1");
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  const mjModel* m = internal::WorldMujoco::Model(world);
  // go1.urdf: FR_calf_joint lower="-2.818" upper="-0.888"; FL_hip_joint +-0.863.
  const int knee = mj_name2id(m, mjOBJ_JOINT, JointName(Leg::kRF, 2).c_str());
  ASSERT_GE(knee, 0);
  EXPECT_NEAR(m->jnt_range[2 * knee], -2.818, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * knee + 1], -0.888, 1e-12);
  const int hip = mj_name2id(m, mjOBJ_JOINT, JointName(Leg::kLF, 0).c_str());
  EXPECT_NEAR(m->jnt_range[2 * hip], -0.863, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * hip + 1], 0.863, 1e-12);
  // The servos: the scaled gain, and each joint's URDF effort limit as its torque limit
  // (go1.urdf: effort 23.7 for the hip and thigh joints, 35.55 for the calf).
  const RobotSimParams p = EffectiveSimParams(model);
  const int act = mj_name2id(m, mjOBJ_ACTUATOR, JointName(Leg::kRF, 2).c_str());
  EXPECT_DOUBLE_EQ(m->actuator_gainprm[act * mjNGAIN], p.kp_Nm_per_rad);
  EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * act + 1], 35.55);
  const int thigh = mj_name2id(m, mjOBJ_ACTUATOR, JointName(Leg::kRF, 1).c_str());
  EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * thigh], -23.7);
  EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * thigh + 1], 23.7);
  // The shipped stance file gives no servo_kp: the paper's gain scaled (20000 M L N m/rad).
  EXPECT_FALSE(model.kinematics->Urdf()->gait.servo_kp_Nm_per_rad.has_value());
  const RobotScale scale = RobotScaleOf(model);
  EXPECT_NEAR(p.kp_Nm_per_rad, RobotSimParams{}.kp_Nm_per_rad * scale.mass * scale.length, 1e-9);
  // A stance file's max_torque sets every joint's limit.
  RobotModel capped = model;
  auto robot = std::make_shared<UrdfRobot>(*model.kinematics->Urdf());
  robot->gait.max_torque_Nm = 20.0;
  capped.kinematics = UrdfLegKinematics(robot);
  const std::array<double, 3> limits =
      JointTorqueLimits(capped, Leg::kLB, EffectiveSimParams(capped));
  for (const double l : limits) EXPECT_DOUBLE_EQ(l, 20.0);
  const std::array<double, 3> urdf = JointTorqueLimits(model, Leg::kLB, p);
  EXPECT_DOUBLE_EQ(urdf[0], 23.7);
  EXPECT_DOUBLE_EQ(urdf[2], 35.55);
  // The paper's robot: the one limit of its parameters.
  for (const double l : JointTorqueLimits(RobotModel::Paper(), Leg::kLF, RobotSimParams{}))
    EXPECT_DOUBLE_EQ(l, 600.0);
}

TEST(UrdfWorldJoints, ServoNumbersLeftOutAreScaledFromThePapersRobot) {
  RobotModel model = LoadRobotModel("go1");
  auto robot = std::make_shared<UrdfRobot>(*model.kinematics->Urdf());
  robot->gait = UrdfGait{};
  model.kinematics = UrdfLegKinematics(robot);
  const RobotScale s = RobotScaleOf(model);
  EXPECT_NEAR(s.length, model.body_height_m / 0.62, 1e-12);
  EXPECT_NEAR(s.mass, 13.100528 / RobotSimParams{}.TotalMassKg(), 1e-12);
  const RobotSimParams paper;
  const RobotSimParams p = EffectiveSimParams(model);
  EXPECT_NEAR(p.kp_Nm_per_rad, paper.kp_Nm_per_rad * s.mass * s.length, 1e-9);
  EXPECT_NEAR(p.max_torque_Nm, paper.max_torque_Nm * s.mass * s.length, 1e-9);
  EXPECT_NEAR(p.armature_kgm2, paper.armature_kgm2 * s.mass * s.length * s.length, 1e-12);
  EXPECT_NEAR(p.damping_Nms_per_rad, paper.damping_Nms_per_rad * s.mass * std::pow(s.length, 1.5),
              1e-9);
}

}  // namespace
}  // namespace foothold
