// The leg check and the selection with it, on hand-made maps whose answer is known.
#include "foothold/planning/leg_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "foothold/base/error.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold_testing/function_maps.h"

namespace foothold {
namespace {

using test::MapOfFunction;

// The robot stands at (1.5, 1.0) facing +x; LB's default foothold is (1.02, 1.30) and its
// rectangle spans x 0.97..1.17, y 1.20..1.40.
const BodyPose2 kPose{{1.5, 1.0}, 0.0};
constexpr double kBodyZ = 0.62;  // RobotModel::body_height_m over flat ground at z = 0

// A 10 cm riser at x = 1.09 across LB's rectangle: LB's default foothold lies 7 cm before it.
constexpr double kRiserX = 1.09;
double Riser(double x, double) {
  return x >= kRiserX ? 0.10 : 0.0;
}
double Flat(double, double) {
  return 0.0;
}

// Weights that only prefer closeness to the default foothold (f1p, docs/FEATURES.md, "Position
// features").
CostWeights DistanceOnly() {
  CostWeights w;
  for (Leg leg : kAllLegs) w.ForLeg(leg)[kDistance] = 1.0;
  return w;
}

Eigen::Vector3d Foot(double x, double y, double z = 0.0) {
  return {x, y, z};
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST(MapHeightStats, DiscAndSegmentOnAStep) {
  // Cells with x >= 1.00 (i >= 100) are 0.10 high. The disc of radius 2 cm around the centre of
  // cell (100, 100) holds the 13 cells within 2 cell widths (1 + 4 + 4 + 4), of which the 4 with
  // i = 98 or 99 are low.
  const ElevationMap map = MapOfFunction([](double x, double) { return x >= 1.0 ? 0.10 : 0.0; });
  const MapHeightStats d = HeightsInDisc(map, {1.005, 1.005}, 0.02);
  EXPECT_EQ(d.cells, 13);
  EXPECT_EQ(d.valid, 13);
  EXPECT_NEAR(d.min_z, 0.0, 1e-12);
  EXPECT_NEAR(d.max_z, 0.10, 1e-12);
  EXPECT_NEAR(d.mean_z, 9.0 * 0.10 / 13.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.valid_fraction(), 1.0);
  // Radius 0: the cell under the point alone.
  const MapHeightStats own = HeightsInDisc(map, {0.995, 0.5}, 0.0);
  EXPECT_EQ(own.cells, 1);
  EXPECT_NEAR(own.max_z, 0.0, 1e-12);
  // A segment of 10 cells along x across the step, radius 0: its 11 cell centres.
  const MapHeightStats s = HeightsAlongSegment(map, {0.955, 0.505}, {1.055, 0.505}, 0.0);
  EXPECT_EQ(s.cells, 11);
  EXPECT_NEAR(s.mean_z, 6.0 * 0.10 / 11.0, 1e-12);
}

TEST(LegCheck, FlatGroundPassesWithNoObstacleNearTheLeg) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  const Eigen::Vector2d p_d = DefaultFoothold(model, kPose, Leg::kLB);
  const LegCheckResult r = CheckLegAgainstMap(model, map, Leg::kLB, Foot(p_d.x(), p_d.y()),
                                              StanceCheckPoses(kPose, kBodyZ, 0.20), {});
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.failure, LegCheckFailure::kNone);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.min_clearance_m, std::numeric_limits<double>::infinity());
}

