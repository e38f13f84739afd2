// The tree ensemble of a boosted ranker (its evaluation and validation) and the boosted weights
// file: round trip, the cost's sign, and every bad input named.
#include "foothold/planning/tree_ensemble.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/planning/cost_weights.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::ScratchPath;

TreeNode Split(int feature, float threshold, int left, int right, bool missing_left = true) {
  TreeNode n;
  n.feature = feature;
  n.threshold = threshold;
  n.left = left;
  n.right = right;
  n.missing_left = missing_left;
  return n;
}

TreeNode Leaf(float value) {
  TreeNode n;
  n.value = value;
  return n;
}

// Tree A: x0 < 1 ? (x1 < -2 ? 0.5 : 0.25) : -1; tree B: x1 < 0 ? 2 : 3 (missing right).
TreeEnsemble HandBuilt(int features = 3) {
  TreeEnsemble e;
  e.feature_count = features;
  e.base_score = 0.5F;
  Tree a;
  a.nodes = {Split(0, 1.0F, 1, 2), Split(1, -2.0F, 3, 4), Leaf(-1.0F), Leaf(0.5F), Leaf(0.25F)};
  Tree b;
  b.nodes = {Split(1, 0.0F, 1, 2, /*missing_left=*/false), Leaf(2.0F), Leaf(3.0F)};
  e.trees = {a, b};
  return e;
}

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

template <typename Fn>
void ExpectInputError(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
    }
  }
}

TEST(TreeEnsemble, EvaluateFollowsTheSplitsAnalytically) {
  const TreeEnsemble e = HandBuilt();
  EXPECT_NO_THROW(e.Validate("hand-built", 3));
  // x0 < 1, x1 < -2: 0.5 + 0.5 + 2.
  EXPECT_EQ(e.Evaluate(Vec({0.0, -3.0, 7.0})), 3.0);
  // x0 < 1, -2 <= x1 < 0: 0.5 + 0.25 + 2.
  EXPECT_EQ(e.Evaluate(Vec({0.0, -1.0, 7.0})), 2.75);
  // x0 >= 1, x1 >= 0: 0.5 - 1 + 3.
  EXPECT_EQ(e.Evaluate(Vec({1.0, 0.0, 7.0})), 2.5);
  // The threshold itself goes right (x < threshold goes left).
  EXPECT_EQ(e.Evaluate(Vec({1.0, -2.0, 0.0})), 0.5 - 1.0 + 2.0);
  // No trees: the base score.
  TreeEnsemble empty;
  empty.feature_count = 3;
  empty.base_score = -0.25F;
  EXPECT_EQ(empty.Evaluate(Vec({1.0, 2.0, 3.0})), -0.25);
  EXPECT_EQ(e.node_count(), 8U);
  EXPECT_EQ(e.depth(), 2);
}

TEST(TreeEnsemble, FeaturesAreComparedAsFloat32LikeXgboost) {
  const TreeEnsemble e = HandBuilt();
  // 1 - 1e-12 is below the threshold 1 as a double but rounds to 1.0f: not less, so right.
  EXPECT_EQ(e.Evaluate(Vec({1.0 - 1e-12, 0.0, 0.0})), 0.5 - 1.0 + 3.0);
  // The largest float below 1 is less: left.
  const double below = static_cast<double>(std::nextafter(1.0F, 0.0F));
  EXPECT_EQ(e.Evaluate(Vec({below, 0.0, 0.0})), 0.5 + 0.25 + 3.0);
}

TEST(TreeEnsemble, NanGoesToTheMissingSide) {
  const TreeEnsemble e = HandBuilt();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Tree A's root sends NaN left, its node 1 left: 0.5; tree B sends NaN right: 3.
  EXPECT_EQ(e.Evaluate(Vec({nan, nan, 0.0})), 0.5 + 0.5 + 3.0);
}

// A random tree of at most `depth` levels below the root (preorder: children after parents),
// splitting on features below `features` at thresholds in [-1, 1].
int AddRandomSubtree(Tree& tree, int depth, int features, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> unit(-1.0F, 1.0F);
  const int index = static_cast<int>(tree.nodes.size());
  if (depth == 0 || unit(rng) < -0.4F) {
    tree.nodes.push_back(Leaf(unit(rng)));
    return index;
  }
  tree.nodes.push_back(Split(std::uniform_int_distribution<int>(0, features - 1)(rng), unit(rng),
                             -1, -1, unit(rng) < 0.0F));
  const int left = AddRandomSubtree(tree, depth - 1, features, rng);
  const int right = AddRandomSubtree(tree, depth - 1, features, rng);
  tree.nodes[static_cast<std::size_t>(index)].left = left;
  tree.nodes[static_cast<std::size_t>(index)].right = right;
  return index;
}

