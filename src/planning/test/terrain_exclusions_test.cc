// The selection's physical exclusions (slope, height spread, filled cells), the reasons of the
// invalid cells, the body height over the default footholds and a tilted trunk
// (docs/SELECTION.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud_io.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/hole_filling.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/robot_model.h"
#include "foothold_testing/function_maps.h"

namespace foothold {
namespace {

using ::foothold::test::MapOfFunction;

const BodyPose2 kPose{{1.5, 1.0}, 0.0};
constexpr double kRiserX = 1.09;  // across LB's rectangle (default foothold x = 1.02)

double Riser(double x, double) {
  return x >= kRiserX ? 0.10 : 0.0;
}

CostWeights DistanceOnly() {
  CostWeights w;
  for (Leg leg : kAllLegs) w.ForLeg(leg)[kDistance] = 1.0;
  return w;
}

// Max minus min of the measured G within the foot radius (3 cm) of c, as docs/SELECTION.md
// defines the spread.
double Spread(const ElevationMap& map, CellIndex c) {
  const CellDisk disk(RobotModel{}.foot_radius_m, map.resolution_m());
  double lo = 1e9, hi = -1e9;
  for (const CellOffset& o : disk.offsets()) {
    const CellIndex q{c.i + o.di, c.j + o.dj};
    if (!map.geometry().Contains(q) || !map.valid(q)) continue;
    lo = std::min(lo, *map.elevation(q));
    hi = std::max(hi, *map.elevation(q));
  }
  return hi - lo;
}

// Every region cell counted once, by its verdict.
void ExpectCountsAddUp(const LegSelection& s) {
  int candidates = 0;
  for (const RegionCell& c : s.cells) candidates += c.verdict == CellVerdict::kCandidate;
  EXPECT_EQ(candidates, s.candidates);
  EXPECT_EQ(s.candidates + s.excluded.total(), static_cast<int>(s.cells.size()));
  EXPECT_EQ(s.excluded.why_invalid.total(), s.excluded.invalid);
  EXPECT_EQ(s.excluded.why_invalid.off_map, s.off_map);
}

TEST(TerrainExclusions, NoCandidateStraddlesTheRiserOrStandsOnItsFace) {
  const RobotModel model;
  const ElevationMap map = MapOfFunction(Riser);
  SelectionOptions options;
  options.body_z_W = 0.71;  // the trunk mostly over the riser's top
  const LegSelection s =
      SelectLegFoothold(model, map, DistanceOnly(), kPose, 0.71, Leg::kLB, options);
  ExpectCountsAddUp(s);
  EXPECT_GT(s.excluded.slope + s.excluded.height_spread, 0);
  for (const RegionCell& c : s.cells) {
    if (c.verdict != CellVerdict::kCandidate) continue;
    EXPECT_LE(Spread(map, c.cell), 0.03 + 1e-12) << c.p_W.transpose();
    EXPECT_LE((*c.xi)[kSlope2cm], 35.0);
    EXPECT_LE((*c.xi)[kSlope5cm], 35.0);
  }
  // With Section 4.1's exclusion alone some candidates straddle the riser.
  SelectionOptions paper = options;
  paper.max_slope_deg = 90.0;
  paper.max_height_spread_m = 1e3;
  const LegSelection p =
      SelectLegFoothold(model, map, DistanceOnly(), kPose, 0.71, Leg::kLB, paper);
  EXPECT_EQ(p.excluded.slope + p.excluded.height_spread, 0);
  int straddling = 0;
  for (const RegionCell& c : p.cells) {
    straddling += c.verdict == CellVerdict::kCandidate && Spread(map, c.cell) > 0.03;
  }
  EXPECT_GT(straddling, 0);
  // Each limit alone: the height spread catches the cells that see the riser's top within 2 cm.
  SelectionOptions spread_only = paper;
  spread_only.max_height_spread_m = 0.03;
  const LegSelection h =
      SelectLegFoothold(model, map, DistanceOnly(), kPose, 0.71, Leg::kLB, spread_only);
  EXPECT_GT(h.excluded.height_spread, 0);
  for (const RegionCell& c : h.cells) {
    if (c.verdict == CellVerdict::kHeightSpread) {
      EXPECT_GT(Spread(map, c.cell), 0.03);
    }
  }
}

TEST(TerrainExclusions, InvalidCellsSayWhy) {
  // A wide unmapped band through LB's rectangle (no height), and the map ends inside RB's.
  const RobotModel model;
  GridGeometry g;
  g.resolution_m = 0.01;
  g.cols = 300;
  g.rows = 200;
  g.origin = {0.0, 0.0};
  ElevationMap map(g, 0.0);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const Eigen::Vector2d c = g.CellCenter({i, j});
      if (c.x() > 0.95 && c.x() < 1.10) continue;  // 15 cm: wider than the 10 cm fill
      for (const double d : {-0.0025, 0.0025}) {
        for (const double e : {-0.0025, 0.0025}) {
          map.AddPoint({c.x() + d, c.y() + e, 0.0});
        }
      }
    }
  }
  FillHoles(map, kDefaultFillHolesM);
  const BodyPose2 pose{{1.5, 0.35}, 0.0};  // RB's rectangle reaches below y = 0
  const SelectionResult r = SelectFootholds(model, map, DistanceOnly(), pose);
  const LegSelection& lb = r.ForLeg(Leg::kLB);
  ExpectCountsAddUp(lb);
  EXPECT_GT(lb.excluded.why_invalid.no_height, 0);
  EXPECT_GT(lb.excluded.why_invalid.circle, 0);  // next to the band the f3 circle has no height
  for (const RegionCell& c : lb.cells) {
    if (c.verdict != CellVerdict::kInvalid) {
      EXPECT_EQ(c.invalid, InvalidReason::kNone);
      continue;
    }
    if (c.invalid == InvalidReason::kNoHeight) {
      EXPECT_FALSE(map.ground_elevation(c.cell));
    }
    if (c.invalid == InvalidReason::kCircle) {
      EXPECT_TRUE(map.valid(c.cell));
    }
  }
  const LegSelection& rb = r.ForLeg(Leg::kRB);
  ExpectCountsAddUp(rb);
  EXPECT_GT(rb.off_map, 0);
  // Counts sum over legs field by field.
  ExclusionCounts sum;
  int total = 0, no_height = 0;
  for (const LegSelection& s : r.legs) {
    sum += s.excluded;
    total += s.excluded.total();
    no_height += s.excluded.why_invalid.no_height;
  }
  EXPECT_EQ(sum.total(), total);
  EXPECT_EQ(sum.why_invalid.no_height, no_height);
  EXPECT_EQ(sum.why_invalid.total(), sum.invalid);
  EXPECT_EQ(InvalidReasonName(InvalidReason::kTooFewPoints), "too_few_points");
  EXPECT_EQ(CellVerdictName(CellVerdict::kHeightSpread), "height_spread");
}

