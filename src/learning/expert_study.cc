#include "foothold/learning/expert_study.h"

#include <algorithm>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/learning/pairwise_accuracy.h"

namespace foothold {
namespace {

// Labels of poses [0, poses) of `clean` (4 per pose), with the noise of probability p applied in
// order from one stream, so that a prefix of the result is the result for fewer poses.
std::vector<LabelGroup> NoisyPrefix(const std::vector<LabelGroup>& clean, int poses, double p,
                                    std::uint64_t seed) {
  std::vector<LabelGroup> out(clean.begin(), clean.begin() + 4 * poses);
  DeterministicRandom rng(NoiseSeed(seed));
  for (LabelGroup& g : out) ApplyOrderNoise(g.order, p, rng);
  return out;
}

// The learned cost of every leg at one point and its results on the training labels.
CostWeights TrainPoint(const std::vector<LabelGroup>& train, const CostLearningOptions& learner,
                       StudyPoint& point) {
  const FeatureSet& set = *train.front().feature_set;
  CostWeights weights = CostWeights::Zero(set);
  PerLeg<TreeEnsemble> trees;
  for (const Leg leg : kAllLegs) {
    const LegCostResult r = TrainLegCost(train, leg, learner, "expert study");
    if (r.boosted) trees[leg] = r.boosted->fit.ensemble;
    if (r.linear) weights.ForLeg(leg) = r.linear->fit.weights;
    StudyLegResult& out = point.legs[leg];
    out.train_accuracy = r.train.accuracy().value_or(0.0);
    out.cv_accuracy = r.cv_accuracy;
    if (r.linear) out.c = r.linear->c;
    point.mean_train_accuracy += out.train_accuracy / 4.0;
  }
  if (learner.model == CostModel::kBoosted) weights = CostWeights::Boosted(set, trees);
  return weights;
}

// Held-out pairs of all legs counted by the rule that decided them.
void CountByRule(const std::vector<LabelGroup>& test,
                 const std::vector<ExpertJudgement>& test_judgements, const CostWeights& weights,
                 StudyPoint& point) {
  FOOTHOLD_CHECK(test.size() == test_judgements.size(), "one judgement per test group");
  for (std::size_t g = 0; g < test.size(); ++g) {
    const LabelGroup& label = test[g];
    std::array<int, kGroupSize> pos{};
    for (std::size_t k = 0; k < label.order.size(); ++k) {
      pos[static_cast<std::size_t>(label.order[k])] = static_cast<int>(k);
    }
    for (const PairDecision& d : test_judgements[g].pairs) {
      const auto a = static_cast<std::size_t>(d.a), b = static_cast<std::size_t>(d.b);
      const std::size_t better = pos[a] < pos[b] ? a : b, worse = better == a ? b : a;
      RulePairCounts& c =
          point.test_by_rule[d.rule ? static_cast<std::size_t>(*d.rule) : kExpertRuleCount];
      ++c.pairs;
      if (weights.Cost(label.leg, label.features[better]) <
          weights.Cost(label.leg, label.features[worse])) {
        ++c.correct;
      }
    }
  }
}

StudyPoint Measure(const std::vector<LabelGroup>& train, const std::vector<LabelGroup>& test,
                   const std::vector<ExpertJudgement>& test_judgements, int groups_per_leg,
                   double noise, const CostLearningOptions& learner) {
  StudyPoint point;
  point.groups_per_leg = groups_per_leg;
  point.noise = noise;
  const CostWeights weights = TrainPoint(train, learner, point);
  const PairwiseReport held_out = EvaluatePairwise(test, weights, "expert study");
  for (const Leg leg : kAllLegs) {
    point.legs[leg].test_accuracy = held_out.ForLeg(leg).accuracy().value_or(0.0);
    point.mean_test_accuracy += point.legs[leg].test_accuracy / 4.0;
  }
  CountByRule(test, test_judgements, weights, point);
  return point;
}

nlohmann::ordered_json PointToJson(const StudyPoint& p) {
  nlohmann::ordered_json j;
  j["groups"] = p.groups_per_leg;
  j["noise"] = p.noise;
  j["train_accuracy"] = p.mean_train_accuracy;
  j["test_accuracy"] = p.mean_test_accuracy;
  nlohmann::ordered_json legs;
  for (const Leg leg : kAllLegs) {
    const StudyLegResult& r = p.legs[leg];
    legs[std::string(LegName(leg))] = {
        {"train_accuracy", r.train_accuracy},
        {"test_accuracy", r.test_accuracy},
        {"cv_accuracy", r.cv_accuracy},
        {"C", r.c ? nlohmann::ordered_json(*r.c) : nlohmann::ordered_json(nullptr)}};
  }
  j["legs"] = legs;
  nlohmann::ordered_json by_rule;
  for (std::size_t r = 0; r < p.test_by_rule.size(); ++r) {
    const RulePairCounts& c = p.test_by_rule[r];
    const std::string name = r < kExpertRuleCount
                                 ? std::string(ExpertRuleName(static_cast<ExpertRule>(r)))
                                 : std::string("undecided");
    by_rule[name] = {
        {"pairs", c.pairs},
        {"accuracy", c.pairs > 0 ? nlohmann::ordered_json(static_cast<double>(c.correct) / c.pairs)
                                 : nlohmann::ordered_json(nullptr)}};
  }
  j["test_by_rule"] = by_rule;
  return j;
}

}  // namespace

void ExpertStudyOptions::Validate() const {
  labeling.Validate();
  if (model == CostModel::kBoosted) boosted.Validate();
  const int needed = model == CostModel::kBoosted ? std::max(boosted.min_groups, boosted.folds)
                                                  : std::max(svm.min_groups, svm.folds);
  auto require_groups = [&](int n, int least, const char* what) {
    if (n < least || n > kMaxStudyGroupsPerLeg) {
      std::ostringstream out;
      out << "expert study option " << what << " must be from " << least << " (the "
          << (model == CostModel::kBoosted ? "boosted ranker" : "ranking SVM") << "'s minimum) to "
          << kMaxStudyGroupsPerLeg << " groups per leg, got " << n;
      throw UsageError(out.str());
    }
  };
  auto require_points = [](std::size_t n, const char* what) {
    if (n > kMaxStudyCurvePoints) {
      throw UsageError("expert study option " + std::string(what) + " has " + std::to_string(n) +
                       " points, more than the limit of " + std::to_string(kMaxStudyCurvePoints));
    }
  };
  if (group_counts.empty()) throw UsageError("expert study option group_counts is empty");
  require_points(group_counts.size(), "group_counts");
  require_points(noise_levels.size(), "noise_levels");
  for (const int n : group_counts) require_groups(n, needed, "group_counts");
  require_groups(noise_curve_groups, needed, "noise_curve_groups");
  require_groups(test_groups, 1, "test_groups");
  for (const double p : noise_levels) {
    if (!(p >= 0.0 && p <= 1.0)) {
      std::ostringstream out;
      out << "expert study option noise_levels holds " << p << ", outside [0, 1]";
      throw UsageError(out.str());
    }
  }
}

ExpertStudyResult RunExpertStudy(const RobotModel& model, const ElevationMap& map,
                                 const ExpertStudyOptions& options, const FeatureMap* features) {
  options.Validate();
  int max_train = *std::max_element(options.group_counts.begin(), options.group_counts.end());
  if (!options.noise_levels.empty()) max_train = std::max(max_train, options.noise_curve_groups);
  TrainingGroupOptions sampling = options.labeling.groups;
  sampling.groups_per_leg = max_train + options.test_groups;
  sampling.progress = options.progress;
  const SyntheticExpert expert(model, map, options.labeling.expert);
  TrainingGroupSet set = GenerateTrainingGroups(model, map, sampling, features);
  const std::uint64_t seed = sampling.seed;
  ExpertLabelingResult clean = LabelTrainingGroups(
      expert, std::move(set.groups), 0.0, 0, options.labeling.map_path, options.labeling.source,
      seed, *options.labeling.features, options.progress);
  // Groups come 4 per pose (LF, RF, LB, RB): poses [0, max_train) train, the rest test.
  const std::vector<LabelGroup> test(clean.labels.begin() + 4 * max_train, clean.labels.end());
  const std::vector<ExpertJudgement> test_judgements(clean.judgements.begin() + 4 * max_train,
                                                     clean.judgements.end());

  ExpertStudyResult result;
  result.model = options.model;
  result.labeling = clean.stats;
  result.labeling.sampling = set.stats;
  const std::vector<LabelGroup> curve_labels =
      NoisyPrefix(clean.labels, max_train, options.labeling.noise, seed);
  const std::size_t points = options.group_counts.size() + options.noise_levels.size();
  CostLearningOptions learner = options.Learner();
  ProgressCounter training(options.progress, "training", points * 4 * learner.FitsPerLeg());
  learner.svm.progress = learner.boosted.progress =
      options.progress ? training.Nested() : ProgressCallback{};
  for (const int n : options.group_counts) {
    const std::vector<LabelGroup> train(curve_labels.begin(), curve_labels.begin() + 4 * n);
    StudyPoint p = Measure(train, test, test_judgements, n, options.labeling.noise, learner);
    p.x = n;
    result.learning_curve.push_back(p);
  }
  for (const double noise : options.noise_levels) {
    const std::vector<LabelGroup> train =
        NoisyPrefix(clean.labels, options.noise_curve_groups, noise, seed);
    StudyPoint p =
        Measure(train, test, test_judgements, options.noise_curve_groups, noise, learner);
    p.x = noise;
    result.noise_curve.push_back(p);
  }
  return result;
}

nlohmann::ordered_json ExpertStudyToJson(const ExpertStudyResult& result) {
  nlohmann::ordered_json j;
  j["model"] = std::string(CostModelName(result.model));
  j["learning_curve"] = nlohmann::ordered_json::array();
  for (const StudyPoint& p : result.learning_curve) j["learning_curve"].push_back(PointToJson(p));
  j["noise_curve"] = nlohmann::ordered_json::array();
  for (const StudyPoint& p : result.noise_curve) j["noise_curve"].push_back(PointToJson(p));
  j["rules_decided"] = RuleCountsToJson(result.labeling.total);
  return j;
}

}  // namespace foothold
