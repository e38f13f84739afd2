// FitBodyPose against analytic terrain: the support plane's slope and the trunk's tilt on a
// tilted plane, the height along the plane's normal, a level fit, and the height search that
// brings every leg within reach over a step.

#include "foothold/planning/body_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "foothold/base/error.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"
#include "foothold_testing/function_maps.h"

namespace foothold {
namespace {

using test::MapOfFunction;

TEST(BodyFit, ATiltedPlaneGivesItsSlopeTiltAndNormalHeight) {
  const ElevationMap map = MapOfFunction([](double x, double y) { return 0.2 * x + 0.1 * y; });
  const RobotModel model = RobotModel::Paper();
  const double heading = DegToRad(30.0);
  const BodyFit fit = FitBodyPose(model, map, BodyPose2{{1.5, 1.0}, heading}, SelectionOptions{});
  // The plane's rise along D = (cos h, sin h) and to the left (-sin h, cos h).
  const double along = 0.2 * std::cos(heading) + 0.1 * std::sin(heading);
  const double left = -0.2 * std::sin(heading) + 0.1 * std::cos(heading);
  EXPECT_EQ(fit.legs_on_plane, 4);
  EXPECT_NEAR(fit.slope.x(), along, 5e-3);
  EXPECT_NEAR(fit.slope.y(), left, 5e-3);
  EXPECT_NEAR(fit.plane_z_W, 0.2 * 1.5 + 0.1 * 1.0, 5e-3);
  // The trunk's z axis is the plane's normal: pitch -atan(along), roll asin(left / N).
  const double n = std::sqrt(1.0 + along * along + left * left);
  EXPECT_NEAR(fit.pose.pitch_rad, -std::atan(along), 5e-3);
  EXPECT_NEAR(fit.pose.roll_rad, std::asin(left / n), 5e-3);
  EXPECT_DOUBLE_EQ(fit.pose.heading_rad, heading);
  const Eigen::Vector3d z_axis = fit.pose.Rotation() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d normal = Eigen::Vector3d(-0.2, -0.1, 1.0).normalized();
  EXPECT_GT(z_axis.dot(normal), std::cos(DegToRad(0.5)));
  // The body height along the normal, and every leg reaching all of its region there.
  EXPECT_NEAR(fit.plane_body_z_W,
              fit.plane_z_W + model.body_height_m * std::sqrt(1.0 + fit.slope.squaredNorm()),
              1e-12);
  EXPECT_NEAR(fit.plane_body_z_W, fit.plane_z_W + model.body_height_m * n, 1e-3);
  EXPECT_DOUBLE_EQ(fit.least_reachable_share, 1.0) << fit.summary;
  EXPECT_DOUBLE_EQ(fit.body_z_W, fit.plane_body_z_W);
  EXPECT_FALSE(fit.tilt_clamped);
}

// The plane through world points in a heading frame, and the tilt it gives (clamped).
TEST(SupportPlane, ThroughPointsInTheHeadingFrameAndItsTilt) {
  const BodyPose2 pose{{1.0, 2.0}, DegToRad(90.0)};  // D = +y, left = -x
  // z = 0.3 + 0.2 (y - 2) + 0.1 (x - 1): along D it rises 0.2, to the left -0.1.
  const auto z = [](double x, double y) { return 0.3 + 0.2 * (y - 2.0) + 0.1 * (x - 1.0); };
  std::vector<Eigen::Vector3d> g;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.3, 2.4), Eigen::Vector2d(0.7, 2.4),
                                   Eigen::Vector2d(1.3, 1.6), Eigen::Vector2d(0.6, 1.5)}) {
    g.emplace_back(p.x(), p.y(), z(p.x(), p.y()));
  }
  const SupportPlane plane = FitSupportPlane(pose, g);
  EXPECT_NEAR(plane.z0, 0.3, 1e-12);
  EXPECT_NEAR(plane.slope.x(), 0.2, 1e-12);
  EXPECT_NEAR(plane.slope.y(), -0.1, 1e-12);
  const TrunkTilt tilt = TiltToSupportPlane(plane, 30.0);
  EXPECT_NEAR(tilt.pitch_rad, -std::atan(0.2), 1e-12);
  EXPECT_NEAR(tilt.roll_rad, std::asin(-0.1 / std::sqrt(1.05)), 1e-12);
  EXPECT_FALSE(tilt.clamped);
  const TrunkTilt clamped = TiltToSupportPlane(plane, 5.0);
  EXPECT_TRUE(clamped.clamped);
  EXPECT_NEAR(clamped.pitch_rad, -DegToRad(5.0), 1e-12);
  EXPECT_NEAR(clamped.roll_rad, -DegToRad(5.0), 1e-12);  // 5.6 deg, clamped too
  // Two points: level through their mean.
  const SupportPlane two = FitSupportPlane(pose, {g[0], g[1]});
  EXPECT_NEAR(two.z0, 0.5 * (g[0].z() + g[1].z()), 1e-12);
  EXPECT_EQ(two.slope, Eigen::Vector2d::Zero());
  EXPECT_THROW(FitSupportPlane(pose, {}), InternalError);
}

