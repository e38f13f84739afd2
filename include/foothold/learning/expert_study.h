#pragma once
/// @file
/// How the learned cost (ranking SVM, Section 5.2, or the boosted ranker) depends on the synthetic
/// expert's labels: pairwise accuracy against the number of training groups (a learning curve) and
/// against the expert's noise. Returns numbers; plots are drawn elsewhere. docs/EXPERT.md.
///
/// One draw of groups serves every point: the first groups of each leg train (nested subsets
/// for the learning curve, so a point differs from the next only by more data), the last
/// `test_groups` are held out and labelled without noise, so the held-out accuracy measures
/// agreement with the rules themselves.

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Most groups per leg any count of ExpertStudyOptions may ask for (group_counts entries,
/// noise_curve_groups, test_groups): 10 times the 1,000 of Section 5.2. The study draws
/// max(training) + test_groups poses and trains K + 1 SVMs per C per leg and point on up to
/// that many groups.
inline constexpr int kMaxStudyGroupsPerLeg = 10000;
/// Most points either curve may have (group_counts, noise_levels): 4 times the default 5.
inline constexpr std::size_t kMaxStudyCurvePoints = 20;

/// What to measure.
struct ExpertStudyOptions {
  /// Sampling, rules, and the noise of the learning curve's training labels (labeling.noise;
  /// groups_per_leg is ignored: the study draws what its points need).
  ExpertLabelingOptions labeling;
  /// Training groups per leg of the learning curve's points (Section 5.2 used 1000).
  std::vector<int> group_counts{50, 100, 200, 500, 1000};
  /// Expert noise of the noise curve's points (ApplyOrderNoise probability).
  std::vector<double> noise_levels{0.0, 0.05, 0.1, 0.2, 0.3};
  /// Training groups per leg of every noise-curve point.
  int noise_curve_groups{1000};
  /// Held-out groups per leg, labelled without noise.
  int test_groups{500};
  /// The model learned at every point (docs/EXPERT.md, "The study"): the paper's linear cost
  /// (default) or the boosted tree ranker.
  CostModel model{CostModel::kLinear};
  /// The ranking SVM (C by cross-validation on the training groups); model kLinear.
  RankingSvmOptions svm;
  /// The boosted tree ranker; model kBoosted.
  BoostedRankerOptions boosted;

  /// The learner of `model` with svm and boosted.
  CostLearningOptions Learner() const { return {model, svm, boosted}; }
  /// Progress of the whole study, in three stages: "drawing poses" (one item per pose),
  /// "ordering groups" (one per group) and "training" (one per fit of every point and leg).
  /// It replaces labeling.groups.progress, svm.progress and boosted.progress, which are not
  /// called. Empty: no reports.
  ProgressCallback progress;

  /// Throws UsageError naming the bad option: a count outside [max(min_groups, folds) of the
  /// model's learner, kMaxStudyGroupsPerLeg] (test_groups: [1, kMaxStudyGroupsPerLeg]), more than
  /// kMaxStudyCurvePoints points, a noise level outside [0, 1], invalid boosted options.
  void Validate() const;
};

/// One leg at one point.
struct StudyLegResult {
  double train_accuracy{0.0};  ///< On its own (possibly noisy) training labels (Table 5 style).
  double test_accuracy{0.0};   ///< On the clean held-out groups.
  double cv_accuracy{0.0};     ///< Cross-validated accuracy (at the chosen C for linear).
  std::optional<double> c;     ///< The chosen C of the linear cost; none for boosted.
};

/// Held-out pairs decided by one rule and how many of them the learned cost orders as the expert.
struct RulePairCounts {
  int pairs{0};
  int correct{0};
};

/// One point of a curve.
struct StudyPoint {
  double x{0.0};  ///< Groups per leg (learning curve) or noise probability (noise curve).
  int groups_per_leg{0};
  double noise{0.0};
  PerLeg<StudyLegResult> legs{};    ///< The results of each leg.
  double mean_train_accuracy{0.0};  ///< Mean over legs.
  double mean_test_accuracy{0.0};   ///< Mean over legs.
  /// Held-out pairs of all legs by the rule that decided them (priority order; the last entry
  /// counts the pairs similar on every rule), with how many the learned costs order correctly:
  /// which kinds of judgement the learned cost captures.
  std::array<RulePairCounts, kExpertRuleCount + 1> test_by_rule{};
};

/// Both curves.
struct ExpertStudyResult {
  std::vector<StudyPoint> learning_curve;  ///< One point per group_counts entry, in order.
  std::vector<StudyPoint> noise_curve;     ///< One point per noise_levels entry, in order.
  ExpertLabelingStats labeling;            ///< Statistics of the one draw (clean orders).
  CostModel model{CostModel::kLinear};     ///< The model learned (ExpertStudyOptions::model).
};

/// Runs both curves on `map`. `features` may be null (computed here).
/// @throws InputError for bad options or a map that cannot host the robot.
ExpertStudyResult RunExpertStudy(const RobotModel& model, const ElevationMap& map,
                                 const ExpertStudyOptions& options,
                                 const FeatureMap* features = nullptr);

/// {"model":"linear"|"boosted","learning_curve":[{"groups":n,"noise":p,"train_accuracy":a,"test_accuracy":a,
///  "legs":{"LF":{...,"C":c|null}},"test_by_rule":{"slope":{"pairs":n,"accuracy":a},...}},...],
///  "noise_curve":[...],"rules_decided":{...}}.
nlohmann::ordered_json ExpertStudyToJson(const ExpertStudyResult& result);

}  // namespace foothold
