// foothold evaluate: pairwise ordering accuracy of cost weights on label groups per leg
// (Section 5.2, Table 5 of the paper); see docs/LEARNING.md.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/leg.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/planning/cost_weights.h"

namespace foothold::cli {
namespace {

struct EvaluateOptions {
  std::string labels, weights;
  bool json = false;
};

std::function<int()> SetupEvaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  app.add_option("LABELS", o->labels, "label groups, JSON Lines (docs/LEARNING.md)")->required();
  app.add_option("--weights", o->weights, "weights file, 'paper' (Table 4) or 'default'")
      ->required();
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer(
      "A pair counts as correct when the candidate the expert ranked better has a strictly lower "
      "cost W^T xi (Eq. 22). Legs without groups are left out.");
  return [o]() {
    const CostWeights weights = LoadWeightsOrPreset(o->weights);
    const std::vector<LabelGroup> groups = ReadLabelGroups(o->labels);
    if (groups.empty()) throw InputError("label file '" + o->labels + "' holds no groups");
    const PairwiseReport report =
        EvaluatePairwise(groups, weights, "label file '" + o->labels + "'");
    if (o->json) {
      nlohmann::json legs = nlohmann::json::object();
      for (Leg leg : kAllLegs) {
        const PairwiseCounts& c = report.ForLeg(leg);
        if (c.groups == 0) continue;
        legs[std::string(LegName(leg))] = {{"groups", c.groups},
                                           {"pairs", c.pairs},
                                           {"correct", c.correct},
                                           {"accuracy", *c.accuracy()}};
      }
      PrintJson(nlohmann::json{{"legs", legs}, {"labels", o->labels}, {"weights", o->weights}});
      return 0;
    }
    std::cout << "pairwise accuracy of weights '" << o->weights << "' on " << o->labels << "\n";
    std::cout << "leg  groups   pairs  correct  accuracy  paper Table 5\n";
    // Table 5
    const PerLeg<const char*> paper{"92.98541 %", "93.8 %", "91.145633 %", "94.24623 %"};
    for (Leg leg : kAllLegs) {
      const PairwiseCounts& c = report.ForLeg(leg);
      if (c.groups == 0) continue;
      char line[200];
      std::snprintf(line, sizeof(line), "%-3s  %6d  %6d  %7d  %7.2f %%  %s\n",
                    std::string(LegName(leg)).c_str(), c.groups, c.pairs, c.correct,
                    100.0 * *c.accuracy(), paper[leg]);
      std::cout << line;
    }
    std::cout << "(paper Table 5: accuracy of its Table 4 weights on its own training data)\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("evaluate", "pairwise ordering accuracy of cost weights on label groups", 42,
                 SetupEvaluate);

}  // namespace foothold::cli
