// Tests of the walking experiment: gait geometry, the Wilson interval, the crawl gait in the
// simulator (flat ground), the failure classification (a foot put on the step's edge, a leg
// driven into the step) and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/foothold_strategy.h"
#include "foothold/simulation/gait.h"
#include "foothold/simulation/robot_mjcf.h"
#include "foothold/simulation/trial.h"
#include "foothold/simulation/walk_map.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/progress_recorder.h"

namespace foothold {
namespace {

// ---------------------------------------------------------------------------------------------
// Geometry.

TEST(SupportTriangle, SignedDistanceAndInsetOfARightTriangle) {
  // Right triangle (0,0), (1,0), (0,1): inradius (a + b - c) / 2 = (2 - sqrt 2) / 2.
  const SupportTriangle t{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)};
  EXPECT_NEAR(SignedDistanceInTriangle(t, {0.2, 0.1}), 0.1, 1e-12);
  EXPECT_NEAR(SignedDistanceInTriangle(t, {0.5, -0.3}), -0.3, 1e-12);
  EXPECT_NEAR(SignedDistanceInTriangle(t, {-0.3, -0.4}), -0.5, 1e-12);  // nearest: the corner
  // Clockwise order gives the same distances.
  const SupportTriangle cw{t[0], t[2], t[1]};
  EXPECT_NEAR(SignedDistanceInTriangle(cw, {0.2, 0.1}), 0.1, 1e-12);