TEST(TerrainExclusions, FilledCellsAreExcludedUnlessAllowed) {
  const RobotModel model;
  // A 4 cm hole 3 cm ahead of LF's default foothold on flat ground.
  const BodyPose2 pose{{1.5, 1.0}, 0.0};
  const Eigen::Vector2d p_d = DefaultFoothold(model, pose, Leg::kLF);
  GridGeometry g;
  g.resolution_m = 0.01;
  g.cols = 300;
  g.rows = 200;
  ElevationMap map(g, 0.0);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const Eigen::Vector2d c = g.CellCenter({i, j});
      if ((c - (p_d + Eigen::Vector2d(0.03, 0.0))).norm() < 0.02) continue;
      for (const double d : {-0.0025, 0.0025}) {
        for (const double e : {-0.0025, 0.0025}) map.AddPoint({c.x() + d, c.y() + e, 0.2});
      }
    }
  }
  FillHoles(map, kDefaultFillHolesM);
  ASSERT_GT(map.filled_cell_count(), 0u);
  const LegSelection s =
      SelectLegFoothold(model, map, DistanceOnly(), pose, 0.82, Leg::kLF, SelectionOptions{});
  ExpectCountsAddUp(s);
  EXPECT_EQ(s.excluded.filled, static_cast<int>(map.filled_cell_count()));
  SelectionOptions allow;
  allow.allow_filled = true;
  const LegSelection a = SelectLegFoothold(model, map, DistanceOnly(), pose, 0.82, Leg::kLF, allow);
  EXPECT_EQ(a.excluded.filled, 0);
  EXPECT_EQ(a.candidates, s.candidates + static_cast<int>(map.filled_cell_count()));
}

