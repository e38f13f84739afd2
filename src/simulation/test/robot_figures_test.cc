// Figs. 12-13: the key moments of a crossing and the skeleton drawn from the kinematics.
#include "foothold/simulation/robot_figures.h"

#include <gtest/gtest.h>

#include "foothold/base/error.h"
#include "foothold/robot/kinematics.h"
#include "foothold/simulation/walk_figures.h"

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
  const Image top = RenderRobotTopView(map, s, "top").Rasterize();
  const Image side = RenderRobotSideView(*terrain, s, "side").Rasterize();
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

// Fig. 16 with no failure: each bar is labelled with its rate and count and drawn as a dark line
// on the zero line, its Wilson interval from 0.
TEST(WalkFigures, BarsOfNoFailureAreLabelledAndSeen) {
  StrategySummary none;
  none.strategy = Strategy::kRect;
  none.trials = 10;
  StrategySummary some = none;
  some.strategy = Strategy::kStatic;
  some.failures = 3;
  some.by_cause = {3, 0, 0, 0};
  const Figure figure = RenderFailureRateFigure({some, none}, "Fig. 16");
  EXPECT_TRUE(figure.HasText("0 % (0 of 10)"));
  EXPECT_TRUE(figure.HasText("30 % (3 of 10)"));
  EXPECT_EQ(none.ci95().first, 0.0);
  EXPECT_GT(none.ci95().second, 0.2);
  // The zero bar: a run of dark grey right above the x axis under the "rect" tick label.
  const Image image = figure.Rasterize();
  int longest = 0;
  for (int y = 0; y < image.height(); ++y) {
    int run = 0;
    for (int x = image.width() / 2; x < image.width(); ++x) {
      run = image.pixel(x, y) == colors::kDarkGray ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_GT(longest, 60);  // the bar's width, 0.56 of a group
}

// Fig. 16 of named bars: two runs of one strategy side by side, each under its own name.
TEST(WalkFigures, NamedBarsStandSideBySide) {
  StrategySummary rect;
  rect.strategy = Strategy::kRect;
  rect.trials = 10;
  rect.failures = 4;
  rect.by_cause = {0, 4, 0, 0};
  StrategySummary boosted = rect;
  boosted.failures = 2;
  boosted.by_cause = {0, 2, 0, 0};
  const std::vector<NamedSummary> named = NamedSummaries({rect});
  ASSERT_EQ(named.size(), 1u);
  EXPECT_EQ(named[0].name, "rect");
  EXPECT_TRUE(named[0].paper_reference);
  const Figure figure =
      RenderFailureRateFigure({named[0], {"rect (boosted)", boosted, false}}, "Fig. 16");
  EXPECT_TRUE(figure.HasText("rect (boosted)"));
  EXPECT_TRUE(figure.HasText("40 % (4 of 10)"));
  EXPECT_TRUE(figure.HasText("20 % (2 of 10)"));
  EXPECT_THROW(RenderFailureRateFigure(std::vector<NamedSummary>{}, "Fig. 16"), InputError);
}

// Fig. 15 says what t1 .. t4 are.
TEST(WalkFigures, FootHeightsExplainThePhases) {
  TrialRecord record;
  record.time_s = {0.0, 1.0, 2.0, 3.0};
  for (const Leg leg : kAllLegs) record.foot_z_B[leg] = {-0.6, -0.5, -0.6, -0.6};
  CrossingPhases phases;
  phases.t_s = {0.5, 1.5, 2.0, 2.5};
  const Figure figure = RenderFootHeightFigure(record, phases, "Fig. 15");
  for (const char* label : {"t1", "t2", "t3", "t4"}) EXPECT_TRUE(figure.HasText(label));
  std::string caption;
  for (const FigureText& t : figure.texts()) caption += t.text + "\n";
  EXPECT_NE(caption.find("t1: the first lift-off of a front foot towards the step; t2: both "
                         "front feet stand past it"),
            std::string::npos)
      << caption;
  EXPECT_NE(caption.find("t3: the first lift-off of a back foot"), std::string::npos);
  EXPECT_NE(caption.find("between t2 and t3 all four feet are down"), std::string::npos);
}

}  // namespace
}  // namespace foothold