TEST(LegCheck, SupportRejectsARiserNextToTheFootAndAnEdgeUnderIt) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Riser);
  const std::vector<CheckPose> poses = {CheckPose{kPose, kBodyZ}};
  // 1.5 cm before the riser: its cells lie within foot_radius + support_margin_m = 4.5 cm.
  const LegCheckResult rise =
      CheckLegAgainstMap(model, map, Leg::kLB, Foot(1.075, 1.305), poses, {});
  EXPECT_FALSE(rise.ok);
  EXPECT_EQ(rise.failure, LegCheckFailure::kSupport);
  EXPECT_FALSE(rise.clearance_only);
  EXPECT_EQ(rise.reason, "support: a rise of 0.100 m next to the foot");
  // On the riser's top, 0.5 cm past its edge: the ground below is within reach of the foot.
  const LegCheckResult drop =
      CheckLegAgainstMap(model, map, Leg::kLB, Foot(1.095, 1.305, 0.10), poses, {});
  EXPECT_EQ(drop.failure, LegCheckFailure::kSupport);
  EXPECT_EQ(drop.reason, "support: a drop of 0.100 m under the foot");
  // 4.5 cm past the edge, the edge's lowest cell centre (1.085) is 5 cm away: supported.
  const LegCheckResult top =
      CheckLegAgainstMap(model, map, Leg::kLB, Foot(1.135, 1.305, 0.10), poses, {});
  EXPECT_NE(top.failure, LegCheckFailure::kSupport) << top.reason;
}

TEST(LegCheck, TheSupportScalesWithTheFootRadius) {
  // The paper robot's 3 cm foot keeps the defaults bit for bit.
  const LegCheckOptions paper = LegCheckOptionsForFoot(RobotModel{});
  const LegCheckOptions defaults;
  EXPECT_EQ(paper.support_margin_m, defaults.support_margin_m);
  EXPECT_EQ(paper.support_tolerance_m, defaults.support_tolerance_m);
  // A 2 cm foot (Go1's): two thirds of the 1.5 cm margin and of the 2 cm tolerance; the leg's
  // clearances and the mapped share are not the foot's.
  RobotModel small;
  small.foot_radius_m = 0.02;
  const LegCheckOptions o = LegCheckOptionsForFoot(small);
  EXPECT_NEAR(o.support_margin_m, 0.01, 1e-15);
  EXPECT_NEAR(o.support_tolerance_m, 0.02 * 2.0 / 3.0, 1e-15);
  EXPECT_EQ(o.clearance_m, defaults.clearance_m);
  EXPECT_EQ(o.obstacle_above_foot_m, defaults.obstacle_above_foot_m);
  EXPECT_EQ(o.support_min_mapped, defaults.support_min_mapped);
  EXPECT_EQ(o.sample_spacing_m, defaults.sample_spacing_m);
  // A drop of 1.5 cm 2 cm from the foothold, within both robots' support discs (4.5 cm and
  // 3 cm): level enough for the 3 cm foot (2 cm tolerance), a drop for the 2 cm one (1.33 cm).
  const ElevationMap map = MapOfFunction([](double x, double) { return x >= 1.10 ? -0.015 : 0.0; });
  const std::vector<CheckPose> none;
  const Eigen::Vector3d p = Foot(1.085, 1.305);
  EXPECT_NE(CheckLegAgainstMap(RobotModel{}, map, Leg::kLB, p, none, paper).failure,
            LegCheckFailure::kSupport);
  const LegCheckResult r = CheckLegAgainstMap(small, map, Leg::kLB, p, none, o);
  EXPECT_EQ(r.failure, LegCheckFailure::kSupport);
  EXPECT_EQ(r.reason, "support: a drop of 0.015 m under the foot");
  small.foot_radius_m = 0.0;
  EXPECT_THROW(LegCheckOptionsForFoot(small), InputError);
}

