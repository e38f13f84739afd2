#include "foothold/simulation/world.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

#include "../world_mujoco.h"
#include "foothold/base/error.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// Joint angles that put every foot on the default foothold (Eq. 4) with the body level at
// `body_z_W` above a floor at `floor_z`.
LegJointArray StanceAtDefaultFootholds(const RobotModel& model, const BodyPose2& pose,
                                       double floor_z, double body_z_W) {
  LegJointArray q{};
  for (const Leg leg : kAllLegs) {
    const Eigen::Vector2d f = DefaultFoothold(model, pose, leg);
    const IkResult ik = LegIkWorld(model, leg, pose, body_z_W, {f.x(), f.y(), floor_z});
    EXPECT_TRUE(ik.ok()) << LegName(leg) << ": " << ik.failure;
    q[LegIndex(leg)] = *ik.joints;
  }
  return q;
}

TEST(World, StandsOnFlatGroundAtDefaultFootholds) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  const BodyPose2 pose{{1.5, 1.5}, 0.0};
  const LegJointArray q = StanceAtDefaultFootholds(model, pose, 0.0, model.body_height_m);
  world.SetBasePose(LevelBasePose(pose, model.body_height_m));
  world.SetJointPositions(q);
  double worst_dz = 0.0, worst_tilt_deg = 0.0;
  const int steps = static_cast<int>(std::lround(2.0 / world.options().timestep_s));
  for (int s = 0; s < steps; ++s) {
    ASSERT_TRUE(world.Step()) << world.last_warning();
    const Eigen::Isometry3d X = world.BasePose();
    worst_dz = std::max(worst_dz, std::abs(X.translation().z() - model.body_height_m));
    const double tilt = RadToDeg(std::acos(std::clamp(X.rotation()(2, 2), -1.0, 1.0)));
    worst_tilt_deg = std::max(worst_tilt_deg, tilt);
  }
  const auto tau = world.JointTorques();
  for (int l = 0; l < 4; ++l)
    std::printf("tau %d: %.1f %.1f %.1f\n", l, tau[l][0], tau[l][1], tau[l][2]);
  std::printf("worst dz %.5f m tilt %.4f deg mass %.2f kg\n", worst_dz, worst_tilt_deg,
              world.RobotMassKg());
  EXPECT_LT(worst_dz, 0.01);
  EXPECT_LT(worst_tilt_deg, 0.5);
  const auto feet = world.FeetInContact();
  for (int l = 0; l < 4; ++l) EXPECT_TRUE(feet[l]) << l;
  EXPECT_FALSE(world.AnyNonFootContact());
}

TEST(World, MassIsTheConfiguredOne) {
  auto terrain = MakeFlatTerrain();
  const WorldOptions options;
  World world(RobotModel::Paper(), *terrain, options);
  EXPECT_NEAR(world.RobotMassKg(), options.robot.TotalMassKg(), 1e-9);
  EXPECT_NEAR(world.RobotMassKg(), 116.2, 1e-9);
}

