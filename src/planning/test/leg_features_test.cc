// The leg and stance features on hand-made maps whose answer follows from the geometry.
#include "foothold/planning/leg_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "foothold/base/error.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/leg_shapes.h"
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

// StanceClearance written out for a riser across the whole floor (cells with x >= x_wall at
// `height`, the floor at 0): the leg height under a point is the riser's when the first riser
// cell's centre lies within the capsule radius R of the point's cell centre (the disk of the
// LegHeightGrid; its widest row is the point's own), and the clearance is the smallest
// p.z - r - H over the points every 1 cm of the thigh and shank, the shank's last 10 cm left out.
double ClearanceToRiserByHand(const RobotModel& model, Leg leg, const Eigen::Vector3d& foot,
                              double x_wall, double height, const LegFeatureOptions& o) {
  const double r_grid = LegClearanceRadius(model);
  double best = std::numeric_limits<double>::infinity();
  std::optional<JointAngles> reference;
  const Eigen::Vector3d sphere = foot + Eigen::Vector3d(0.0, 0.0, model.foot_radius_m);
  for (const CheckPose& cp : StanceCheckPoses(kPose, model.body_height_m, o.stance_travel_m, 3)) {
    const IkResult ik = LegIkWorld(model, leg, cp.pose, cp.body_z_W, foot, reference);
    EXPECT_TRUE(ik.ok()) << ik.failure;
    reference = ik.joints;
    for (const LegCapsule& c : LegCapsulesInWorld(model, leg, cp.pose, cp.body_z_W, *ik.joints)) {
      if (c.body < 2) continue;
      const int n = static_cast<int>(std::ceil((c.b_B - c.a_B).norm() / 0.01));
      for (int s = 0; s <= n; ++s) {
        const Eigen::Vector3d p = c.a_B + (c.b_B - c.a_B) * (static_cast<double>(s) / n);
        if (c.body == 3 && (p - sphere).norm() < 0.10) continue;
        const double cx = std::floor(p.x() * 100.0) / 100.0 + 0.005;
        const double riser_cx = x_wall + 0.005;
        const double h = cx >= riser_cx - r_grid - 1e-9 ? height : 0.0;
        if (h > foot.z() + 0.02) best = std::min(best, p.z() - c.radius_m - h);
      }
    }
  }
  return std::clamp(best, -o.max_clearance_m, o.max_clearance_m);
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
      EXPECT_EQ(StanceClearance(model, map, leg, kPose, model.body_height_m, foot), 0.02)
          << LegName(leg);  // the leg check's clearance margin
      LegFeatureOptions o;
      o.max_clearance_m = 0.05;
      EXPECT_EQ(StanceClearance(model, map, leg, kPose, model.body_height_m, foot, o), 0.05);
    }
  }
}