TEST(LegCheck, TheSpreadOfACellsPointsCountsWhenAsked) {
  // Flat ground; the cell 2 cm ahead of the foothold also holds four points 3 cm below (or
  // above) it: 8 points, mean -1.5 cm (+1.5 cm), standard deviation 1.5 cm.
  const RobotModel model;
  const std::vector<CheckPose> none;
  const Eigen::Vector3d p = Foot(1.085, 1.305);
  for (const double dz : {-0.03, 0.03}) {
    ElevationMap map = MapOfFunction(Flat);
    for (int k = 0; k < 4; ++k) map.AddPoint({1.102 + 0.002 * k, 1.305, dz});
    const MapHeightStats mean = HeightsInDisc(map, p.head<2>(), 0.045);
    const MapHeightStats spread = HeightsInDisc(map, p.head<2>(), 0.045, 2.0);
    EXPECT_NEAR(dz < 0 ? mean.min_z : mean.max_z, dz / 2, 1e-12);
    EXPECT_NEAR(dz < 0 ? spread.min_z : spread.max_z, dz / 2 + (dz < 0 ? -0.03 : 0.03), 1e-12);
    EXPECT_NEAR(spread.mean_z, mean.mean_z, 1e-15);
    // 1.5 cm from the mean: within the 2 cm tolerance; 4.5 cm with two deviations: not.
    LegCheckOptions o;
    EXPECT_TRUE(CheckLegAgainstMap(model, map, Leg::kLB, p, none, o).ok);
    o.support_spread_sigmas = 2.0;
    const LegCheckResult r = CheckLegAgainstMap(model, map, Leg::kLB, p, none, o);
    EXPECT_EQ(r.failure, LegCheckFailure::kSupport);
    EXPECT_EQ(r.reason, dz < 0 ? "support: a drop of 0.045 m under the foot"
                               : "support: a rise of 0.045 m next to the foot");
  }
  LegCheckOptions bad;
  bad.support_spread_sigmas = -1.0;
  EXPECT_THROW(bad.Validate(), InputError);
}

TEST(LegCheck, SupportRejectsUnmappedGround) {
  // Flat ground, unmapped within 3 cm of (1.025, 1.305): of the cells within
  // foot_radius + support_margin_m = 4.5 cm of it, fewer than support_min_mapped = 60 % are
  // mapped (the disc's area outside the hole is 1 - (3 / 4.5)^2 = 56 % of it).
  const RobotModel model;
  GridGeometry g;
  g.cols = 300;
  g.rows = 200;
  ElevationMap map(g, 0.0);
  const Eigen::Vector2d hole(1.025, 1.305);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const Eigen::Vector2d c = g.CellCenter({i, j});
      if ((c - hole).norm() > 0.03 + 1e-9) map.AddPoint({c.x(), c.y(), 0.0});
    }
  }
  const MapHeightStats around = HeightsInDisc(map, hole, model.foot_radius_m + 0.015);
  ASSERT_LT(around.valid_fraction(), 0.6);
  const LegCheckResult r = CheckLegAgainstMap(model, map, Leg::kLB, Foot(hole.x(), hole.y()),
                                              {CheckPose{kPose, kBodyZ}}, {});
  EXPECT_EQ(r.failure, LegCheckFailure::kSupport);
  EXPECT_TRUE(StartsWith(r.reason, "support: only ")) << r.reason;
  // Without a demand on the mapped fraction the hole is no support failure.
  LegCheckOptions lax;
  lax.support_min_mapped = 0.0;
  EXPECT_NE(CheckLegAgainstMap(model, map, Leg::kLB, Foot(hole.x(), hole.y()),
                               {CheckPose{kPose, kBodyZ}}, lax)
                .failure,
            LegCheckFailure::kSupport);
}

TEST(LegCheck, FootOutOfReachAtALaterPoseIsUnreachable) {
  // LB's default foothold with the body 1 m ahead at the second pose.
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  const Eigen::Vector2d p_d = DefaultFoothold(model, kPose, Leg::kLB);
  BodyPose2 far = kPose;
  far.p_W_center.x() += 1.0;
  const LegCheckResult r =
      CheckLegAgainstMap(model, map, Leg::kLB, Foot(p_d.x(), p_d.y()),
                         {CheckPose{kPose, kBodyZ}, CheckPose{far, kBodyZ}}, {});
  EXPECT_EQ(r.failure, LegCheckFailure::kUnreachable);
  EXPECT_FALSE(r.clearance_only);
  EXPECT_TRUE(StartsWith(r.reason, "unreachable at pose 1: ")) << r.reason;
}

