// The leg and stance features on hand-made maps whose answer follows from the geometry.
#include "foothold/select/leg_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "foothold/core/error.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/select/checked_selection.h"
#include "foothold/terrain/terrain.h"
#include "foothold_testing/function_maps.h"

namespace foothold {
namespace {

using test::MapOfFunction;

// The robot stands at (1.5, 1.0) facing +x on the 1 cm test floor (cell (i, j) covers
// [i, i+1) x [j, j+1) cm).
const BodyPose2 kPose{{1.5, 1.0}, 0.0};

std::vector<RobotModel> Robots() {
  return {RobotModel::Paper(), LoadRobotModel("go1")};
}

// The centre of the cell under p, at height z.
Eigen::Vector3d CellCentreFoot(const Eigen::Vector2d& p, double z = 0.0) {
  return {std::floor(p.x() * 100.0) / 100.0 + 0.005, std::floor(p.y() * 100.0) / 100.0 + 0.005, z};
}

// LB's default foothold snapped to its cell centre, on the floor at z = 0.
Eigen::Vector3d LbFoot(const RobotModel& model) {
  return CellCentreFoot(DefaultFoothold(model, kPose, Leg::kLB));
}

// The smallest clearance [m] of the thigh and shank capsules over the stance to the solid
// quadrant {x >= x_wall, z <= height} (a riser across the whole floor), by dense sampling of
// every capsule axis: the definition of StanceClearance written out independently of the map.
double ClearanceToRiserByHand(const RobotModel& model, Leg leg, const Eigen::Vector3d& foot,
                              double x_wall, double height, const LegFeatureOptions& o) {
  double best = o.max_clearance_m;
  std::optional<JointAngles> reference;
  for (const CheckPose& cp : StanceCheckPoses(kPose, model.body_height, o.stance_travel_m, 3)) {
    const IkResult ik = LegIkWorld(model, leg, cp.pose, cp.body_z_W, foot, reference);
    EXPECT_TRUE(ik.ok()) << ik.failure;
    reference = ik.joints;
    for (const LegCapsule& c : LegCapsulesInWorld(model, leg, cp.pose, cp.body_z_W, *ik.joints)) {
      if (c.body < 2) continue;
      constexpr int kSteps = 20000;
      for (int s = 0; s <= kSteps; ++s) {
        const Eigen::Vector3d p = c.a_B + (c.b_B - c.a_B) * (static_cast<double>(s) / kSteps);
        const double d = std::hypot(std::max(0.0, x_wall - p.x()), std::max(0.0, p.z() - height));
        best = std::min(best, d - c.radius_m);
      }
    }
  }
  return best;
}

// Smallest distance of the default stance's joints to their limits [deg], by hand.
double DefaultStanceMarginDeg(const RobotModel& model, Leg leg) {
  const IkResult ik = DefaultStanceIk(model, leg);
  EXPECT_TRUE(ik.ok());
  const std::array<JointRange, 3> r = JointRanges(model, leg);
  const std::array<double, 3> q{RadToDeg(ik.joints->alpha_rad), RadToDeg(ik.joints->beta_rad),
                                RadToDeg(ik.joints->gamma_rad)};
  double m = 1e9;
  for (int k = 0; k < 3; ++k) m = std::min({m, q[k] - r[k].min_deg, r[k].max_deg - q[k]});
  return m;
}

TEST(StanceClearance, FlatGroundIsTheCapForEveryLegAndRobot) {
  const ElevationMap map = MapOfFunction([](double, double) { return 0.0; });
  for (const RobotModel& model : Robots()) {
    for (const Leg leg : kAllLegs) {
      const Eigen::Vector3d foot = CellCentreFoot(DefaultFoothold(model, kPose, leg));
      EXPECT_EQ(StanceClearance(model, map, leg, kPose, model.body_height, foot), 0.20)
          << LegName(leg);
      LegFeatureOptions o;
      o.max_clearance_m = 0.05;
      EXPECT_EQ(StanceClearance(model, map, leg, kPose, model.body_height, foot, o), 0.05);
    }
  }
}

// A riser across the floor at known distances ahead of LB (whose knee points forward) and of
// known heights: the clearance equals the capsule geometry against the solid quadrant, for both
// robots, from far (the cap) through near to touching (-radius).
TEST(StanceClearance, RiserAheadEqualsTheCapsuleGeometry) {
  int cases = 0;
  for (const RobotModel& model : Robots()) {
    const Eigen::Vector3d foot = LbFoot(model);
    for (const double ahead : {0.015, 0.045, 0.085, 0.145, 0.305}) {
      for (const double height : {0.03, 0.10, 0.25}) {
        const double x_wall = foot.x() + ahead;  // a cell boundary
        const ElevationMap map =
            MapOfFunction([&](double x, double) { return x >= x_wall ? height : 0.0; });
        const LegFeatureOptions o;
        const double expected = ClearanceToRiserByHand(model, Leg::kLB, foot, x_wall, height, o);
        EXPECT_NEAR(StanceClearance(model, map, Leg::kLB, kPose, model.body_height, foot), expected,
                    1e-4)
            << model.is_urdf() << " ahead " << ahead << " height " << height;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 30);
}

// The clearance to every obstacle column of a map by brute force: every cell, every capsule
// axis sampled every 0.2 mm, no pruning. The distance from a point to a column is exact.
double ClearanceByBruteForce(const RobotModel& model, const ElevationMap& map, Leg leg,
                             const Eigen::Vector3d& foot, const LegFeatureOptions& o) {
  double best = o.max_clearance_m;
  std::optional<JointAngles> reference;
  const GridGeometry& g = map.geometry();
  for (const CheckPose& cp : StanceCheckPoses(kPose, model.body_height, o.stance_travel_m, 3)) {
    const IkResult ik = LegIkWorld(model, leg, cp.pose, cp.body_z_W, foot, reference);
    if (!ik.ok()) return -o.max_clearance_m;
    reference = ik.joints;
    for (const LegCapsule& c : LegCapsulesInWorld(model, leg, cp.pose, cp.body_z_W, *ik.joints)) {
      if (c.body < 2) continue;
      const int steps = std::max(1, static_cast<int>((c.b_B - c.a_B).norm() / 2e-4));
      for (int j = 0; j < g.rows; ++j) {
        for (int i = 0; i < g.cols; ++i) {
          const std::optional<double> h = map.elevation(CellIndex{i, j});
          if (!h || *h <= foot.z() + o.obstacle_above_foot_m) continue;
          const Eigen::Vector2d lo = g.origin + g.resolution * Eigen::Vector2d(i, j);
          const Eigen::Vector2d centre = lo + Eigen::Vector2d::Constant(0.5 * g.resolution);
          // Too far for the cap: skip (half diagonal + longest reach).
          if ((centre - c.a_B.head<2>()).norm() > (c.b_B - c.a_B).norm() + 0.3) continue;
          for (int s = 0; s <= steps; ++s) {
            const Eigen::Vector3d p = c.a_B + (c.b_B - c.a_B) * (static_cast<double>(s) / steps);
            const double dx = std::max({0.0, lo.x() - p.x(), p.x() - lo.x() - g.resolution});
            const double dy = std::max({0.0, lo.y() - p.y(), p.y() - lo.y() - g.resolution});
            const double dz = std::max(0.0, p.z() - *h);
            best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz) - c.radius_m);
          }
        }
      }
    }
  }
  return best;
}

// Rough terrain (8 cm bumps): the pruned search equals the brute force for candidates around
// LB's default foothold, for both robots.
TEST(StanceClearance, RoughTerrainEqualsBruteForce) {
  const auto terrain = MakeRoughTerrain(7, 0.08, {0.6, 1.8, 0.6, 1.6});
  const ElevationMap map = test::MapOf(*terrain);
  const LegFeatureOptions o;
  int compared = 0, below_cap = 0;
  for (const RobotModel& model : Robots()) {
    for (const Eigen::Vector2d& offset :
         {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.05, -0.03), Eigen::Vector2d(-0.04, 0.04)}) {
      const Eigen::Vector2d xy = LbFoot(model).head<2>() + offset;
      const Eigen::Vector3d foot(xy.x(), xy.y(), *map.ElevationAt(xy));
      const double expected = ClearanceByBruteForce(model, map, Leg::kLB, foot, o);
      EXPECT_NEAR(StanceClearance(model, map, Leg::kLB, kPose, model.body_height, foot, o),
                  expected, 2e-4)
          << model.is_urdf() << " " << offset.transpose();
      ++compared;
      below_cap += expected < o.max_clearance_m ? 1 : 0;
    }
  }
  EXPECT_EQ(compared, 6);
  EXPECT_GE(below_cap, 4);  // the bumps are near the leg: the search had something to find
}

TEST(StanceClearance, RiserNearTheKneeGivesASmallOrNegativeClearance) {
  // The paper's LB: a 25 cm riser 1.5 cm ahead of the foot cuts through the shank.
  const RobotModel model;
  const Eigen::Vector3d foot = LbFoot(model);
  const double x_wall = foot.x() + 0.01;
  const ElevationMap map =
      MapOfFunction([&](double x, double) { return x >= x_wall ? 0.25 : 0.0; });
  const double c = StanceClearance(model, map, Leg::kLB, kPose, model.body_height, foot);
  EXPECT_LE(c, 0.0);
  EXPECT_GE(c, -std::max(model.shank_radius, model.thigh_radius));
  // A riser of 1 cm is no obstacle.
  const ElevationMap low =
      MapOfFunction([&](double x, double) { return x >= x_wall ? 0.01 : 0.0; });
  EXPECT_EQ(StanceClearance(model, low, Leg::kLB, kPose, model.body_height, foot), 0.20)
      << "1 cm is below the 2 cm obstacle margin";
}

TEST(StanceClearance, UnreachableIsMinusTheCap) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction([](double, double) { return 0.0; });
  const Eigen::Vector3d far = LbFoot(model) + Eigen::Vector3d(-0.6, 0.0, 0.0);
  EXPECT_EQ(StanceClearance(model, map, Leg::kLB, kPose, model.body_height, far), -0.20);
}

