// foothold train: learns the per-leg cost weights (Eq. 21) from expert-ordered groups with a
// ranking SVM and K-fold cross-validation (Section 5.2), or with --model boosted a boosted tree
// ranker per leg (XGBoost); see docs/LEARNING.md.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/leg.h"
#include "foothold/base/parse.h"
#include "foothold/learning/boosted_ranker.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/feature_set.h"
#include "progress_bar.h"

namespace foothold::cli {
namespace {

struct TrainOptions {
  std::string labels, output, legs, base, c_grid, source, features;
  std::string model{kLinearModelName};
  int trees = BoostedRankerOptions{}.trees;
  int depth = BoostedRankerOptions{}.max_depth;
  double eta = BoostedRankerOptions{}.eta;
  double min_child_weight = BoostedRankerOptions{}.min_child_weight;
  double lambda = BoostedRankerOptions{}.lambda;
  int folds = RankingSvmOptions{}.folds;
  int min_groups = RankingSvmOptions{}.min_groups;
  std::uint64_t seed = RankingSvmOptions{}.seed;
  bool json = false;
  bool quiet = false;
};

// Parses "LF,RB" into legs (no duplicates).
std::vector<Leg> ParseLegList(const std::string& text) {
  std::vector<Leg> legs;
  for (const std::string& item : SplitCommaList(text)) {
    const Leg leg = ParseOptionValue([&] { return ParseLegOrThrow(item, "--legs"); });
    for (Leg seen : legs) {
      if (seen == leg) {
        throw UsageError("--legs: leg " + std::string(LegName(leg)) + " is listed twice in '" +
                         text + "'");
      }
    }
    legs.push_back(leg);
  }
  return legs;
}

// Parses "0.01,1,100" into a list of C values, each in [kMinSvmC, kMaxSvmC].
std::vector<double> ParseCGrid(const std::string& text) {
  const std::vector<std::string> items = SplitCommaList(text);
  if (items.size() > kMaxSvmCGridSize) {
    throw UsageError("--c-grid: " + std::to_string(items.size()) + " values, more than the " +
                     "limit of " + std::to_string(kMaxSvmCGridSize) + ", in '" + text + "'");
  }
  std::vector<double> grid;
  for (const std::string& item : items) {
    const double c = ParseNumber(item, "--c-grid");
    if (!(c >= kMinSvmC && c <= kMaxSvmC)) {
      throw UsageError("--c-grid: every C must lie in [" + FormatFixed(kMinSvmC, 6) + ", " +
                       FormatFixed(kMaxSvmC, 0) + "], got '" + item + "' in '" + text + "'");
    }
    grid.push_back(c);
  }
  return grid;
}

std::string Sci(double v) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(0) << v;
  return out.str();
}

// The paper's Table 5 entry of each leg as printed there.
constexpr PerLeg<const char*> kPaperTable5Text{"92.98541 %", "93.8 %", "91.145633 %", "94.24623 %"};

// The legs to train and, when some are not, the weights they come from (--base).
struct LegPlan {
  std::vector<Leg> legs;
  std::set<Leg> trained;
  std::optional<CostWeights> base;
};

LegPlan PlanLegs(const TrainOptions& o) {
  LegPlan plan;
  plan.legs =
      o.legs.empty() ? std::vector<Leg>(kAllLegs.begin(), kAllLegs.end()) : ParseLegList(o.legs);
  plan.trained = std::set<Leg>(plan.legs.begin(), plan.legs.end());
  if (plan.trained.size() < kAllLegs.size()) {
    if (o.base.empty()) {
      std::string missing;
      for (Leg leg : kAllLegs) {
        if (!plan.trained.count(leg)) {
          if (!missing.empty()) missing += ", ";
          missing += LegName(leg);
        }
      }
      throw UsageError("--legs " + o.legs + " leaves " + missing +
                       " untrained; give --base FILE|paper to supply them (a weights file "
                       "always holds all four legs)");
    }
    plan.base = LoadWeightsOrPreset(o.base);
  } else if (!o.base.empty()) {
    throw UsageError("--base " + o.base + " is unused: every leg is trained");
  }
  return plan;
}

// A table row of numbers per feature and leg, e.g. "slope_2cm   0.120  0.110 ...".
std::string ImportanceRow(std::string_view name, const std::vector<std::string>& cells) {
  std::string row(name);
  row.resize(std::max<std::size_t>(row.size(), 18), ' ');
  for (const std::string& cell : cells) {
    std::string padded = cell;
    if (padded.size() < 8) padded.insert(0, 8 - padded.size(), ' ');
    row += padded;
  }
  return row;
}

// --model boosted: one boosted tree ranker per leg.
int RunBoosted(const TrainOptions& o) {
  if (!o.c_grid.empty()) throw UsageError("--c-grid is an option of --model linear");
  BoostedRankerOptions options;
  options.trees = o.trees;
  options.max_depth = o.depth;
  options.eta = o.eta;
  options.min_child_weight = o.min_child_weight;
  options.lambda = o.lambda;
  options.folds = o.folds;
  options.seed = o.seed;
  options.min_groups = o.min_groups;
  options.Validate();
  RequireDistinctPaths(o.output, "-o", o.labels, "LABELS");
  if (!o.base.empty()) RequireDistinctPaths(o.output, "-o", o.base, "--base");
  const FeatureSet* asked =
      o.features.empty() ? nullptr : &FeatureSet::ByName(o.features, "--features");
  LegPlan plan = PlanLegs(o);
  if (plan.base && !plan.base->is_boosted()) {
    throw UsageError("--base " + o.base + " holds linear weights; --model boosted needs a " +
                     "boosted model for the legs not trained (a weights file holds one kind)");
  }

  const std::vector<LabelGroup> read = ReadLabelGroups(o.labels);
  if (read.empty()) throw InputError("label file '" + o.labels + "' holds no groups");
  const FeatureSet& set = asked ? *asked : CommonFeatureSet(read);
  const std::vector<LabelGroup> groups = ProjectGroups(read, set, "label file '" + o.labels + "'");
  if (plan.base && &plan.base->feature_set() != &set) {
    throw InputError("--base " + o.base + " holds a model of the " +
                     std::string(plan.base->feature_set().name()) + " feature set, the legs " +
                     "trained here use the " + std::string(set.name()) + " set");
  }
  int skipped = 0;
  for (const auto& g : groups) skipped += plan.trained.count(g.leg) ? 0 : 1;

  std::vector<BoostedLegResult> results;
  ProgressBar bar(o.quiet);
  options.progress = bar.Callback();
  for (Leg leg : plan.legs) results.push_back(TrainLegBoosted(groups, leg, options, o.labels));

  PerLeg<TreeEnsemble> trees;
  if (plan.base) trees = *plan.base->boosted;
  nlohmann::ordered_json training = nlohmann::ordered_json::object();
  training["labels"] = o.labels;
  training["feature_set"] = std::string(set.name());
  training["model"] = std::string(kBoostedModelName);
  training["folds"] = options.folds;
  training["seed"] = options.seed;
  training["options"] = BoostedRankerOptionsToJson(options);
  if (!o.base.empty()) training["base"] = o.base;
  nlohmann::ordered_json legs_json = nlohmann::ordered_json::object();
  for (const auto& r : results) {
    trees[r.leg] = r.fit.ensemble;
    legs_json[std::string(LegName(r.leg))] = BoostedLegResultToJson(r);
  }
  training["legs"] = legs_json;
  CostWeights weights = CostWeights::Boosted(set, trees);
  weights.source = o.source.empty() ? "train:" + o.labels : o.source;
  weights.units = set.needs_leg_features()
                      ? std::string(kRawFeatureUnits) + "; " + std::string(kLegFeatureUnits)
                      : std::string(kRawFeatureUnits);
  weights.training = nlohmann::json::parse(training.dump());
  SaveWeights(o.output, weights);

  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    nlohmann::ordered_json out_legs = nlohmann::ordered_json::object();
    for (const auto& r : results) {
      nlohmann::ordered_json e = BoostedLegResultToJson(r);
      e["paper_table5_accuracy"] = kPaperTable5Accuracy[r.leg];
      out_legs[std::string(LegName(r.leg))] = e;
    }
    j["model"] = std::string(kBoostedModelName);
    j["legs"] = out_legs;
    j["labels"] = o.labels;
    j["feature_set"] = std::string(set.name());
    j["output"] = o.output;
    j["folds"] = options.folds;
    j["seed"] = options.seed;
    j["options"] = BoostedRankerOptionsToJson(options);
    j["skipped_groups"] = skipped;
    if (!o.base.empty()) j["base"] = o.base;
    PrintJson(j);
    return 0;
  }
  std::cout << "boosted tree ranker per leg (XGBoost rank:pairwise, " << options.trees
            << " trees of depth <= " << options.max_depth << ", eta " << options.eta << "), "
            << set.name() << " features (" << set.size() << "), " << options.folds
            << "-fold cross-validation over groups (seed " << options.seed << ")\n";
  std::cout << "leg  groups  train acc   CV acc (mean +- std)   nodes  paper Table 5\n";
  for (const auto& r : results) {
    char line[256];
    std::snprintf(line, sizeof(line), "%-3s  %6d  %7s %%  %7s +- %5s %%  %7zu  %s\n",
                  std::string(LegName(r.leg)).c_str(), r.groups,
                  FormatPercent(r.train.accuracy().value_or(0.0), 2, "").c_str(),
                  FormatPercent(r.cv.mean_accuracy, 2, "").c_str(),
                  FormatPercent(r.cv.std_accuracy, 2, "").c_str(), r.fit.ensemble.node_count(),
                  kPaperTable5Text[r.leg]);
    std::cout << line;
  }
  std::cout << "(paper Table 5: accuracy of its Table 4 weights on its own training data)\n";
  std::cout << "feature importance per leg (total gain of its splits, normalised to 1)\n";
  std::vector<std::string> header;
  for (const auto& r : results) header.emplace_back(LegName(r.leg));
  std::cout << ImportanceRow("feature", header) << "\n";
  for (const std::vector<std::string>& row : ImportanceRows(set, results)) {
    std::cout << ImportanceRow(row.front(), {row.begin() + 1, row.end()}) << "\n";
  }
  if (skipped > 0) std::cout << "skipped " << skipped << " groups of legs not trained\n";
  if (!o.base.empty()) std::cout << "legs not trained taken from --base " << o.base << "\n";
  std::cout << "wrote " << o.output << "\n";
  return 0;
}

