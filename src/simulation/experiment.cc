#include "foothold/simulation/experiment.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/json_parse.h"
#include "json_fields.h"

namespace foothold {

std::pair<double, double> WilsonInterval95(int successes, int n) {
  FOOTHOLD_CHECK(n > 0 && successes >= 0 && successes <= n,
                 "Wilson interval of " << successes << " out of " << n);
  constexpr double z = 1.959963984540054;  // the 97.5 % quantile of the standard normal
  const double p = static_cast<double>(successes) / n;
  const double z2n = z * z / n;
  const double center = (p + 0.5 * z2n) / (1.0 + z2n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / (1.0 + z2n);
  // The bounds are exactly 0 and 1 at the extremes (the formula leaves a rounding residue).
  const double lo = successes == 0 ? 0.0 : std::max(0.0, center - half);
  const double hi = successes == n ? 1.0 : std::min(1.0, center + half);
  return {lo, hi};
}

double McNemarExactPValue(int only_a, int only_b) {
  FOOTHOLD_CHECK(only_a >= 0 && only_b >= 0, "McNemar counts " << only_a << ", " << only_b);
  const int n = only_a + only_b;
  if (n == 0) return 1.0;
  const int k = std::min(only_a, only_b);
  // P[X <= k] for X ~ Binomial(n, 1/2), summed in logs so that n in the thousands is exact to
  // rounding: log C(n, i) - n log 2.
  double tail = 0.0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

PairedComparison ComparePaired(const ExperimentResult& result, std::size_t a, std::size_t b) {
  FOOTHOLD_CHECK(a < result.trials.size() && b < result.trials.size() &&
                     a < result.summaries.size() && b < result.summaries.size(),
                 "strategy index " << a << " or " << b << " out of range");
  const auto& ta = result.trials[a];
  const auto& tb = result.trials[b];
  FOOTHOLD_CHECK(ta.size() == tb.size(),
                 "paired strategies ran " << ta.size() << " and " << tb.size() << " trials");
  PairedComparison c;
  c.a = result.summaries[a].strategy;
  c.b = result.summaries[b].strategy;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    FOOTHOLD_CHECK(ta[i].index == tb[i].index, "trial " << i << " is not paired");
    const bool fa = !ta[i].success, fb = !tb[i].success;
    if (fa && fb) ++c.both_failed;
    if (fa && !fb) ++c.only_a_failed;
    if (!fa && fb) ++c.only_b_failed;
    if (!fa && !fb) ++c.neither_failed;
  }
  c.p_value = McNemarExactPValue(c.only_a_failed, c.only_b_failed);
  return c;
}

std::vector<PairedComparison> CompareConsecutive(const ExperimentResult& result) {
  std::vector<PairedComparison> out;
  for (std::size_t k = 1; k < result.summaries.size(); ++k)
    out.push_back(ComparePaired(result, k - 1, k));
  return out;
}

nlohmann::ordered_json PairedComparisonToJson(const PairedComparison& c) {
  nlohmann::ordered_json j;
  j["a"] = std::string(StrategyName(c.a));
  j["b"] = std::string(StrategyName(c.b));
  j["both_failed"] = c.both_failed;
  j["only_a_failed"] = c.only_a_failed;
  j["only_b_failed"] = c.only_b_failed;
  j["neither_failed"] = c.neither_failed;
  j["mcnemar_p"] = c.p_value;
  return j;
}

std::vector<int> ShardTrialIndices(int trials, ShardSpec shard) {
  FOOTHOLD_CHECK(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count,
                 "shard " << shard.index << " of " << shard.count);
  std::vector<int> out;
  for (int i = shard.index; i < trials; i += shard.count) out.push_back(i);
  return out;
}

namespace {

// A whole number of decimal digits only ("07" is 7), below 2^31.
std::optional<int> ParseDigits(std::string_view text) {
  int value = 0;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) return {};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return {};
  return value;
}

}  // namespace

ShardSpec ParseShardSpec(std::string_view text, std::string_view what) {
  const std::size_t slash = text.find('/');
  const std::optional<int> k = ParseDigits(text.substr(0, slash));
  const std::optional<int> n =
      slash == std::string_view::npos ? std::nullopt : ParseDigits(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k >= *n) {
    std::ostringstream m;
    m << what << ": '" << QuoteForMessage(text)
      << "' is not K/N, shard K of N shards with 0 <= K < N (two whole numbers, K from 0)";
    throw InputError(m.str());
  }
  return {*k, *n};
}

void ExperimentOptions::Validate() const {
  if (strategies.empty()) throw UsageError("the experiment has no strategy to run");
  if (trials < 1) {
    throw UsageError("the number of trials must be at least 1, got " + std::to_string(trials));
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    std::ostringstream m;
    m << "shard " << shard.index << " of " << shard.count << " does not exist (0 <= K < N)";
    throw UsageError(m.str());
  }
  if (shard.count > trials) {
    std::ostringstream m;
    m << shard.count << " shards of " << trials
      << " trials would leave shards without a trial: at most one shard per trial";
    throw UsageError(m.str());
  }
  if (threads < 0) {
    throw UsageError("the number of threads must be >= 0, got " + std::to_string(threads));
  }
  trial.Validate();
}

TrialScene ExperimentScene(const ExperimentOptions& options, int index) {
  TrialScene scene = MakeTrialScene(options.seed, index, options.trial.placement);
  if (options.flat_ground) {
    scene.step.reset();
    scene.flat_goal_m = options.trial.flat_goal_m;
  }
  return scene;
}

int StrategySummary::count(FailureCause cause) const {
  for (std::size_t k = 0; k < kFailureCauses.size(); ++k) {
    if (kFailureCauses[k] == cause) return by_cause[k];
  }
  return 0;
}

StrategySummary Summarize(Strategy strategy, const std::vector<TrialResult>& trials) {
  StrategySummary s;
  s.strategy = strategy;
  s.trials = static_cast<int>(trials.size());
  for (const TrialResult& t : trials) {
    s.pose_error_mean_m += t.pose_error_mean_m / static_cast<double>(trials.size());
    s.pose_error_max_m = std::max(s.pose_error_max_m, t.pose_error_max_m);
    s.pose_error_max_yaw_deg = std::max(s.pose_error_max_yaw_deg, t.pose_error_max_deg);
    s.rejected_frames += t.rejected_frames;
    s.gated_frames += t.gated_frames;
    s.pose_sigma_mean_m += t.pose_sigma_mean_m / static_cast<double>(trials.size());
    if (t.success) continue;
    ++s.failures;
    for (std::size_t k = 0; k < kFailureCauses.size(); ++k) {
      if (kFailureCauses[k] == t.failure.cause) ++s.by_cause[k];
    }
  }
  return s;
}

ExperimentResult RunExperiment(const ExperimentOptions& options, const CostWeights& weights) {
  options.Validate();
  const std::vector<int> indices = ShardTrialIndices(options.trials, options.shard);
  const int strategies = static_cast<int>(options.strategies.size());
  const int total = strategies * static_cast<int>(indices.size());
  ExperimentResult result;
  result.trials.assign(static_cast<std::size_t>(strategies),
                       std::vector<TrialResult>(indices.size()));
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, total);
  result.threads = threads;