TEST(ReachMargin, OnePoseOnFlatGroundEqualsTheDefaultStanceByHand) {
  LegFeatureOptions single;
  single.stance_travel_m = 0.0;
  for (const RobotModel& model : Robots()) {
    for (const Leg leg : kAllLegs) {
      // The default stance in W: the body at kPose, the foot at Eq. 4 on the floor.
      const Eigen::Vector2d p = DefaultFoothold(model, kPose, leg);
      const Eigen::Vector3d foot(p.x(), p.y(), 0.0);
      const double by_hand = DefaultStanceMarginDeg(model, leg);
      EXPECT_GT(by_hand, 0.0);
      EXPECT_NEAR(ReachMargin(model, leg, kPose, model.body_height, foot, single), by_hand, 1e-6)
          << model.is_urdf() << " " << LegName(leg);
      // Over the stance the margin can only shrink.
      const double stance = ReachMargin(model, leg, kPose, model.body_height, foot);
      EXPECT_LE(stance, by_hand + 1e-9);
      EXPECT_GT(stance, 0.0);
    }
  }
}

TEST(ReachMargin, PaperDefaultStanceMarginIsTheKnee) {
  // The paper's default stance needs gamma = 110.52 deg ("about 110.4", kinematics.h) against
  // Table 2's [81.5307, 180.7252]: 28.99 deg to the lower limit, less than alpha's and beta's.
  const RobotModel model;
  const IkResult ik = DefaultStanceIk(model, Leg::kLB);
  EXPECT_NEAR(DefaultStanceMarginDeg(model, Leg::kLB), RadToDeg(ik.joints->gamma_rad) - 81.5307,
              1e-4);
  EXPECT_NEAR(DefaultStanceMarginDeg(model, Leg::kLB), 28.99, 0.01);
}