TEST(BodyFit, FlatGroundIsTheStanceAndALevelFitStaysLevel) {
  const ElevationMap flat = MapOfFunction([](double, double) { return 0.05; });
  const RobotModel model = RobotModel::Paper();
  const BodyFit fit = FitBodyPose(model, flat, BodyPose2{{1.5, 1.0}, 0.0}, SelectionOptions{});
  EXPECT_NEAR(fit.pose.pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(fit.pose.roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(fit.body_z_W, 0.05 + model.body_height_m, 1e-9);
  EXPECT_NEAR(fit.body_z_W, BodyHeightOverMap(model, flat, BodyPose2{{1.5, 1.0}, 0.0}), 1e-9);
  const ElevationMap slope = MapOfFunction([](double x, double) { return 0.3 * x; });
  BodyFitOptions level;
  level.fit_attitude = false;
  const BodyFit l =
      FitBodyPose(model, slope, BodyPose2{{1.5, 1.0}, 0.0}, SelectionOptions{}, level);
  EXPECT_EQ(l.pose.pitch_rad, 0.0);
  EXPECT_EQ(l.pose.roll_rad, 0.0);
  EXPECT_NEAR(l.plane_body_z_W, 0.45 + model.body_height_m, 5e-3);
  // Clamped: a 30 deg limit on a 0.8 rise (38.7 deg).
  const ElevationMap steep = MapOfFunction([](double x, double) { return 0.8 * x; });
  BodyFitOptions clamp;
  clamp.max_tilt_deg = 30.0;
  const BodyFit c =
      FitBodyPose(model, steep, BodyPose2{{1.5, 1.0}, 0.0}, SelectionOptions{}, clamp);
  EXPECT_TRUE(c.tilt_clamped);
  EXPECT_NEAR(RadToDeg(c.pose.pitch_rad), -30.0, 1e-9);
}

TEST(BodyFit, TheHeightSearchBringsTheLegsOverAStepWithinReach) {
  // The back feet 0.2 m below the front feet, the trunk level: at the mean height plus the body
  // height the back legs reach less of their regions; the search finds a better height.
  const ElevationMap step = MapOfFunction([](double x, double) { return x < 1.5 ? -0.2 : 0.0; });
  const RobotModel model = RobotModel::Paper();
  BodyFitOptions level;
  level.fit_attitude = false;
  const BodyFit fit =
      FitBodyPose(model, step, BodyPose2{{1.5, 1.0}, 0.0}, SelectionOptions{}, level);
  EXPECT_NEAR(fit.plane_body_z_W, -0.1 + model.body_height_m, 1e-9);
  EXPECT_LT(fit.body_z_W, fit.plane_body_z_W);
  // Without the search (a range of 0) the least share is the plane height's, and smaller.
  BodyFitOptions unsearched = level;
  unsearched.height_range_share = 0.0;
  const BodyFit at_plane =
      FitBodyPose(model, step, BodyPose2{{1.5, 1.0}, 0.0}, SelectionOptions{}, unsearched);
  EXPECT_EQ(at_plane.body_z_W, fit.plane_body_z_W);
  EXPECT_LT(at_plane.least_reachable_share, fit.least_reachable_share) << at_plane.summary;
  // The counts are the selection's reachability test at the same pose and height.
  SelectionOptions options;
  options.body_z_W = fit.body_z_W;
  options.curvature_limit = 1e9;  // every cell reaches the reachability test
  options.max_slope_deg = 90.0;
  options.max_height_spread_m = 1e9;
  const SelectionResult r = SelectFootholds(model, step, PaperWeights(), fit.pose, options);
  for (Leg leg : kAllLegs) {
    EXPECT_EQ(r.legs[leg].excluded.unreachable, fit.region_cells[leg] - fit.reachable_cells[leg])
        << LegName(leg);
  }
}

TEST(BodyFit, BadOptionsAndARobotOffTheMapAreOneError) {
  const ElevationMap flat = MapOfFunction([](double, double) { return 0.0; });
  BodyFitOptions bad;
  bad.max_tilt_deg = 60.0;
  EXPECT_THROW(FitBodyPose(RobotModel::Paper(), flat, BodyPose2{{1.5, 1.0}, 0.0}, {}, bad),
               UsageError);
  EXPECT_THROW(FitBodyPose(RobotModel::Paper(), flat, BodyPose2{{40.0, 40.0}, 0.0}, {}),
               InputError);
}

}  // namespace
}  // namespace foothold
