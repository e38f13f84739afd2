// Drawing training groups (Section 5.1) and the whole labelling run on the training terrain.
#include "foothold/learning/training_groups.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>  // std::remove
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "foothold/base/error.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/learning/label_group.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold_testing/function_maps.h"
#include "foothold_testing/progress_recorder.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

// The training terrain of Fig. 7 (seed 7) mapped at 1 cm, shared by the tests of this file.
const ElevationMap& TrainingMap() {
  static const ElevationMap map = [] {
    const auto terrain = MakeTrainingTerrain(7);
    SampleOptions sample;
    sample.seed = 11;
    MapOptions options;
    options.origin = Eigen::Vector2d(terrain->extent()[0], terrain->extent()[2]);
    return BuildElevationMap(SampleTerrain(*terrain, sample), options, "training terrain").map;
  }();
  return map;
}

const FeatureMap& TrainingFeatures() {
  static const FeatureMap features = ComputeFeatureMapFast(TrainingMap());
  return features;
}

bool SameGroups(const std::vector<TrainingGroup>& a, const std::vector<TrainingGroup>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t g = 0; g < a.size(); ++g) {
    if (a[g].leg != b[g].leg || a[g].pose.p_W_center != b[g].pose.p_W_center ||
        a[g].pose.heading_rad != b[g].pose.heading_rad || a[g].cells != b[g].cells) {
      return false;
    }
    for (int k = 0; k < kGroupSize; ++k) {
      if (a[g].features[static_cast<std::size_t>(k)] !=
          b[g].features[static_cast<std::size_t>(k)]) {
        return false;
      }
    }
  }
  return true;
}

TEST(TrainingGroups, DrawsNPerLegOfDistinctSelectableCellsInsideTheRectangle) {
  const RobotModel model;
  TrainingGroupOptions options;
  options.groups_per_leg = 30;
  options.seed = 3;
  const TrainingGroupSet set =
      GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  ASSERT_EQ(set.groups.size(), 120u);
  EXPECT_EQ(set.stats.poses_kept, 30);
  EXPECT_EQ(set.stats.poses_drawn, set.stats.poses_kept + set.stats.rejected_off_map +
                                       set.stats.rejected_unmapped + set.stats.rejected_candidates);
  const GridGeometry& grid = TrainingMap().geometry();
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const TrainingGroup& group = set.groups[g];
    // The four groups of a pose are consecutive, LF, RF, LB, RB.
    EXPECT_EQ(group.leg, kAllLegs[g % 4]);
    EXPECT_EQ(group.pose.p_W_center, set.groups[g - g % 4].pose.p_W_center);
    EXPECT_GE(RadToDeg(group.pose.heading_rad), -180.0);
    EXPECT_LT(RadToDeg(group.pose.heading_rad), 180.0);
    EXPECT_TRUE(internal::RobotInsideGrid(model, grid, group.pose, options.selection));
    EXPECT_DOUBLE_EQ(group.body_z_W, BodyHeightOverMap(model, TrainingMap(), group.pose));
    EXPECT_EQ(group.p_W_default, DefaultFoothold(model, group.pose, group.leg));
    EXPECT_EQ(group.p_W_feet, DefaultFootholds(model, group.pose));
    const auto region =
        CandidateRegionCells(grid, group.p_W_default, group.pose.heading_rad, options.selection);
    std::set<std::pair<int, int>> seen;
    for (int k = 0; k < kGroupSize; ++k) {
      const CellIndex c = group.cells[static_cast<std::size_t>(k)];
      EXPECT_TRUE(seen.insert({c.i, c.j}).second) << "duplicate candidate";
      EXPECT_NE(std::find(region.begin(), region.end(), c), region.end());
      EXPECT_EQ(group.p_W_candidates[static_cast<std::size_t>(k)], grid.CellCenter(c));
      const auto xi = ComputeFeatureVector(TrainingMap(), TrainingFeatures(), c, group.p_W_default,
                                           group.pose.heading_rad);
      ASSERT_TRUE(xi.has_value());
      EXPECT_EQ(*xi, group.features[static_cast<std::size_t>(k)]);
      EXPECT_LE((*xi)[kCurvature2cm], 0.16);
      EXPECT_LE((*xi)[kCurvature5cm], 0.16);
      const Eigen::Vector2d p = grid.CellCenter(c);
      EXPECT_TRUE(LegIkWorld(model, group.leg, group.pose, group.body_z_W,
                             Eigen::Vector3d(p.x(), p.y(), *TrainingMap().elevation(c)))
                      .ok());
    }
  }
}