TEST(LegCheck, TallWallBesideTheHipHitsTheThigh) {
  // A 0.5 m wall 2 cm thick at x 0.96..0.98 behind LB's foot, under the upper end of the thigh
  // (the hip joint at z = 0.536 m): the thigh's first sample point alone leaves 0.536 - 0.035 -
  // 0.5 = 0.0015 m. A 0.3 m wall there is far below the thigh and clear of the shank.
  const RobotModel model;
  const Eigen::Vector3d foot = Foot(1.025, 1.305);
  const auto wall = [](double h) {
    return MapOfFunction([h](double x, double y) {
      return x >= 0.96 && x < 0.98 && y > 1.20 && y < 1.40 ? h : 0.0;
    });
  };
  const std::vector<CheckPose> poses = {CheckPose{kPose, kBodyZ}};
  const IkResult ik = LegIkWorld(model, Leg::kLB, kPose, kBodyZ, foot);
  ASSERT_TRUE(ik.ok());
  const LegSegments seg = LegSegmentsInWorld(model, Leg::kLB, kPose, kBodyZ, *ik.joints);
  const LegCheckOptions options;
  const LegCheckResult hit = CheckLegAgainstMap(model, wall(0.5), Leg::kLB, foot, poses, options);
  EXPECT_EQ(hit.failure, LegCheckFailure::kThigh);
  EXPECT_TRUE(hit.clearance_only);
  EXPECT_LE(hit.min_clearance_m, seg.link_c_end.z() - model.thigh_radius - 0.5 + 1e-12);
  EXPECT_TRUE(StartsWith(hit.reason, "thigh clearance ")) << hit.reason;
  const LegCheckResult low = CheckLegAgainstMap(model, wall(0.3), Leg::kLB, foot, poses, options);
  EXPECT_TRUE(low.ok) << low.reason;
  // A thinner thigh (the robot model's radius) clears the tall wall's top by more.
  RobotModel thin_model = model;
  thin_model.thigh_radius = 0.01;
  thin_model.rod_radius = 0.01;
  LegCheckOptions thin = options;
  thin.clearance_m = 0.0;
  const LegCheckResult thin_hit =
      CheckLegAgainstMap(thin_model, wall(0.5), Leg::kLB, foot, poses, thin);
  EXPECT_GT(thin_hit.min_clearance_m, hit.min_clearance_m);
}

TEST(LegCheck, BadOptionsNameTheOption) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  const auto message = [&](const LegCheckOptions& o) {
    try {
      CheckLegAgainstMap(model, map, Leg::kLF, Foot(1.98, 1.30), {}, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LegCheckOptions a;
  a.sample_spacing_m = 0.0;
  EXPECT_NE(message(a).find("sample_spacing_m"), std::string::npos) << message(a);
  LegCheckOptions b;
  b.clearance_m = std::nan("");
  EXPECT_NE(message(b).find("clearance_m"), std::string::npos) << message(b);
  LegCheckOptions c;
  c.support_min_mapped = 1.5;
  EXPECT_NE(message(c).find("support_min_mapped"), std::string::npos) << message(c);
  CheckedSelectionOptions d;
  d.stance_travel_m = -0.1;
  try {
    d.Validate();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stance_travel_m"), std::string::npos) << e.what();
  }
}

TEST(StanceCheckPoses, TouchdownMidStanceLiftOffAlongTheHeading) {
  const BodyPose2 pose{{1.0, 2.0}, DegToRad(90.0)};
  const std::vector<CheckPose> p = StanceCheckPoses(pose, 0.7, 0.20);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].pose.p_W_center.x(), 1.0, 1e-12);
  EXPECT_NEAR(p[0].pose.p_W_center.y(), 1.9, 1e-12);
  EXPECT_NEAR(p[1].pose.p_W_center.y(), 2.0, 1e-12);
  EXPECT_NEAR(p[2].pose.p_W_center.y(), 2.1, 1e-12);
  for (const CheckPose& c : p) {
    EXPECT_EQ(c.body_z_W, 0.7);
    EXPECT_EQ(c.pose.heading_rad, pose.heading_rad);
  }
  ASSERT_EQ(StanceCheckPoses(pose, 0.7, 0.0).size(), 1u);
}