// A riser across the floor at known distances ahead of LB (whose knee points forward) and of
// known heights: the clearance equals the definition written out, for both robots, from far
// (the cap) through near to cutting through the shank (the floor).
TEST(StanceClearance, RiserAheadEqualsTheDefinition) {
  int cases = 0, between = 0;
  for (const RobotModel& model : Robots()) {
    const Eigen::Vector3d foot = LbFoot(model);
    for (const double ahead : {0.015, 0.045, 0.065, 0.085, 0.145, 0.305}) {
      for (const double height : {0.03, 0.06, 0.10, 0.25}) {
        const double x_wall = foot.x() + ahead;  // a cell boundary
        const ElevationMap map =
            MapOfFunction([&](double x, double) { return x >= x_wall ? height : 0.0; });
        const LegFeatureOptions o;
        const double expected = ClearanceToRiserByHand(model, Leg::kLB, foot, x_wall, height, o);
        EXPECT_NEAR(StanceClearance(model, map, Leg::kLB, kPose, model.body_height_m, foot),
                    expected, 1e-12)
            << model.kinematics->Source() << " ahead " << ahead << " height " << height;
        ++cases;
        between += std::abs(expected) < o.max_clearance_m ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(cases, 48);
  EXPECT_GE(between, 4);  // some risers are neither clear nor deep in the leg
}

// The leg height grid of rough terrain with unmeasured patches equals the highest measured cell
// within the radius by brute force, over the whole map and over a window.
TEST(LegHeightGrid, EqualsBruteForceOnRoughTerrainWithHoles) {
  const auto terrain = MakeRoughTerrain(7, 0.08, {0.0, 0.6, 0.0, 0.5});
  SampleOptions sample;
  sample.jitter = false;
  PointCloud cloud = SampleTerrain(*terrain, sample);
  // Unmeasured patches of 7 x 5 cells inside the extent (its border stays measured).
  std::erase_if(cloud.points, [](const Eigen::Vector3d& p) {
    const int i = static_cast<int>(std::floor(p.x() * 100.0));
    const int j = static_cast<int>(std::floor(p.y() * 100.0));
    return i > 2 && j > 2 && i < 57 && j < 47 && (i / 7 + j / 5) % 4 == 0;
  });
  MapOptions map_options;
  map_options.origin = Eigen::Vector2d(0.0, 0.0);
  const ElevationMap map = BuildElevationMap(cloud, map_options, "holes").map;
  const GridGeometry& g = map.geometry();
  for (const double radius : {0.0, 0.025, 0.045}) {
    const LegHeightGrid whole(map, radius);
    const LegHeightGrid window(map, radius, {0.1, 0.12}, {0.33, 0.4});
    int checked = 0, unknown = 0;
    for (int j = 0; j < g.rows; ++j) {
      for (int i = 0; i < g.cols; ++i) {
        double best = -std::numeric_limits<double>::infinity();
        const Eigen::Vector2d c = g.CellCenter(CellIndex{i, j});
        for (int v = 0; v < g.rows; ++v) {
          for (int u = 0; u < g.cols; ++u) {
            if ((g.CellCenter(CellIndex{u, v}) - c).norm() > radius + 1e-9) continue;
            if (const auto h = map.elevation(CellIndex{u, v})) best = std::max(best, *h);
          }
        }
        const double want = std::isfinite(best) ? best : std::nan("");
        const double got = whole.at(c);
        EXPECT_TRUE(got == want || (std::isnan(got) && std::isnan(want))) << i << "," << j;
        const bool inside = i >= 10 && i <= 33 && j >= 12 && j <= 40;  // the window's cells
        if (inside) {
          const double w = window.at(c);
          EXPECT_TRUE(w == want || (std::isnan(w) && std::isnan(want))) << i << "," << j;
        }
        ++checked;
        unknown += std::isnan(want) ? 1 : 0;
      }
    }
    EXPECT_EQ(checked, g.cols * g.rows);
    if (radius == 0.0) {
      EXPECT_GT(unknown, 0);
    }
  }
  EXPECT_TRUE(std::isnan(LegHeightGrid(map, 0.045, {0.1, 0.1}, {0.2, 0.2}).at({0.5, 0.45})));
}

TEST(StanceClearance, RiserNearTheKneeGivesANegativeClearance) {
  // The paper's LB: a 25 cm riser 1 cm ahead of the foot cuts through the shank.
  const RobotModel model;
  const Eigen::Vector3d foot = LbFoot(model);
  const double x_wall = foot.x() + 0.01;
  const ElevationMap map =
      MapOfFunction([&](double x, double) { return x >= x_wall ? 0.25 : 0.0; });
  const double c = StanceClearance(model, map, Leg::kLB, kPose, model.body_height_m, foot);
  EXPECT_LT(c, 0.0);
  EXPECT_GE(c, -0.02);
  // A riser of 1 cm is no obstacle.
  const ElevationMap low =
      MapOfFunction([&](double x, double) { return x >= x_wall ? 0.01 : 0.0; });
  EXPECT_EQ(StanceClearance(model, low, Leg::kLB, kPose, model.body_height_m, foot), 0.02)
      << "1 cm is below the 2 cm obstacle margin";
}

TEST(StanceClearance, UnreachableIsMinusTheCap) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction([](double, double) { return 0.0; });
  const Eigen::Vector3d far = LbFoot(model) + Eigen::Vector3d(-0.6, 0.0, 0.0);
  EXPECT_EQ(StanceClearance(model, map, Leg::kLB, kPose, model.body_height_m, far), -0.02);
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
      EXPECT_NEAR(ReachMargin(model, leg, kPose, model.body_height_m, foot, single), by_hand, 1e-6)
          << model.kinematics->Source() << " " << LegName(leg);
      // Over the stance the margin can only shrink.
      const double stance = ReachMargin(model, leg, kPose, model.body_height_m, foot);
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
  EXPECT_EQ(ReachMargin(model, Leg::kLB, kPose, model.body_height_m, far), -30.0);
  LegFeatureOptions o;
  o.unreachable_margin_deg = -5.0;
  EXPECT_EQ(ReachMargin(model, Leg::kLB, kPose, model.body_height_m, far, o), -5.0);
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
  EXPECT_NEAR(NextSupportTriangle(Leg::kRB, rb + Eigen::Vector2d(0.1, 0.0), feet, {0, 0}).area_m2,
              0.06, 1e-12);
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
        ComputeLegFeatures(model, map, Leg::kLB, kPose, model.body_height_m, feet, candidates);
    ASSERT_EQ(all.size(), candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Eigen::Vector3d& p = candidates[k];
      const double z = model.body_height_m;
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

namespace foothold {
namespace {

// The candidates of LB's rect region at kPose on `map`, as the selection passes them.
std::vector<RegionLegCandidate> RegionCandidates(const RobotModel& model, const ElevationMap& map,
                                                 const BodyPose2& pose = kPose,
                                                 Leg leg = Leg::kLB) {
  std::vector<RegionLegCandidate> out;
  const GridGeometry& g = map.geometry();
  const Eigen::Vector2d d = DefaultFoothold(model, pose, leg);
  for (int dj = -10; dj <= 10; ++dj) {
    for (int di = -5; di <= 15; ++di) {
      const auto c = g.CellAt(d + 0.01 * Eigen::Vector2d(di, dj));
      if (!c || !map.elevation(*c)) continue;
      const Eigen::Vector2d p = g.CellCenter(*c);
      out.push_back({*c, Eigen::Vector3d(p.x(), p.y(), *map.elevation(*c))});
    }
  }
  return out;
}

TEST(ComputeRegionLegFeatures, StrideOneEqualsComputeLegFeatures) {
  for (const RobotModel& model : Robots()) {
    const double x_wall = LbFoot(model).x() + 0.045;
    const ElevationMap map =
        MapOfFunction([&](double x, double) { return x >= x_wall ? 0.1 : 0.0; });
    const std::vector<RegionLegCandidate> cands = RegionCandidates(model, map);
    std::vector<Eigen::Vector3d> points;
    for (const RegionLegCandidate& c : cands) points.push_back(c.p_W_foot);
    const auto feet = DefaultFootholds(model, kPose);
    LegFeatureOptions o;
    o.lattice_stride = 1;
    const auto region =
        ComputeRegionLegFeatures(model, map, Leg::kLB, kPose, model.body_height_m, feet, cands, o);
    const auto exact =
        ComputeLegFeatures(model, map, Leg::kLB, kPose, model.body_height_m, feet, points, o);
    ASSERT_EQ(region.size(), cands.size());
    int edges = 0;
    for (std::size_t k = 0; k < cands.size(); ++k) {
      EXPECT_EQ(region[k].stance_clearance_m, exact[k].stance_clearance_m);
      EXPECT_EQ(region[k].reach_margin_deg, exact[k].reach_margin_deg);
      EXPECT_EQ(region[k].reachable, exact[k].reachable);
      EXPECT_NEAR(region[k].edge_distance_ahead_m, exact[k].edge_distance_ahead_m, 1e-12);
      EXPECT_EQ(region[k].support.area_m2, exact[k].support.area_m2);
      edges += region[k].edge_distance_ahead_m < o.edge_range_m ? 1 : 0;
    }
    EXPECT_GT(edges, 100);
  }
}

// The same on rough terrain (bumps of 15 cm) at headings along and across the grid's axes and
// oblique to them, for a back and a front leg: the region's corridor search (its box and its
// blocks of sixteen cells) finds the edges EdgeDistanceAhead finds, and every other feature is
// the same value.
TEST(ComputeRegionLegFeatures, StrideOneEqualsComputeLegFeaturesOnRoughTerrainAtAnyHeading) {
  const auto terrain = MakeRoughTerrain(2019, 0.15, {0.0, 3.0, 0.0, 2.0});
  const ElevationMap map = test::MapOf(*terrain);
  LegFeatureOptions o;
  o.lattice_stride = 1;
  for (const RobotModel& model : Robots()) {
    int edges = 0, none = 0;
    // Not 0 or 180 deg: there EdgeDistanceAhead's row search leaves out the corridor's outermost
    // rows (exactly a foot radius to the side, which the corridor's definition keeps and the
    // region finds); StrideOneEqualsComputeLegFeatures covers 0 deg with a riser across D.
    for (const double heading_deg : {10.0, 37.0, 90.0, 200.0, -135.0}) {
      const BodyPose2 pose{{1.5, 1.0}, DegToRad(heading_deg)};
      const auto feet = DefaultFootholds(model, pose);
      for (const Leg leg : {Leg::kLB, Leg::kRF}) {
        const std::vector<RegionLegCandidate> cands = RegionCandidates(model, map, pose, leg);
        std::vector<Eigen::Vector3d> points;
        for (const RegionLegCandidate& c : cands) points.push_back(c.p_W_foot);
        const auto region =
            ComputeRegionLegFeatures(model, map, leg, pose, model.body_height_m, feet, cands, o);
        const auto exact =
            ComputeLegFeatures(model, map, leg, pose, model.body_height_m, feet, points, o);
        ASSERT_EQ(region.size(), cands.size());
        for (std::size_t k = 0; k < cands.size(); ++k) {
          SCOPED_TRACE(testing::Message() << heading_deg << " deg, " << LegName(leg) << ", " << k);
          EXPECT_EQ(region[k].stance_clearance_m, exact[k].stance_clearance_m);
          EXPECT_EQ(region[k].reach_margin_deg, exact[k].reach_margin_deg);
          EXPECT_EQ(region[k].reachable, exact[k].reachable);
          EXPECT_NEAR(region[k].edge_distance_ahead_m, exact[k].edge_distance_ahead_m, 1e-12);
          EXPECT_EQ(region[k].support.area_m2, exact[k].support.area_m2);
          EXPECT_EQ(region[k].support.com_margin_m, exact[k].support.com_margin_m);
          (region[k].edge_distance_ahead_m < o.edge_range_m ? edges : none) += 1;
        }
      }
    }
    EXPECT_GT(edges, 300) << none;  // both cases, many times
    EXPECT_GT(none, 50) << edges;
  }
}

// The lattice: exact at lattice cells, next to the riser (the four lattice cells do not share the
// candidate's height) and everywhere within a measured bound of the exact values on rough
// terrain (bumps of 5 cm, the benchmark's terrain).
TEST(ComputeRegionLegFeatures, LatticeIsExactAtItsCellsAndCloseElsewhere) {
  const auto terrain = MakeRoughTerrain(2019, 0.05, {0.0, 3.0, 0.0, 2.0});
  const ElevationMap map = test::MapOf(*terrain);
  for (const RobotModel& model : Robots()) {
    const std::vector<RegionLegCandidate> cands = RegionCandidates(model, map);
    std::vector<Eigen::Vector3d> points;
    for (const RegionLegCandidate& c : cands) points.push_back(c.p_W_foot);
    const auto feet = DefaultFootholds(model, kPose);
    const auto exact =
        ComputeLegFeatures(model, map, Leg::kLB, kPose, model.body_height_m, feet, points);
    for (const int stride : {2, 3}) {
      LegFeatureOptions o;
      o.lattice_stride = stride;
      const auto region = ComputeRegionLegFeatures(model, map, Leg::kLB, kPose, model.body_height_m,
                                                   feet, cands, o);
      double clearance_err = 0.0, margin_err = 0.0;
      int on_lattice = 0;
      for (std::size_t k = 0; k < cands.size(); ++k) {
        const CellIndex c = cands[k].cell;
        if (c.i % stride == 0 && c.j % stride == 0) {
          EXPECT_EQ(region[k].stance_clearance_m, exact[k].stance_clearance_m);
          EXPECT_EQ(region[k].reach_margin_deg, exact[k].reach_margin_deg);
          ++on_lattice;
        }
        clearance_err = std::max(
            clearance_err, std::abs(region[k].stance_clearance_m - exact[k].stance_clearance_m));
        margin_err =
            std::max(margin_err, std::abs(region[k].reach_margin_deg - exact[k].reach_margin_deg));
        EXPECT_NEAR(region[k].edge_distance_ahead_m, exact[k].edge_distance_ahead_m, 1e-12);
      }
      EXPECT_GT(on_lattice, 0);
      std::printf("stride %d (%s): max clearance error %.4f m, max margin error %.3f deg\n", stride,
                  model.kinematics->Urdf() != nullptr ? "go1" : "paper", clearance_err, margin_err);
      // Measured: at most 0.6 / 1.0 deg (paper robot, stride 2 / 3), 1.1 / 2.8 deg (Go1), and no
      // clearance error (where the clearance changes, the corners disagree and the candidate is
      // solved exactly).
      EXPECT_LE(margin_err, 3.0);
      EXPECT_LE(clearance_err, o.lattice_max_clearance_spread_m);
    }
  }
}

}  // namespace
}  // namespace foothold

namespace foothold {
namespace {

// Extended weights that only see the distance to the default foothold and the stance clearance.
CostWeights DistanceAndClearance(double w_clearance) {
  CostWeights w = CostWeights::Zero(FeatureSet::Extended());
  for (WeightVector& v : w.legs) {
    v(kDistance) = 1.0;
    v(FeatureSet::Extended().IndexOf("stance_clearance")) = w_clearance;
  }
  return w;
}

// A riser 4.5 cm ahead of LB's default foothold cuts into its shank's sweep: with the distance
// alone the selection stays next to the default foothold, where the leg comes too close to the
// riser; a weight on the stance clearance moves the choice to where the leg is clear. The selection
// computes the leg features only for extended weights.
TEST(SelectWithLegFeatures, ClearanceWeightMovesTheBackFootAwayFromTheRiser) {
  const RobotModel model;
  const double x_wall = LbFoot(model).x() + 0.045;
  const ElevationMap map =
      MapOfFunction([&](double x, double) { return x >= x_wall ? 0.12 : 0.0; });
  SelectionOptions options;
  options.body_z_W = model.body_height_m;
  const LegSelection near = SelectLegFoothold(model, map, DistanceAndClearance(0.0), kPose,
                                              model.body_height_m, Leg::kLB, options);
  const LegSelection clear = SelectLegFoothold(model, map, DistanceAndClearance(-100.0), kPose,
                                               model.body_height_m, Leg::kLB, options);
  ASSERT_TRUE(near.chosen && clear.chosen);
  const RegionCell& a = near.cells[*near.chosen];
  const RegionCell& b = clear.cells[*clear.chosen];
  ASSERT_TRUE(a.leg && b.leg);
  EXPECT_LT(a.leg->stance_clearance_m, 0.02);           // the shank comes too close
  EXPECT_NEAR(b.leg->stance_clearance_m, 0.02, 1e-15);  // clear by the leg check's margin
  EXPECT_NE(a.cell.i, b.cell.i);  // a different cell along D (here onto the step's top)
  // Each candidate's leg features are those of ComputeRegionLegFeatures.
  EXPECT_NEAR(
      b.leg->stance_clearance_m,
      StanceClearance(model, map, Leg::kLB, kPose, model.body_height_m, CandidateFootPoint(map, b)),
      1e-15);
  // Paper weights compute no leg features.
  const LegSelection paper =
      SelectLegFoothold(model, map, PaperWeights(), kPose, model.body_height_m, Leg::kLB, options);
  ASSERT_TRUE(paper.chosen);
  EXPECT_FALSE(paper.cells[*paper.chosen].leg.has_value());
}

}  // namespace
}  // namespace foothold
