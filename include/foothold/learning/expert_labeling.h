#pragma once
/// @file
/// The synthetic expert's whole labelling run (Section 5.1-5.2): draw the training groups on a
/// map, order each with the rules, optionally perturb the orders, and produce the label records
/// of docs/LEARNING.md with the statistics of which rule decided how many pairs. `foothold expert`
/// and the demo call this.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/base/progress.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/synthetic_expert.h"
#include "foothold/learning/training_groups.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Options of a labelling run.
struct ExpertLabelingOptions {
  TrainingGroupOptions groups;  ///< Sampling (groups per leg, seed, heading range, pool).
  ExpertOptions expert;         ///< Rules, thresholds, tolerances.
  /// Probability of each adjacent swap of ApplyOrderNoise (ours: an inconsistent human). The
  /// noise draws use their own stream, seeded from groups.seed, so the same seed gives the same
  /// groups at every noise level.
  double noise{0.0};
  std::string map_path;                ///< Recorded in every label ("map").
  std::string source{"expert:rules"};  ///< Recorded in every label ("source").
  /// The feature vectors the labels carry. Default `extended`: a label of the extended set
  /// trains either set (the paper's 11 are its first features).
  const FeatureSet* features{&FeatureSet::Extended()};

  /// Throws InputError naming the bad option (noise outside [0, 1], and the nested options').
  void Validate() const;
};

/// How many pairs each rule decided.
struct RuleCounts {
  std::array<int, kExpertRuleCount> decided{};  ///< Pairs decided by each rule (priority order).
  int undecided{0};                             ///< Pairs similar on all eight rules.
  int conflicts{0};   ///< Decided pairs the chosen order reverses (cycles of "similar").
  int pairs() const;  ///< All pairs counted.
  /// Counts the six pairs and the conflicts of one judged group.
  void Add(const ExpertJudgement& judgement);
  /// Adds another set of counts.
  void Add(const RuleCounts& other);
};

/// Statistics of a labelling run.
struct ExpertLabelingStats {
  PerLeg<int> groups{};         ///< Groups of each leg.
  PerLeg<RuleCounts> legs{};    ///< Rule counts of each leg.
  RuleCounts total;             ///< Over all legs.
  int noise_swaps{0};           ///< Adjacent swaps made by the noise.
  TrainingGroupStats sampling;  ///< From GenerateTrainingGroups.
};

/// The result of a labelling run.
struct ExpertLabelingResult {
  std::vector<LabelGroup> labels;           ///< In the order of `groups`.
  std::vector<TrainingGroup> groups;        ///< The unordered groups.
  std::vector<ExpertJudgement> judgements;  ///< One per group (orders before noise).
  ExpertLabelingStats stats;
};

/// Orders already drawn `groups` with `expert` and applies `noise` (seeded with `noise_seed`);
/// labels carry `map_path`, `source`, `seed` and the feature vectors of `set`. `progress`
/// (optional) gets stage "ordering groups", one item per group.
ExpertLabelingResult LabelTrainingGroups(const SyntheticExpert& expert,
                                         std::vector<TrainingGroup> groups, double noise,
                                         std::uint64_t noise_seed, const std::string& map_path,
                                         const std::string& source, std::uint64_t seed,
                                         const FeatureSet& set,
                                         const ProgressCallback& progress = {});

/// Draws the groups (GenerateTrainingGroups) and labels them (LabelTrainingGroups), reporting
/// both stages ("drawing poses", "ordering groups") to options.groups.progress.
/// `features` may be null (computed here). Throws InputError as GenerateTrainingGroups does.
ExpertLabelingResult RunSyntheticExpert(const RobotModel& model, const ElevationMap& map,
                                        const ExpertLabelingOptions& options,
                                        const FeatureMap* features = nullptr);

/// The seed of the noise stream for sampling seed `seed` (MixSeed of a fixed mix, base/random.h).
std::uint64_t NoiseSeed(std::uint64_t seed);

/// {"shallow_pit":n,...,"support_triangle":n,"undecided":n,"conflicts":n}.
nlohmann::ordered_json RuleCountsToJson(const RuleCounts& counts);

}  // namespace foothold
