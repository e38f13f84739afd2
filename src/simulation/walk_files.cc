#include "foothold/simulation/walk_files.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/json_parse.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/walk_map.h"
#include "json_fields.h"

namespace foothold {

using internal::OJson;

namespace {

constexpr const char* kShardFormat = "foothold-walk-shard";
constexpr int kShardVersion = 1;

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

bool IsWeightsHash(std::string_view text) {
  constexpr std::string_view prefix = "fnv1a64:";
  return text.size() == prefix.size() + 16 && text.substr(0, prefix.size()) == prefix &&
         text.find_first_not_of("0123456789abcdef", prefix.size()) == std::string_view::npos;
}

std::vector<Strategy> StrategiesAt(const OJson& j, std::string_view what) {
  const OJson& list = internal::ValueAt(j, "strategy_names", what);
  if (!list.is_array() || list.empty() || list.size() > kAllStrategies.size()) {
    internal::BadKey(what, "strategy_names", "is not a list of 1 to 4 strategy names");
  }
  std::vector<Strategy> out;
  for (const OJson& name : list) {
    if (!name.is_string()) internal::BadKey(what, "strategy_names", "holds a non-string");
    const Strategy s = ParseStrategy(name.get<std::string>(), std::string(what) + " strategy");
    if (std::find(out.begin(), out.end(), s) != out.end()) {
      internal::BadKey(what, "strategy_names", "lists a strategy twice");
    }
    out.push_back(s);
  }
  return out;
}

std::string WeightsHashAt(const OJson& j, std::string_view what) {
  const OJson& v = internal::ValueAt(j, "weights_hash", what);
  if (v.is_null()) return {};
  if (!v.is_string() || !IsWeightsHash(v.get<std::string>())) {
    internal::BadKey(what, "weights_hash", "is neither null nor fnv1a64: and 16 hex digits");
  }
  return v.get<std::string>();
}

// The map, terrain and noise keys, each in the one spelling the writer uses.
void ReadScene(const OJson& j, std::string_view what, WalkRunKeys& run) {
  run.map = internal::StringAt(j, "map", what);
  ParseMapSource(run.map, std::string(what) + " \"map\"");
  run.localisation = internal::StringAt(j, "localisation", what);
  ParseLocalisation(run.localisation, std::string(what) + " \"localisation\"");
  run.map_uncertainty = internal::StringAt(j, "map_uncertainty", what);
  if (run.map_uncertainty != "on" && run.map_uncertainty != "off") {
    internal::BadKey(what, "map_uncertainty", "is neither on nor off");
  }
  run.trunk = internal::StringAt(j, "trunk", what);
  if (run.trunk != "level" && run.trunk != "fitted") {
    internal::BadKey(what, "trunk", "is neither level nor fitted");
  }
  run.balance = internal::StringAt(j, "balance", what);
  if (run.balance != "centre" && run.balance != "com") {
    internal::BadKey(what, "balance", "is neither centre nor com");
  }
  run.mixed_filter = internal::StringAt(j, "mixed_filter", what);
  if (run.mixed_filter != "on" && run.mixed_filter != "off") {
    internal::BadKey(what, "mixed_filter", "is neither on nor off");
  }
  run.support_spread = internal::StringAt(j, "support_spread", what);
  if (run.support_spread != "on" && run.support_spread != "off") {
    internal::BadKey(what, "support_spread", "is neither on nor off");
  }
  run.terrain = internal::StringAt(j, "terrain", what);
  if (run.terrain != "step" && run.terrain != "flat") {
    internal::BadKey(what, "terrain", "is neither step nor flat");
  }
  run.noise = internal::StringAt(j, "noise", what);
  if (run.noise.size() > 64 ||
      TofNoiseOptions::Parse(run.noise, std::string(what) + " \"noise\"").EnabledList() !=
          run.noise) {
    internal::BadKey(what, "noise", "is not a list of noise models as walk writes it");
  }
}

}  // namespace

std::string WeightsHash(const CostWeights& weights) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(Fnv1a64(WeightsToJson(weights).dump())));
  return std::string("fnv1a64:") + hex;
}

