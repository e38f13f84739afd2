// The synthetic expert's rules on hand-made maps whose answer is known (Section 5.1).
#include "foothold/learning/synthetic_expert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/learning/training_groups.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold_testing/function_maps.h"

namespace foothold {
namespace {

using test::MapOfFunction;

// The robot stands at (1.5, 1.0) facing +x; LF's default foothold is (1.98, 1.30), the corner of
// cells (197..198, 129..130), and its rectangle spans x 1.93..2.13, y 1.20..1.40.
const BodyPose2 kPose{{1.5, 1.0}, 0.0};

struct Scene {
  ElevationMap map;
  FeatureMap features;
};

Scene MakeScene(std::function<double(double, double)> height) {
  Scene s;
  s.map = MapOfFunction(std::move(height));
  s.features = ComputeFeatureMapFast(s.map);
  return s;
}

// The group of `leg` with candidates a, b and two filler cells.
TrainingGroup GroupOf(const Scene& s, Leg leg, CellIndex a, CellIndex b,
                      const BodyPose2& pose = kPose) {
  const auto p_d = s.map.geometry().UncheckedCellAt(DefaultFoothold(RobotModel{}, pose, leg));
  return MakeTrainingGroup(
      RobotModel{}, s.map, s.features, pose, leg,
      {a, b, CellIndex{p_d.i + 2, p_d.j - 6}, CellIndex{p_d.i + 3, p_d.j + 5}});
}

// Index of candidate k in the order (0 = best).
int Rank(const ExpertJudgement& j, int k) {
  return static_cast<int>(std::find(j.order.begin(), j.order.end(), k) - j.order.begin());
}

// The decision on candidates 0 and 1 (always pairs[0]).
const PairDecision& FirstPair(const ExpertJudgement& j) {
  return j.pairs[0];
}

double Flat(double, double) {
  return 0.0;
}

TEST(SyntheticExpert, FlatGroundIsClearEverywhereInTheRectangles) {
  // The collision thresholds must not flag a leg standing on flat ground anywhere the selection
  // could put its foot.
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  for (const Leg leg : kAllLegs) {
    const TrainingGroup g = GroupOf(s, leg, {190, 100}, {191, 100});
    int cells = 0;
    for (const CellIndex c : CandidateRegionCells(s.map.geometry(), g.p_W_default,
                                                  kPose.heading_rad, SelectionOptions{})) {
      const CandidateAssessment a = expert.AssessCell(g, c);
      ASSERT_TRUE(a.reachable) << LegName(leg) << " cell " << c.i << "," << c.j;
      EXPECT_EQ(a.collision_m, 0.0) << LegName(leg) << " cell " << c.i << "," << c.j;
      EXPECT_NEAR(a.slope_deg, 0.0, 1e-9);
      EXPECT_NEAR(a.edge_m, 0.0, 1e-12);
      EXPECT_NEAR(a.pit_depth_m, 0.0, 1e-12);
      EXPECT_EQ(a.stick_m, 0.0);
      EXPECT_EQ(a.leg_points_unknown, 0);
      ++cells;
    }
    EXPECT_EQ(cells, 20 * 20);  // p_d on a cell corner: 20 centres each way in 0.2 m x 0.2 m
  }
}

TEST(SyntheticExpert, PlaneOfAnySlopeIsNoPitNoEdgeAndHasItsSlope) {
  const RobotModel model;
  const double slope = DegToRad(12.0);
  const Scene s =
      MakeScene([&](double x, double y) { return std::tan(slope) * (0.6 * x + 0.8 * y); });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {200, 131}, {205, 135});
  const CandidateAssessment a = expert.Assess(g, 0);
  EXPECT_NEAR(a.slope_deg, 12.0, 1e-6);
  EXPECT_LT(a.pit_depth_m, 0.0);  // the downhill sector is lower
  EXPECT_EQ(a.scores[static_cast<std::size_t>(ExpertRule::kShallowPit)], 0.0);
  EXPECT_NEAR(a.edge_m, 0.0, 1e-9);
}

TEST(SyntheticExpert, CloserBeatsFartherOnFlatGround) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  // Default foothold (1.98, 1.30): candidates 0.7, 4.5, 9.5 and 13.5 cm away.
  const TrainingGroup g = MakeTrainingGroup(
      model, s.map, s.features, kPose, Leg::kLF,
      {CellIndex{211, 130}, CellIndex{198, 130}, CellIndex{193, 130}, CellIndex{198, 139}});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_EQ(j.order, (std::array<int, 4>{1, 2, 3, 0}));
  for (const PairDecision& d : j.pairs) {
    ASSERT_TRUE(d.rule.has_value());
    EXPECT_EQ(*d.rule, ExpertRule::kDistance);
  }
  EXPECT_EQ(j.conflicts, 0);
}

