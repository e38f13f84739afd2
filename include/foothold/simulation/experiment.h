#pragma once
/// @file
/// The walking experiment of Section 6.2: N trials per strategy over randomly placed steps,
/// spread over threads (one World per thread at a time), with failure rates, Wilson 95 %
/// intervals and failures by cause. The result depends on the seed only, never on the thread
/// count: trial i of every strategy meets the same step (MakeTrialScene(seed, i)). A shard runs
/// every N-th trial of the same experiment, with the same results (docs/EXPERIMENT.md,
/// "Trials across machines").

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>
#include <vector>

#include "foothold/base/progress.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/simulation/failure.h"
#include "foothold/simulation/foothold_strategy.h"
#include "foothold/simulation/trial.h"

namespace foothold {

/// The 95 % Wilson score interval [lo, hi] of a proportion with `successes` out of `n` trials
/// (z = 1.959964). Precondition 0 <= successes <= n, n > 0 (checked).
std::pair<double, double> WilsonInterval95(int successes, int n);

/// Most trials per strategy an experiment runs: 1,000 times the 100 of Section 6.2.
inline constexpr int kMaxExperimentTrials = 100000;

/// Shard `index` of `count` (0-based, as Slurm's SLURM_ARRAY_TASK_ID): trial i belongs to shard
/// i mod count. The default is the whole experiment.
struct ShardSpec {
  int index{0};
  int count{1};
  bool whole() const { return count == 1; }
  bool operator==(const ShardSpec&) const = default;
};

/// The trials of `shard` among `trials`: index, index + count, ... below `trials`, ascending.
std::vector<int> ShardTrialIndices(int trials, ShardSpec shard);

/// Parses "K/N" (two whole numbers, 0 <= K < N); InputError naming `what` and quoting `text`
/// otherwise.
ShardSpec ParseShardSpec(std::string_view text, std::string_view what);

/// What the experiment runs.
struct ExperimentOptions {
  std::vector<Strategy> strategies{Strategy::kStatic};
  int trials{100};  ///< Per strategy (Section 6.2: "three groups ... 100 times, respectively").
  std::uint64_t seed{1};
  /// The trials run: ShardTrialIndices(trials, shard), each exactly as in the whole experiment.
  /// At most `trials` shards (none is empty).
  ShardSpec shard;
  int threads{0};  ///< 0: std::thread::hardware_concurrency().
  /// Walk on flat ground (TrialOptions::flat_goal_m ahead) instead of across the step; the
  /// trials then differ in their sensor noise only.
  bool flat_ground{false};
  TrialOptions trial;
  /// Progress of RunExperiment: stage "trials", one item per finished (strategy, trial) pair,
  /// strategies.size() x the shard's trials items; called from the worker threads, serialised.
  /// Empty: no reports.
  ProgressCallback progress;

  /// Throws InputError naming the field for a bad value.
  void Validate() const;
};

/// The scene of trial `index`: MakeTrialScene(seed, index, placement), without the step and with
/// the goal trial.flat_goal_m on flat ground.
TrialScene ExperimentScene(const ExperimentOptions& options, int index);

/// The outcome of one strategy.
struct StrategySummary {
  Strategy strategy{Strategy::kStatic};
  int trials{0};
  int failures{0};
  /// Localisation (docs/LOCALISATION.md; 0 with truth): the mean of the trials' mean pose errors
  /// [m], the largest pose error of any trial [m] and yaw [deg], and the frames rejected in all.
  double pose_error_mean_m{0.0};
  double pose_error_max_m{0.0};
  double pose_error_max_yaw_deg{0.0};
  int rejected_frames{0};
  /// The filter (docs/LOCALISATION.md, "The filter"): registrations its gate refused in all, and
  /// the mean of the trials' mean horizontal 1-sigma position [m].
  int gated_frames{0};
  double pose_sigma_mean_m{0.0};
  /// Failures by cause, in kFailureCauses order (edge, collision, fall, stuck).
  std::array<int, 4> by_cause{0, 0, 0, 0};
  double failure_rate() const { return trials > 0 ? static_cast<double>(failures) / trials : 0.0; }
  /// WilsonInterval95(failures, trials).
  std::pair<double, double> ci95() const { return WilsonInterval95(failures, trials); }
  /// Failures of one cause.
  int count(FailureCause cause) const;
};

/// Everything the experiment produced.
struct ExperimentResult {
  std::vector<StrategySummary> summaries;  ///< One per strategy, in the options' order.
  /// [strategy][k]: the k-th trial of the shard run (ShardTrialIndices), all of them for the
  /// whole experiment; TrialResult::index is its index in the experiment.
  std::vector<std::vector<TrialResult>> trials;
  int threads{1};  ///< Threads used.
};

/// Summarises the trials of one strategy.
StrategySummary Summarize(Strategy strategy, const std::vector<TrialResult>& trials);

/// Runs every (strategy, trial) pair on `threads` threads, reporting to options.progress.
ExperimentResult RunExperiment(const ExperimentOptions& options, const CostWeights& weights);

/// Two strategies compared trial by trial on the same step placements (paired), with the exact
/// two-sided McNemar test: under "no difference" each discordant trial is as likely to fail
/// with either strategy, so only_a ~ Binomial(only_a + only_b, 1/2).
struct PairedComparison {
  Strategy a{Strategy::kStatic};
  Strategy b{Strategy::kStatic};
  int both_failed{0};
  int only_a_failed{0};  ///< Trials where a failed and b succeeded.
  int only_b_failed{0};  ///< Trials where b failed and a succeeded.
  int neither_failed{0};
  /// Two-sided exact p-value, min(1, 2 P[X <= min(only_a, only_b)]) for X ~ Binomial(only_a +
  /// only_b, 1/2); 1 when no trial is discordant.
  double p_value{1.0};
};

/// The exact two-sided McNemar p-value of `only_a` against `only_b` discordant trials.
/// Precondition: both >= 0 (checked).
double McNemarExactPValue(int only_a, int only_b);

/// Compares strategies `a` and `b` of `result` (indices into summaries/trials) trial by trial.
/// Precondition: both ran the same number of trials (checked).
PairedComparison ComparePaired(const ExperimentResult& result, std::size_t a, std::size_t b);

/// Every pair of consecutive strategies of `result` (static-line, line-rect, ...), in order.
std::vector<PairedComparison> CompareConsecutive(const ExperimentResult& result);

/// {"a":s,"b":s,"both_failed":n,"only_a_failed":n,"only_b_failed":n,"neither_failed":n,
/// "mcnemar_p":p}.
nlohmann::ordered_json PairedComparisonToJson(const PairedComparison& c);

/// The summary as JSON: {"strategy":s,"trials":n,"failures":f,"failure_rate":r,
/// "ci95":[lo,hi],"by_cause":{"edge":..,"collision":..,"fall":..,"stuck":..}} plus
/// "paper_failure_rate" (number or null).
nlohmann::ordered_json SummaryToJson(const StrategySummary& summary);

/// One trial as JSON (index, seed, step, outcome, cause, detail, time, distance, swings, ...).
nlohmann::ordered_json TrialToJson(const TrialResult& trial);

/// Reads a TrialToJson object back: exactly its keys, in its order, with its types (a number may
/// be null, as a non-finite one is written); "cause" is "none" exactly when "success" is true.
/// The step's yaw comes back from degrees to rounding. InputError naming `what` and the key.
TrialResult TrialFromJson(const nlohmann::ordered_json& j, std::string_view what);

}  // namespace foothold