  // Work items interleave the strategies trial by trial, so every strategy progresses evenly.
  std::atomic<int> next{0};
  std::atomic<bool> abort{false};
  std::mutex mutex;  // guards first_error
  std::exception_ptr first_error;
  ProgressCounter progress(options.progress, "trials", static_cast<std::size_t>(total));
  const auto worker = [&]() {
    for (;;) {
      if (abort.load()) return;
      const int item = next.fetch_add(1);
      if (item >= total) return;
      const std::size_t k = static_cast<std::size_t>(item / strategies);
      const int s = item % strategies;
      try {
        const TrialScene scene = ExperimentScene(options, indices[k]);
        TrialResult r = RunTrial(scene, options.strategies[static_cast<std::size_t>(s)], weights,
                                 options.trial);
        r.index = indices[k];
        result.trials[static_cast<std::size_t>(s)][k] = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        abort.store(true);
        return;
      }
      progress.Advance();  // thread-safe, the reports serialised
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);

  for (int s = 0; s < strategies; ++s) {
    result.summaries.push_back(Summarize(options.strategies[static_cast<std::size_t>(s)],
                                         result.trials[static_cast<std::size_t>(s)]));
  }
  return result;
}

nlohmann::ordered_json SummaryToJson(const StrategySummary& summary) {
  nlohmann::ordered_json j;
  j["strategy"] = std::string(StrategyName(summary.strategy));
  j["trials"] = summary.trials;
  j["failures"] = summary.failures;
  j["failure_rate"] = summary.failure_rate();
  const auto ci = summary.ci95();
  j["ci95"] = {ci.first, ci.second};
  nlohmann::ordered_json causes = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < kFailureCauses.size(); ++k) {
    causes[std::string(FailureCauseName(kFailureCauses[k]))] = summary.by_cause[k];
  }
  j["by_cause"] = causes;
  const std::optional<double> paper = PaperFailureRate(summary.strategy);
  j["paper_failure_rate"] = paper ? nlohmann::ordered_json(*paper) : nlohmann::ordered_json();
  j["pose_error_mean_m"] = summary.pose_error_mean_m;
  j["pose_error_max_m"] = summary.pose_error_max_m;
  j["pose_error_max_yaw_deg"] = summary.pose_error_max_yaw_deg;
  j["rejected_frames"] = summary.rejected_frames;
  j["gated_frames"] = summary.gated_frames;
  j["pose_sigma_mean_m"] = summary.pose_sigma_mean_m;
  return j;
}

