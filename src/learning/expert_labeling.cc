#include "foothold/learning/expert_labeling.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"

namespace foothold {

void ExpertLabelingOptions::Validate() const {
  groups.Validate();
  expert.Validate();
  if (!(noise >= 0.0 && noise <= 1.0)) {
    std::ostringstream out;
    out << "expert noise must be a probability in [0, 1], got " << noise;
    throw UsageError(out.str());
  }
}

int RuleCounts::pairs() const {
  int n = undecided;
  for (const int d : decided) n += d;
  return n;
}

void RuleCounts::Add(const ExpertJudgement& judgement) {
  for (const PairDecision& d : judgement.pairs) {
    if (d.rule) {
      ++decided[static_cast<std::size_t>(*d.rule)];
    } else {
      ++undecided;
    }
  }
  conflicts += judgement.conflicts;
}

void RuleCounts::Add(const RuleCounts& other) {
  for (std::size_t r = 0; r < decided.size(); ++r) decided[r] += other.decided[r];
  undecided += other.undecided;
  conflicts += other.conflicts;
}

std::uint64_t NoiseSeed(std::uint64_t seed) {
  return MixSeed(seed ^ 0x6E6F6973655F6F72ull, 0);  // "noise_or"
}

ExpertLabelingResult LabelTrainingGroups(const SyntheticExpert& expert,
                                         std::vector<TrainingGroup> groups, double noise,
                                         std::uint64_t noise_seed, const std::string& map_path,
                                         const std::string& source, std::uint64_t seed,
                                         const FeatureSet& set, const ProgressCallback& progress) {
  if (!(noise >= 0.0 && noise <= 1.0)) {
    std::ostringstream out;
    out << "expert noise must be a probability in [0, 1], got " << noise;
    throw InputError(out.str());
  }
  ExpertLabelingResult out;
  out.labels.reserve(groups.size());
  out.judgements.reserve(groups.size());
  DeterministicRandom rng(noise_seed);
  ProgressCounter counter(progress, "ordering groups", groups.size());
  for (const TrainingGroup& group : groups) {
    ExpertJudgement judgement = expert.Judge(group);
    std::array<int, kGroupSize> order = judgement.order;
    out.stats.noise_swaps += ApplyOrderNoise(order, noise, rng);
    ++out.stats.groups[group.leg];
    out.stats.legs[group.leg].Add(judgement);
    out.stats.total.Add(judgement);
    out.labels.push_back(ToLabelGroup(group, order, map_path, source, seed, set));
    out.judgements.push_back(std::move(judgement));
    counter.Advance();
  }
  counter.Finish();  // no group: the one item of an empty stage
  out.groups = std::move(groups);
  return out;
}

ExpertLabelingResult RunSyntheticExpert(const RobotModel& model, const ElevationMap& map,
                                        const ExpertLabelingOptions& options,
                                        const FeatureMap* features) {
  options.Validate();
  const SyntheticExpert expert(model, map, options.expert);
  TrainingGroupSet set = GenerateTrainingGroups(model, map, options.groups, features);
  ExpertLabelingResult out =
      LabelTrainingGroups(expert, std::move(set.groups), options.noise,
                          NoiseSeed(options.groups.seed), options.map_path, options.source,
                          options.groups.seed, *options.features, options.groups.progress);
  out.stats.sampling = set.stats;
  return out;
}

nlohmann::ordered_json RuleCountsToJson(const RuleCounts& counts) {
  nlohmann::ordered_json j;
  for (const ExpertRule rule : kAllExpertRules) {
    j[std::string(ExpertRuleName(rule))] = counts.decided[static_cast<std::size_t>(rule)];
  }
  j["undecided"] = counts.undecided;
  j["conflicts"] = counts.conflicts;
  return j;
}

}  // namespace foothold