TEST(CandidateOrder, BestFirstIsSortedAndStartsWithTheChoice) {
  // Rough ground so that costs differ; every adjacent pair is in order and ties keep the
  // row-major order (a check of every pair, the slow reference).
  const RobotModel model;
  const ElevationMap map = MapOfFunction([](double x, double y) {
    return 0.02 * std::sin(17.0 * x) * std::cos(23.0 * y) + 0.01 * std::sin(41.0 * x + 7.0 * y);
  });
  for (const Leg leg : kAllLegs) {
    const LegSelection s =
        SelectLegFoothold(model, map, PaperWeights(), kPose, kBodyZ, leg, SelectionOptions{});
    const std::vector<std::size_t> order = CandidatesBestFirst(s);
    ASSERT_EQ(static_cast<int>(order.size()), s.candidates);
    ASSERT_FALSE(order.empty());
    EXPECT_EQ(order.front(), *s.chosen) << LegName(leg);
    for (std::size_t a = 0; a < order.size(); ++a) {
      EXPECT_EQ(s.cells[order[a]].verdict, CellVerdict::kCandidate);
      for (std::size_t b = a + 1; b < order.size(); ++b) {
        const RegionCell& ca = s.cells[order[a]];
        const RegionCell& cb = s.cells[order[b]];
        const bool in_order = ca.averaged < cb.averaged ||
                              (ca.averaged == cb.averaged &&
                               (ca.cost < cb.cost || (ca.cost == cb.cost && order[a] < order[b])));
        ASSERT_TRUE(in_order) << LegName(leg) << " positions " << a << ", " << b;
      }
    }
  }
}