nlohmann::ordered_json TrialToJson(const TrialResult& t) {
  nlohmann::ordered_json j;
  j["index"] = t.index;
  j["seed"] = t.seed;
  if (t.step) {
    j["step"] = {{"center_x_m", t.step->center_x_m},
                 {"center_y_m", t.step->center_y_m},
                 {"yaw_deg", RadToDeg(t.step->yaw_rad)}};
  } else {
    j["step"] = nullptr;
  }
  j["strategy"] = std::string(StrategyName(t.strategy));
  j["success"] = t.success;
  j["cause"] = std::string(FailureCauseName(t.failure.cause));
  j["detail"] = t.failure.detail;
  j["failure_leg"] = t.failure.leg ? nlohmann::ordered_json(std::string(LegName(*t.failure.leg)))
                                   : nlohmann::ordered_json();
  j["failure_time_s"] =
      t.success ? nlohmann::ordered_json() : nlohmann::ordered_json(t.failure.time_s);
  j["sim_time_s"] = t.sim_time_s;
  j["distance_m"] = t.distance_m;
  j["swings"] = t.swings;
  j["frames"] = t.frames;
  j["max_abs_roll_deg"] = t.max_abs_roll_deg;
  j["max_abs_pitch_deg"] = t.max_abs_pitch_deg;
  j["min_stability_margin_m"] = t.min_stability_margin_m;
  j["max_slide_m"] = t.max_slide_m;
  j["rejected_by_check"] = t.rejected_by_check;
  j["check_fallbacks"] = t.check_fallbacks;
  j["widened_choices"] = t.widened_choices;
  j["pose_error_mean_m"] = t.pose_error_mean_m;
  j["pose_error_max_m"] = t.pose_error_max_m;
  j["pose_error_max_yaw_deg"] = t.pose_error_max_deg;
  j["rejected_frames"] = t.rejected_frames;
  j["gated_frames"] = t.gated_frames;
  j["pose_sigma_mean_m"] = t.pose_sigma_mean_m;
  j["pose_sigma_max_m"] = t.pose_sigma_max_m;
  j["uncertainty_fallbacks"] = t.uncertainty_fallbacks;
  j["mixed_pixels_removed"] = t.mixed_pixels_removed;
  return j;
}

namespace {

using internal::BadKey;
using internal::IntAt;
using internal::NumberAt;
using internal::OJson;
using internal::RequireKeysOf;
using internal::StringAt;
using internal::WholeAt;

FailureCause CauseAt(const OJson& j, std::string_view what) {
  const std::string& name = StringAt(j, "cause", what);
  if (const std::optional<FailureCause> c = ParseEnum(kFailureCauseNames, name)) return *c;
  BadKey(what, "cause", "is not " + JoinEnumNames(kFailureCauseNames));
}

// Largest simulated time and distance a trial file may claim: far beyond any walk (a crossing
// takes about 30 s over 2 m), so a mistyped or hostile value is an error, not a statistic.
constexpr double kMaxTrialSimTimeS = 1e6;
constexpr double kMaxTrialDistanceM = 1e6;

// Throws InputError naming `key` unless lo <= value <= hi.
void RequireWithin(const char* key, double value, double lo, double hi, std::string_view what) {
  if (value >= lo && value <= hi) return;
  std::ostringstream m;
  m << "is " << value << ", outside [" << lo << ", " << hi << "]";
  BadKey(what, key, m.str());
}

// TrialToJson of a trial with a step: every key a trial object has, the step's too.
const OJson& TrialShape() {
  static const OJson shape = [] {
    TrialResult t;
    t.step = StepPlacement{};
    return TrialToJson(t);
  }();
  return shape;
}

std::optional<StepPlacement> StepAt(const OJson& j, std::string_view what) {
  const OJson& v = internal::ValueAt(j, "step", what);
  if (v.is_null()) return std::nullopt;
  const std::string step_what = std::string(what) + " step";
  RequireKeysOf(v, TrialShape()["step"], step_what);
  return StepPlacement{NumberAt(v, "center_x_m", step_what), NumberAt(v, "center_y_m", step_what),
                       DegToRad(NumberAt(v, "yaw_deg", step_what))};
}

// The failure of a trial object; its cause agrees with "success".
Failure FailureAt(const OJson& j, bool success, std::string_view what) {
  Failure f;
  f.cause = CauseAt(j, what);
  if (success != (f.cause == FailureCause::kNone)) {
    BadKey(what, "cause", success ? "is a failure of a successful trial" : "is none for a failure");
  }
  f.detail = StringAt(j, "detail", what);
  if (!internal::ValueAt(j, "failure_leg", what).is_null()) {
    f.leg = ParseLeg(StringAt(j, "failure_leg", what));
    if (!f.leg) BadKey(what, "failure_leg", "is not LF, RF, LB or RB");
  }
  const double time_s = NumberAt(j, "failure_time_s", what);  // null for a success
  f.time_s = success ? 0.0 : time_s;
  return f;
}

}  // namespace

