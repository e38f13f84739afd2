#include "foothold/simulation/robot_mjcf.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "foothold/base/error.h"
#include "foothold/robot/kinematics.h"
#include "foothold/simulation/world.h"

namespace foothold {
namespace {

// MuJoCo's foot site equals the library's forward kinematics (Eq. 1 in each leg's mirrored hip
// frame) for random joint angles within Table 2 and random level base poses.
void ExpectFootSitesMatchFk(const RobotModel& model) {
  auto terrain = MakeFlatTerrain();
  World world(model, *terrain);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto in = [&](const JointRange& r) {
    return DegToRad(r.min_deg + (r.max_deg - r.min_deg) * u01(rng));
  };
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    LegJointArray q{};
    for (auto& ql : q) ql = {in(model.alpha_deg), in(model.beta_deg), in(model.gamma_deg)};
    const BodyPose2 pose{{u01(rng), u01(rng)}, 6.0 * u01(rng) - 3.0};
    const double z = 0.5 + 0.3 * u01(rng);
    world.SetBasePose(LevelBasePose(pose, z));
    world.SetJointPositions(q);
    for (const Leg leg : kAllLegs) {
      const Eigen::Vector3d expected = FootInWorld(model, leg, pose, z, q[LegIndex(leg)]);
      const double err = (world.FootPosition(leg) - expected).norm();
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-9) << LegName(leg) << " trial " << trial;
    }
  }
  std::printf("worst foot error %.3g m\n", worst);
}

TEST(RobotMjcf, FootSiteMatchesLibraryFk) {
  ExpectFootSitesMatchFk(RobotModel::Paper());
}

TEST(RobotMjcf, FootSiteMatchesLibraryFkForAnotherModel) {
  RobotModel model;
  model.a = 0.42;
  model.b = 0.2;
  model.c = 0.06;
  model.d = 0.34;
  model.e = 0.33;
  ExpectFootSitesMatchFk(model);
}

TEST(RobotMjcf, AFootSmallerThanTheShankIsOneClearError) {
  RobotModel model;
  model.foot_radius_m = 0.015;  // below the model's shank_radius = 0.025
  try {
    MakeRobotMjcf(model);
    FAIL() << "a foot thinner than the shank must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("foot_radius"), std::string::npos) << e.what();
  }
  RobotModel thin = model;
  thin.shank_radius = 0.01;
  EXPECT_NO_THROW(MakeRobotMjcf(thin));
}

TEST(RobotMjcf, NumbersComeFromTheModel) {
  RobotModel model;
  model.a = 0.42;
  const RobotMjcf mjcf = MakeRobotMjcf(model);
  // The trunk box is 2a x 2b.
  EXPECT_NE(mjcf.body_xml.find("size=\"0.41999999999999998 0.17499999999999999"), std::string::npos)
      << mjcf.body_xml.substr(0, 400);
  // Table 2's ranges, in radians, on every joint.
  auto range = [](const JointRange& r) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "range=\"%.17g %.17g\"", DegToRad(r.min_deg),
                  DegToRad(r.max_deg));
    return std::string(buf);
  };
  for (const JointRange& r : {model.alpha_deg, model.beta_deg, model.gamma_deg}) {
    EXPECT_NE(mjcf.body_xml.find(range(r)), std::string::npos) << range(r);
  }
  int hinges = 0;
  for (std::size_t at = 0; (at = mjcf.body_xml.find("type=\"hinge\"", at)) != std::string::npos;
       ++at) {
    ++hinges;
  }
  EXPECT_EQ(hinges, 12);
  EXPECT_THROW(MakeRobotMjcf(RobotModel{.a = -1.0}), InputError);
}

}  // namespace
}  // namespace foothold