TEST(SyntheticExpert, InFrontBeatsBehindAtEqualDistance) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  // Cell centres 1.935 and 2.025, both 4.5 cm behind / ahead of x = 1.98 at y = 1.305.
  const TrainingGroup g = GroupOf(s, Leg::kLF, {193, 130}, {202, 130});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_NEAR(j.candidates[0].distance_m, j.candidates[1].distance_m, 1e-12);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kFront);
  EXPECT_EQ(FirstPair(j).preference, 1);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, LargerSupportTriangleWinsWhenAllElseIsEqual) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  // LF: y = 1.345 (outward) and 1.255 (inward), both at x = 1.985: equal distance and forward.
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 125}, {198, 134});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_NEAR(j.candidates[0].distance_m, j.candidates[1].distance_m, 1e-12);
  EXPECT_NEAR(j.candidates[0].forward_m, j.candidates[1].forward_m, 1e-12);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kSupportTriangle);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
  // LF's next support triangle (the crawl RB, RF, LB, LF swings RB next) is LF, RF, LB at the
  // default footholds: (c, (2.01, 0.70), (1.02, 1.30)).
  const Eigen::Vector2d c = j.candidates[1].p_W, rf(2.01, 0.70), lb(1.02, 1.30);
  const Eigen::Vector2d u = rf - c, v = lb - c;
  EXPECT_NEAR(j.candidates[1].triangle_area_m2, 0.5 * std::abs(u.x() * v.y() - u.y() * v.x()),
              1e-12);
  EXPECT_GT(j.candidates[1].triangle_area_m2 - j.candidates[0].triangle_area_m2, 0.04);
}

TEST(SyntheticExpert, BackLegPrefersOutwardSideLikeFigure9) {
  // Fig. 9: for LB the candidate on the left (outward) side is better than the one on the right.
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  // LB default (1.02, 1.30): cells at x = 1.025, y = 1.255 / 1.345.
  const TrainingGroup g = GroupOf(s, Leg::kLB, {102, 125}, {102, 134});
  const ExpertJudgement j = expert.Judge(g);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kSupportTriangle);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, SmallestOfThreeTriangleMode) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  ExpertOptions options;
  options.triangle = SupportTriangleMode::kSmallestOfThree;
  const SyntheticExpert expert(model, s.map, options);
  const TrainingGroup g = GroupOf(s, Leg::kRF, {201, 70}, {205, 75});
  const CandidateAssessment a = expert.Assess(g, 0);
  auto area = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    const Eigen::Vector2d u = q - p, v = r - p;
    return 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
  };
  const auto& f = g.p_W_feet.values();  // LF, RF, LB, RB
  const double expected =
      std::min({area(a.p_W, f[0], f[2]), area(a.p_W, f[0], f[3]), area(a.p_W, f[2], f[3])});
  EXPECT_NEAR(a.triangle_area_m2, expected, 1e-12);
}

TEST(SyntheticExpert, StepEdgeRanksBelowFlatGround) {
  // A 10 cm block whose edge x = 2.00 crosses LF's rectangle.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double) { return x >= 2.0 ? 0.10 : 0.0; });
  const SyntheticExpert expert(model, s.map);
  for (const CellIndex edge : {CellIndex{199, 130}, CellIndex{200, 130}}) {  // either side
    const TrainingGroup g = GroupOf(s, Leg::kLF, edge, {210, 130});          // 10 cm onto the block
    const ExpertJudgement j = expert.Judge(g);
    EXPECT_LT(Rank(j, 1), Rank(j, 0)) << "edge cell " << edge.i;
    EXPECT_GT(j.candidates[0].edge_m, 0.04);
    EXPECT_NEAR(j.candidates[1].edge_m, 0.0, 1e-12);
    // The foot stands on the floor (199) or the top (200): a level surface with a step under
    // part of it, an edge rather than a slope.
    EXPECT_NEAR(j.candidates[0].slope_deg, 0.0, 1e-9);
    ASSERT_TRUE(FirstPair(j).rule.has_value());
    EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kEdge);
  }
}