TreeEnsemble RandomEnsemble(int trees, int depth, int features, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TreeEnsemble e;
  e.feature_count = features;
  e.base_score = 0.5F;
  for (int t = 0; t < trees; ++t) {
    Tree tree;
    AddRandomSubtree(tree, depth, features, rng);
    e.trees.push_back(std::move(tree));
  }
  return e;
}

// Feature-major vectors that meet the thresholds of `e` exactly, just below them as doubles
// (equal as float32), NaN, infinities and random values.
std::vector<double> TestVectors(const TreeEnsemble& e, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> thresholds;
  for (const Tree& t : e.trees) {
    for (const TreeNode& n : t.nodes) {
      if (!n.is_leaf()) thresholds.push_back(n.threshold);
    }
  }
  if (thresholds.empty()) thresholds.push_back(0.0F);
  std::uniform_int_distribution<std::size_t> pick(0, thresholds.size() - 1);
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> unit(-1.5, 1.5);
  std::vector<double> x(static_cast<std::size_t>(e.feature_count) * count);
  for (double& v : x) {
    switch (kind(rng)) {
      case 0: v = std::numeric_limits<double>::quiet_NaN(); break;
      case 1: v = kind(rng) < 5 ? std::numeric_limits<double>::infinity() : -1e300; break;
      case 2: v = static_cast<double>(thresholds[pick(rng)]); break;
      case 3: v = static_cast<double>(thresholds[pick(rng)]) - 1e-12; break;
      default: v = unit(rng);
    }
  }
  return x;
}

TEST(FlatTreeEnsemble, ScoresEqualEvaluateBitForBit) {
  // Depth 0 (lone leaves) to 7 (beyond kMaxFlatTreeDepth: one vector at a time); trees of
  // every shape (leaves at any level); 150 vectors: two whole blocks of 64 and a partial one.
  for (const int depth : {0, 1, 2, 3, kMaxFlatTreeDepth, kMaxFlatTreeDepth + 1}) {
    const TreeEnsemble e = RandomEnsemble(60, depth, 17, 2019 + depth);
    ASSERT_NO_THROW(e.Validate("random", 17));
    const std::size_t count = 150, stride = 151;
    std::vector<double> x = TestVectors(e, stride, 7 + depth);
    std::vector<double> scores(count);
    FlatTreeEnsemble(e).Evaluate(x.data(), stride, count, scores.data());
    int differ = 0;
    for (std::size_t c = 0; c < count; ++c) {
      std::vector<double> v(17);
      for (std::size_t f = 0; f < 17; ++f) v[f] = x[f * stride + c];
      const double expected = e.Evaluate(v.data(), 17);
      if (std::memcmp(&expected, &scores[c], sizeof(double)) != 0) ++differ;
    }
    EXPECT_EQ(differ, 0) << "depth " << depth << " (" << e.depth() << ")";
  }
}

TEST(FlatTreeEnsemble, HandBuiltTreesAnalytically) {
  const TreeEnsemble e = HandBuilt();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Feature-major: vectors (0, -3, 7), (1 - 1e-12, 0, 0) and (NaN, NaN, 0).
  const std::vector<double> x = {0.0, 1.0 - 1e-12, nan, -3.0, 0.0, nan, 7.0, 0.0, 0.0};
  std::vector<double> scores(3);
  FlatTreeEnsemble(e).Evaluate(x.data(), 3, 3, scores.data());
  EXPECT_EQ(scores[0], 3.0);
  EXPECT_EQ(scores[1], 0.5 - 1.0 + 3.0);
  EXPECT_EQ(scores[2], 0.5 + 0.5 + 3.0);
}

