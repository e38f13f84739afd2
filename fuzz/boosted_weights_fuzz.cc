// libFuzzer target: the input as the content of a boosted weights file (docs/LEARNING.md, "The
// boosted ranker"), read by ParseWeights, the reader behind every --weights option. A model read
// is written back (WeightsToText) and read again: it must come back bit for bit and be written
// to the same text; its cost is evaluated on the zero vector, on every threshold of every node
// and on NaN (the walk of a tree must stay within it). Finds: a crash, an exception other than
// InputError, a model the writer refuses or changes, or a NaN cost.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/planning/cost_weights.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CostWeights weights;
  try {
    weights = ParseWeights(text, "fuzz input");
  } catch (const InputError&) {
    return 0;  // a bad file, told as such
  }
  const std::string written = WeightsToText(weights);
  const CostWeights again = ParseWeights(written, "written weights");
  if (again.boosted != weights.boosted || again.legs != weights.legs) std::abort();
  if (WeightsToText(again) != written) std::abort();
  if (!weights.is_boosted()) return 0;
  const int n = weights.feature_set().size();
  for (Leg leg : kAllLegs) {
    const TreeEnsemble& e = (*weights.boosted)[leg];
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    // A sum of finite float32 leaves may overflow to infinity, never become NaN.
    if (std::isnan(weights.Cost(leg, x))) std::abort();
    for (const Tree& tree : e.trees) {
      for (const TreeNode& node : tree.nodes) {
        if (node.is_leaf()) continue;
        x(node.feature) = static_cast<double>(node.threshold);
      }
    }
    if (std::isnan(weights.Cost(leg, x))) std::abort();
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    if (std::isnan(weights.Cost(leg, x))) std::abort();
  }
  return 0;
}