TEST(SyntheticExpert, EdgeRuleDecidesWhenNoSlopeOrPitExplainsTheDiscontinuity) {
  // Two 3 cm spikes (cells 196 and 200 of row 130) at opposite sides inside the footprint of the
  // candidate cell (198, 130):
  // their plane is level, the median height and the surround ring are untouched, but the foot
  // rests on a discontinuity.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double y) {
    const bool spike =
        y >= 1.30 && y < 1.31 && ((x >= 2.00 && x < 2.01) || (x >= 1.96 && x < 1.97));
    return spike ? 0.03 : 0.0;
  });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 130}, {198, 122});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_NEAR(j.candidates[0].slope_deg, 0.0, 1e-6);
  EXPECT_NEAR(j.candidates[0].edge_m, 0.03, 1e-9);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kEdge);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, ShankHittingABlockRanksBelowAClearCandidate) {
  // LF's knee points backwards: the shank rises from the foot towards the body. A 12 cm block
  // 7 to 22 cm behind the candidate at x = 1.985 is in its way, not in the way of a candidate
  // 12 cm further ahead (its shank passes 19 cm up at the block's dilated edge, above the 12 cm
  // + 2.5 cm shank radius + 2 cm clearance); the ground under both feet is flat.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double y) {
    return (x >= 1.76 && x < 1.915 && y >= 1.20 && y < 1.40) ? 0.12 : 0.0;
  });
  ExpertOptions one_pose;  // the geometry above is for the group's pose alone
  one_pose.stance_samples = 1;
  const SyntheticExpert expert(model, s.map, one_pose);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 130}, {210, 135});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_GT(j.candidates[0].collision_m, 0.04);
  EXPECT_EQ(j.candidates[1].collision_m, 0.0);
  EXPECT_TRUE(j.candidates[0].reachable);
  EXPECT_NEAR(j.candidates[0].slope_deg, 0.0, 1e-9);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kCollision);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, BackShankSweepingIntoARiserDuringTheStanceIsACollision) {
  // A 10 cm riser at x = 1.10 across LB's rectangle (default foothold (1.02, 1.30)). LB's knee
  // points forward: at the group's pose the shank (the leg model's capsule, 2.5 cm radius, to the
  // foot sphere's centre) of a foot 6.5 cm before the riser (cell 103, centre 1.035) passes above
  // it, but as the trunk moves on over the stance the shank sweeps
  // forward into the riser's top edge (the walk's most frequent failure, docs/EXPERIMENT.md). A
  // foot 10.5 cm before the riser (cell 99) stays clear over the whole stance.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double) { return x >= 1.10 ? 0.10 : 0.0; });
  ExpertOptions one_pose;
  one_pose.stance_samples = 1;
  const SyntheticExpert at_pose(model, s.map, one_pose);
  const SyntheticExpert over_stance(model, s.map);
  TrainingGroup g = GroupOf(s, Leg::kLB, {103, 130}, {99, 130});
  // The trunk stands mostly over the riser's top: 0.71 m, the mean height under its footprint
  // (90 % of it on the riser) plus 0.62 m, the scene this test is about. (The default, the ground
  // under the four default footholds, would put it 4 cm lower.)
  g.body_z_W = 0.71;
  const CandidateAssessment near_once = at_pose.Assess(g, 0);
  const CandidateAssessment near = over_stance.Assess(g, 0);
  const CandidateAssessment far = over_stance.Assess(g, 1);
  ASSERT_TRUE(near.reachable);
  EXPECT_EQ(near_once.collision_m, 0.0);
  EXPECT_GT(near.collision_m, ExpertOptions{}.collision_tolerance_m);  // rule 3 tells them apart
  EXPECT_EQ(near.leg_poses_unreachable, 0);
  EXPECT_EQ(far.collision_m, 0.0);
  const ExpertJudgement j = over_stance.Judge(g);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kCollision);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
  // Bad stance options are rejected.
  ExpertOptions bad;
  bad.stance_samples = 0;
  EXPECT_THROW(SyntheticExpert(model, s.map, bad), InputError);
}