std::function<int()> SetupTrain(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  app.add_option("LABELS", o->labels, "label groups, JSON Lines (docs/LEARNING.md)")->required();
  app.add_option("-o,--output", o->output, "weights file to write (JSON)")->required();
  app.add_option("--folds", o->folds, "K of K-fold cross-validation over groups")
      ->check(IntRange(2, std::numeric_limits<int>::max()));
  app.add_option("--legs", o->legs,
                 "legs to train, e.g. LF,RB (default all four; a subset needs --base)");
  app.add_option("--base", o->base,
                 "weights for the legs not trained: a weights file, 'paper' or 'default'");
  AddSeedOption(app, o->seed, "seed of the fold shuffle");
  app.add_option("--c-grid", o->c_grid,
                 "comma-separated C values to cross-validate, each in [1e-6, 1e4], at most 20 "
                 "(default 1e-3,...,1e3 by decades)");
  app.add_option("--min-groups", o->min_groups, "fewest groups a leg may be trained on")
      ->check(IntRange(1, std::numeric_limits<int>::max()));
  app.add_option("--source", o->source,
                 "how the labels were made, for the weights file's \"source\" field "
                 "(default: train:LABELS)");
  app.add_option("--features", o->features,
                 "feature set to learn: paper (the 11 of Eq. 20), extended (with the leg and "
                 "stance features) or rules (extended and the threshold features); default: the "
                 "set every group of LABELS carries");
  app.add_option("--model", o->model,
                 "linear: the weights W of Eq. 22 by the ranking SVM (the paper's, default); "
                 "boosted: a boosted tree ranker per leg (XGBoost rank:pairwise)");
  const BoostedRankerOptions boosted_defaults;
  std::vector<CLI::Option*> boosted_only;
  boosted_only.push_back(
      app.add_option("--trees", o->trees, "boosted: number of trees (boosting rounds)")
          ->check(IntRange(1, static_cast<long long>(kMaxTrees)))
          ->default_val(boosted_defaults.trees));
  boosted_only.push_back(
      app.add_option("--depth", o->depth, "boosted: deepest split level of a tree")
          ->check(IntRange(1, kMaxTreeDepth))
          ->default_val(boosted_defaults.max_depth));
  boosted_only.push_back(
      app.add_option("--eta", o->eta, "boosted: shrinkage of each tree, in (0, 1]")
          ->check(FiniteIn(0.0, 1.0, /*open_lo=*/true))
          ->default_val(boosted_defaults.eta));
  boosted_only.push_back(
      app.add_option("--min-child-weight", o->min_child_weight,
                     "boosted: least hessian sum of a child (XGBoost min_child_weight)")
          ->check(FiniteIn(0.0, 1e6))
          ->default_val(boosted_defaults.min_child_weight));
  boosted_only.push_back(
      app.add_option("--lambda", o->lambda, "boosted: L2 penalty on leaf values (XGBoost lambda)")
          ->check(FiniteIn(0.0, 1e6))
          ->default_val(boosted_defaults.lambda));
  app.add_flag("--json", o->json, "print one JSON object");
  AddQuietFlag(app, o->quiet);
  app.footer(
      "Writes a complete weights file (all four legs). Without --legs every leg is trained and "
      "needs at least max(10, K) groups; with --legs the other legs come from --base (of the "
      "same --model). The reference column is the paper's Table 5 (its Table 4 weights on its "
      "own training data). --model boosted ignores --c-grid and reports the feature importance "
      "(total gain) per leg.");
  return [o, boosted_only]() {
    if (ParseCostModel(o->model, "--model") == CostModel::kBoosted) return RunBoosted(*o);
    RankingSvmOptions options;
    options.folds = o->folds;
    options.seed = o->seed;
    options.min_groups = o->min_groups;
    if (!o->c_grid.empty()) options.c_grid = ParseCGrid(o->c_grid);
    for (const CLI::Option* option : boosted_only) {
      if (option->count() > 0) {
        throw UsageError(option->get_name() + " is an option of --model boosted");
      }
    }
    RequireDistinctPaths(o->output, "-o", o->labels, "LABELS");
    if (!o->base.empty()) RequireDistinctPaths(o->output, "-o", o->base, "--base");

    const FeatureSet* asked =
        o->features.empty() ? nullptr : &FeatureSet::ByName(o->features, "--features");
    const std::vector<Leg> legs = o->legs.empty()
                                      ? std::vector<Leg>(kAllLegs.begin(), kAllLegs.end())
                                      : ParseLegList(o->legs);
    std::set<Leg> trained(legs.begin(), legs.end());
    CostWeights weights;
    if (trained.size() < kAllLegs.size()) {
      if (o->base.empty()) {
        std::string missing;
        for (Leg leg : kAllLegs) {
          if (!trained.count(leg))
            missing += (missing.empty() ? "" : ", ") + std::string(LegName(leg));
        }
        throw UsageError("--legs " + o->legs + " leaves " + missing +
                         " untrained; give --base FILE|paper to supply them (a weights file "
                         "always holds all four legs)");
      }
      weights = LoadWeightsOrPreset(o->base);
      if (weights.is_boosted()) {
        throw UsageError("--base " + o->base + " holds a boosted model; --model linear needs " +
                         "linear weights for the legs not trained (a weights file holds one kind)");
      }
    } else if (!o->base.empty()) {
      throw UsageError("--base " + o->base + " is unused: every leg is trained");
    }

    const std::vector<LabelGroup> read = ReadLabelGroups(o->labels);
    if (read.empty()) throw InputError("label file '" + o->labels + "' holds no groups");
    const FeatureSet& set = asked ? *asked : CommonFeatureSet(read);
    const std::vector<LabelGroup> groups =
        ProjectGroups(read, set, "label file '" + o->labels + "'");
    if (trained.size() < kAllLegs.size() && &weights.feature_set() != &set) {
      throw InputError("--base " + o->base + " holds weights of the " +
                       std::string(weights.feature_set().name()) + " feature set, the legs " +
                       "trained here use the " + std::string(set.name()) + " set");
    }
    if (trained.size() == kAllLegs.size()) weights = CostWeights::Zero(set);
    int skipped = 0;
    for (const auto& g : groups) skipped += trained.count(g.leg) ? 0 : 1;

    std::vector<LegTrainingResult> results;
    ProgressBar bar(o->quiet);
    options.progress = bar.Callback();
    for (Leg leg : legs) results.push_back(TrainLegWeights(groups, leg, options, o->labels));

    nlohmann::json training = nlohmann::json::object();
    training["labels"] = o->labels;
    training["feature_set"] = std::string(set.name());
    training["folds"] = options.folds;
    training["seed"] = options.seed;
    training["c_grid"] = options.c_grid;
    if (!o->base.empty()) training["base"] = o->base;
    nlohmann::json legs_json = nlohmann::json::object();
    for (const auto& r : results) {
      weights.ForLeg(r.leg) = r.fit.weights;
      legs_json[std::string(LegName(r.leg))] = LegTrainingResultToJson(r);
    }
    training["legs"] = legs_json;
    weights.source = o->source.empty() ? "train:" + o->labels : o->source;
    weights.units = set.needs_leg_features()
                        ? std::string(kRawFeatureUnits) + "; " + std::string(kLegFeatureUnits)
                        : std::string(kRawFeatureUnits);
    weights.training = training;
    SaveWeights(o->output, weights);

    if (o->json) {
      nlohmann::json j;
      nlohmann::json out_legs = nlohmann::json::object();
      for (const auto& r : results) {
        nlohmann::json e = LegTrainingResultToJson(r);
        e["paper_table5_accuracy"] = kPaperTable5Accuracy[r.leg];
        out_legs[std::string(LegName(r.leg))] = e;
      }
      j["legs"] = out_legs;
      j["labels"] = o->labels;
      j["feature_set"] = std::string(set.name());
      j["output"] = o->output;
      j["folds"] = options.folds;
      j["seed"] = options.seed;
      j["skipped_groups"] = skipped;
      if (!o->base.empty()) j["base"] = o->base;
      PrintJson(j);
      return 0;
    }
    std::cout << "ranking SVM per leg, " << set.name() << " features (" << set.size() << "), "
              << options.folds << "-fold cross-validation over groups"
              << " (seed " << options.seed << ")\n";
    std::cout << "leg  groups  train acc   CV acc (mean +- std)      C  paper Table 5\n";
    for (const auto& r : results) {
      char line[256];
      std::snprintf(line, sizeof(line), "%-3s  %6d  %7s %%  %7s +- %5s %%  %6s  %s\n",
                    std::string(LegName(r.leg)).c_str(), r.groups,
                    FormatPercent(r.train.accuracy().value_or(0.0), 2, "").c_str(),
                    FormatPercent(r.cv_accuracy, 2, "").c_str(),
                    FormatPercent(r.cv_std, 2, "").c_str(), Sci(r.c).c_str(),
                    kPaperTable5Text[r.leg]);
      std::cout << line;
    }
    std::cout << "(paper Table 5: accuracy of its Table 4 weights on its own training data)\n";
    if (skipped > 0) std::cout << "skipped " << skipped << " groups of legs not trained\n";
    if (!o->base.empty()) {
      std::cout << "legs not trained taken from --base " << o->base << "\n";
    }
    std::cout << "wrote " << o->output << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("train", "learn the per-leg cost weights from label groups (ranking SVM)", 41,
                 SetupTrain);

}  // namespace foothold::cli