TEST(ReachMargin, OutOfReachIsTheDocumentedValue) {
  const RobotModel model;
  const Eigen::Vector3d far = LbFoot(model) + Eigen::Vector3d(-0.6, 0.0, 0.0);
  EXPECT_EQ(ReachMargin(model, Leg::kLB, kPose, model.body_height, far), -30.0);
  LegFeatureOptions o;
  o.unreachable_margin_deg = -5.0;
  EXPECT_EQ(ReachMargin(model, Leg::kLB, kPose, model.body_height, far, o), -5.0);
}

TEST(EdgeDistanceAhead, RisersDropsAndNothing) {
  const RobotModel model;  // foot_radius 0.03: the corridor is 6 cm wide
  const Eigen::Vector3d foot(1.025, 1.305, 0.0);
  const auto step_at = [](double x_wall, double dz) {
    return MapOfFunction([=](double x, double) { return x >= x_wall ? dz : 0.0; });
  };
  // Riser 10 cm high, its face 6.5 cm ahead of the foothold.
  EXPECT_NEAR(EdgeDistanceAhead(model, step_at(1.09, 0.10), kPose, foot), 0.065, 1e-9);
  // A 5 cm drop counts as well.
  EXPECT_NEAR(EdgeDistanceAhead(model, step_at(1.09, -0.05), kPose, foot), 0.065, 1e-9);
  // A 2 cm step is below the 3 cm threshold: nothing within range.
  EXPECT_EQ(EdgeDistanceAhead(model, step_at(1.09, 0.02), kPose, foot), 0.30);
  // Beyond the 0.30 m range.
  EXPECT_EQ(EdgeDistanceAhead(model, step_at(1.35, 0.10), kPose, foot), 0.30);
  EXPECT_NEAR(EdgeDistanceAhead(model, step_at(1.32, 0.10), kPose, foot), 0.295, 1e-9);
  // Walking -x, the riser is behind: nothing; a riser at x < 0.96 is 6.5 cm ahead.
  const BodyPose2 back{{1.5, 1.0}, M_PI};
  EXPECT_EQ(EdgeDistanceAhead(model, step_at(1.09, 0.10), back, foot), 0.30);
  const ElevationMap behind = MapOfFunction([](double x, double) { return x < 0.96 ? 0.1 : 0.0; });
  EXPECT_NEAR(EdgeDistanceAhead(model, behind, back, foot), 0.065, 1e-9);
  // Walking +y, a riser at y >= 1.40 is 9.5 cm ahead.
  const BodyPose2 left{{1.5, 1.0}, M_PI / 2.0};
  const ElevationMap side = MapOfFunction([](double, double y) { return y >= 1.40 ? 0.1 : 0.0; });
  EXPECT_NEAR(EdgeDistanceAhead(model, side, left, foot), 0.095, 1e-9);
  // A post 4 cm beside the line through the foot is outside the foot's corridor; at 2 cm inside.
  const auto post_at = [](double y_post) {
    return MapOfFunction([=](double x, double y) {
      return (x >= 1.10 && x < 1.11 && y >= y_post && y < y_post + 0.01) ? 0.2 : 0.0;
    });
  };
  EXPECT_EQ(EdgeDistanceAhead(model, post_at(1.345), kPose, foot), 0.30);
  EXPECT_NEAR(EdgeDistanceAhead(model, post_at(1.325), kPose, foot), 0.075, 1e-9);
}

