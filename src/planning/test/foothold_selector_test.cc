#include "foothold/planning/foothold_selector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/perception/feature_map.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

// A 3 m x 3 m map at 1 cm from a terrain sampled on a 4-points-per-cell lattice.
ElevationMap MapOf(const Terrain& terrain, double noise = 0.0) {
  SampleOptions sample;
  sample.density_per_m2 = 40000.0;
  sample.jitter = noise > 0.0;
  sample.noise_sigma_m = noise;
  sample.seed = 3;
  MapOptions options;
  options.resolution_m = 0.01;
  options.origin = Eigen::Vector2d(terrain.extent()[0], terrain.extent()[2]);
  return BuildElevationMap(SampleTerrain(terrain, sample), options).map;
}

// Weights that only prefer closeness to the default foothold (f1p, docs/FEATURES.md, "Position
// features").
CostWeights DistanceOnly() {
  CostWeights w;
  for (Leg leg : kAllLegs) w.ForLeg(leg)[kDistance] = 1.0;
  return w;
}

// Weights that avoid slopes and prefer the default foothold: 1 degree of slope costs as much as
// 1 cm of distance.
CostWeights SlopeAndDistance() {
  CostWeights w;
  for (Leg leg : kAllLegs) {
    w.ForLeg(leg)[kSlope2cm] = 1.0;
    w.ForLeg(leg)[kSlope5cm] = 1.0;
    w.ForLeg(leg)[kDistance] = 100.0;
  }
  return w;
}

TEST(CandidateRegion, RectangleHasTheDesignedSize) {
  GridGeometry grid;
  grid.resolution_m = 0.01;
  grid.cols = grid.rows = 300;
  SelectionOptions options;
  // docs/SELECTION.md: 0.15 ahead + 0.05 behind by 0.10 to each side -> 21 x 21 cell centres when
  // the default foothold is a cell centre.
  const auto cells = CandidateRegionCells(grid, {1.505, 1.505}, 0.0, options);
  EXPECT_EQ(cells.size(), 21u * 21u);
  // Rotated by 90 degrees: the same count, extents swapped.
  const auto rotated = CandidateRegionCells(grid, {1.505, 1.505}, DegToRad(90.0), options);
  EXPECT_EQ(rotated.size(), 21u * 21u);
  int max_j = 0;
  for (auto c : rotated) max_j = std::max(max_j, c.j);
  EXPECT_EQ(max_j, 150 + 15);
}

// A rectangle that holds no cell centre (a zero-size region, or a map coarser than the region)
// is a leg with no foothold and a reason, not a crash (it read region.front() of no cells).
TEST(Select, ARegionWithoutCellCentresChoosesNothingAndSaysWhy) {
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  const RobotModel model = RobotModel::Paper();
  SelectionOptions empty;
  empty.ahead_m = empty.behind_m = empty.side_m = 0.0;
  // A default foothold off the cell centres: the degenerate rectangle is one point between them.
  for (const double heading_deg : {0.0, 30.0}) {
    const BodyPose2 pose{{1.503, 1.497}, DegToRad(heading_deg)};
    const SelectionResult result = SelectFootholds(model, map, DistanceOnly(), pose, empty);
    for (Leg leg : kAllLegs) {
      const LegSelection& s = result.ForLeg(leg);
      if (!s.cells.empty()) continue;  // the point may fall on a centre for some leg
      EXPECT_FALSE(s.chosen.has_value());
      EXPECT_EQ(s.candidates, 0);
      EXPECT_NE(s.NoChoiceReason().find("holds no cell centre"), std::string::npos)
          << s.NoChoiceReason();
    }
  }
  // A 0.5 m map: the default 0.2 m x 0.2 m rectangle holds no centre of its cells.
  MapOptions coarse;
  coarse.resolution_m = 0.5;
  coarse.origin = Eigen::Vector2d(0.0, 0.0);
  SampleOptions sample;
  sample.density_per_m2 = 400.0;
  const ElevationMap big = BuildElevationMap(SampleTerrain(*flat, sample), coarse).map;
  const SelectionResult result = SelectFootholds(model, big, DistanceOnly(), {{1.1, 1.1}, 0.0});
  int legs_without_cells = 0;
  for (Leg leg : kAllLegs) {
    const LegSelection& s = result.ForLeg(leg);
    if (s.cells.empty()) {
      ++legs_without_cells;
      EXPECT_FALSE(s.chosen.has_value());
    }
  }
  EXPECT_GT(legs_without_cells, 0);
}