TEST(BodyHeight, IsTheGroundUnderTheDefaultFootholdsPlusTheBodyHeight) {
  const RobotModel model;
  // Front feet on a 10 cm block, back feet on the floor: (0.1 + 0.1 + 0 + 0) / 4 + 0.62.
  const ElevationMap map = MapOfFunction([](double x, double) { return x >= 1.5 ? 0.1 : 0.0; });
  EXPECT_NEAR(BodyHeightOverMap(model, map, kPose), 0.05 + model.body_height_m, 1e-12);
  const SelectionResult r = SelectFootholds(model, map, DistanceOnly(), kPose);
  EXPECT_NEAR(r.body_z_W, 0.67, 1e-12);
  SelectionOptions given;
  given.body_z_W = 0.75;
  EXPECT_EQ(SelectFootholds(model, map, DistanceOnly(), kPose, given).body_z_W, 0.75);
  // Off the map entirely: one sentence.
  EXPECT_THROW(BodyHeightOverMap(model, map, {{50.0, 50.0}, 0.0}), InputError);
}

TEST(TiltedTrunk, FramesAndReachabilityFollowPitchAndRoll) {
  const RobotModel model;
  BodyPose2 pose{{1.5, 1.0}, 0.4, -0.3, 0.2};
  const double z = 0.7;
  // BodyToWorld and WorldToBody invert each other; positive pitch lowers the nose.
  const Eigen::Vector3d p_B(0.3, -0.2, -0.5);
  EXPECT_NEAR((WorldToBody(pose, z, BodyToWorld(pose, z, p_B)) - p_B).norm(), 0.0, 1e-12);
  BodyPose2 nose_down{{0.0, 0.0}, 0.0, 0.2, 0.0};
  EXPECT_LT(HipPositionInWorld(model, Leg::kLF, nose_down, z).z(), z);
  EXPECT_GT(HipPositionInWorld(model, Leg::kLB, nose_down, z).z(), z);
  BodyPose2 right_down{{0.0, 0.0}, 0.0, 0.0, 0.2};
  EXPECT_LT(HipPositionInWorld(model, Leg::kRF, right_down, z).z(), z);
  // The selection's reachability equals LegIkWorld cell by cell at a tilted pose.
  const ElevationMap map = MapOfFunction([](double x, double) { return 0.3 * (x - 1.0); });
  const SelectionResult r = SelectFootholds(model, map, DistanceOnly(), pose);
  int reachable = 0, unreachable = 0;
  for (const LegSelection& s : r.legs) {
    ExpectCountsAddUp(s);
    for (const RegionCell& c : s.cells) {
      if (c.verdict != CellVerdict::kCandidate && c.verdict != CellVerdict::kUnreachable) continue;
      const bool ok = LegIkWorld(model, s.leg, pose, r.body_z_W,
                                 Eigen::Vector3d(c.p_W.x(), c.p_W.y(), *map.elevation(c.cell)))
                          .ok();
      EXPECT_EQ(ok, c.verdict == CellVerdict::kCandidate) << LegName(s.leg) << c.p_W.transpose();
      reachable += ok;
      unreachable += !ok;
    }
  }
  EXPECT_GT(reachable, 0);
  EXPECT_GT(unreachable, 0);
  // Beyond 45 degrees: named.
  for (const BodyPose2& bad : {BodyPose2{{1.5, 1.0}, 0.0, DegToRad(50.0), 0.0},
                               BodyPose2{{1.5, 1.0}, 0.0, 0.0, DegToRad(-46.0)}}) {
    try {
      SelectFootholds(model, map, DistanceOnly(), bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.pitch_rad != 0.0 ? "pitch" : "roll"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace foothold

namespace foothold {
namespace {

// The real ANYmal staircase cloud at 2 cm (docs/REAL_DATA.md): with the default map (lattice
// origin, holes filled) and selection, the poses of the docs' figures give the legs they state,
// and no chosen foothold stands across a riser or on a face.
TEST(RealStaircase, ThePosesOfTheDocsAndNoFootAcrossARiser) {
  const CloudReadResult read = ReadPointCloud(std::string(FOOTHOLD_SHARED_DATA_DIR) +
                                              "/plane_seg/anymal_ori_entrance_stair_climb_06.pcd");
  MapOptions options;
  options.resolution_m = 0.02;
  const MapBuildResult built = BuildElevationMap(read.cloud, options, "staircase");
  ASSERT_TRUE(built.stats.lattice_origin);
  EXPECT_EQ(built.map.valid_cell_count(), 18323u);
  EXPECT_EQ(built.stats.filled_cells, 93u);
  const RobotModel model;
  const CostWeights weights = LoadWeightsOrPreset("default");
  struct Case {
    BodyPose2 pose;
    int feet;
  };
  const std::vector<Case> cases = {
      {{{2.3, 0.6}, 0.0}, 3},                         // lower landing: LF on the first riser
      {{{3.3, 0.8}, 0.0}, 0},                         // mid flight, level trunk: nothing reachable
      {{{3.3, 0.8}, 0.0, DegToRad(-20.0), 0.0}, 4}};  // the trunk along the stairs
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pose.p_W_center.transpose());
    const SelectionResult r = SelectFootholds(model, built.map, weights, c.pose);
    int feet = 0;
    for (const LegSelection& s : r.legs) {
      ExpectCountsAddUp(s);
      if (!s.chosen) continue;
      ++feet;
      const CellDisk disk(0.02, 0.02);
      double lo = 1e9, hi = -1e9;
      for (const CellOffset& o : disk.offsets()) {
        const CellIndex q{s.cells[*s.chosen].cell.i + o.di, s.cells[*s.chosen].cell.j + o.dj};
        if (!built.map.geometry().Contains(q) || !built.map.valid(q)) continue;
        lo = std::min(lo, *built.map.elevation(q));
        hi = std::max(hi, *built.map.elevation(q));
      }
      EXPECT_LE(hi - lo, 0.03) << LegName(s.leg);
    }
    EXPECT_EQ(feet, c.feet);
  }
}

// A URDF robot's reachability test (SerialLeg::Reachable) equals LegIkWorld cell by cell, level
// and tilted, for Go1 and ANYmal C, on a slope that leaves some cells out of reach.
TEST(UrdfReachability, EqualsLegIkWorldCellByCell) {
  for (const char* name : {"go1", "anymal_c"}) {
    const RobotModel model = LoadRobotModel(name);
    const ElevationMap map = MapOfFunction([](double x, double) { return 0.4 * (x - 1.0); });
    int reachable = 0, unreachable = 0;
    for (const BodyPose2& pose :
         {BodyPose2{{1.5, 1.0}, 0.4}, BodyPose2{{1.5, 1.0}, 0.4, -0.3, 0.2}}) {
      SelectionOptions options;
      options.ahead_m = 0.25;  // a region wider than the legs reach on the slope
      options.behind_m = 0.25;
      options.side_m = 0.2;
      const SelectionResult r = SelectFootholds(model, map, DistanceOnly(), pose, options);
      for (const LegSelection& s : r.legs) {
        for (const RegionCell& c : s.cells) {
          if (c.verdict != CellVerdict::kCandidate && c.verdict != CellVerdict::kUnreachable)
            continue;
          const bool ok = LegIkWorld(model, s.leg, pose, r.body_z_W,
                                     Eigen::Vector3d(c.p_W.x(), c.p_W.y(), *map.elevation(c.cell)))
                              .ok();
          EXPECT_EQ(ok, c.verdict == CellVerdict::kCandidate) << name << LegName(s.leg);
          reachable += ok;
          unreachable += !ok;
        }
      }
    }
    EXPECT_GT(reachable, 100) << name;
    EXPECT_GT(unreachable, 100) << name;
  }
}

// The number of legs of `r` with a foothold, each checked to stand on one tread: at most 3 cm
// of measured height within ANYmal's 3 cm foot sphere.
int FeetOnTreads(const SelectionResult& r, const ElevationMap& map, double x) {
  int feet = 0;
  for (const LegSelection& s : r.legs) {
    ExpectCountsAddUp(s);
    if (!s.chosen) continue;
    ++feet;
    const CellDisk disk(0.03, 0.02);  // ANYmal's foot sphere
    double lo = 1e9, hi = -1e9;
    for (const CellOffset& o : disk.offsets()) {
      const CellIndex q{s.cells[*s.chosen].cell.i + o.di, s.cells[*s.chosen].cell.j + o.dj};
      if (!map.geometry().Contains(q) || !map.valid(q)) continue;
      lo = std::min(lo, *map.elevation(q));
      hi = std::max(hi, *map.elevation(q));
    }
    EXPECT_LE(hi - lo, 0.03) << x << " " << LegName(s.leg);  // no foot across a riser
  }
  return feet;
}

MapBuildResult RealStaircaseMap() {
  const CloudReadResult read = ReadPointCloud(std::string(FOOTHOLD_SHARED_DATA_DIR) +
                                              "/plane_seg/anymal_ori_entrance_stair_climb_06.pcd");
  MapOptions options;
  options.resolution_m = 0.02;
  return BuildElevationMap(read.cloud, options, "staircase");
}

// The same poses with the body fitted to the terrain (FitBodyPose, `select --fit-body`) and no
// other pose option: every leg of the 16 gets a foothold, none across a riser, the pitch follows
// the flight (docs/REAL_DATA.md).
TEST(RealStaircase, AnymalCWithItsBodyFittedGetsEveryFoothold) {
  const MapBuildResult built = RealStaircaseMap();
  const RobotModel model = LoadRobotModel("anymal_c");
  const CostWeights weights = LoadWeightsOrPreset("default");
  int feet = 0;
  for (double x : {2.6, 3.0, 3.4, 3.8}) {
    const BodyFit fit = FitBodyPose(model, built.map, BodyPose2{{x, 0.8}, 0.0}, SelectionOptions{});
    EXPECT_EQ(fit.legs_on_plane, 4);
    EXPECT_DOUBLE_EQ(fit.least_reachable_share, 1.0) << fit.summary;
    // Nose up on the flight; at 3.8 m every foot is on the top landing.
    EXPECT_LT(RadToDeg(fit.pose.pitch_rad), x < 3.7 ? -5.0 : 0.0) << fit.summary;
    EXPECT_LT(std::abs(RadToDeg(fit.pose.roll_rad)), 3.0) << fit.summary;
    SelectionOptions options;
    options.body_z_W = fit.body_z_W;
    feet +=
        FeetOnTreads(SelectFootholds(model, built.map, weights, fit.pose, options), built.map, x);
  }
  EXPECT_EQ(feet, 16);
}

// The robot that recorded the staircase, ANYmal C (read from its URDF), with its trunk pitched
// along the flight (rise 0.68 m over 1.8 m, about 20 deg), at four poses 0.4 m apart up the
// stairs. docs/REAL_DATA.md, "ANYmal C on its staircase": all 16 legs get a foothold, none across
// a riser (with ANYmal's straighter usual stance, 14: the two back legs at x = 3.0 m could not
// reach one step down).
TEST(RealStaircase, AnymalCWithItsTrunkAlongTheStairs) {
  const MapBuildResult built = RealStaircaseMap();
  const RobotModel model = LoadRobotModel("anymal_c");
  const CostWeights weights = LoadWeightsOrPreset("default");
  int feet = 0;
  for (double x : {2.6, 3.0, 3.4, 3.8}) {
    const BodyPose2 pose{{x, 0.8}, 0.0, DegToRad(-20.0), 0.0};
    feet += FeetOnTreads(SelectFootholds(model, built.map, weights, pose), built.map, x);
  }
  EXPECT_EQ(feet, 16);
}

}  // namespace
}  // namespace foothold