TrialResult TrialFromJson(const nlohmann::ordered_json& j, std::string_view what) {
  RequireKeysOf(j, TrialShape(), what);
  TrialResult t;
  t.index = IntAt(j, "index", what);
  t.seed = WholeAt(j, "seed", what, std::numeric_limits<std::uint64_t>::max());
  t.step = StepAt(j, what);
  t.strategy = ParseStrategy(StringAt(j, "strategy", what), std::string(what) + " \"strategy\"");
  const OJson& success = internal::ValueAt(j, "success", what);
  if (!success.is_boolean()) BadKey(what, "success", "is not true or false");
  t.success = success.get<bool>();
  t.failure = FailureAt(j, t.success, what);
  t.sim_time_s = NumberAt(j, "sim_time_s", what);
  RequireWithin("sim_time_s", t.sim_time_s, 0.0, kMaxTrialSimTimeS, what);
  t.distance_m = NumberAt(j, "distance_m", what);
  RequireWithin("distance_m", t.distance_m, -kMaxTrialDistanceM, kMaxTrialDistanceM, what);
  t.swings = IntAt(j, "swings", what);
  t.frames = IntAt(j, "frames", what);
  t.max_abs_roll_deg = NumberAt(j, "max_abs_roll_deg", what);
  RequireWithin("max_abs_roll_deg", t.max_abs_roll_deg, 0.0, 180.0, what);
  t.max_abs_pitch_deg = NumberAt(j, "max_abs_pitch_deg", what);
  RequireWithin("max_abs_pitch_deg", t.max_abs_pitch_deg, 0.0, 180.0, what);
  t.min_stability_margin_m = NumberAt(j, "min_stability_margin_m", what);
  t.max_slide_m = NumberAt(j, "max_slide_m", what);
  RequireWithin("max_slide_m", t.max_slide_m, 0.0, kMaxTrialDistanceM, what);
  t.rejected_by_check = IntAt(j, "rejected_by_check", what);
  t.check_fallbacks = IntAt(j, "check_fallbacks", what);
  t.widened_choices = IntAt(j, "widened_choices", what);
  t.pose_error_mean_m = NumberAt(j, "pose_error_mean_m", what);
  RequireWithin("pose_error_mean_m", t.pose_error_mean_m, 0.0, kMaxTrialDistanceM, what);
  t.pose_error_max_m = NumberAt(j, "pose_error_max_m", what);
  RequireWithin("pose_error_max_m", t.pose_error_max_m, 0.0, kMaxTrialDistanceM, what);
  t.pose_error_max_deg = NumberAt(j, "pose_error_max_yaw_deg", what);
  RequireWithin("pose_error_max_yaw_deg", t.pose_error_max_deg, 0.0, 360.0, what);
  t.rejected_frames = IntAt(j, "rejected_frames", what);
  t.gated_frames = IntAt(j, "gated_frames", what);
  t.pose_sigma_mean_m = NumberAt(j, "pose_sigma_mean_m", what);
  RequireWithin("pose_sigma_mean_m", t.pose_sigma_mean_m, 0.0, kMaxTrialDistanceM, what);
  t.pose_sigma_max_m = NumberAt(j, "pose_sigma_max_m", what);
  RequireWithin("pose_sigma_max_m", t.pose_sigma_max_m, 0.0, kMaxTrialDistanceM, what);
  t.uncertainty_fallbacks = IntAt(j, "uncertainty_fallbacks", what);
  t.mixed_pixels_removed = IntAt(j, "mixed_pixels_removed", what);
  return t;
}

}  // namespace foothold