OJson WalkRunKeysToJson(const WalkRunKeys& run) {
  OJson j;
  j["seed"] = run.seed;
  j["trials_per_strategy"] = run.trials_per_strategy;
  OJson names = OJson::array();
  for (const Strategy s : run.strategies) names.push_back(std::string(StrategyName(s)));
  j["strategy_names"] = names;
  j["weights"] = run.weights;
  j["weights_hash"] = run.weights_hash.empty() ? OJson() : OJson(run.weights_hash);
  j["map"] = run.map;
  j["localisation"] = run.localisation;
  j["map_uncertainty"] = run.map_uncertainty;
  j["trunk"] = run.trunk;
  j["balance"] = run.balance;
  j["mixed_filter"] = run.mixed_filter;
  j["support_spread"] = run.support_spread;
  j["robot"] = run.robot;
  j["terrain"] = run.terrain;
  j["noise"] = run.noise;
  return j;
}

WalkRunKeys WalkRunKeysFromJson(const OJson& j, std::string_view what) {
  WalkRunKeys run;
  run.seed = internal::WholeAt(j, "seed", what, std::numeric_limits<std::uint64_t>::max());
  run.trials_per_strategy =
      static_cast<int>(internal::WholeAt(j, "trials_per_strategy", what, kMaxExperimentTrials, 1));
  run.strategies = StrategiesAt(j, what);
  run.weights = internal::StringAt(j, "weights", what);
  run.weights_hash = WeightsHashAt(j, what);
  run.robot = internal::StringAt(j, "robot", what);
  ReadScene(j, what, run);
  return run;
}

std::string DescribeDifference(const WalkRunKeys& a, const WalkRunKeys& b) {
  const OJson ja = WalkRunKeysToJson(a), jb = WalkRunKeysToJson(b);
  for (const auto& [key, value] : ja.items()) {
    if (value != jb[key]) return '"' + key + "\" " + value.dump() + " and " + jb[key].dump();
  }
  return {};
}

WalkShard MakeWalkShard(const WalkRunKeys& run, ShardSpec shard, const ExperimentResult& result) {
  WalkShard out{shard, run, {}, result.trials};
  for (const auto& per_strategy : result.trials) {
    std::vector<OJson>& objects = out.trials.emplace_back();
    for (const TrialResult& t : per_strategy) objects.push_back(TrialToJson(t));
  }
  return out;
}

ExperimentResult ResultOf(const WalkShard& shard) {
  ExperimentResult r;
  r.trials = shard.results;
  for (std::size_t s = 0; s < shard.run.strategies.size(); ++s) {
    r.summaries.push_back(Summarize(shard.run.strategies[s], shard.results.at(s)));
  }
  return r;
}

std::string ShardFileName(ShardSpec shard) {
  std::ostringstream name;
  name << "shard-" << shard.index << "-of-" << shard.count << ".json";
  return name.str();
}

std::optional<ShardSpec> ShardOfFileName(std::string_view name) {
  constexpr std::string_view head = "shard-", tail = ".json";
  if (name.size() <= head.size() + tail.size() || name.substr(0, head.size()) != head ||
      name.substr(name.size() - tail.size()) != tail) {
    return std::nullopt;
  }
  std::string spec(name.substr(head.size(), name.size() - head.size() - tail.size()));
  const std::size_t of = spec.find("-of-");
  if (of == std::string::npos) return std::nullopt;
  spec.replace(of, 4, "/");
  try {
    return ParseShardSpec(spec, "shard file name");
  } catch (const InputError&) {
    return std::nullopt;
  }
}

OJson WalkShardToJson(const WalkShard& shard) {
  OJson j;
  j["format"] = kShardFormat;
  j["version"] = kShardVersion;
  j["shard"] = {{"index", shard.shard.index}, {"count", shard.shard.count}};
  const OJson run = WalkRunKeysToJson(shard.run);
  for (const auto& [key, value] : run.items()) j[key] = value;
  OJson trials = OJson::array();
  for (const auto& per_strategy : shard.trials) {
    for (const OJson& t : per_strategy) trials.push_back(t);
  }
  j["trials"] = std::move(trials);
  return j;
}

