#include "foothold/planning/tree_ensemble.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "foothold/base/error.h"
#include "foothold/base/simd.h"

namespace foothold {
namespace {

// The value of the leaf `x` reaches in `tree` (XGBoost's rule: float(x) < threshold goes left,
// NaN to the missing side).
float LeafValue(const Tree& tree, const double* x) {
  const TreeNode* nodes = tree.nodes.data();
  const TreeNode* node = nodes;
  while (!node->is_leaf()) {
    const double v = x[node->feature];
    int next;
    if (std::isnan(v)) {
      next = node->missing_left ? node->left : node->right;
    } else {
      next = static_cast<float>(v) < node->threshold ? node->left : node->right;
    }
    node = nodes + next;
  }
  return node->value;
}

// "tree 3 node 7" (0-based, as in the file).
std::string NodeName(std::size_t tree, std::size_t node) {
  return "tree " + std::to_string(tree) + " node " + std::to_string(node);
}

void ValidateTree(const Tree& tree, std::size_t t, int feature_count, const std::string& where) {
  const std::size_t n = tree.nodes.size();
  if (n == 0) throw InputError(where + " has an empty tree " + std::to_string(t));
  if (n > kMaxTreeNodes) {
    throw InputError(where + " tree " + std::to_string(t) + " has " + std::to_string(n) +
                     " nodes, more than the limit of " + std::to_string(kMaxTreeNodes));
  }
  std::vector<int> parents(n, 0);  // times each node is named as a child
  std::vector<int> depth(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const TreeNode& node = tree.nodes[i];
    if (node.is_leaf()) {
      if (!std::isfinite(node.value)) {
        std::ostringstream msg;
        msg << where << " " << NodeName(t, i) << " has a non-finite leaf value " << node.value;
        throw InputError(msg.str());
      }
      continue;
    }
    if (node.feature < 0 || node.feature >= feature_count) {
      throw InputError(where + " " + NodeName(t, i) + " splits on feature " +
                       std::to_string(node.feature) + ", not in [0, " +
                       std::to_string(feature_count) + ")");
    }
    if (!std::isfinite(node.threshold)) {
      std::ostringstream msg;
      msg << where << " " << NodeName(t, i) << " has a non-finite threshold " << node.threshold;
      throw InputError(msg.str());
    }
    if (node.left == node.right) {
      throw InputError(where + " " + NodeName(t, i) + " has the same node " +
                       std::to_string(node.left) + " as both children");
    }
    for (const int child : {node.left, node.right}) {
      if (child <= static_cast<int>(i) || child >= static_cast<int>(n)) {
        throw InputError(where + " " + NodeName(t, i) + " has child " + std::to_string(child) +
                         ", which must lie in (" + std::to_string(i) + ", " + std::to_string(n) +
                         "): a child comes after its parent, within the tree's " +
                         std::to_string(n) + " nodes");
      }
      const auto c = static_cast<std::size_t>(child);
      if (++parents[c] > 1) {
        throw InputError(where + " " + NodeName(t, c) + " is the child of more than one node");
      }
      depth[c] = depth[i] + 1;
      if (depth[c] > kMaxTreeDepth) {
        throw InputError(where + " tree " + std::to_string(t) + " is deeper than the limit of " +
                         std::to_string(kMaxTreeDepth) + " (at node " + std::to_string(c) + ")");
      }
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (parents[i] == 0) {
      throw InputError(where + " " + NodeName(t, i) + " is not reachable from the root");
    }
  }
}

// Vectors scored together by FlatTreeEnsemble: 64, so that a block's features (17 of the
// extended set: 4 kB), its scores and the selects of one tree stay in the first-level cache and
// every loop over the block has whole AVX2 vectors.
constexpr std::size_t kFlatBlock = 64;

// Writes the subtree of `tree` at `node` into the perfect tree of depth `depth` at heap index
// `k` on `level`: a split in place, a leaf repeated over the leaves below k (the splits below
// it keep both sides equal, so any comparison there reaches the same value).
void PadSubtree(const Tree& tree, int node, std::size_t k, int level, int depth, int* feature,
                float* threshold, unsigned char* missing_left, float* leaf) {
  const TreeNode& n = tree.nodes[static_cast<std::size_t>(node)];
  if (n.is_leaf()) {
    const std::size_t first = (k - ((std::size_t{1} << level) - 1)) << (depth - level);
    std::fill_n(leaf + first, std::size_t{1} << (depth - level), n.value);
    return;  // the splits below keep feature 0 and both sides equal
  }
  feature[k] = n.feature;
  threshold[k] = n.threshold;
  missing_left[k] = n.missing_left ? 1 : 0;
  PadSubtree(tree, n.left, 2 * k + 1, level + 1, depth, feature, threshold, missing_left, leaf);
  PadSubtree(tree, n.right, 2 * k + 2, level + 1, depth, feature, threshold, missing_left, leaf);
}

// out[c] = the value on the side of a split `x[c]` takes: right[c] when it goes right, else
// left[c] (x < threshold goes left; NaN to the missing side: x >= threshold is false for NaN,
// !(x < threshold) true). Branch-free over the block.
inline void SelectBySplit(const float* __restrict x, float threshold, bool missing_left,
                          const float* __restrict left, const float* __restrict right,
                          float* __restrict out) {
  if (missing_left) {
    for (std::size_t c = 0; c < kFlatBlock; ++c) out[c] = x[c] >= threshold ? right[c] : left[c];
  } else {
    for (std::size_t c = 0; c < kFlatBlock; ++c) out[c] = !(x[c] < threshold) ? right[c] : left[c];
  }
}

// The same with the two leaves `left` and `right` of a split of the deepest level.
inline void SelectLeaf(const float* __restrict x, float threshold, bool missing_left, float left,
                       float right, float* __restrict out) {
  if (missing_left) {
    for (std::size_t c = 0; c < kFlatBlock; ++c) out[c] = x[c] >= threshold ? right : left;
  } else {
    for (std::size_t c = 0; c < kFlatBlock; ++c) out[c] = !(x[c] < threshold) ? right : left;
  }
}

// score[c] += value[c] over the block (float32, as XGBoost sums).
inline void AddBlock(const float* __restrict value, float* __restrict score) {
  for (std::size_t c = 0; c < kFlatBlock; ++c) score[c] += value[c];
}

// The arrays of a FlatTreeEnsemble: per tree 2^depth - 1 splits in heap order, 2^depth leaves.
struct FlatTrees {
  const int* feature;
  const float* threshold;
  const unsigned char* missing_left;
  const float* leaf;
  std::size_t trees;
  int depth;
};

// The value tree t gives each vector of a block (features xf, one row of the block per
// feature), computed in `value` and `next` (a row per split of the widest level): one of them.
inline const float* TreeValues(const FlatTrees& f, std::size_t t, const float* xf, float* value,
                               float* next) {
  const std::size_t splits = (std::size_t{1} << f.depth) - 1;
  const float* leaf = f.leaf + t * (splits + 1);
  if (f.depth == 0) {
    std::fill_n(value, kFlatBlock, leaf[0]);
    return value;
  }
  const int* feature = f.feature + t * splits;
  const float* threshold = f.threshold + t * splits;
  const unsigned char* missing_left = f.missing_left + t * splits;
  const auto column = [&](std::size_t k) {
    return xf + static_cast<std::size_t>(feature[k]) * kFlatBlock;
  };
  // The deepest level's splits choose between their leaves.
  std::size_t width = std::size_t{1} << (f.depth - 1), first = width - 1;
  for (std::size_t k = 0; k < width; ++k) {
    SelectLeaf(column(first + k), threshold[first + k], missing_left[first + k] != 0, leaf[2 * k],
               leaf[2 * k + 1], value + k * kFlatBlock);
  }
  // Each level above between its children's values.
  while (width > 1) {
    width /= 2;
    first = width - 1;
    for (std::size_t k = 0; k < width; ++k) {
      SelectBySplit(column(first + k), threshold[first + k], missing_left[first + k] != 0,
                    value + 2 * k * kFlatBlock, value + (2 * k + 1) * kFlatBlock,
                    next + k * kFlatBlock);
    }
    std::swap(value, next);
  }
  return value;
}

// score[c] += the value of every tree for each vector c of a block, in tree order: one function
// per instruction set for the whole block, the loops above inlined into it.
FOOTHOLD_SIMD_CLONES
void ScoreBlock(const FlatTrees& f, const float* xf, float* value, float* next, float* score) {
  for (std::size_t t = 0; t < f.trees; ++t) AddBlock(TreeValues(f, t, xf, value, next), score);
}

}  // namespace

double TreeEnsemble::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi) const {
  FOOTHOLD_CHECK(xi.size() == feature_count,
                 "a tree ensemble of " << feature_count << " features given " << xi.size());
  return Evaluate(xi.data(), static_cast<int>(xi.size()));
}

double TreeEnsemble::Evaluate(const double* xi, int count) const {
  FOOTHOLD_CHECK(count == feature_count,
                 "a tree ensemble of " << feature_count << " features given " << count);
  // float32 and tree order, as XGBoost's CPU predictor sums (bit-identical scores).
  float score = base_score;
  for (const Tree& tree : trees) score += LeafValue(tree, xi);
  return static_cast<double>(score);
}

FlatTreeEnsemble::FlatTreeEnsemble(const TreeEnsemble& ensemble)
    : feature_count_(ensemble.feature_count),
      depth_(ensemble.depth()),
      base_score_(ensemble.base_score),
      trees_(ensemble.trees.size()) {
  if (depth_ > kMaxFlatTreeDepth) {
    deep_ = ensemble;
    return;
  }
  const std::size_t splits = (std::size_t{1} << depth_) - 1, leaves = std::size_t{1} << depth_;
  feature_.assign(trees_ * splits, 0);
  threshold_.assign(trees_ * splits, 0.0F);
  missing_left_.assign(trees_ * splits, 1);
  leaf_.assign(trees_ * leaves, 0.0F);
  for (std::size_t t = 0; t < trees_; ++t) {
    PadSubtree(ensemble.trees[t], 0, 0, 0, depth_, feature_.data() + t * splits,
               threshold_.data() + t * splits, missing_left_.data() + t * splits,
               leaf_.data() + t * leaves);
  }
}

void FlatTreeEnsemble::Evaluate(const double* x, std::size_t stride, std::size_t count,
                                double* scores) const {
  FOOTHOLD_CHECK(stride >= count, "feature-major vectors of stride " << stride << " for " << count);
  const auto features = static_cast<std::size_t>(feature_count_);
  if (deep_) {
    std::vector<double> v(features);
    for (std::size_t c = 0; c < count; ++c) {
      for (std::size_t f = 0; f < features; ++f) v[f] = x[f * stride + c];
      scores[c] = deep_->Evaluate(v.data(), feature_count_);
    }
    return;
  }
  const std::size_t leaves = std::size_t{1} << depth_;
  const FlatTrees trees{
      feature_.data(), threshold_.data(), missing_left_.data(), leaf_.data(), trees_, depth_};
  // The block's features rounded to float32 (feature-major), its scores, and the values of the
  // splits of one level of the current tree (one row per split, the widest level's).
  std::vector<float> xf(features * kFlatBlock), score(kFlatBlock),
      value(std::max<std::size_t>(1, leaves / 2) * kFlatBlock), next(value.size());
  for (std::size_t c0 = 0; c0 < count; c0 += kFlatBlock) {
    const std::size_t n = std::min(kFlatBlock, count - c0);
    for (std::size_t f = 0; f < features; ++f) {
      float* row = xf.data() + f * kFlatBlock;
      for (std::size_t c = 0; c < n; ++c) row[c] = static_cast<float>(x[f * stride + c0 + c]);
      std::fill(row + n, row + kFlatBlock, 0.0F);
    }
    std::fill(score.begin(), score.end(), base_score_);
    ScoreBlock(trees, xf.data(), value.data(), next.data(), score.data());
    for (std::size_t c = 0; c < n; ++c) scores[c0 + c] = static_cast<double>(score[c]);
  }
}

std::size_t TreeEnsemble::node_count() const {
  std::size_t n = 0;
  for (const Tree& tree : trees) n += tree.nodes.size();
  return n;
}

int TreeEnsemble::depth() const {
  int deepest = 0;
  std::vector<int> d;  // per node of one tree; one allocation for all trees
  for (const Tree& tree : trees) {
    d.assign(tree.nodes.size(), 0);
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
      const TreeNode& node = tree.nodes[i];
      deepest = std::max(deepest, d[i]);
      if (node.is_leaf()) continue;
      for (const int child : {node.left, node.right}) {
        if (child > static_cast<int>(i) && child < static_cast<int>(d.size())) {
          d[static_cast<std::size_t>(child)] = d[i] + 1;
        }
      }
    }
  }
  return deepest;
}

void TreeEnsemble::Validate(std::string_view what, int max_features) const {
  const std::string where(what);
  if (feature_count < 1 || feature_count > max_features) {
    throw InputError(where + " has a feature count of " + std::to_string(feature_count) +
                     ", not in [1, " + std::to_string(max_features) + "]");
  }
  if (!std::isfinite(base_score)) throw InputError(where + " has a non-finite base_score");
  if (trees.size() > kMaxTrees) {
    throw InputError(where + " has " + std::to_string(trees.size()) +
                     " trees, more than the limit of " + std::to_string(kMaxTrees));
  }
  std::size_t total = 0;
  for (std::size_t t = 0; t < trees.size(); ++t) {
    ValidateTree(trees[t], t, feature_count, where);
    total += trees[t].nodes.size();
    if (total > kMaxEnsembleNodes) {
      throw InputError(where + " has more than " + std::to_string(kMaxEnsembleNodes) +
                       " nodes in all (the limit) by tree " + std::to_string(t));
    }
  }
}

}  // namespace foothold