TEST(Select, FlatGroundChoosesTheDefaultFoothold) {
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  const RobotModel model = RobotModel::Paper();
  for (double heading_deg : {0.0, 30.0, 90.0, 200.0}) {
    const BodyPose2 pose{{1.5, 1.5}, DegToRad(heading_deg)};
    const SelectionResult result = SelectFootholds(model, map, DistanceOnly(), pose);
    EXPECT_NEAR(result.body_z_W, 0.62, 1e-9);
    for (Leg leg : kAllLegs) {
      const LegSelection& s = result.ForLeg(leg);
      ASSERT_TRUE(s.chosen.has_value()) << s.NoChoiceReason();
      EXPECT_EQ(s.excluded.total(), 0) << LegName(leg);
      // The chosen cell is the one whose centre is nearest the default foothold (within half a
      // cell diagonal; when the default lies on a cell corner several cells tie).
      double nearest = 1e9;
      for (const RegionCell& c : s.cells)
        nearest = std::min(nearest, (c.p_W - s.p_W_default).norm());
      EXPECT_NEAR((*s.p_W_chosen() - s.p_W_default).norm(), nearest, 1e-12)
          << LegName(leg) << " at " << heading_deg;
      EXPECT_LE(nearest, 0.005 * std::sqrt(2.0) + 1e-12);
      ASSERT_TRUE(s.chosen_joints.has_value());
    }
  }
}

TEST(Select, PaperWeightsOnFlatGroundStayNearTheDefaultForLF) {
  // Table 4's LF row weighs distance (1.68e-5) above the linear position terms (|(1.67e-6,
  // 1.70e-6)| = 2.4e-6), so the minimum of the cost on flat ground is the default foothold.
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  const BodyPose2 pose{{1.5, 1.5}, 0.0};
  const SelectionResult result = SelectFootholds(RobotModel::Paper(), map, PaperWeights(), pose);
  const LegSelection& lf = result.ForLeg(Leg::kLF);
  ASSERT_TRUE(lf.chosen);
  EXPECT_LE((*lf.p_W_chosen() - lf.p_W_default).norm(), 0.01 * std::sqrt(2.0));
}

TEST(Select, StepEdgeUnderTheDefaultFootholdIsAvoided) {
  const RobotModel model = RobotModel::Paper();
  const BodyPose2 pose{{1.2, 1.5}, 0.0};
  const Eigen::Vector2d lf_default = DefaultFoothold(model, pose, Leg::kLF);
  // The step's near edge (x = centre - 0.15) right under the LF default foothold.
  StepSpec spec;
  spec.center_W = {lf_default.x() + 0.15, 1.5};
  spec.extent = {0.0, 3.0, 0.0, 3.0};
  const auto step = MakeStepTerrain(spec);
  const ElevationMap map = MapOf(*step, 0.001);
  const SelectionResult result = SelectFootholds(model, map, SlopeAndDistance(), pose);
  for (Leg leg : {Leg::kLF, Leg::kRF}) {
    const LegSelection& s = result.ForLeg(leg);
    ASSERT_TRUE(s.chosen) << s.NoChoiceReason();
    EXPECT_GT(s.excluded.curvature, 0) << "the edge must be excluded by curvature";
    const double x = s.p_W_chosen()->x();
    const double edge_near = spec.center_W.x() - 0.15;
    const double edge_far = spec.center_W.x() + 0.15;
    // The foot sphere (RobotModel::foot_radius_m) stays clear of both edges.
    const double clearance = std::min(std::abs(x - edge_near), std::abs(x - edge_far));
    EXPECT_GE(clearance, model.foot_radius_m) << LegName(leg) << " chose x = " << x;
  }
}

TEST(Select, LineModeOnlyChoosesOnTheLine) {
  const auto rough = MakeRoughTerrain(5, 0.05);
  const ElevationMap map = MapOf(*rough, 0.0);
  SelectionOptions options;
  options.mode = SelectionMode::kLine;
  for (double heading_deg : {0.0, 37.0}) {
    const BodyPose2 pose{{1.5, 1.5}, DegToRad(heading_deg)};
    const SelectionResult result =
        SelectFootholds(RobotModel::Paper(), map, SlopeAndDistance(), pose, options);
    for (Leg leg : kAllLegs) {
      const LegSelection& s = result.ForLeg(leg);
      ASSERT_TRUE(s.chosen) << s.NoChoiceReason();
      const Eigen::Vector2d v = *s.p_W_chosen() - s.p_W_default;
      // The chosen cell is crossed by the line: its centre is within half a cell diagonal.
      EXPECT_LE(std::abs(v.dot(pose.left())), 0.005 * std::sqrt(2.0) + 1e-12);
      EXPECT_LE(s.cells.size(), 30u);
    }
  }
}