TEST(SyntheticExpert, ShallowPitBeatsBump) {
  // A Gaussian dip 1.5 cm deep under candidate 0 and a bump 1.5 cm high under candidate 1.
  const RobotModel model;
  const Eigen::Vector2d pit(1.985, 1.255), bump(1.985, 1.355);
  const Scene s = MakeScene([&](double x, double y) {
    const double sigma2 = 2.0 * 0.03 * 0.03;
    const Eigen::Vector2d p(x, y);
    return -0.015 * std::exp(-(p - pit).squaredNorm() / sigma2) +
           0.015 * std::exp(-(p - bump).squaredNorm() / sigma2);
  });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 125}, {198, 135});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_GT(j.candidates[0].pit_depth_m, 0.004);
  EXPECT_LT(j.candidates[1].pit_depth_m, -0.004);
  EXPECT_LT(j.candidates[0].slope_deg, 1.0);  // the other bump's tail tilts it a little
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kShallowPit);
  EXPECT_LT(Rank(j, 0), Rank(j, 1));
  // The pit also beats flat ground by rule 1; the bump is level ground to rule 1.
  const CandidateAssessment flat = expert.AssessCell(g, {205, 130});
  const PairDecision pit_flat = expert.Compare(j.candidates[0], flat);
  EXPECT_EQ(pit_flat.preference, -1);
  EXPECT_EQ(pit_flat.rule, ExpertRule::kShallowPit);
  EXPECT_NE(expert.Compare(j.candidates[1], flat).rule, ExpertRule::kShallowPit);
}

TEST(SyntheticExpert, DeepPitIsNotPreferredByRuleOne) {
  const RobotModel model;
  const Eigen::Vector2d pit(1.985, 1.305);
  const Scene s = MakeScene([&](double x, double y) {
    return -0.06 * std::exp(-(Eigen::Vector2d(x, y) - pit).squaredNorm() / (2.0 * 0.03 * 0.03));
  });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 130}, {210, 130});
  const CandidateAssessment a = expert.Assess(g, 0);
  EXPECT_GT(a.pit_depth_m, expert.options().shallow_pit_max_m);
  EXPECT_EQ(a.scores[static_cast<std::size_t>(ExpertRule::kShallowPit)], 0.0);
}

TEST(SyntheticExpert, SteepSlopeRanksBelowFlat) {
  // A 20 deg ramp rising along +x from x = 2.03.
  const RobotModel model;
  const Scene s = MakeScene(
      [](double x, double) { return x > 2.03 ? (x - 2.03) * std::tan(DegToRad(20.0)) : 0.0; });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {210, 130}, {196, 130});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_NEAR(j.candidates[0].slope_deg, 20.0, 1e-6);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kSlope);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, FootWedgedAgainstAWallRanksBelowFreeFoot) {
  // A 10 cm wall whose face is 4 cm ahead of the candidate's centre: clear of the footprint
  // (3 cm) and of the shank (behind the foot), but higher than the foot radius right next to it.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double) { return x >= 2.025 ? 0.10 : 0.0; });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 130}, {195, 126});
  const ExpertJudgement j = expert.Judge(g);
  EXPECT_NEAR(j.candidates[0].stick_m, 0.10 - 0.03, 1e-9);
  EXPECT_LE(j.candidates[0].pit_depth_m, 0.0);  // a wall on one side is no pit
  EXPECT_NEAR(j.candidates[0].edge_m, 0.0, 1e-12);
  EXPECT_EQ(j.candidates[0].collision_m, 0.0);
  ASSERT_TRUE(FirstPair(j).rule.has_value());
  EXPECT_EQ(*FirstPair(j).rule, ExpertRule::kSlideStick);
  EXPECT_LT(Rank(j, 1), Rank(j, 0));
}

TEST(SyntheticExpert, UnreachableCandidateCountsAsTheWorstCollision) {
  // A 40 cm tower: standing on it the leg cannot reach within Table 2.
  const RobotModel model;
  const Scene s = MakeScene([](double x, double y) {
    return (x >= 2.05 && x < 2.15 && y >= 1.30 && y < 1.40) ? 0.40 : 0.0;
  });
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {210, 135}, {196, 128});
  const CandidateAssessment a = expert.Assess(g, 0);
  EXPECT_FALSE(a.reachable);
  EXPECT_EQ(a.collision_m, kUnreachableCollisionM);
}