TEST(CheckedSelection, BackShankSweepingIntoARiserMovesTheFootBack) {
  // LB's default foothold 7 cm before a 10 cm riser; the trunk stands partly over the riser's
  // top (body_z_W 0.71 m). The plain selection (closest to the default) puts the foot 6.5 cm
  // before the riser, where LB's shank, its knee pointing forward, passes the riser's top edge
  // by less than clearance_m at the selection pose. 1 cm farther back the shank clears it there
  // but sweeps into it as the trunk moves on to lift-off (the walk's most frequent failure,
  // docs/EXPERIMENT.md). The checked selection takes the best candidate that clears the whole
  // stance: at least 8.5 cm before the riser, or on its top beyond the edge band of the support
  // check (foot_radius + support_margin_m).
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Riser);
  const CostWeights weights = DistanceOnly();
  // The trunk's height of this scene: the mean under its footprint (90 % on the riser) plus
  // 0.62 m. (The default, the ground under the four default footholds, is 4 cm lower.)
  SelectionOptions over_riser;
  over_riser.body_z_W = 0.71;
  const SelectionResult plain = SelectFootholds(model, map, weights, kPose, over_riser);
  const CheckedSelectionResult checked =
      SelectFootholdsChecked(model, map, weights, kPose, over_riser);
  const LegSelection& p = plain.ForLeg(Leg::kLB);
  const LegSelection& c = checked.selection.ForLeg(Leg::kLB);
  const LegCheckSearch& search = checked.CheckOf(Leg::kLB);
  ASSERT_TRUE(p.chosen.has_value());
  ASSERT_TRUE(c.chosen.has_value()) << search.first_reason;
  EXPECT_EQ(checked.selection.body_z_W, plain.body_z_W);

  // The plain choice: the check rejects it for the shank.
  const Eigen::Vector3d p_plain = CandidateFootPoint(map, p.cells[*p.chosen]);
  EXPECT_LT(kRiserX - p_plain.x(), 0.085);
  const LegCheckResult plain_check =
      CheckLegAgainstMap(model, map, Leg::kLB, p_plain,
                         StanceCheckPoses(kPose, plain.body_z_W, 0.20), LegCheckOptions{});
  EXPECT_EQ(plain_check.failure, LegCheckFailure::kShank) << plain_check.reason;
  EXPECT_EQ(search.unchecked, p.chosen);
  EXPECT_EQ(search.first_reason, plain_check.reason);

  // The checked choice.
  EXPECT_EQ(search.outcome, LegCheckOutcome::kCleared);
  EXPECT_FALSE(search.fallback());
  const Eigen::Vector3d p_checked = CandidateFootPoint(map, c.cells[*c.chosen]);
  const double edge_band = model.foot_radius_m + LegCheckOptions{}.support_margin_m;
  EXPECT_TRUE(p_checked.x() <= kRiserX - 0.085 || p_checked.x() >= kRiserX + edge_band)
      << p_checked.transpose();
  EXPECT_TRUE(CheckLegAgainstMap(model, map, Leg::kLB, p_checked,
                                 StanceCheckPoses(kPose, plain.body_z_W, 0.20), {})
                  .ok);
  ASSERT_TRUE(c.chosen_joints.has_value());
  EXPECT_NEAR(
      (FootInWorld(model, Leg::kLB, kPose, plain.body_z_W, *c.chosen_joints) - p_checked).norm(),
      0.0, 1e-9);

  // Every candidate ranked before the checked choice was rejected, and counted by its reason.
  const std::vector<std::size_t> order = CandidatesBestFirst(p);
  const auto position = std::find(order.begin(), order.end(), *c.chosen) - order.begin();
  ASSERT_EQ(static_cast<std::size_t>(search.rejected.total()), search.rejected_cells.size());
  EXPECT_EQ(search.rejected.total(), position);
  EXPECT_GT(search.rejected.shank, 0);
  EXPECT_EQ(search.rejected.extra, 0);
  LegCheckRejections recount;
  for (std::size_t k = 0; k < search.rejected_cells.size(); ++k) {
    EXPECT_EQ(search.rejected_cells[k].cell, order[k]);
    recount.Count(search.rejected_cells[k].failure);
  }
  EXPECT_EQ(recount.support, search.rejected.support);
  EXPECT_EQ(recount.unreachable, search.rejected.unreachable);
  EXPECT_EQ(recount.thigh, search.rejected.thigh);
  EXPECT_EQ(recount.shank, search.rejected.shank);

  // The stance matters: 7.5 cm before the riser the leg clears it at the selection pose but
  // not at lift-off, and without the stance poses the checked choice is closer to the riser.
  const double body_z = plain.body_z_W;
  const Eigen::Vector3d p_75 = Foot(kRiserX - 0.075, p_checked.y());
  EXPECT_TRUE(CheckLegAgainstMap(model, map, Leg::kLB, p_75, {CheckPose{kPose, body_z}}, {}).ok);
  const LegCheckResult lift_off =
      CheckLegAgainstMap(model, map, Leg::kLB, p_75, StanceCheckPoses(kPose, body_z, 0.20), {});
  EXPECT_EQ(lift_off.failure, LegCheckFailure::kShank);
  EXPECT_TRUE(StartsWith(lift_off.reason, "shank clearance ")) << lift_off.reason;
  EXPECT_NE(lift_off.reason.find("at pose 2"), std::string::npos) << lift_off.reason;
  CheckedSelectionOptions no_stance;
  no_stance.stance_travel_m = 0.0;
  const CheckedSelectionResult at_pose =
      SelectFootholdsChecked(model, map, weights, kPose, over_riser, no_stance);
  const LegSelection& a = at_pose.selection.ForLeg(Leg::kLB);
  ASSERT_TRUE(a.chosen.has_value());
  EXPECT_GT(a.cells[*a.chosen].p_W.x(), p_checked.x() + 0.005);
  EXPECT_LT(at_pose.CheckOf(Leg::kLB).rejected.total(), search.rejected.total());

  // The one-leg API gives the same.
  const CheckedLegSelection one = SelectLegFootholdChecked(
      model, map, weights, kPose, plain.body_z_W, Leg::kLB, SelectionOptions{});
  EXPECT_EQ(one.selection.chosen, c.chosen);
  EXPECT_EQ(one.check.rejected.total(), search.rejected.total());
  EXPECT_TRUE(one.NoChoiceReason().empty());
}

