#pragma once
/// @file
/// The files of a walking experiment (docs/EXPERIMENT.md, "Trials across machines";
/// docs/JSON.md): trials.json, the result of a whole experiment, and the shard file
/// shard-K-of-N.json, the trials one shard ran. Merging every shard of an experiment gives the
/// trials.json one run writes, byte for byte: both hold only what the seed and the options
/// decide (no wall time, no thread count).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "foothold/planning/cost_weights.h"
#include "foothold/simulation/experiment.h"

namespace foothold {

/// The options that decide an experiment's trials, as the command line gave them. Two shards
/// merge only when every key is equal.
struct WalkRunKeys {
  std::uint64_t seed{1};
  int trials_per_strategy{100};
  std::vector<Strategy> strategies{Strategy::kStatic};
  std::string weights{"default"};  ///< The --weights value: a file path or a preset name.
  /// WeightsHash of the weights the trials used; empty when no strategy used weights.
  std::string weights_hash;
  std::string map{"camera"};           ///< MapSourceName.
  std::string localisation{"truth"};   ///< LocalisationName.
  std::string map_uncertainty{"off"};  ///< "on" or "off": TrialOptions::uncertain_map.
  std::string trunk{"level"};  ///< "level" or "fitted": GaitParams::fit_trunk_tilt (--trunk).
  /// "centre" or "com": GaitParams::balance_com (--balance).
  std::string balance{"centre"};
  /// "on" or "off": TrialOptions::filter_mixed_pixels (--mixed-filter).
  std::string mixed_filter{"off"};
  /// "on" or "off": the leg check's support_spread_sigmas (--support-spread).
  std::string support_spread{"off"};
  std::string robot{"paper"};                ///< The --robot value, "paper" for the built-in robot.
  std::string terrain{"step"};               ///< "step" or "flat".
  std::string noise{"range,mixed,dropout"};  ///< TofNoiseOptions::EnabledList.
  bool operator==(const WalkRunKeys&) const = default;
};

/// "fnv1a64:" and 16 hex digits: the 64-bit FNV-1a hash of WeightsToJson(weights) (compact
/// dump). It tells weights apart, not files: the same weights in another layout hash the same.
/// Not a cryptographic hash: it detects a changed file, not a forged one.
std::string WeightsHash(const CostWeights& weights);

/// The keys as JSON, in the order both files write them: "seed", "trials_per_strategy",
/// "strategy_names", "weights", "weights_hash" (null when empty), "map", "localisation", "robot",
/// "map_uncertainty", "trunk", "balance", "mixed_filter", "support_spread",
/// "terrain", "noise".
nlohmann::ordered_json WalkRunKeysToJson(const WalkRunKeys& run);

/// Reads those keys of `j` (other keys are ignored); InputError naming `what` and the key.
WalkRunKeys WalkRunKeysFromJson(const nlohmann::ordered_json& j, std::string_view what);

/// The first key whose value differs between `a` and `b`, with both values ("seed" 1 and 2);
/// empty when a == b.
std::string DescribeDifference(const WalkRunKeys& a, const WalkRunKeys& b);

/// The trials of one shard of an experiment (the whole experiment: shard 0 of 1).
struct WalkShard {
  ShardSpec shard;
  WalkRunKeys run;
  /// [strategy][k]: the TrialToJson object of the shard's k-th trial (ShardTrialIndices), as
  /// written: a merge copies it unchanged.
  std::vector<std::vector<nlohmann::ordered_json>> trials;
  /// [strategy][k]: TrialFromJson of trials[strategy][k].
  std::vector<std::vector<TrialResult>> results;
};

/// The shard of `run` that `result` holds (RunExperiment with options.shard = shard).
WalkShard MakeWalkShard(const WalkRunKeys& run, ShardSpec shard, const ExperimentResult& result);

/// The summaries of a shard's trials (Summarize per strategy).
ExperimentResult ResultOf(const WalkShard& shard);

/// Largest shard file read [bytes]: 1 GiB. A trial is about 600 bytes, so 100,000 trials of
/// four strategies (the --trials limit) take 240 MB.
inline constexpr std::uint64_t kMaxWalkShardFileBytes = std::uint64_t{1} << 30;

/// "shard-K-of-N.json", the shard file of `shard`.
std::string ShardFileName(ShardSpec shard);

/// The shard a file name names when it has the form shard-K-of-N.json (digits, 0 <= K < N);
/// nullopt for any other name.
std::optional<ShardSpec> ShardOfFileName(std::string_view name);

/// The shard file: {"format":"foothold-walk-shard","version":1,"shard":{"index":K,"count":N},
/// the run keys, "trials":[every trial object, strategy by strategy, by index]}.
nlohmann::ordered_json WalkShardToJson(const WalkShard& shard);

/// Reads a shard file's text. InputError naming `what` for text that is not JSON, is larger
/// than kMaxWalkShardFileBytes or nests deeper than kMaxJsonDepth, a missing, extra or mistyped
/// key, a shard that does not exist (K >= N, N above the trials), or trials that are not exactly
/// the shard's: every strategy's trials ShardTrialIndices(trials_per_strategy, shard), in order.
WalkShard ParseWalkShard(std::string_view text, std::string_view what);

/// Reads the shard file `path` (ParseWalkShard); InputError naming `path`, also when its name is
/// a shard-K-of-N.json that is not the shard it holds.
WalkShard LoadWalkShard(const std::string& path);

/// The whole experiment from all of its shards (`first`: the file each came from, for
/// messages). InputError naming the files for shards of different runs (DescribeDifference) or
/// of different shard counts, a shard given twice, or a missing shard; none given is a
/// precondition (checked).
WalkShard MergeWalkShards(const std::vector<std::pair<std::string, WalkShard>>& shards);

/// trials.json of the whole experiment `whole` (shard 0 of 1, checked): the run keys, then
/// "strategies" (SummaryToJson of each), "paired" (CompareConsecutive), "trials" (every trial
/// object, strategy by strategy, by index).
nlohmann::ordered_json ExperimentDocument(const WalkShard& whole);

}  // namespace foothold