namespace {

// The shard keys of a shard file: its format, version and "shard"; 0 <= K < N <= trials.
ShardSpec ShardAt(const OJson& j, int trials, std::string_view what) {
  if (internal::ValueAt(j, "format", what) != kShardFormat) {
    internal::BadKey(what, "format", "is not \"foothold-walk-shard\" (not a walk shard file)");
  }
  if (internal::ValueAt(j, "version", what) != kShardVersion) {
    internal::BadKey(what, "version", "is not 1, the version this program reads");
  }
  const OJson& spec = internal::ValueAt(j, "shard", what);
  const std::string spec_what = std::string(what) + " \"shard\"";
  ShardSpec shard;
  shard.count = static_cast<int>(
      internal::WholeAt(spec, "count", spec_what, static_cast<unsigned>(trials), 1));
  shard.index = internal::IntAt(spec, "index", spec_what);
  if (shard.index >= shard.count) internal::BadKey(spec_what, "index", "is not below \"count\"");
  internal::RequireKeysOf(spec, OJson{{"index", 0}, {"count", 1}}, spec_what);
  return shard;
}

// The trials of `shard`: every strategy's ShardTrialIndices, in order.
void ReadTrials(const OJson& j, std::string_view what, WalkShard& shard) {
  const std::vector<int> indices = ShardTrialIndices(shard.run.trials_per_strategy, shard.shard);
  const OJson& trials = internal::ValueAt(j, "trials", what);
  if (!trials.is_array() || trials.size() != shard.run.strategies.size() * indices.size()) {
    std::ostringstream m;
    m << "is not a list of the shard's " << shard.run.strategies.size() * indices.size()
      << " trials (" << indices.size() << " per strategy)";
    internal::BadKey(what, "trials", m.str());
  }
  for (std::size_t p = 0; p < trials.size(); ++p) {
    const std::size_t s = p / indices.size(), k = p % indices.size();
    std::ostringstream trial_what;
    trial_what << what << " trial " << p;
    TrialResult t = TrialFromJson(trials[p], trial_what.str());
    if (t.index != indices[k] || t.strategy != shard.run.strategies[s]) {
      internal::BadKey(trial_what.str(), "index",
                       "or \"strategy\" is not the shard's next trial (strategy by strategy, "
                       "each by index, trial i in shard i mod N)");
    }
    if (k == 0) {
      shard.trials.emplace_back();
      shard.results.emplace_back();
    }
    shard.trials.back().push_back(trials[p]);
    shard.results.back().push_back(std::move(t));
  }
}

}  // namespace

// The most trials a shard's "trials" may hold, from the keys before it (written first by
// WalkShardToJson); nullopt when one is missing or malformed (ParseWalkShard reports it).
std::optional<std::size_t> TrialCountBound(const OJson& head, std::string_view what) {
  try {
    const WalkRunKeys run = WalkRunKeysFromJson(head, what);
    const ShardSpec shard = ShardAt(head, run.trials_per_strategy, what);
    return run.strategies.size() * ShardTrialIndices(run.trials_per_strategy, shard).size();
  } catch (const InputError&) {
    return std::nullopt;
  }
}

WalkShard ParseWalkShard(std::string_view text, std::string_view what) {
  const OJson j = ParseOrderedJson(
      text, what, kMaxWalkShardFileBytes,
      TopLevelArrayBound{"trials", [&](const OJson& head) { return TrialCountBound(head, what); }});
  internal::RequireKeysOf(j, WalkShardToJson(WalkShard{}), what);
  WalkShard shard;
  shard.run = WalkRunKeysFromJson(j, what);
  shard.shard = ShardAt(j, shard.run.trials_per_strategy, what);
  ReadTrials(j, what, shard);
  return shard;
}

