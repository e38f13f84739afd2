// Figs. 12-13: the key moments of a crossing and the skeleton drawn from the kinematics.
#include "foothold/simulation/robot_figures.h"

#include <gtest/gtest.h>

#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

SwingEvent Swing(Leg leg, double touchdown_s, double landed_z) {
  SwingEvent ev;
  ev.leg = leg;
  ev.touchdown_s = touchdown_s;
  ev.touched_down = true;
  ev.landed_W = {1.0, 0.0, landed_z};
  return ev;
}

TEST(RobotFigures, KeyMomentsAreTheFirstTouchdownsOnTheStep) {
  TrialRecord record;
  for (int k = 0; k < 100; ++k) record.time_s.push_back(0.1 * k);
  record.swings = {Swing(Leg::kLF, 1.0, 0.0),     // on the floor
                   Swing(Leg::kRF, 2.05, 0.098),  // front onto the 10 cm step
                   Swing(Leg::kLF, 3.0, 0.1),     // a later front one
                   Swing(Leg::kLB, 4.0, 0.04),    // below half the step's height
                   Swing(Leg::kRB, 6.0, 0.1)};
  const auto m = CrossingKeyMoments(record, 0.10);
  ASSERT_TRUE(m[0].has_value());
  EXPECT_EQ(m[0]->leg, Leg::kRF);
  EXPECT_DOUBLE_EQ(m[0]->t_s, 2.05);
  EXPECT_EQ(m[0]->sample, 21u);  // the first sample at or after 2.05 s
  ASSERT_TRUE(m[1].has_value());
  EXPECT_EQ(m[1]->leg, Leg::kRB);
  EXPECT_EQ(m[1]->sample, 60u);
  record.swings.pop_back();
  EXPECT_FALSE(CrossingKeyMoments(record, 0.10)[1].has_value());
}

TEST(RobotFigures, SkeletonIsTheKinematicsMovedWithTheTrunk) {
  const RobotModel model = RobotModel::Paper();
  const JointAngles q = JointAngles::FromDegrees(-11.4, 53.46, 110.4);  // docs/ROBOT.md stance
  const LegJointArray joints{q, q, q, q};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.0, 2.0, 0.62);
  X.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const RobotSkeleton s = SkeletonInWorld(model, X, joints);
  for (const Leg leg : kAllLegs) {
    const LegSegments b = LegSegmentsInBody(model, leg, q);
    const auto& w = s[leg];
    EXPECT_LT((w[0] - X * b.hip).norm(), 1e-12);
    EXPECT_LT((w[2] - X * b.knee).norm(), 1e-12);
    EXPECT_LT((w[3] - X * b.foot).norm(), 1e-12);
    EXPECT_NEAR((w[3] - w[2]).norm(), (b.foot - b.knee).norm(), 1e-12);  // the shank's length
  }
}

TEST(RobotFigures, ViewsDrawTheRobot) {
  const RobotModel model = RobotModel::Paper();
  const JointAngles q = JointAngles::FromDegrees(-11.4, 53.46, 110.4);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1.0, 1.0, 0.62);
  const RobotSkeleton s = SkeletonInWorld(model, X, {q, q, q, q});
  auto terrain = MakeFlatTerrain(0.0, {0.0, 2.0, 0.0, 2.0});
  ElevationMap map({{0.0, 0.0}, 0.01, 200, 200}, 0.0);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) map.AddPoint({i * 0.01 + 0.005, j * 0.01 + 0.005, 0.0});
  const Image top = RenderRobotTopView(map, s, "top");
  const Image side = RenderRobotSideView(*terrain, s, "side");
  EXPECT_GT(top.width(), 300);
  EXPECT_GT(side.width(), 300);
  // LF's links are drawn in red, RF's in blue (no other part of the figures uses them but the
  // legend's short swatches).
  const auto count = [](const Image& image, Rgb colour) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colour ? 1 : 0;
    return n;
  };
  EXPECT_GT(count(top, colors::kRed), 200);
  EXPECT_GT(count(top, colors::kBlue), 200);
  // From the side the right legs (dashed, drawn last) hide much of the left ones.
  EXPECT_GT(count(side, colors::kRed) + count(side, colors::kBlue) + count(side, colors::kOrange) +
                count(side, colors::kMagenta),
            600);
}

}  // namespace
}  // namespace foothold