TEST(TreeEnsemble, ValidateNamesTheTreeAndNode) {
  auto expect = [](const std::function<void(TreeEnsemble&)>& edit,
                   const std::vector<std::string>& parts) {
    TreeEnsemble e = HandBuilt();
    edit(e);
    ExpectInputError([&] { e.Validate("model 'm'", 3); }, parts);
  };
  expect([](TreeEnsemble& e) { e.trees[1].nodes[0].feature = 3; },
         {"model 'm' tree 1 node 0", "feature 3", "[0, 3)"});
  expect([](TreeEnsemble& e) { e.trees[0].nodes[1].left = 1; },
         {"tree 0 node 1", "child 1", "after its parent"});  // a cycle
  expect([](TreeEnsemble& e) { e.trees[0].nodes[1].right = 0; }, {"tree 0 node 1", "child 0"});
  expect([](TreeEnsemble& e) { e.trees[0].nodes[0].right = 5; },
         {"tree 0 node 0", "child 5"});  // out of range
  expect([](TreeEnsemble& e) { e.trees[0].nodes[1].right = 2; },
         {"tree 0 node 2", "more than one node"});  // node 2 shared, node 4 orphaned
  expect([](TreeEnsemble& e) { e.trees[0].nodes[1].right = 3; },
         {"tree 0 node 1", "the same node 3 as both children"});
  expect([](TreeEnsemble& e) { e.trees[0].nodes.push_back(Leaf(1.0F)); },
         {"tree 0 node 5", "not reachable"});
  expect([](TreeEnsemble& e) { e.trees[0].nodes[3].value = std::nanf(""); },
         {"tree 0 node 3", "non-finite leaf"});
  expect(
      [](TreeEnsemble& e) { e.trees[0].nodes[4].value = std::numeric_limits<float>::infinity(); },
      {"tree 0 node 4", "non-finite leaf"});
  expect([](TreeEnsemble& e) { e.trees[1].nodes[0].threshold = std::nanf(""); },
         {"tree 1 node 0", "non-finite threshold"});
  expect([](TreeEnsemble& e) { e.trees[1].nodes.clear(); }, {"empty tree 1"});
  expect([](TreeEnsemble& e) { e.base_score = std::nanf(""); }, {"model 'm'", "base_score"});
  expect([](TreeEnsemble& e) { e.feature_count = 4; }, {"feature count of 4", "[1, 3]"});
  expect([](TreeEnsemble& e) { e.trees.resize(kMaxTrees + 1, e.trees[1]); },
         {"2001 trees", "limit of 2000"});
  // A chain deeper than kMaxTreeDepth.
  expect(
      [](TreeEnsemble& e) {
        Tree chain;
        for (int d = 0; d <= kMaxTreeDepth; ++d) {
          const int at = static_cast<int>(chain.nodes.size());
          chain.nodes.push_back(Split(0, 0.0F, at + 1, at + 2));
          chain.nodes.push_back(Leaf(0.0F));
        }
        // Fix up: node 2k's right child is the leaf 2k + 1, its left the next split 2k + 2.
        for (std::size_t i = 0; i < chain.nodes.size(); i += 2) {
          chain.nodes[i].left = static_cast<int>(i) + 2;
          chain.nodes[i].right = static_cast<int>(i) + 1;
        }
        chain.nodes.push_back(Leaf(0.0F));
        e.trees.push_back(chain);
      },
      {"tree 2 is deeper than the limit of 12"});
}