TEST(Select, PrecomputedFeatureMapGivesTheSameSelectionAsOnDemand) {
  // The on-demand path (RegionFeatureEvaluator) and a whole-map ComputeFeatureMapFast must agree
  // cell by cell: the same verdicts everywhere, costs to rounding, and the same chosen cell
  // unless two candidates' averaged costs tie to rounding.
  StepSpec spec;
  spec.center_W = {1.95, 1.5};
  spec.yaw_rad = DegToRad(12.0);
  spec.extent = {0.0, 3.0, 0.0, 3.0};
  const auto step = MakeStepTerrain(spec);
  const ElevationMap map = MapOf(*step, 0.002);
  const FeatureMap features = ComputeFeatureMapFast(map);
  const RobotModel model = RobotModel::Paper();
  int compared = 0;
  for (SelectionMode mode : {SelectionMode::kRect, SelectionMode::kLine}) {
    SelectionOptions options;
    options.mode = mode;
    for (double x : {1.2, 1.35, 1.5}) {
      for (double heading_deg : {0.0, 20.0}) {
        const BodyPose2 pose{{x, 1.5}, DegToRad(heading_deg)};
        const SelectionResult a = SelectFootholds(model, map, PaperWeights(), pose, options);
        const SelectionResult b =
            SelectFootholds(model, map, PaperWeights(), pose, options, &features);
        for (Leg leg : kAllLegs) {
          const LegSelection& sa = a.ForLeg(leg);
          const LegSelection& sb = b.ForLeg(leg);
          ASSERT_EQ(sa.cells.size(), sb.cells.size());
          EXPECT_EQ(sa.candidates, sb.candidates);
          EXPECT_EQ(sa.excluded.curvature, sb.excluded.curvature);
          EXPECT_EQ(sa.excluded.invalid, sb.excluded.invalid);
          EXPECT_EQ(sa.excluded.unreachable, sb.excluded.unreachable);
          for (std::size_t n = 0; n < sa.cells.size(); ++n) {
            ASSERT_EQ(sa.cells[n].verdict, sb.cells[n].verdict) << LegName(leg) << " cell " << n;
            if (sa.cells[n].verdict != CellVerdict::kCandidate) continue;
            EXPECT_NEAR(sa.cells[n].cost, sb.cells[n].cost,
                        1e-9 * (1.0 + std::abs(sb.cells[n].cost)));
            EXPECT_NEAR(sa.cells[n].averaged, sb.cells[n].averaged, 1e-9);
            ++compared;
          }
          ASSERT_EQ(sa.chosen.has_value(), sb.chosen.has_value());
          if (sa.chosen && *sa.chosen != *sb.chosen) {
            EXPECT_NEAR(sb.cells[*sa.chosen].averaged, sb.cells[*sb.chosen].averaged, 1e-9)
                << LegName(leg) << ": different choices must be a tie";
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 5000);
}

TEST(Select, NothingLeftSaysWhy) {
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  SelectionOptions options;
  options.body_z_W = 2.0;  // far above the reach c + d + e = 0.751 m
  const SelectionResult result =
      SelectFootholds(RobotModel::Paper(), map, DistanceOnly(), {{1.5, 1.5}, 0.0}, options);
  for (const LegSelection& s : result.legs) {
    EXPECT_FALSE(s.chosen);
    EXPECT_EQ(s.excluded.unreachable, static_cast<int>(s.cells.size()));
    EXPECT_NE(s.NoChoiceReason().find("unreachable"), std::string::npos);
  }
}

TEST(Select, RobotOffTheMapIsAnError) {
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  EXPECT_THROW(SelectFootholds(RobotModel::Paper(), map, DistanceOnly(), {{10.0, 10.0}, 0.0}),
               InputError);
  SelectionOptions bad;
  bad.curvature_limit = -1.0;
  EXPECT_THROW(SelectFootholds(RobotModel::Paper(), map, DistanceOnly(), {{1.5, 1.5}, 0.0}, bad),
               InputError);
}

// The message of the InputError `f` throws ("" when none).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SelectionOptions, ValuesBeyondTheirLimitsNameTheField) {
  struct Case {
    void (*edit)(SelectionOptions&);
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](SelectionOptions& o) { o.side_m = 1e6; },
       "selection option side_m = 1e+06 must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.ahead_m = 1.5; },
       "selection option ahead_m = 1.5 must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.behind_m = -0.1; },
       "selection option behind_m = -0.1 must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.behind_m = NAN; },
       "selection option behind_m = nan must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.average_radius_m = 1e6; },
       "selection option average_radius_m = 1e+06 must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.features.radii_m[1] = 2.0; },
       "selection option features.radii_m = 2 must be a number of metres in [0, 1]"},
      {[](SelectionOptions& o) { o.curvature_limit = 0.0; },
       "selection option curvature_limit = 0 must be a positive number"},
      {[](SelectionOptions& o) { o.body_z_W = INFINITY; },
       "selection option body_z_W = inf must be a finite height in metres"},
  };
  for (const Case& c : cases) {
    SelectionOptions o;
    c.edit(o);
    EXPECT_EQ(ErrorOf([&] { o.Validate(); }), c.message);
  }
  SelectionOptions largest;
  largest.ahead_m = largest.behind_m = largest.side_m = kMaxRegionExtentM;
  largest.average_radius_m = kMaxSelectionRadiusM;
  EXPECT_NO_THROW(largest.Validate());
}

TEST(Select, NonFinitePoseIsNamedNotOffTheMap) {
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  const std::string message = ErrorOf([&] {
    SelectFootholds(RobotModel::Paper(), map, DistanceOnly(), {{1.5, 1.5}, NAN});
  });
  EXPECT_EQ(message, "selection pose: centre (1.5, 1.5) m and heading nan rad must be finite");
}

TEST(Select, RegionTooLargeForTheMapResolutionIsAnError) {
  // A 1 mm map: the largest options give 2003 x 2003 region cells; circles of 1 m are 2001^2.
  GridGeometry fine;
  fine.resolution_m = 0.001;
  fine.cols = fine.rows = 100;
  SelectionOptions o;
  o.ahead_m = o.behind_m = o.side_m = 1.0;
  EXPECT_EQ(ErrorOf([&] {
              CandidateRegionCells(fine, {0.05, 0.05}, 0.0, o);
            }),
            "the candidate region (ahead 1 m, behind 1 m, side 1 m) on a map of resolution 0.001 m "
            "would have 4.012e+06 cells, more than the limit of 1e+06; use smaller selection "
            "options or a coarser map");
  SelectionOptions wide_circle;
  wide_circle.average_radius_m = 1.0;
  EXPECT_NE(ErrorOf([&] {
              RequireRegionWithinLimits(fine, 0.0, wide_circle);
            }).find("would need circles of radius 1 m over 4.004e+06 cells"),
            std::string::npos);
  // At 1 cm the largest region with the largest circle is too much work, the defaults are not.
  GridGeometry cm = fine;
  cm.resolution_m = 0.01;
  o.average_radius_m = 1.0;
  EXPECT_NE(ErrorOf([&] { RequireRegionWithinLimits(cm, 0.3, o); }).find("cell sums"),
            std::string::npos);
  EXPECT_NO_THROW(RequireRegionWithinLimits(cm, 0.3, SelectionOptions{}));
  // The line mode: samples at a quarter cell.
  SelectionOptions line;
  line.mode = SelectionMode::kLine;
  line.ahead_m = line.behind_m = 1.0;
  GridGeometry micro = fine;
  micro.resolution_m = 1e-6;
  EXPECT_NE(ErrorOf([&] {
              CandidateRegionCells(micro, {0.0, 0.0}, 0.0, line);
            }).find("would have 8e+06 cells"),
            std::string::npos);
}

TEST(Select, HugeRobotOnAFineMapFinishes) {
  // A valid 5 m robot over a 1 cm map: the trunk sampling stays bounded (it used to scan 2a x 2b
  // at the map's spacing, hanging for a = 1e6).
  const auto flat = MakeFlatTerrain(0.0);
  const ElevationMap map = MapOf(*flat);
  RobotModel big = RobotModel::Paper();
  big.a = 5.0;
  big.b = 5.0;
  big.Validate();
  const double z = BodyHeightOverMap(big, map, {{1.5, 1.5}, 0.3});
  EXPECT_NEAR(z, big.body_height_m, 1e-3);
}

}  // namespace
}  // namespace foothold