WalkShard LoadWalkShard(const std::string& path) {
  const std::string what = "walk shard file '" + path + "'";
  WalkShard shard =
      ParseWalkShard(ReadWholeFile(path, "walk shard file", kMaxWalkShardFileBytes), what);
  const std::string name = std::filesystem::path(path).filename().string();
  const std::optional<ShardSpec> named = ShardOfFileName(name);
  if (named && *named != shard.shard) {
    std::ostringstream m;
    m << what << ": its name says shard " << named->index << " of " << named->count
      << ", it holds shard " << shard.shard.index << " of " << shard.shard.count;
    throw InputError(m.str());
  }
  return shard;
}

namespace {

// Every shard has the first one's run and count, and each of 0 .. N-1 is given once.
void RequireCompleteSet(const std::vector<std::pair<std::string, WalkShard>>& shards) {
  const auto& [first_name, first] = shards.front();
  std::vector<const std::string*> by_index(static_cast<std::size_t>(first.shard.count), nullptr);
  for (const auto& [name, shard] : shards) {
    std::ostringstream m;
    if (const std::string d = DescribeDifference(first.run, shard.run); !d.empty()) {
      m << "shard files '" << first_name << "' and '" << name
        << "' come from different runs: " << d;
    } else if (shard.shard.count != first.shard.count) {
      m << "shard files '" << first_name << "' and '" << name << "' split the trials into "
        << first.shard.count << " and " << shard.shard.count << " shards";
    } else if (const std::string* other = by_index[shard.shard.index]) {
      m << "shard " << shard.shard.index << " of " << shard.shard.count << " is given twice: '"
        << *other << "' and '" << name << "'";
    }
    if (!m.str().empty()) throw InputError(m.str());
    by_index[shard.shard.index] = &name;
  }
  std::ostringstream missing;
  for (std::size_t k = 0; k < by_index.size(); ++k) {
    if (!by_index[k]) missing << (missing.str().empty() ? "" : ", ") << k;
  }
  if (!missing.str().empty()) {
    std::ostringstream m;
    m << "shard " << missing.str() << " of " << first.shard.count
      << " is missing: no shard file given holds it (the run of '" << first_name << "')";
    throw InputError(m.str());
  }
}

}  // namespace

WalkShard MergeWalkShards(const std::vector<std::pair<std::string, WalkShard>>& shards) {
  FOOTHOLD_CHECK(!shards.empty(), "no shard to merge");
  RequireCompleteSet(shards);
  const WalkRunKeys& run = shards.front().second.run;
  const std::size_t strategies = run.strategies.size();
  WalkShard whole{ShardSpec{}, run, std::vector<std::vector<OJson>>(strategies),
                  std::vector<std::vector<TrialResult>>(strategies)};
  for (std::size_t s = 0; s < strategies; ++s) {
    whole.trials[s].resize(static_cast<std::size_t>(run.trials_per_strategy));
    whole.results[s].resize(static_cast<std::size_t>(run.trials_per_strategy));
    for (const auto& [name, shard] : shards) {
      for (std::size_t k = 0; k < shard.results[s].size(); ++k) {
        const auto i = static_cast<std::size_t>(shard.results[s][k].index);
        whole.trials[s][i] = shard.trials[s][k];
        whole.results[s][i] = shard.results[s][k];
      }
    }
  }
  return whole;
}

OJson ExperimentDocument(const WalkShard& whole) {
  FOOTHOLD_CHECK(whole.shard.whole(), "trials.json of shard " << whole.shard.index);
  const ExperimentResult r = ResultOf(whole);
  OJson j = WalkRunKeysToJson(whole.run);
  OJson summaries = OJson::array();
  for (const StrategySummary& s : r.summaries) summaries.push_back(SummaryToJson(s));
  j["strategies"] = std::move(summaries);
  OJson paired = OJson::array();
  for (const PairedComparison& c : CompareConsecutive(r))
    paired.push_back(PairedComparisonToJson(c));
  j["paired"] = std::move(paired);
  OJson trials = OJson::array();
  for (const auto& per_strategy : whole.trials) {
    for (const OJson& t : per_strategy) trials.push_back(t);
  }
  j["trials"] = std::move(trials);
  return j;
}

}  // namespace foothold