// The feet at the corners of a 0.4 m x 0.3 m rectangle around the origin.
std::array<Eigen::Vector2d, 4> RectangleFeet() {
  std::array<Eigen::Vector2d, 4> f;
  f[LegIndex(Leg::kLF)] = {0.2, 0.15};
  f[LegIndex(Leg::kRF)] = {0.2, -0.15};
  f[LegIndex(Leg::kLB)] = {-0.2, 0.15};
  f[LegIndex(Leg::kRB)] = {-0.2, -0.15};
  return f;
}

TEST(NextSupportTriangle, AreaAndMarginOfAKnownRectangle) {
  const std::array<Eigen::Vector2d, 4> feet = RectangleFeet();
  const Eigen::Vector2d lf = feet[LegIndex(Leg::kLF)], rb = feet[LegIndex(Leg::kRB)];
  // LF's next leg in the crawl RB, RF, LB, LF is RB: the triangle LF, RF, LB (half of 0.12 m^2).
  // Its hypotenuse RF-LB has the unit normal (0.6, 0.8).
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, feet, {0.0, 0.0}).area_m2, 0.06, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, feet, {0.0, 0.0}).com_margin_m, 0.0, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, feet, {0.05, 0.05}).com_margin_m, 0.07, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, feet, {-0.05, -0.05}).com_margin_m, -0.07, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, feet, {1.0, 0.0}).com_margin_m, -0.8, 1e-12);
  // RB's next leg is RF: the triangle RB, LF, LB; (-0.1, 0.05) is 0.1 m from all three edges.
  const SupportTriangleFeature rb_t = NextSupportTriangle(Leg::kRB, rb, feet, {-0.1, 0.05});
  EXPECT_NEAR(rb_t.area_m2, 0.06, 1e-12);
  EXPECT_NEAR(rb_t.com_margin_m, 0.10, 1e-12);
  // A candidate moved 0.1 m forward: the triangle RB', LF, LB has the base LF-LB (0.4 m) and
  // the height 0.3 m: still 0.06 m^2 (the candidate moves parallel to the base).
  EXPECT_NEAR(NextSupportTriangle(Leg::kRB, rb + Eigen::Vector2d(0.1, 0.0), feet, {0, 0}).area_m2, 0.06,
              1e-12);
  // Another gait order: RB, LB, RF, LF makes LF's next leg RB again but RB's next LB: RB, LF, RF.
  LegFeatureOptions o;
  o.gait_sequence = {Leg::kRB, Leg::kLB, Leg::kRF, Leg::kLF};
  EXPECT_NEAR(NextSupportTriangle(Leg::kRB, rb, feet, {0.1, -0.05}, o).com_margin_m, 0.1, 1e-12);
  // Collinear feet: no area, the centre on the line has margin 0, beside it a negative one.
  std::array<Eigen::Vector2d, 4> line = feet;
  line[LegIndex(Leg::kRF)] = {0.0, 0.15};
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, line, {0.0, 0.15}).area_m2, 0.0, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, line, {0.0, 0.15}).com_margin_m, 0.0, 1e-12);
  EXPECT_NEAR(NextSupportTriangle(Leg::kLF, lf, line, {0.0, 0.05}).com_margin_m, -0.1, 1e-12);
}

