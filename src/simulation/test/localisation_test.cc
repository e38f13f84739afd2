// Localisation of the walking robot (docs/LOCALISATION.md): the odometry's drift model and walks
// under each localisation.
#include "foothold/simulation/localisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/simulation/trial.h"

namespace foothold {
namespace {

Eigen::Isometry3d Planar(double x, double y, double yaw_deg, double z = 0.62) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

OdometryModel Without() {
  OdometryModel m;
  m.scale_sigma = m.yaw_drift_sigma_deg_per_m = m.noise_per_m = m.yaw_noise_deg_per_m =
      m.z_noise_per_m = 0.0;
  return m;
}

TEST(Odometry, WithoutDriftTheBeliefIsTheTruth) {
  Odometry odometry(Without(), 1);
  odometry.Move(Planar(0, 0, 0), Planar(0.5, 0.1, 10));
  odometry.Move(Planar(0.5, 0.1, 10), Planar(1.0, -0.2, -5, 0.72));
  EXPECT_NEAR(odometry.error().t.norm(), 0.0, 1e-12);
  EXPECT_NEAR(odometry.error().yaw_rad, 0.0, 1e-12);
}

// A scale error s alone: after walking 1 m straight along x the belief is 1 + s metres ahead, on
// the line; walking on keeps the error in proportion.
TEST(Odometry, AScaleErrorGrowsWithTheDistanceAlongTheWay) {
  OdometryModel m = Without();
  m.scale_sigma = 0.03;
  Odometry odometry(m, 7);
  odometry.Move(Planar(0, 0, 0), Planar(1, 0, 0));
  const double s = odometry.error().t.x();
  EXPECT_GT(std::abs(s), 1e-6);
  EXPECT_NEAR(odometry.error().t.y(), 0.0, 1e-12);
  EXPECT_NEAR(odometry.error().yaw_rad, 0.0, 1e-12);
  odometry.Move(Planar(1, 0, 0), Planar(2, 0, 0));
  EXPECT_NEAR(odometry.error().t.x(), 2.0 * s, 1e-12);
}

// A yaw drift alone: the believed heading turns by the drift per metre walked; the believed
// position of the robot at x = 1 m, turned about the start, is beside the truth.
TEST(Odometry, AYawDriftTurnsTheBeliefPerMetre) {
  OdometryModel m = Without();
  m.yaw_drift_sigma_deg_per_m = 2.0;
  Odometry odometry(m, 11);
  odometry.Move(Planar(0, 0, 0), Planar(0.5, 0, 0));
  const double half = odometry.error().yaw_rad;
  odometry.Move(Planar(0.5, 0, 0), Planar(1.0, 0, 0));
  EXPECT_NEAR(odometry.error().yaw_rad, 2.0 * half, 1e-12);
  const Eigen::Vector3d believed = odometry.error().Transform() * Eigen::Vector3d(1.0, 0, 0.62);
  // Heading error h/2 over the first half metre, then h: the believed position of x = 1 m.
  const Eigen::Vector2d expected = 0.5 * Eigen::Vector2d(std::cos(half), std::sin(half)) +
                                   0.5 * Eigen::Vector2d(std::cos(2 * half), std::sin(2 * half));
  EXPECT_NEAR(believed.x(), expected.x(), 1e-12);
  EXPECT_NEAR(believed.y(), expected.y(), 1e-12);
}

TEST(Odometry, ParseAndBadModel) {
  EXPECT_EQ(ParseLocalisation("camera", "--localisation"), Localisation::kCamera);
  EXPECT_EQ(LocalisationName(Localisation::kOdometry), "odometry");
  try {
    ParseLocalisation("gps", "--localisation");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--localisation: unknown localisation 'gps'; expected truth, odometry or camera");
  }
  OdometryModel m;
  m.scale_sigma = -1.0;
  EXPECT_THROW(m.Validate(), InputError);
}

// Odometry without drift maps every frame where the truth does and walks the same trial, to the
// rounding of the belief's pass through the filter (a pose composed and corrected per frame);
// with the default drift the trial reports its pose error.
TEST(LocalisedWalk, OdometryWithoutDriftWalksAsTheTruth) {
  TrialScene scene;
  scene.step = StepPlacement{0.95, 0.0, 0.0};
  scene.seed = 4;
  TrialOptions truth;
  TrialOptions odometry = truth;
  odometry.localisation = Localisation::kOdometry;
  odometry.odometry = Without();
  const CostWeights weights = PaperWeights();
  const TrialResult a = RunTrial(scene, Strategy::kRectCheck, weights, truth);
  const TrialResult b = RunTrial(scene, Strategy::kRectCheck, weights, odometry);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.swings, b.swings);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_NEAR(a.distance_m, b.distance_m, 1e-6);  // a micrometre: the contacts amplify rounding
  EXPECT_LT(b.pose_error_max_m, 1e-12);           // rounding in the planar pose of a level trunk
  TrialOptions drift = truth;
  drift.localisation = Localisation::kOdometry;
  const TrialResult c = RunTrial(scene, Strategy::kRectCheck, weights, drift);
  EXPECT_GT(c.pose_error_max_m, 0.0);
  EXPECT_GE(c.pose_error_max_m, c.pose_error_mean_m);
}

TEST(LocalisedWalk, LocalisationNeedsTheCameraMap) {
  TrialOptions o;
  o.localisation = Localisation::kCamera;
  o.map_source = MapSource::kExact;
  try {
    o.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "trial option localisation camera needs the camera map (map_source camera), not "
                 "exact");
  }
}

}  // namespace
}  // namespace foothold