  const std::optional<SupportTriangle> inset = InsetTriangle(t, 0.1);
  ASSERT_TRUE(inset.has_value());
  // The inset of a right isosceles triangle: corner (0.1, 0.1), legs shortened by
  // 0.1 (1 + sqrt 2).
  const double leg = 1.0 - 0.1 * (2.0 + std::sqrt(2.0));
  EXPECT_NEAR(((*inset)[0] - Eigen::Vector2d(0.1, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((*inset)[1] - Eigen::Vector2d(0.1 + leg, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((*inset)[2] - Eigen::Vector2d(0.1, 0.1 + leg)).norm(), 0.0, 1e-12);
  for (const auto& v : *inset) EXPECT_NEAR(SignedDistanceInTriangle(t, v), 0.1, 1e-12);
  EXPECT_FALSE(InsetTriangle(t, (2.0 - std::sqrt(2.0)) / 2.0 + 1e-9).has_value());

  EXPECT_EQ(ClosestPointInTriangle(t, {0.2, 0.2}), Eigen::Vector2d(0.2, 0.2));
  EXPECT_NEAR((ClosestPointInTriangle(t, {1.0, 1.0}) - Eigen::Vector2d(0.5, 0.5)).norm(), 0.0,
              1e-12);
}

TEST(SwingProfile, LiftsTransfersAndSearchesBelowThePlan) {
  GaitParams g;
  SwingProfile p;
  p.start_W = {0.0, 0.0, 0.0};
  p.end_W = {0.2, 0.1, 0.1};
  p.apex_z_W = 0.15;
  EXPECT_EQ(p.At(0.0, g), p.start_W);
  const Eigen::Vector3d top = p.At(g.lift_time_s, g);
  EXPECT_NEAR(top.z(), 0.15, 1e-12);
  EXPECT_NEAR(top.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR((p.At(g.lift_time_s + g.transfer_time_s, g) - Eigen::Vector3d(0.2, 0.1, 0.15)).norm(),
              0.0, 1e-12);
  const double t_nominal = SwingProfile::NominalDuration(g);
  EXPECT_NEAR((p.At(t_nominal, g) - p.end_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.At(t_nominal + 0.1, g).z(), 0.1 - 0.1 * g.search_speed_mps, 1e-12);
  EXPECT_NEAR(p.At(t_nominal + 100.0, g).z(), 0.1 - g.search_depth_m, 1e-12);
  EXPECT_FALSE(p.SearchExhausted(t_nominal, g));
  EXPECT_TRUE(p.SearchExhausted(t_nominal + g.search_depth_m / g.search_speed_mps, g));
}

TEST(WalkMap, HeightsInDiscAndAlongSegment) {
  GridGeometry geo;
  geo.origin = {0.0, 0.0};
  geo.resolution_m = 0.01;
  geo.cols = 100;
  geo.rows = 100;
  ElevationMap map(geo, 0.0);
  // Column i has height i mm; row 50 is left unmapped.
  for (int j = 0; j < 100; ++j) {
    if (j == 50) continue;
    for (int i = 0; i < 100; ++i) {
      map.AddPoint(Eigen::Vector3d(0.005 + 0.01 * i, 0.005 + 0.01 * j, 0.001 * i));
    }
  }
  const MapHeightStats d = HeightsInDisc(map, {0.305, 0.305}, 0.02);
  EXPECT_EQ(d.cells, 13);  // docs/FEATURES.md, "Validity": 13 cells within 2 cm at 1 cm cells
  EXPECT_EQ(d.valid, 13);
  EXPECT_NEAR(d.min_z, 0.028, 1e-12);
  EXPECT_NEAR(d.max_z, 0.032, 1e-12);
  EXPECT_NEAR(d.mean_z, 0.030, 1e-12);
  const MapHeightStats hole = HeightsInDisc(map, {0.505, 0.505}, 0.0);
  EXPECT_EQ(hole.cells, 1);
  EXPECT_EQ(hole.valid, 0);
  const MapHeightStats s = HeightsAlongSegment(map, {0.105, 0.305}, {0.405, 0.305}, 0.0);
  EXPECT_EQ(s.cells, 31);
  EXPECT_NEAR(s.min_z, 0.010, 1e-12);
  EXPECT_NEAR(s.max_z, 0.040, 1e-12);
  // Unmapped cell: the mean of the mapped ones around it.
  const std::optional<double> z = FootholdElevation(map, {0.305, 0.505}, 0.011);
  ASSERT_TRUE(z.has_value());
  EXPECT_NEAR(*z, 0.030, 1e-12);
  EXPECT_FALSE(FootholdElevation(map, {5.0, 5.0}, 0.02).has_value());
}

TEST(Experiment, WilsonIntervalMatchesTheClosedForm) {
  // Wilson's score interval, (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), evaluated
  // independently: 5/100 -> [0.021544, 0.111750], 0/10 -> [0, 0.277533], 10/10 -> [0.722467, 1].
  const auto a = WilsonInterval95(5, 100);
  EXPECT_NEAR(a.first, 0.021543, 1e-5);
  EXPECT_NEAR(a.second, 0.111750, 1e-5);
  const auto zero = WilsonInterval95(0, 10);
  EXPECT_EQ(zero.first, 0.0);
  EXPECT_NEAR(zero.second, 0.277533, 1e-5);
  const auto all = WilsonInterval95(10, 10);
  EXPECT_NEAR(all.first, 0.722467, 1e-5);
  EXPECT_EQ(all.second, 1.0);
}

TEST(Experiment, PairedComparisonCountsDiscordantTrialsAndMcNemarIsExact) {
  // Exact binomial tails with p = 1/2, by hand: (5, 6): P[X <= 5 | n = 11] = 1024/2048 -> p = 1;
  // (0, 6): 2 / 64; (1, 9): 2 * 11 / 1024; none discordant: 1.
  EXPECT_DOUBLE_EQ(McNemarExactPValue(5, 6), 1.0);
  EXPECT_NEAR(McNemarExactPValue(0, 6), 2.0 / 64.0, 1e-14);
  EXPECT_NEAR(McNemarExactPValue(9, 1), 22.0 / 1024.0, 1e-14);
  EXPECT_DOUBLE_EQ(McNemarExactPValue(0, 0), 1.0);
  // Two strategies over 6 trials: a fails 0, 1, 2, 3; b fails 2, 3, 4.
  ExperimentResult r;
  r.summaries.resize(2);
  r.summaries[0].strategy = Strategy::kLine;
  r.summaries[1].strategy = Strategy::kRect;
  r.trials.resize(2);
  for (int i = 0; i < 6; ++i) {
    TrialResult ta, tb;
    ta.index = tb.index = i;
    ta.success = i > 3;
    tb.success = !(i >= 2 && i <= 4);
    r.trials[0].push_back(ta);
    r.trials[1].push_back(tb);
  }
  const PairedComparison c = ComparePaired(r, 0, 1);
  EXPECT_EQ(c.a, Strategy::kLine);
  EXPECT_EQ(c.b, Strategy::kRect);
  EXPECT_EQ(c.both_failed, 2);
  EXPECT_EQ(c.only_a_failed, 2);
  EXPECT_EQ(c.only_b_failed, 1);
  EXPECT_EQ(c.neither_failed, 1);
  EXPECT_DOUBLE_EQ(c.p_value, 1.0);  // 2 * P[X <= 1 | n = 3] = 2 * 4 / 8
  ASSERT_EQ(CompareConsecutive(r).size(), 1u);
  EXPECT_EQ(PairedComparisonToJson(c)["only_a_failed"], 2);
}

TEST(Experiment, PlacementsDependOnSeedAndIndexOnlyAndStayInTheRange) {
  const PlacementRange range;
  double lo = 1e9, hi = -1e9, yaw_max = 0.0;
  for (int i = 0; i < 200; ++i) {
    const StepPlacement p = DrawStepPlacement(7, i, range);
    const StepPlacement q = DrawStepPlacement(7, i, range);
    EXPECT_EQ(p.center_x_m, q.center_x_m);
    EXPECT_EQ(p.yaw_rad, q.yaw_rad);
    lo = std::min(lo, p.center_x_m);
    hi = std::max(hi, p.center_x_m);
    yaw_max = std::max(yaw_max, std::abs(p.yaw_rad));
  }
  EXPECT_GE(lo, range.min_center_x_m);
  EXPECT_LE(hi, range.max_center_x_m);
  EXPECT_LT(lo, range.min_center_x_m + 0.02);  // the draws fill the range
  EXPECT_GT(hi, range.max_center_x_m - 0.02);
  EXPECT_LE(yaw_max, DegToRad(range.max_yaw_deg));
  EXPECT_GT(yaw_max, DegToRad(range.max_yaw_deg - 0.5));
  EXPECT_NE(DrawStepPlacement(7, 0, range).center_x_m, DrawStepPlacement(8, 0, range).center_x_m);
}

TEST(Strategy, NamesRoundTripAndUnknownNamesAreRejected) {
  for (const Strategy s : kAllStrategies)
    EXPECT_EQ(ParseStrategy(StrategyName(s), "--strategy"), s);
  try {
    ParseStrategy("walk", "--strategy");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--strategy"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'walk'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(PaperFailureRate(Strategy::kStatic), 0.69);  // Section 6.2
  EXPECT_EQ(PaperFailureRate(Strategy::kLine), 0.28);
  EXPECT_EQ(PaperFailureRate(Strategy::kRect), 0.05);
  EXPECT_FALSE(PaperFailureRate(Strategy::kRectCheck).has_value());
}

TEST(Strategy, RectCheckWidensTheRectangleWhenNoneOfItsCandidatesPasses) {
  // Flat ground, weights that prefer the default foothold, and a swing check that refuses every
  // point of the rectangle (closer along x than its ahead extent plus 1 cm to the default
  // foothold): nothing in the rectangle passes, the rectangle widened 2 times holds points that do.
  const RobotModel model;
  const ElevationMap map = test::MapOfFunction([](double, double) { return 0.0; });
  CostWeights weights;
  for (Leg leg : kAllLegs) weights.ForLeg(leg)[kDistance] = 1.0;
  FootholdRequest request;
  request.leg = Leg::kLF;
  request.selection_pose = BodyPose2{{1.5, 1.0}, 0.0};
  request.selection_body_z_W = model.body_height_m;
  StrategyOptions options;
  const Eigen::Vector2d p_default = DefaultFoothold(model, request.selection_pose, request.leg);
  const double reach_x = p_default.x() + options.selection.ahead_m + 0.01;
  request.swing_check = [&](const Eigen::Vector3d& p) -> std::optional<std::string> {
    if (p.x() < reach_x) return "inside the rectangle";
    return std::nullopt;
  };
  const FootholdChoice wide =
      ChooseFoothold(Strategy::kRectCheck, model, map, weights, request, options);
  ASSERT_TRUE(wide.p_W.has_value()) << wide.reason;
  EXPECT_TRUE(wide.widened);
  EXPECT_FALSE(wide.check_fallback);
  // The nearest passing point: straight ahead of the default foothold, just past the refusal.
  EXPECT_GE(wide.p_W->x(), reach_x);
  EXPECT_LT(wide.p_W->x(), reach_x + 0.011);
  EXPECT_NEAR(wide.p_W->y(), p_default.y(), 0.006);
  // Widening off: nothing is chosen, and the reason says why.
  options.widen_factor = 1.0;
  const FootholdChoice narrow =
      ChooseFoothold(Strategy::kRectCheck, model, map, weights, request, options);
  EXPECT_FALSE(narrow.p_W.has_value());
  EXPECT_FALSE(narrow.widened);
  EXPECT_EQ(narrow.rejected_by_check, narrow.candidates);
  // The widened search refused every candidate of the rectangle, and more before its choice.
  EXPECT_GT(wide.rejected_by_check, narrow.candidates);
  EXPECT_GT(wide.candidates, 3 * narrow.candidates);
  EXPECT_NE(narrow.reason.find("inside the rectangle"), std::string::npos) << narrow.reason;
}

// ---------------------------------------------------------------------------------------------
// The gait in the simulator.

TEST(Gait, WalksOneMetreOnFlatGroundWithTheTrunkLevel) {
  TrialOptions o;
  TrialScene scene;  // no step
  scene.flat_goal_m = 1.0;
  TrialRecord rec;
  const TrialResult r = RunTrial(scene, Strategy::kStatic, PaperWeights(), o, &rec);
  ASSERT_TRUE(r.success) << FailureCauseName(r.failure.cause) << ": " << r.failure.detail;
  EXPECT_GE(r.distance_m, 1.0 - 0.02);
  EXPECT_GE(r.swings, 20);  // 1 m at 0.2 m a cycle of four swings
  // Fig. 14: the trunk stays within +-2 degrees.
  EXPECT_LT(r.max_abs_roll_deg, 2.0);
  EXPECT_LT(r.max_abs_pitch_deg, 2.0);
  // The CoM stays inside every support triangle while a foot is up.
  EXPECT_GT(r.min_stability_margin_m, 0.02);
  // No stance foot slips on flat ground (far below the 3 cm edge threshold).
  EXPECT_LT(r.max_slide_m, 0.01);
  // The record: every swing touched down, feet 0.62 m below the trunk when in stance.
  ASSERT_EQ(rec.swings.size(), static_cast<std::size_t>(r.swings));
  for (const SwingEvent& ev : rec.swings) {
    EXPECT_TRUE(ev.touched_down);
    EXPECT_NEAR(ev.landed_W.z(), 0.0, 0.01);
    EXPECT_GT(ev.stability_margin_m, 0.02);
  }
  ASSERT_FALSE(rec.time_s.empty());
  EXPECT_NEAR(rec.foot_z_B[Leg::kLF].front(), -0.62, 0.01);
  EXPECT_NEAR(rec.body_z_W.back(), 0.62, 0.01);
}

// A URDF robot walks with the options scaled to it (TrialOptionsForRobot): Go1, 13 kg with its
// trunk 0.285 m up, crosses its scaled flat goal with the trunk level.
TEST(Gait, Go1WalksOnFlatGroundWithTheOptionsScaledToIt) {
  const RobotModel go1 = LoadRobotModel("go1");
  const TrialOptions o = TrialOptionsForRobot(go1);
  const double s = go1.body_height_m / 0.62;
  const double m = RobotScaleOf(go1).mass;
  EXPECT_NEAR(m, 13.1005 / 116.2, 1e-4);  // the URDF's mass over the simulated paper robot's
  // The shipped stance file gives no gait key: the paper's numbers scaled.
  EXPECT_NEAR(o.gait.stride_m, 0.20 * s, 1e-12);
  EXPECT_NEAR(o.gait.swing_clearance_m, 0.05 * s, 1e-12);
  EXPECT_NEAR(o.gait.touchdown_force_N, 40.0 * m, 1e-12);
  EXPECT_NEAR(o.step_height_m, 0.10 * s, 1e-12);
  EXPECT_NEAR(o.step_depth_m, 0.30 * s, 1e-12);
  EXPECT_NEAR(o.flat_goal_m, 1.0 * s, 1e-12);
  EXPECT_NEAR(o.failure.fall_drop_m, 0.10 * s, 1e-12);
  EXPECT_NEAR(o.camera.p_B_camera.z(), 0.05 * s, 1e-12);
  EXPECT_NEAR(o.map_extent_W[1], 4.0 * s, 1e-12);
  TrialScene scene;  // no step
  scene.flat_goal_m = o.flat_goal_m;
  TrialRecord rec;
  const TrialResult r = RunTrial(scene, Strategy::kStatic, PaperWeights(), o, &rec);
  ASSERT_TRUE(r.success) << FailureCauseName(r.failure.cause) << ": " << r.failure.detail;
  EXPECT_GE(r.distance_m, o.flat_goal_m - 0.01);
  EXPECT_GE(r.swings, 16);  // 0.285 m at 0.092 m a cycle of four swings
  EXPECT_LT(r.max_abs_roll_deg, 3.0);
  EXPECT_LT(r.max_abs_pitch_deg, 3.0);
  EXPECT_GT(r.min_stability_margin_m, 0.0);
  EXPECT_LT(r.max_slide_m, 0.01);
  for (const SwingEvent& ev : rec.swings) {
    EXPECT_TRUE(ev.touched_down);
    EXPECT_NEAR(ev.landed_W.z(), 0.0, 0.01);
  }
  EXPECT_NEAR(rec.body_z_W.back(), go1.body_height_m, 0.01);
  // The paper's robot keeps the paper's options.
  EXPECT_DOUBLE_EQ(TrialOptionsForRobot(RobotModel::Paper()).step_height_m, 0.10);
}

// A MuJoCo error (here a stack too small for the model) is a failed trial with MuJoCo's reason,
// never the end of the process.
TEST(Failure, AMujocoErrorIsAFailedTrialWithItsReason) {
  TrialOptions o;
  o.map_source = MapSource::kExact;
  o.world.stack_mjtnums = 100;
  TrialScene scene;
  scene.seed = 5;
  const TrialResult r = RunTrial(scene, Strategy::kStatic, PaperWeights(), o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure.cause, FailureCause::kFall);
  EXPECT_NE(r.failure.detail.find("simulation error: MuJoCo error"), std::string::npos)
      << r.failure.detail;
  EXPECT_EQ(r.seed, 5u);
}

// A step with its near edge at x = 0.85 m, straight across the path.
TrialScene StepScene(double center_x_m) {
  TrialScene scene;
  scene.step = StepPlacement{center_x_m, 0.0, 0.0};
  scene.seed = 3;
  return scene;
}

TEST(Failure, AFootPutOnTheStepEdgeIsAnEdgeFailure) {
  TrialOptions o;
  o.map_source = MapSource::kExact;
  // The first swing of RF (swing 1) lands with its foot point 1 cm short of the step's near edge
  // at x = 0.85 m, so the foot sphere rests on the edge.
  o.forced_foothold = [](int swing, Leg leg) -> std::optional<Eigen::Vector2d> {
    if (swing == 1 && leg == Leg::kRF) return Eigen::Vector2d(0.84, -0.30);
    return std::nullopt;
  };
  const TrialResult r = RunTrial(StepScene(1.0), Strategy::kStatic, PaperWeights(), o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure.cause, FailureCause::kEdge) << r.failure.detail;
  ASSERT_TRUE(r.failure.leg.has_value());
  EXPECT_EQ(*r.failure.leg, Leg::kRF);
  EXPECT_LT(r.failure.time_s, 6.0);  // during or right after that second swing
  std::printf("edge: %s at %.2f s\n", r.failure.detail.c_str(), r.failure.time_s);
}

TEST(Failure, ALegDrivenIntoTheStepIsACollision) {
  TrialOptions o;
  o.map_source = MapSource::kExact;
  // The step stands under the trunk, its near edge at x = -0.20 m; the first swing of RB puts
  // the foot 4 cm before that edge, and the back shank, which leans forward from the foot, runs
  // into the step's top edge.
  o.forced_foothold = [](int swing, Leg leg) -> std::optional<Eigen::Vector2d> {
    if (swing == 0 && leg == Leg::kRB) return Eigen::Vector2d(-0.24, -0.30);
    return std::nullopt;
  };
  const TrialResult r = RunTrial(StepScene(-0.05), Strategy::kStatic, PaperWeights(), o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure.cause, FailureCause::kCollision) << r.failure.detail;
  ASSERT_TRUE(r.failure.leg.has_value());
  EXPECT_EQ(*r.failure.leg, Leg::kRB);
  EXPECT_NE(r.failure.detail.find("terrain_box"), std::string::npos) << r.failure.detail;
  std::printf("collision: %s at %.2f s\n", r.failure.detail.c_str(), r.failure.time_s);
}

TEST(Experiment, TheSameSeedGivesTheSameTrialsWithAnyThreadCount) {
  ExperimentOptions e;
  e.strategies = {Strategy::kStatic};
  e.trials = 2;
  e.seed = 11;
  e.threads = 1;
  const ExperimentResult one = RunExperiment(e, PaperWeights());
  e.threads = 2;
  ::foothold::testing::ProgressRecorder recorder;  // called from both threads, serialised
  e.progress = recorder.Callback();
  const ExperimentResult two = RunExperiment(e, PaperWeights());
  EXPECT_EQ(recorder.Stages(), std::vector<std::string>{"trials"});
  recorder.ExpectCountsUpTo("trials", 2);
  ASSERT_EQ(one.trials[0].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const TrialResult& a = one.trials[0][static_cast<std::size_t>(i)];
    const TrialResult& b = two.trials[0][static_cast<std::size_t>(i)];
    EXPECT_EQ(a.index, i);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.step->center_x_m, b.step->center_x_m);
    EXPECT_EQ(a.success, b.success);
    EXPECT_EQ(a.failure.cause, b.failure.cause);
    EXPECT_EQ(a.failure.detail, b.failure.detail);
    EXPECT_EQ(a.sim_time_s, b.sim_time_s);
    EXPECT_EQ(a.distance_m, b.distance_m);
    EXPECT_EQ(a.swings, b.swings);
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.max_abs_roll_deg, b.max_abs_roll_deg);
  }
  EXPECT_EQ(SummaryToJson(one.summaries[0]).dump(), SummaryToJson(two.summaries[0]).dump());
  const nlohmann::ordered_json j = SummaryToJson(one.summaries[0]);
  EXPECT_EQ(j["strategy"], "static");
  EXPECT_EQ(j["trials"], 2);
  EXPECT_TRUE(j["ci95"].is_array());
  EXPECT_EQ(j["by_cause"].size(), 4u);
}

// Shard 1 of 2 runs trials 1 and 3 of the whole experiment, each the same to the bit.
TEST(Experiment, AShardRunsEveryNthTrialAsTheWholeRunDoes) {
  ExperimentOptions e;
  e.strategies = {Strategy::kStatic};
  e.trials = 4;
  e.seed = 11;
  e.threads = 2;
  e.flat_ground = true;
  e.trial.map_source = MapSource::kExact;
  const ExperimentResult whole = RunExperiment(e, PaperWeights());
  e.shard = {1, 2};
  const ExperimentResult shard = RunExperiment(e, PaperWeights());
  ASSERT_EQ(shard.trials[0].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const TrialResult& t = shard.trials[0][k];
    EXPECT_EQ(t.index, static_cast<int>(2 * k + 1));
    EXPECT_EQ(TrialToJson(t).dump(), TrialToJson(whole.trials[0][2 * k + 1]).dump());
  }
  e.shard = {0, 5};  // more shards than trials
  EXPECT_THROW(RunExperiment(e, PaperWeights()), InputError);
}

}  // namespace
}  // namespace foothold