TEST(TrainingGroups, SameSeedSameGroupsOtherSeedOtherGroups) {
  const RobotModel model;
  TrainingGroupOptions options;
  options.groups_per_leg = 8;
  options.seed = 21;
  const auto a = GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  const auto b = GenerateTrainingGroups(model, TrainingMap(), options);  // own feature map
  EXPECT_TRUE(SameGroups(a.groups, b.groups));
  options.seed = 22;
  const auto c = GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  EXPECT_FALSE(SameGroups(a.groups, c.groups));
}

TEST(TrainingGroups, ValidPoolAlsoDrawsCellsTheSelectionExcludes) {
  // On the training terrain's block edges some valid cells are too curved; the selectable pool
  // skips them, the valid pool may draw them.
  const RobotModel model;
  TrainingGroupOptions options;
  options.groups_per_leg = 60;
  options.seed = 5;
  const auto selectable =
      GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  EXPECT_GT(selectable.stats.cells_curvature, 0);
  options.pool = CandidatePool::kAllValid;
  const auto valid = GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  EXPECT_EQ(valid.stats.cells_curvature, 0);
  EXPECT_EQ(valid.stats.cells_unreachable, 0);
  int curved = 0;
  for (const TrainingGroup& g : valid.groups) {
    for (const FeatureVector& xi : g.features) {
      if (xi[kCurvature2cm] > 0.16 || xi[kCurvature5cm] > 0.16) ++curved;
    }
  }
  EXPECT_GT(curved, 0);
}

TEST(TrainingGroups, FixedHeadingRange) {
  const RobotModel model;
  TrainingGroupOptions options;
  options.groups_per_leg = 5;
  options.heading_min_deg = options.heading_max_deg = 30.0;
  const auto set = GenerateTrainingGroups(model, TrainingMap(), options, &TrainingFeatures());
  for (const TrainingGroup& g : set.groups) EXPECT_DOUBLE_EQ(g.pose.heading_rad, DegToRad(30.0));
}