TEST(CheckedSelection, FlatGroundGivesThePlainSelection) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  for (const CostWeights& weights : {DistanceOnly(), PaperWeights()}) {
    for (const double heading_deg : {0.0, 30.0}) {
      const BodyPose2 pose{{1.5, 1.0}, DegToRad(heading_deg)};
      for (const SelectionMode mode : {SelectionMode::kRect, SelectionMode::kLine}) {
        SelectionOptions options;
        options.mode = mode;
        const SelectionResult plain = SelectFootholds(model, map, weights, pose, options);
        const CheckedSelectionResult checked =
            SelectFootholdsChecked(model, map, weights, pose, options);
        for (const Leg leg : kAllLegs) {
          const LegSelection& p = plain.ForLeg(leg);
          const LegSelection& c = checked.selection.ForLeg(leg);
          const LegCheckSearch& s = checked.CheckOf(leg);
          ASSERT_TRUE(p.chosen.has_value()) << p.NoChoiceReason();
          EXPECT_EQ(c.chosen, p.chosen) << LegName(leg) << " " << heading_deg << " deg";
          EXPECT_EQ(s.outcome, LegCheckOutcome::kCleared) << s.first_reason;
          EXPECT_EQ(s.rejected.total(), 0);
          ASSERT_TRUE(c.chosen_joints.has_value());
          EXPECT_EQ(c.chosen_joints->alpha_rad, p.chosen_joints->alpha_rad);
          EXPECT_EQ(c.chosen_joints->beta_rad, p.chosen_joints->beta_rad);
          EXPECT_EQ(c.chosen_joints->gamma_rad, p.chosen_joints->gamma_rad);
        }
      }
    }
  }
}

TEST(CheckedSelection, NoClearCandidateFallsBackToTheMostClearance) {
  // A rectangle only 3 cm ahead, so every candidate lies before the riser, and a clearance
  // demand of 0.3 m that none meets: all fail on clearance alone. The fallback is the candidate
  // with the largest smallest clearance, the better-ranked one on a tie (reference: every
  // candidate checked in order).
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Riser);
  SelectionOptions options;
  options.ahead_m = 0.03;
  CheckedSelectionOptions checked;
  checked.check.clearance_m = 0.3;
  const CheckedSelectionResult r =
      SelectFootholdsChecked(model, map, DistanceOnly(), kPose, options, checked);
  const LegSelection& s = r.selection.ForLeg(Leg::kLB);
  const LegCheckSearch& search = r.CheckOf(Leg::kLB);
  const std::vector<CheckPose> poses = StanceCheckPoses(kPose, r.selection.body_z_W, 0.20);
  std::optional<std::size_t> best;
  double best_clearance = -std::numeric_limits<double>::infinity();
  int clearance_only = 0;
  for (const std::size_t k : CandidatesBestFirst(s)) {
    const LegCheckResult c = CheckLegAgainstMap(
        model, map, Leg::kLB, CandidateFootPoint(map, s.cells[k]), poses, checked.check);
    ASSERT_FALSE(c.ok);
    if (!c.clearance_only) continue;
    ++clearance_only;
    if (c.min_clearance_m > best_clearance) {
      best_clearance = c.min_clearance_m;
      best = k;
    }
  }
  ASSERT_GT(clearance_only, 0);
  EXPECT_EQ(search.outcome, LegCheckOutcome::kFallback);
  EXPECT_TRUE(search.fallback());
  EXPECT_EQ(search.chosen, best);
  EXPECT_EQ(s.chosen, best);
  EXPECT_EQ(search.fallback_clearance_m, best_clearance);
  EXPECT_LT(search.fallback_clearance_m, checked.check.clearance_m);
  EXPECT_EQ(search.rejected.total(), search.candidates);
  EXPECT_EQ(search.rejected.thigh + search.rejected.shank, clearance_only);
}