// The batch equals the single functions, cell by cell, on a riser map, for both robots.
TEST(ComputeLegFeatures, EqualsTheSingleFunctions) {
  int compared = 0;
  for (const RobotModel& model : Robots()) {
    const Eigen::Vector3d centre = LbFoot(model);
    const double x_wall = centre.x() + 0.045;
    const ElevationMap map =
        MapOfFunction([&](double x, double) { return x >= x_wall ? 0.1 : 0.0; });
    std::vector<Eigen::Vector3d> candidates;
    for (int di = -4; di <= 4; di += 2) {
      for (int dj = -4; dj <= 4; dj += 2) {
        const Eigen::Vector3d p = centre + Eigen::Vector3d(0.01 * di, 0.01 * dj, 0.0);
        candidates.emplace_back(p.x(), p.y(), *map.ElevationAt(p.head<2>()));
      }
    }
    candidates.push_back(centre + Eigen::Vector3d(-0.6, 0.0, 0.0));  // out of reach
    const std::array<Eigen::Vector2d, 4> feet = DefaultFootholds(model, kPose);
    const std::vector<LegFeatures> all =
        ComputeLegFeatures(model, map, Leg::kLB, kPose, model.body_height, feet, candidates);
    ASSERT_EQ(all.size(), candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Eigen::Vector3d& p = candidates[k];
      const double z = model.body_height;
      EXPECT_EQ(all[k].stance_clearance_m, StanceClearance(model, map, Leg::kLB, kPose, z, p));
      EXPECT_EQ(all[k].reach_margin_deg, ReachMargin(model, Leg::kLB, kPose, z, p));
      EXPECT_EQ(all[k].reachable, k + 1 < candidates.size());
      EXPECT_EQ(all[k].edge_distance_ahead_m, EdgeDistanceAhead(model, map, kPose, p));
      const SupportTriangleFeature t =
          NextSupportTriangle(Leg::kLB, p.head<2>(), feet, kPose.p_W_center);
      EXPECT_EQ(all[k].support.area_m2, t.area_m2);
      EXPECT_EQ(all[k].support.com_margin_m, t.com_margin_m);
      ++compared;
    }
    // The riser is seen from the centre candidate: its face is 0.045 m ahead of the foot point.
    EXPECT_LT(all[12].stance_clearance_m, 0.20);
    EXPECT_NEAR(all[12].edge_distance_ahead_m, 0.045, 1e-9);
  }
  EXPECT_EQ(compared, 52);
}