TEST(TrainingGroups, MapSmallerThanTheRobotIsAnError) {
  const RobotModel model;
  const ElevationMap small = test::MapOf(test::FunctionTerrain(
      [](double, double) { return 0.0; }, Eigen::Vector4d(0.0, 0.8, 0.0, 0.8)));
  TrainingGroupOptions options;
  options.groups_per_leg = 3;
  options.max_draws_per_pose = 20;
  try {
    GenerateTrainingGroups(model, small, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot host the robot"), std::string::npos) << e.what();
  }
}

TEST(TrainingGroups, RobotOffTheMapIsAnError) {
  const RobotModel model;
  const ElevationMap map = test::MapOfFunction([](double, double) { return 0.0; });
  const FeatureMap features = ComputeFeatureMapFast(map);
  const std::array<CellIndex, 4> cells{CellIndex{10, 10}, CellIndex{11, 10}, CellIndex{12, 10},
                                       CellIndex{13, 10}};
  // The body centre 0.2 m from the corner puts the back legs' rectangles off the grid.
  EXPECT_THROW(MakeTrainingGroup(model, map, features, BodyPose2{{0.2, 0.2}, 0.0}, Leg::kLF, cells),
               InputError);
  // Wholly outside.
  EXPECT_THROW(MakeTrainingGroup(model, map, features, BodyPose2{{5.0, 5.0}, 0.0}, Leg::kLF, cells),
               InputError);
  // On the map, but a candidate off it.
  const std::array<CellIndex, 4> off{CellIndex{198, 130}, CellIndex{-1, 130}, CellIndex{199, 130},
                                     CellIndex{200, 130}};
  EXPECT_THROW(MakeTrainingGroup(model, map, features, BodyPose2{{1.5, 1.0}, 0.0}, Leg::kLF, off),
               InputError);
}

TEST(TrainingGroups, BadOptionsThrow) {
  TrainingGroupOptions o;
  o.groups_per_leg = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.heading_min_deg = 10.0;
  o.heading_max_deg = 0.0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.selection.mode = SelectionMode::kLine;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_EQ(ParseCandidatePool("valid", "--pool"), CandidatePool::kAllValid);
  EXPECT_THROW(ParseCandidatePool("all", "--pool"), InputError);
}

// ---------------------------------------------------------------------------------------------

ExpertLabelingResult Label(int groups, std::uint64_t seed, double noise,
                           bool paper_exclusions_only = false) {
  ExpertLabelingOptions options;
  if (paper_exclusions_only) {  // no slope or height-spread limit: Section 4.1's alone
    options.groups.selection.max_slope_deg = 90.0;
    options.groups.selection.max_height_spread_m = 1e3;
  }
  options.groups.groups_per_leg = groups;
  options.groups.seed = seed;
  options.noise = noise;
  options.map_path = "training.map";
  static const RobotModel model;
  return RunSyntheticExpert(model, TrainingMap(), options, &TrainingFeatures());
}

TEST(ExpertLabeling, EveryPairIsCountedOnceAndLabelsCarryEveryContextField) {
  const ExpertLabelingResult r = Label(20, 9, 0.0);
  ASSERT_EQ(r.labels.size(), 80u);
  for (const Leg leg : kAllLegs) EXPECT_EQ(r.stats.groups[leg], 20);
  EXPECT_EQ(r.stats.total.pairs(), 80 * 6);
  int per_leg = 0;
  for (const RuleCounts& c : r.stats.legs) per_leg += c.pairs();
  EXPECT_EQ(per_leg, 80 * 6);
  EXPECT_EQ(r.stats.noise_swaps, 0);
  for (std::size_t g = 0; g < r.labels.size(); ++g) {
    const LabelGroup& l = r.labels[g];
    EXPECT_EQ(l.order, r.judgements[g].order);  // no noise: the rules' order
    ASSERT_TRUE(l.map_path && l.p_W_center && l.heading_deg && l.p_W_default && l.p_W_candidates &&
                l.source && l.seed);
    EXPECT_EQ(*l.map_path, "training.map");
    EXPECT_EQ(*l.source, "expert:rules");
    EXPECT_EQ(*l.seed, 9u);
    EXPECT_EQ(*l.p_W_center, r.groups[g].pose.p_W_center);
    EXPECT_DOUBLE_EQ(*l.heading_deg, RadToDeg(r.groups[g].pose.heading_rad));
    EXPECT_EQ(*l.p_W_candidates, r.groups[g].p_W_candidates);
  }
  // The file has every key of docs/LEARNING.md on every line.
  const std::string path = ::foothold::testing::ScratchPath("expert_labels_test.jsonl");
  WriteLabelGroups(path, r.labels);
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    for (const char* key : {"leg", "order", "features", "map", "center", "heading_deg", "default",
                            "candidates", "source", "seed"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    ++lines;
  }
  EXPECT_EQ(lines, 80);
  const auto back = ReadLabelGroups(path);
  ASSERT_EQ(back.size(), 80u);
  EXPECT_EQ(back[7].order, r.labels[7].order);
  EXPECT_EQ(back[7].features[2], r.labels[7].features[2]);
  std::remove(path.c_str());
}

TEST(ExpertLabeling, ProgressCountsPosesThenGroups) {
  ExpertLabelingOptions options;
  options.groups.groups_per_leg = 7;
  options.groups.seed = 4;
  ::foothold::testing::ProgressRecorder recorder;
  options.groups.progress = recorder.Callback();
  const RobotModel model;
  const ExpertLabelingResult r =
      RunSyntheticExpert(model, TrainingMap(), options, &TrainingFeatures());
  EXPECT_EQ(recorder.Stages(), (std::vector<std::string>{"drawing poses", "ordering groups"}));
  recorder.ExpectCountsUpTo("drawing poses", 7);
  recorder.ExpectCountsUpTo("ordering groups", 28);
  // The reports change nothing: the same groups and orders as without them.
  const ExpertLabelingResult plain = Label(7, 4, 0.0);
  EXPECT_TRUE(SameGroups(r.groups, plain.groups));
  for (std::size_t g = 0; g < r.labels.size(); ++g)
    EXPECT_EQ(r.labels[g].order, plain.labels[g].order);
}

TEST(ExpertLabeling, DeterministicAndNoiseOnlyChangesTheOrder) {
  const ExpertLabelingResult a = Label(15, 4, 0.0);
  const ExpertLabelingResult b = Label(15, 4, 0.0);
  const ExpertLabelingResult noisy = Label(15, 4, 1.0);
  const ExpertLabelingResult some = Label(15, 4, 0.3);
  ASSERT_EQ(a.labels.size(), b.labels.size());
  EXPECT_TRUE(SameGroups(a.groups, noisy.groups));
  EXPECT_TRUE(SameGroups(a.groups, some.groups));
  int changed = 0;
  for (std::size_t g = 0; g < a.labels.size(); ++g) {
    EXPECT_EQ(a.labels[g].order, b.labels[g].order);
    const auto& o = a.labels[g].order;
    // p = 1: every adjacent position swaps in turn, the best ends last.
    EXPECT_EQ(noisy.labels[g].order, (std::array<int, 4>{o[1], o[2], o[3], o[0]}));
    if (some.labels[g].order != o) ++changed;
  }
  EXPECT_EQ(noisy.stats.noise_swaps, 3 * 60);
  EXPECT_GT(changed, 0);
  EXPECT_LT(changed, 60);
}

TEST(ExpertLabeling, TerrainRulesDecidePairsOnTheTrainingTerrain) {
  // Flat-topped blocks: slopes (mixed cells), collisions and edges occur, pits never do.
  // The slopes are those of cells straddling a block's edge, which the selection's slope and
  // height-spread limits exclude from the candidates: with only the paper's exclusions the slope
  // rule decides pairs, with the defaults no candidate is steeper than the limit.
  const ExpertLabelingResult paper = Label(40, 12, 0.0, /*paper_exclusions_only=*/true);
  EXPECT_GT(paper.stats.total.decided[static_cast<std::size_t>(ExpertRule::kSlope)], 0);
  const ExpertLabelingResult r = Label(40, 12, 0.0);
  for (const LabelGroup& g : r.labels) {
    for (const auto& xi : g.features) {
      EXPECT_LE(xi[kSlope2cm], SelectionOptions{}.max_slope_deg);
      EXPECT_LE(xi[kSlope5cm], SelectionOptions{}.max_slope_deg);
    }
  }
  const auto& d = r.stats.total.decided;
  auto count = [&](ExpertRule rule) { return d[static_cast<std::size_t>(rule)]; };
  EXPECT_EQ(count(ExpertRule::kShallowPit), 0);
  EXPECT_GT(count(ExpertRule::kCollision), 0);
  EXPECT_GT(count(ExpertRule::kEdge), 0);
  EXPECT_GT(count(ExpertRule::kDistance), 0);
  EXPECT_GT(count(ExpertRule::kFront), 0);
  EXPECT_GT(count(ExpertRule::kSupportTriangle), 0);
  // Distance decides most pairs: four random cells of a 20 cm rectangle rarely lie within 2 cm
  // of the same distance.
  EXPECT_GT(count(ExpertRule::kDistance), r.stats.total.pairs() / 3);
}

}  // namespace
}  // namespace foothold