TEST(World, CenterOfMassAtAnyConfigurationIsTheSimulatorsAndLeavesItsStateAlone) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  // In the default stance the hind legs are the front legs mirrored front to back (Eq. 1's hip
  // mirror): the centre of mass lies in the trunk's lateral plane through its centre.
  const BodyPose2 pose{{1.5, 0.5}, 0.0};
  const Eigen::Isometry3d X_W_B = LevelBasePose(pose, model.body_height_m);
  const LegJointArray q = StanceAtDefaultFootholds(model, pose, 0.0, model.body_height_m);
  const Eigen::Vector3d com = world.CenterOfMassAt(X_W_B, q);
  EXPECT_NEAR(com.x(), 1.5, 1e-9) << com.transpose();
  // Another configuration: the LF foot 0.2 m ahead, the trunk pitched. The same as the
  // simulator's own forward pass puts there, and nothing of the simulation changes.
  BodyPose2 tilted = pose;
  tilted.pitch_rad = 0.1;
  Eigen::Isometry3d X_tilted = Eigen::Isometry3d::Identity();
  X_tilted.linear() = tilted.Rotation();
  X_tilted.translation() = X_W_B.translation();
  LegJointArray q_moved = q;
  const Eigen::Vector2d f = DefaultFoothold(model, pose, Leg::kLF) + Eigen::Vector2d(0.2, 0.0);
  const IkResult ik =
      LegIkWorld(model, Leg::kLF, tilted, model.body_height_m, {f.x(), f.y(), 0.05});
  ASSERT_TRUE(ik.ok()) << ik.failure;
  q_moved[LegIndex(Leg::kLF)] = *ik.joints;
  const Eigen::Vector3d before = world.RobotCenterOfMass();
  const double t_before = world.time_s();
  const Eigen::Vector3d at = world.CenterOfMassAt(X_tilted, q_moved);
  EXPECT_EQ(world.RobotCenterOfMass(), before);
  EXPECT_EQ(world.time_s(), t_before);
  world.SetBasePose(X_tilted);
  world.SetJointPositions(q_moved);
  EXPECT_NEAR((world.RobotCenterOfMass() - at).norm(), 0.0, 1e-12);
  // The LF foot 0.2 m ahead with the trunk level: the leg's mass moved forward, and so did the
  // centre of mass, by less than the leg's share of the mass times 0.2 m.
  const IkResult level =
      LegIkWorld(model, Leg::kLF, pose, model.body_height_m, {f.x(), f.y(), 0.0});
  ASSERT_TRUE(level.ok()) << level.failure;
  LegJointArray q_level = q;
  q_level[LegIndex(Leg::kLF)] = *level.joints;
  const double moved = world.CenterOfMassAt(X_W_B, q_level).x() - com.x();
  const WorldOptions options;
  const double leg_share = (options.robot.rod_mass_kg + options.robot.thigh_mass_kg +
                            options.robot.shank_mass_kg + options.robot.foot_mass_kg) /
                           options.robot.TotalMassKg();
  EXPECT_GT(moved, 0.25 * leg_share * 0.2);
  EXPECT_LT(moved, leg_share * 0.2);
}

TEST(World, ResetIsTheDefaultStance) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  for (const Leg leg : kAllLegs) {
    const IkResult ik = DefaultStanceIk(model, leg);
    ASSERT_TRUE(ik.ok());
    const JointAngles q = world.JointPositions()[LegIndex(leg)];
    EXPECT_NEAR(q.alpha_rad, ik.joints->alpha_rad, 1e-12);
    EXPECT_NEAR(q.beta_rad, ik.joints->beta_rad, 1e-12);
    EXPECT_NEAR(q.gamma_rad, ik.joints->gamma_rad, 1e-12);
    // The foot sphere's lowest point is the Eq. 1 foot point in the default stance.
    const Eigen::Vector3d lowest =
        world.FootSphereCenter(leg) - Eigen::Vector3d(0, 0, model.foot_radius_m);
    EXPECT_NEAR((lowest - world.FootPosition(leg)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(world.FootPosition(leg).z(), 0.0, 1e-12);
  }
}

TEST(World, TargetsOutsideTable2AreRejectedNamingTheLeg) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  LegJointArray q = world.stance_joints();
  q[LegIndex(Leg::kRB)].gamma_rad = DegToRad(75.0);  // Table 2: gamma >= 81.5307 deg
  try {
    world.SetJointTargets(q);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("RB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
  }
  EXPECT_THROW(world.SetJointPositions(q), InputError);
  q[LegIndex(Leg::kRB)].gamma_rad = std::nan("");
  EXPECT_THROW(world.SetJointTargets(q), InputError);
}

TEST(World, ContactsNameTheLegAndPart) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  // Standing: only the feet touch.
  world.SetBasePose(LevelBasePose(BodyPose2{{1.0, 1.0}, 0.0}, model.body_height_m));
  EXPECT_FALSE(world.AnyNonFootContact());
  // Sunk 0.4 m into the floor: shanks and thighs touch it too, and every contact pushes up.
  world.SetBasePose(LevelBasePose(BodyPose2{{1.0, 1.0}, 0.0}, model.body_height_m - 0.4));
  EXPECT_TRUE(world.AnyNonFootContact());
  std::array<bool, 4> shank{false, false, false, false};
  for (const RobotContact& c : world.Contacts()) {
    ASSERT_TRUE(c.leg.has_value() || c.part == RobotPart::kTrunk);
    EXPECT_EQ(world.GeomName(c.terrain_geom), "terrain_floor");
    EXPECT_NEAR(c.normal_W.z(), 1.0, 1e-9);
    EXPECT_LT(c.distance_m, 0.0);
    if (c.part == RobotPart::kShank) shank[LegIndex(*c.leg)] = true;
  }
  for (int l = 0; l < 4; ++l) {
    EXPECT_TRUE(shank[l]) << l;
    EXPECT_TRUE(world.FeetInContact()[l]) << l;
  }
}