TEST(CheckedSelection, NothingClearsWhenTheStanceIsOutOfReach) {
  // A stance of 2 m: no foot is reachable with the body 1 m away, so every candidate is
  // rejected as unreachable, none on clearance, and nothing is chosen.
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  CheckedSelectionOptions checked;
  checked.stance_travel_m = 2.0;
  const CheckedSelectionResult r =
      SelectFootholdsChecked(model, map, DistanceOnly(), kPose, SelectionOptions{}, checked);
  for (const Leg leg : kAllLegs) {
    const LegCheckSearch& s = r.CheckOf(leg);
    EXPECT_EQ(s.outcome, LegCheckOutcome::kNoneCleared) << LegName(leg);
    EXPECT_FALSE(r.selection.ForLeg(leg).chosen.has_value());
    EXPECT_FALSE(r.selection.ForLeg(leg).chosen_joints.has_value());
    EXPECT_GT(s.candidates, 0);
    EXPECT_EQ(s.rejected.unreachable, s.candidates);
    EXPECT_TRUE(StartsWith(s.NoneClearedReason(leg),
                           "none of the " + std::to_string(s.candidates) + " candidates of " +
                               std::string(LegName(leg)) +
                               " passed the leg check (best: unreachable at pose 0: "))
        << s.NoneClearedReason(leg);
  }
  const CheckedLegSelection one =
      SelectLegFootholdChecked(model, map, DistanceOnly(), kPose, r.selection.body_z_W, Leg::kRF,
                               SelectionOptions{}, checked);
  EXPECT_EQ(one.NoChoiceReason(), one.check.NoneClearedReason(Leg::kRF));
}

TEST(CheckedSelection, ExtraCheckRejectionsAreCountedAndNeverAFallback) {
  // The walk's swing check: a further test after the leg check. Here it refuses every point
  // closer than 3 cm to the default foothold.
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Flat);
  const LegSelection s =
      SelectLegFoothold(model, map, DistanceOnly(), kPose, kBodyZ, Leg::kLF, SelectionOptions{});
  const Eigen::Vector2d p_d = s.p_W_default;
  int calls = 0;
  const LegCheckSearch search = SearchCandidatesWithLegCheck(
      model, map, s, [&](const Eigen::Vector3d&) { return StanceCheckPoses(kPose, kBodyZ, 0.2); },
      LegCheckOptions{},
      [&](const Eigen::Vector3d& p) -> std::optional<std::string> {
        ++calls;
        if ((p.head<2>() - p_d).norm() < 0.03) return "too close";
        return std::nullopt;
      });
  ASSERT_TRUE(search.chosen.has_value());
  EXPECT_EQ(search.outcome, LegCheckOutcome::kCleared);
  EXPECT_GE((s.cells[*search.chosen].p_W - p_d).norm(), 0.03);
  EXPECT_GT(search.rejected.extra, 0);
  EXPECT_EQ(search.rejected.total(), search.rejected.extra);
  EXPECT_EQ(calls, search.rejected.extra + 1);
  EXPECT_EQ(search.first_reason, "too close");
}

}  // namespace
}  // namespace foothold