TEST(SyntheticExpert, SimilarityIsATolerance) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  const SyntheticExpert expert(model, s.map);
  const TrainingGroup g = GroupOf(s, Leg::kLF, {198, 130}, {199, 130});
  CandidateAssessment a = expert.Assess(g, 0), b = a;
  b.scores[static_cast<std::size_t>(ExpertRule::kDistance)] += 0.019;  // < 2 cm: similar
  b.scores[static_cast<std::size_t>(ExpertRule::kFront)] += 0.021;     // >= 2 cm: decides
  const PairDecision d = expert.Compare(a, b);
  ASSERT_TRUE(d.rule.has_value());
  EXPECT_EQ(*d.rule, ExpertRule::kFront);
  EXPECT_EQ(d.preference, -1);
  EXPECT_FALSE(expert.Compare(a, a).rule.has_value());
  EXPECT_EQ(expert.Compare(a, a).preference, 0);
}

TEST(SyntheticExpert, OrderReversesFewestDecidedPairsInACycle) {
  // "Similar" is not transitive: 0 beats 1, 1 beats 2, 2 beats 0, and all beat 3. Every order
  // reverses at least one decided pair; the plain lexicographic order of the scores (here
  // 1 < 0 < 2 < 3 on rule 1) picks among the three that reverse exactly one.
  std::array<PairDecision, 6> pairs{};
  auto set = [&](int idx, int a, int b, int pref) {
    pairs[static_cast<std::size_t>(idx)] = PairDecision{a, b, pref, ExpertRule::kDistance};
  };
  set(0, 0, 1, -1);  // 0 > 1
  set(1, 0, 2, +1);  // 2 > 0
  set(2, 0, 3, -1);
  set(3, 1, 2, -1);  // 1 > 2
  set(4, 1, 3, -1);
  set(5, 2, 3, -1);
  std::array<std::array<double, kExpertRuleCount>, 4> scores{};
  scores[0][0] = 0.2;
  scores[1][0] = 0.1;
  scores[2][0] = 0.3;
  scores[3][0] = 0.4;
  int conflicts = -1;
  const auto order = internal::OrderFromPairs(pairs, scores, &conflicts);
  EXPECT_EQ(conflicts, 1);
  // With 3 last, (0,1,2) reverses 2>0 and the lexicographic pair (1,0); (1,2,0) reverses 0>1
  // and (0,2); (2,0,1) reverses 1>2 and three lexicographic pairs. The first two tie; the first
  // permutation wins.
  EXPECT_EQ(order, (std::array<int, 4>{0, 1, 2, 3}));
}

TEST(SyntheticExpert, NoiseZeroKeepsNoiseOneRotates) {
  DeterministicRandom rng(5);
  std::array<int, 4> order{2, 0, 3, 1};
  EXPECT_EQ(ApplyOrderNoise(order, 0.0, rng), 0);
  EXPECT_EQ(order, (std::array<int, 4>{2, 0, 3, 1}));
  EXPECT_EQ(ApplyOrderNoise(order, 1.0, rng), 3);
  EXPECT_EQ(order, (std::array<int, 4>{0, 3, 1, 2}));
  // At p = 0.5 about half the adjacent positions swap.
  int swaps = 0;
  for (int t = 0; t < 2000; ++t) swaps += ApplyOrderNoise(order, 0.5, rng);
  EXPECT_NEAR(swaps / 6000.0, 0.5, 0.03);
}

TEST(SyntheticExpert, BadOptionsThrow) {
  const RobotModel model;
  const Scene s = MakeScene(Flat);
  ExpertOptions o;
  o.leg_sample_step_m = 0.0;
  EXPECT_THROW(SyntheticExpert(model, s.map, o), InputError);
  o = {};
  o.surround_factor = 1.0;
  EXPECT_THROW(SyntheticExpert(model, s.map, o), InputError);
  o = {};
  o.gait_sequence = {Leg::kLF, Leg::kLF, Leg::kRB, Leg::kRF};
  EXPECT_THROW(SyntheticExpert(model, s.map, o), InputError);
  RobotModel no_foot;
  no_foot.foot_radius_m = 0.0;
  EXPECT_THROW(SyntheticExpert(no_foot, s.map), InputError);
}

}  // namespace
}  // namespace foothold