TEST(World, StandsOnRoughGroundWithFeetOnTheHeightField) {
  const RobotModel model = RobotModel::Paper();
  auto terrain = MakeRoughTerrain(1, 0.03);
  World world(model, *terrain);
  const BodyPose2 pose{{1.5, 1.5}, 0.0};
  const double body_z = model.body_height_m;  // ground within +-3 cm of 0
  LegJointArray q{};
  for (const Leg leg : kAllLegs) {
    const Eigen::Vector2d f = DefaultFoothold(model, pose, leg);
    const IkResult ik =
        LegIkWorld(model, leg, pose, body_z, {f.x(), f.y(), terrain->HeightAt(f.x(), f.y())});
    ASSERT_TRUE(ik.ok()) << ik.failure;
    q[LegIndex(leg)] = *ik.joints;
  }
  world.SetBasePose(LevelBasePose(pose, body_z));
  world.SetJointPositions(q);
  ASSERT_TRUE(world.Step(1000)) << world.last_warning();
  const Eigen::Isometry3d X = world.BasePose();
  EXPECT_NEAR(X.translation().z(), body_z, 0.01);
  EXPECT_LT(RadToDeg(std::acos(X.rotation()(2, 2))), 0.5);
  std::vector<RobotContact> contacts;
  world.CollectContacts(&contacts);
  std::array<double, 4> force{0, 0, 0, 0};
  for (const RobotContact& c : contacts) {
    ASSERT_EQ(c.part, RobotPart::kFoot);
    EXPECT_EQ(world.GeomName(c.terrain_geom), "terrain_hfield");
    force[LegIndex(*c.leg)] += c.normal_force_N;
  }
  // The four feet carry the robot's weight.
  const double weight = world.RobotMassKg() * 9.81;
  EXPECT_NEAR(force[0] + force[1] + force[2] + force[3], weight, 0.02 * weight);
  for (int l = 0; l < 4; ++l) EXPECT_GT(force[l], 0.1 * weight) << l;
}

// MuJoCo's default error handler ends the process; the World's handler turns the error into a
// failed step with MuJoCo's reason, and Reset() makes the world usable again.
TEST(World, AMujocoErrorInAStepIsAFailedStepNotTheEndOfTheProcess) {
  auto terrain = MakeFlatTerrain();
  World world(RobotModel::Paper(), *terrain);
  ASSERT_TRUE(world.Step(10)) << world.last_warning();
  // Leave MuJoCo one free stack slot, so the next step's first stack allocation overflows.
  mjData* d = internal::WorldMujoco::Data(world);
  d->pstack = d->nstack - 1;
  EXPECT_FALSE(world.Step(1));
  EXPECT_NE(world.last_warning().find("MuJoCo error"), std::string::npos) << world.last_warning();
  EXPECT_NE(world.last_warning().find("Stack overflow"), std::string::npos) << world.last_warning();
  world.Reset();
  EXPECT_TRUE(world.Step(10)) << world.last_warning();
}

TEST(World, AStackTooSmallForTheModelIsAMujocoErrorFromTheConstructor) {
  auto terrain = MakeFlatTerrain();
  WorldOptions options;
  options.stack_mjtnums = 100;  // far below what one forward pass of the robot needs
  try {
    World world(RobotModel::Paper(), *terrain, options);
    FAIL() << "a 100-mjtNum stack was accepted";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("Stack overflow"), std::string::npos) << e.what();
  }
  options.stack_mjtnums = -1;
  EXPECT_THROW(World(RobotModel::Paper(), *terrain, options), InputError);
}

}  // namespace
}  // namespace foothold
