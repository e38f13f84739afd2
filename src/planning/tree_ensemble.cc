#include "foothold/planning/tree_ensemble.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "foothold/base/error.h"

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

std::size_t TreeEnsemble::node_count() const {
  std::size_t n = 0;
  for (const Tree& tree : trees) n += tree.nodes.size();
  return n;
}

int TreeEnsemble::depth() const {
  int deepest = 0;
  for (const Tree& tree : trees) {
    std::vector<int> d(tree.nodes.size(), 0);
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