TEST(LegFeatureOptions, BadOptionsNameTheOptionAndValue) {
  const auto message = [](const LegFeatureOptions& o) -> std::string {
    try {
      o.Validate();
    } catch (const UsageError& e) {
      return e.what();
    }
    return "no error";
  };
  LegFeatureOptions o;
  EXPECT_EQ(message(o), "no error");
  o.max_clearance_m = 0.0;
  EXPECT_EQ(message(o), "leg feature option max_clearance_m must be in (0, 1] m, got 0");
  o = {};
  o.edge_range_m = 2.0;
  EXPECT_EQ(message(o), "leg feature option edge_range_m must be in (0, 1] m, got 2");
  o = {};
  o.stance_samples = 21;
  EXPECT_EQ(message(o), "leg feature option stance_samples must be in [1, 20], got 21");
  o = {};
  o.stance_travel_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(o), "leg feature option stance_travel_m must be a number >= 0, got nan");
  o = {};
  o.obstacle_above_foot_m = -0.01;
  EXPECT_EQ(message(o),
            "leg feature option obstacle_above_foot_m must be a number >= 0, got -0.01");
  o = {};
  o.unreachable_margin_deg = 0.0;
  EXPECT_EQ(message(o),
            "leg feature option unreachable_margin_deg must be a negative number, got 0");
  o = {};
  o.gait_sequence = {Leg::kRB, Leg::kRB, Leg::kLB, Leg::kLF};
  EXPECT_EQ(message(o), "leg feature option gait_sequence must name each of LF, RF, LB, RB once");
  // Every entry point validates.
  const RobotModel model;
  const ElevationMap map = MapOfFunction([](double, double) { return 0.0; });
  EXPECT_THROW(ComputeLegFeatures(model, map, Leg::kLB, kPose, 0.62, RectangleFeet(), {}, o),
               UsageError);
  EXPECT_THROW(NextSupportTriangle(Leg::kLB, {0, 0}, RectangleFeet(), {0, 0}, o), UsageError);
}

}  // namespace
}  // namespace foothold