// A boosted model of the paper set: the hand-built ensemble shape per leg, feature indices
// within the 11 features, distinct values per leg.
CostWeights BoostedPaperModel() {
  PerLeg<TreeEnsemble> trees;
  for (Leg leg : kAllLegs) {
    TreeEnsemble e = HandBuilt(kFeatureCount);
    e.trees[0].nodes[2].value = -1.0F - static_cast<float>(LegIndex(leg));
    e.trees[1].nodes[0].threshold = 0.1F;  // not a short double: round trip of a float32
    e.base_score = 0.5F;
    trees[leg] = e;
  }
  CostWeights w = CostWeights::Boosted(FeatureSet::Paper(), trees);
  w.source = "test";
  w.units = "raw";
  w.training = {{"model", "boosted"}};
  return w;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(BoostedWeights, CostIsTheNegatedScoreInBothForms) {
  const CostWeights w = BoostedPaperModel();
  ASSERT_TRUE(w.is_boosted());
  EXPECT_EQ(w.model_name(), "boosted");
  FeatureVector xi = FeatureVector::Zero();
  xi(0) = 2.0;  // tree A right: -1 - leg index; tree B (x1 = 0 < 0.1) left: 2
  for (Leg leg : kAllLegs) {
    const double score = 0.5 + (-1.0 - LegIndex(leg)) + 2.0;
    EXPECT_EQ(w.boosted->values()[LegIndex(leg)].Evaluate(Eigen::VectorXd(xi)), score);
    EXPECT_EQ(w.Cost(leg, Eigen::VectorXd(xi)), -score) << LegName(leg);
    EXPECT_EQ(w.Cost(leg, CandidateValues{&xi, nullptr}), -score) << LegName(leg);
  }
  // A better-scored candidate has the lower cost.
  FeatureVector better = FeatureVector::Zero();  // tree A left-left: 0.5; B left: 2
  better(1) = -3.0;
  EXPECT_LT(w.Cost(Leg::kLF, CandidateValues{&better, nullptr}),
            w.Cost(Leg::kLF, CandidateValues{&xi, nullptr}));
  // Linear weights are unchanged: W^T xi.
  const CostWeights paper = PaperWeights();
  EXPECT_FALSE(paper.is_boosted());
  EXPECT_EQ(paper.Cost(Leg::kLF, Eigen::VectorXd(xi)), 2.0 * paper.ForLeg(Leg::kLF)(0));
}

TEST(BoostedWeights, ExtendedSetEvaluatesTheLegFeatures) {
  const FeatureSet& set = FeatureSet::Extended();
  PerLeg<TreeEnsemble> trees;
  for (Leg leg : kAllLegs) {
    TreeEnsemble e;
    e.feature_count = set.size();
    Tree t;
    // Split on the last feature (a leg feature).
    t.nodes = {Split(set.size() - 1, 0.05F, 1, 2), Leaf(1.0F), Leaf(-1.0F)};
    e.trees = {t};
    trees[leg] = e;
  }
  const CostWeights w = CostWeights::Boosted(set, trees);
  const FeatureVector xi = FeatureVector::Zero();
  LegFeatures legs;
  const CandidateValues c{&xi, &legs};
  const Eigen::VectorXd values = set.Values(c);
  const double expected = -trees[Leg::kRB].Evaluate(values);
  EXPECT_EQ(w.Cost(Leg::kRB, c), expected);
  EXPECT_EQ(w.Cost(Leg::kRB, values), expected);
}

TEST(BoostedWeights, CostsEqualCostForEveryCandidate) {
  const FeatureSet& set = FeatureSet::Extended();
  PerLeg<TreeEnsemble> trees;
  for (const Leg leg : kAllLegs) {
    trees[leg] = RandomEnsemble(40, 2, set.size(), 11 + static_cast<std::uint64_t>(LegIndex(leg)));
  }
  const CostWeights boosted = CostWeights::Boosted(set, trees);
  CostWeights linear = CostWeights::Zero(set);
  for (const Leg leg : kAllLegs) linear.ForLeg(leg).setLinSpaced(-1.0, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<FeatureVector> xi(70);
  std::vector<LegFeatures> legs(70);
  std::vector<CandidateValues> c;
  for (std::size_t k = 0; k < xi.size(); ++k) {
    for (int f = 0; f < kFeatureCount; ++f) xi[k](f) = unit(rng);
    legs[k].stance_clearance_m = 0.02 * unit(rng);
    legs[k].reach_margin_deg = 30.0 * unit(rng);
    legs[k].edge_distance_ahead_m = unit(rng);
    legs[k].support.area_m2 = unit(rng);
    legs[k].support.com_margin_m = unit(rng);
    c.push_back({&xi[k], &legs[k]});
  }
  for (const CostWeights* w : std::vector<const CostWeights*>{&boosted, &linear}) {
    for (const Leg leg : kAllLegs) {
      std::vector<double> costs(c.size());
      w->Costs(leg, c, costs.data());
      for (std::size_t k = 0; k < c.size(); ++k) {
        EXPECT_EQ(costs[k], w->Cost(leg, c[k]))
            << w->model_name() << " " << LegName(leg) << " " << k;
      }
    }
  }
}

TEST(BoostedWeights, FileRoundTripIsBitExact) {
  const CostWeights w = BoostedPaperModel();
  const std::string path = ScratchPath("boosted.json");
  SaveWeights(path, w);
  const CostWeights back = LoadWeights(path);
  ASSERT_TRUE(back.is_boosted());
  EXPECT_EQ(*back.boosted, *w.boosted);
  EXPECT_EQ(&back.feature_set(), &FeatureSet::Paper());
  EXPECT_EQ(back.source, "test");
  EXPECT_EQ(back.units, "raw");
  EXPECT_EQ(back.training, w.training);
  // Written again: the same bytes.
  const std::string text = ReadWholeFile(path, "weights file", kMaxWeightsFileBytes);
  EXPECT_EQ(WeightsToText(back), text);
  // The keys in order, each tree's nodes on one line.
  EXPECT_EQ(text.rfind("{\n  \"model\": \"boosted\",\n  \"version\": 1,\n  \"features\": [", 0), 0U)
      << text.substr(0, 200);
  EXPECT_NE(text.find("\"nodes\": [[0,1.0,1,2,true],[1,-2.0,3,4,true],[-1.0],[0.5],[0.25]]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[1,0.10000000149011612,1,2,false]"), std::string::npos);
}

TEST(BoostedWeights, LinearFilesAreWrittenAsBefore) {
  const CostWeights paper = PaperWeights();
  const std::string text = WeightsToText(paper);
  EXPECT_EQ(text, WeightsToJson(paper).dump(2) + "\n");
  EXPECT_EQ(text.find("\"model\""), std::string::npos);
  EXPECT_EQ(text.rfind("{\n  \"features\": [", 0), 0U);
  // "model": "linear" is accepted as the same thing.
  nlohmann::json j = WeightsToJson(paper);
  j["model"] = "linear";
  const CostWeights back = WeightsFromJson(j, "explicit linear");
  EXPECT_FALSE(back.is_boosted());
  EXPECT_EQ(back.legs, paper.legs);
}

// The boosted model's text with `edit` applied to its JSON.
std::string EditedBoosted(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(WeightsToText(BoostedPaperModel()));
  edit(j);
  return j.dump(1);
}

TEST(BoostedWeights, BadFilesNameTheFileLegTreeAndNode) {
  const std::string path = ScratchPath("bad-boosted.json");
  const std::string file = "weights '" + path + "'";
  auto check = [&](const std::function<void(nlohmann::json&)>& edit,
                   std::vector<std::string> parts) {
    WriteText(path, EditedBoosted(edit));
    parts.insert(parts.begin(), file);
    ExpectInputError([&] { return LoadWeights(path); }, parts);
  };
  check([](nlohmann::json& j) { j["version"] = 2; }, {"version 2", "reads version 1"});
  check([](nlohmann::json& j) { j.erase("version"); }, {"without a \"version\""});
  check([](nlohmann::json& j) { j["model"] = "forest"; },
        {"model \"forest\"", "\"linear\" or \"boosted\""});
  // Another feature set's names (the extended set's first 12 are no set).
  check([](nlohmann::json& j) { j["features"].push_back("stance_clearance"); },
        {"no set's order", "reach_margin"});
  // A split on a feature the set does not have (trees of a larger set).
  check([](nlohmann::json& j) { j["legs"]["RF"]["trees"][1]["nodes"][0][0] = 11; },
        {"leg RF tree 1 node 0", "feature 11", "[0, 11)"});
  check([](nlohmann::json& j) { j["legs"]["LB"]["trees"][0]["nodes"][0][3] = 9; },
        {"leg LB tree 0 node 0", "child 9"});
  check([](nlohmann::json& j) { j["legs"]["LB"]["trees"][0]["nodes"][1][2] = 0; },
        {"leg LB tree 0 node 1", "child 0"});  // a cycle back to the root
  check([](nlohmann::json& j) { j["legs"]["RB"]["trees"][0]["nodes"][3][0] = 1e39; },
        {"leg RB tree 0 node 3", "leaf value", "finite float32"});
  check([](nlohmann::json& j) { j["legs"]["RB"]["trees"][0]["nodes"][3][0] = nullptr; },
        {"leg RB tree 0 node 3", "leaf value null"});
  check([](nlohmann::json& j) { j["legs"]["LF"]["trees"][0]["nodes"][0][4] = 1; },
        {"leg LF tree 0 node 0", "missing_left 1"});
  check([](nlohmann::json& j) { j["legs"]["LF"]["trees"][0]["nodes"][0][0] = 0.5; },
        {"leg LF tree 0 node 0", "feature 0.5", "not an integer"});
  check(
      [](nlohmann::json& j) {
        j["legs"]["LF"]["trees"][0]["nodes"][2] = {1, 2};
      },
      {"leg LF tree 0 node 2", "not a leaf [value] or a split"});
  check(
      [](nlohmann::json& j) {
        j["legs"]["LF"]["trees"][0] = {{"leaves", 1}};
      },
      {"leg LF tree 0", "\"nodes\" array"});
  check([](nlohmann::json& j) { j["legs"]["LF"].erase("base_score"); },
        {"leg LF", "no \"base_score\""});
  check([](nlohmann::json& j) { j["legs"]["LF"] = {0.1, 0.2}; }, {"leg LF", "not an object"});
  check([](nlohmann::json& j) { j["legs"].erase("RB"); }, {"no trees for leg RB"});
  // A truncated file.
  const std::string text = WeightsToText(BoostedPaperModel());
  WriteText(path, text.substr(0, text.size() / 2));
  ExpectInputError([&] { return LoadWeights(path); }, {"weights file '" + path + "'"});
  // NaN is no JSON number.
  std::string nan_text = text;
  nan_text.replace(nan_text.find("[0.5]"), 5, "[NaN]");
  WriteText(path, nan_text);
  ExpectInputError([&] { return LoadWeights(path); }, {"weights file '" + path + "'"});
}

}  // namespace
}  // namespace foothold
