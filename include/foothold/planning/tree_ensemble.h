#pragma once
/// @file
/// A gradient-boosted tree ensemble, the score of one leg's boosted ranker (docs/LEARNING.md,
/// "The boosted ranker"): score(xi) = base_score + the sum over trees of the leaf xi reaches. The
/// evaluation is this project's own and needs no library; training is in
/// foothold/learning/boosted_ranker.h (XGBoost). Higher scores rank a candidate better, so the
/// foothold cost of a boosted model is -score (CostWeights::Cost).
///
/// The arithmetic is XGBoost's (1.7, its CPU predictor), so that a converted model gives the
/// same scores bit for bit: thresholds, leaves and the sum are float32, a feature is rounded to
/// float32 before it is compared, and a split sends x to the left child when x < threshold (a NaN
/// feature goes to the node's missing side).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace foothold {

/// Most trees one ensemble may hold. A trained ensemble has BoostedRankerOptions::trees (default
/// 1000, at most this); the bound keeps a wrong file from taking unbounded memory and time.
inline constexpr std::size_t kMaxTrees = 2000;
/// Deepest tree accepted: edges from the root to the deepest leaf (a lone leaf has depth 0).
/// XGBoost's own default is 6; the training options allow at most this.
inline constexpr int kMaxTreeDepth = 12;
/// Most nodes one tree may hold: a full binary tree of depth kMaxTreeDepth.
inline constexpr std::size_t kMaxTreeNodes = (std::size_t{1} << (kMaxTreeDepth + 1)) - 1;
/// Most nodes all the trees of one ensemble may hold together (1,048,576). The default 1000 trees
/// of depth 2 have at most 7,000, 2000 of depth 6 at most 254,000; the bound keeps a file within
/// kMaxTrees x kMaxTreeNodes (16 million nodes of 24 bytes) from taking 390 MB per leg.
inline constexpr std::size_t kMaxEnsembleNodes = std::size_t{1} << 20;

/// One node of a tree. A node is a leaf when `feature` is kLeafFeature.
struct TreeNode {
  /// `feature` of a leaf.
  static constexpr int kLeafFeature = -1;
  /// Index of the split feature in the ensemble's feature vector; kLeafFeature for a leaf.
  int feature{kLeafFeature};
  /// Split threshold (float32, as XGBoost's): x < threshold goes to `left`.
  float threshold{0.0F};
  /// Index of the left child in the tree's node array (splits only).
  int left{-1};
  /// Index of the right child in the tree's node array (splits only).
  int right{-1};
  /// Where a NaN feature goes: the left child when true, else the right one (splits only).
  bool missing_left{true};
  /// The leaf's value, added to the score (leaves only).
  float value{0.0F};

  /// True for a leaf.
  bool is_leaf() const { return feature == kLeafFeature; }
  /// Exact equality of every field.
  bool operator==(const TreeNode&) const = default;
};

/// One regression tree as a flat node array; node 0 is the root.
struct Tree {
  /// The nodes; every child index is greater than its parent's (so there is no cycle) and every
  /// node but the root is the child of exactly one node.
  std::vector<TreeNode> nodes;

  /// Exact equality of the nodes.
  bool operator==(const Tree&) const = default;
};

/// A tree ensemble over a feature vector of `feature_count` values.
struct TreeEnsemble {
  /// Size of the feature vector the trees split on.
  int feature_count{0};
  /// The score before any tree (XGBoost's base_score; float32 as there).
  float base_score{0.0F};
  /// The trees, summed in this order.
  std::vector<Tree> trees;

  /// base_score + the sum over trees of the value of the leaf `xi` reaches, summed in float32 in
  /// tree order (XGBoost's predictor). No allocation. Precondition (checked):
  /// xi.size() == feature_count. Assumes a valid ensemble (Validate).
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const;
  /// The same score of a feature vector given as `count` values at `xi`.
  double Evaluate(const double* xi, int count) const;

  /// Total number of nodes of all trees.
  std::size_t node_count() const;
  /// Depth of the deepest tree (0 for none or lone leaves).
  int depth() const;

  /// Throws InputError naming `where` (and the tree and node) unless: feature_count is in
  /// [1, `max_features`]; there are at most kMaxTrees trees of 1..kMaxTreeNodes nodes, at most
  /// kMaxEnsembleNodes in all; base_score, thresholds and leaf values are finite; every split's
  /// feature lies in [0, feature_count); its children are greater than its own index and less
  /// than the node count; every node but the root is a child exactly once; no tree is deeper than
  /// kMaxTreeDepth.
  void Validate(std::string_view where, int max_features) const;

  /// Exact equality of every field.
  bool operator==(const TreeEnsemble&) const = default;
};

/// Deepest ensemble FlatTreeEnsemble lays out as perfect trees: 6, XGBoost's default depth (a
/// perfect tree of depth 6 has 63 splits and 64 leaves). Deeper ensembles it scores one vector at
/// a time (TreeEnsemble::Evaluate).
inline constexpr int kMaxFlatTreeDepth = 6;

/// A TreeEnsemble laid out for scoring many feature vectors at once (docs/LEARNING.md, "The
/// boosted ranker"): every tree padded to a perfect tree of the ensemble's depth (a leaf above
/// the deepest level repeated under splits whose two sides hold the same value, so every vector
/// reaches the value it reaches in the tree), the splits and leaves in flat arrays, and the trees
/// added one after the other over a block of vectors, every split compared for all vectors of the
/// block and the leaves chosen by selects, without branches. Each score is summed in float32 in
/// tree order with the features rounded to float32, as TreeEnsemble::Evaluate: the same scores
/// bit for bit.
class FlatTreeEnsemble {
 public:
  /// Lays out `ensemble`. Precondition: a valid ensemble (TreeEnsemble::Validate).
  explicit FlatTreeEnsemble(const TreeEnsemble& ensemble);

  int feature_count() const { return feature_count_; }

  /// scores[c] = ensemble.Evaluate(vector c) for c < count, the feature f of vector c at
  /// x[f * stride + c] (feature-major). Precondition (checked): stride >= count.
  void Evaluate(const double* x, std::size_t stride, std::size_t count, double* scores) const;

 private:
  int feature_count_{0};
  int depth_{0};
  float base_score_{0.0F};
  std::size_t trees_{0};
  std::vector<int> feature_;                 // per tree 2^depth - 1 splits, heap order
  std::vector<float> threshold_;             // the same
  std::vector<unsigned char> missing_left_;  // the same
  std::vector<float> leaf_;                  // per tree 2^depth leaves, left to right
  std::optional<TreeEnsemble> deep_;         // deeper than kMaxFlatTreeDepth: the ensemble
};

}  // namespace foothold
