// foothold walk: the walking experiment of Section 6.2 in the simulator. The robot walks a static
// crawl gait across a wooden step placed at random ahead of it, mapping the terrain with its own
// TOF camera, and every trial ends in success or in a classified failure (docs/EXPERIMENT.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/foothold_strategy.h"
#include "foothold/simulation/walk_files.h"
#include "foothold/simulation/walk_map.h"
#include "progress_bar.h"
#include "walk_output.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;

struct WalkCommandOptions {
  std::string strategy;
  int trials{100};
  std::uint64_t seed{1};
  std::string weights{"default"};
  std::string out;
  std::string map{"camera"};
  std::string localisation{"truth"};
  std::string map_uncertainty{"off"};
  std::string trunk{"level"};         // GaitParams::fit_trunk_tilt
  std::string balance{"centre"};      // GaitParams::balance_com
  std::string mixed_filter{"off"};    // TrialOptions::filter_mixed_pixels
  std::string support_spread{"off"};  // LegCheckOptions::support_spread_sigmas
  std::string noise{"all"};
  std::string robot;
  std::string terrain{"step"};
  std::string shard;
  int threads{0};
  bool json{false};
  bool quiet{false};
};

// Limit of --threads: more threads than any machine this runs on has cores (each holds its own
// simulated world). --trials: kMaxExperimentTrials.
constexpr int kMaxWalkThreads = 256;

// "all", one strategy, or a comma list of distinct strategies (run in the order given).
std::vector<Strategy> ParseStrategies(const std::string& text) {
  if (text == "all") return {kAllStrategies.begin(), kAllStrategies.end()};
  std::vector<Strategy> out;
  for (const std::string& item : SplitCommaList(text)) {
    const Strategy s = ParseOptionValue([&] { return ParseStrategy(item, "--strategy"); });
    if (std::find(out.begin(), out.end(), s) != out.end()) {
      throw UsageError("--strategy: '" + item + "' is listed twice");
    }
    out.push_back(s);
  }
  return out;
}

// The run's keys from the options; the weights' hash when `weights` were loaded.
WalkRunKeys RunKeysOf(const WalkCommandOptions& o, const ExperimentOptions& e,
                      const CostWeights* weights) {
  WalkRunKeys run;
  run.seed = o.seed;
  run.trials_per_strategy = o.trials;
  run.strategies = e.strategies;
  run.weights = o.weights;
  run.weights_hash = weights ? WeightsHash(*weights) : std::string();
  run.map = std::string(MapSourceName(e.trial.map_source));
  run.localisation = std::string(LocalisationName(e.trial.localisation));
  run.map_uncertainty = e.trial.uncertain_map ? "on" : "off";
  run.trunk = e.trial.gait.fit_trunk_tilt ? "fitted" : "level";
  run.balance = e.trial.gait.balance_com ? "com" : "centre";
  run.mixed_filter = e.trial.filter_mixed_pixels ? "on" : "off";
  run.support_spread = o.support_spread;
  run.robot = o.robot.empty() ? std::string("paper") : o.robot;
  run.terrain = o.terrain;
  run.noise = e.trial.noise.EnabledList();
  return run;
}

// The files --out gets: a shard's file, or trials.json and the figures.
std::vector<std::string> OutFiles(const WalkCommandOptions& o, ShardSpec shard) {
  if (shard.whole()) return WalkOutputFiles(o.out);
  return {(fs::path(o.out) / ShardFileName(shard)).string()};
}

// --shard K/N: usage errors name the option; a shard needs --out.
ShardSpec ShardOption(const WalkCommandOptions& o) {
  if (o.shard.empty()) return {};
  const ShardSpec shard = ParseOptionValue([&] { return ParseShardSpec(o.shard, "--shard"); });
  if (shard.count > o.trials) {
    std::ostringstream m;
    m << "--shard: " << shard.count << " shards of --trials " << o.trials
      << " would leave shards without a trial; use at most one shard per trial";
    throw UsageError(m.str());
  }
  if (o.out.empty()) throw UsageError("--shard needs --out, the folder of the shard file");
  return shard;
}

void WriteShardFile(const std::string& path, const WalkShard& shard) {
  const std::string text = WalkShardToJson(shard).dump(1) + "\n";
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

// The experiment of the options, checked before any trial runs.
ExperimentOptions ExperimentOf(const WalkCommandOptions& o) {
  ExperimentOptions e;
  e.flat_ground = o.terrain == "flat";
  e.strategies = ParseStrategies(o.strategy);
  e.trials = o.trials;
  e.seed = o.seed;
  e.threads = o.threads;
  e.shard = ShardOption(o);
  const MapSource map = ParseOptionValue([&] { return ParseMapSource(o.map, "--map"); });
  const Localisation localisation =
      ParseOptionValue([&] { return ParseLocalisation(o.localisation, "--localisation"); });
  if (localisation != Localisation::kTruth && map != MapSource::kCamera) {
    throw UsageError("--localisation " + o.localisation + " needs --map camera, not --map " +
                     o.map);
  }
  const TofNoiseOptions noise =
      ParseOptionValue([&] { return TofNoiseOptions::Parse(o.noise, "--noise"); });
  if (!o.out.empty()) {
    for (const std::string& file : OutFiles(o, e.shard)) {
      RequireDistinctPaths(file, "--out", o.weights, "--weights");
      if (!o.robot.empty()) RequireDistinctPaths(file, "--out", o.robot, "--robot");
    }
  }
  // Every length and force of the trial scaled to the robot (docs/SIMULATION.md).
  e.trial = TrialOptionsForRobot(RobotFromOption(o.robot));
  e.trial.map_source = map;
  e.trial.localisation = localisation;
  e.trial.uncertain_map = o.map_uncertainty == "on";
  e.trial.gait.fit_trunk_tilt = o.trunk == "fitted";
  e.trial.gait.balance_com = o.balance == "com";
  e.trial.filter_mixed_pixels = o.mixed_filter == "on";
  if (o.support_spread == "on") {
    e.trial.strategy.check.support_spread_sigmas = kSupportSpreadSigmasOn;
  }
  e.trial.noise = noise;
  e.Validate();  // every option, the robot's simulated model included, before any trial runs
  return e;
}

void PrintText(const WalkCommandOptions& o, const ExperimentOptions& e, const ExperimentResult& r) {
  std::cout << (e.flat_ground ? "walking on flat ground, "
                              : "walking across the step (Section 6.2), ")
            << e.trials << " trials per strategy, seed " << o.seed << ", map " << o.map
            << ", localisation " << o.localisation << ", noise " << e.trial.noise.EnabledList()
            << "\n";
  if (!e.shard.whole()) {
    std::cout << "shard " << e.shard.index << " of " << e.shard.count << ": "
              << r.trials.front().size() << " trials per strategy (i mod " << e.shard.count << " = "
              << e.shard.index << ")\n";
  }
  PrintExperimentSummary(r);
  if (o.out.empty()) return;
  if (!e.shard.whole()) {
    std::cout << "wrote " << OutFiles(o, e.shard).front() << "\n";
  } else {
    std::cout << "wrote " << (fs::path(o.out) / "trials.json").string()
              << ", fig14_body_angles.png, fig15_foot_heights.png, fig16_failure_rates.png and "
                 "index.html\n";
  }
}

int RunWalk(const WalkCommandOptions& o, bool weights_given) {
  ExperimentOptions e = ExperimentOf(o);
  bool needs_weights = weights_given;  // a given file is checked in any case
  for (const Strategy s : e.strategies) needs_weights = needs_weights || s != Strategy::kStatic;
  const CostWeights weights = needs_weights ? LoadWeightsOrPreset(o.weights) : CostWeights{};
  if (!o.out.empty()) CreateOutFolder(o.out, "--out");

  const auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar(o.quiet);
  e.progress = bar.Callback();
  const ExperimentResult r = RunExperiment(e, weights);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) {
    std::fprintf(stderr, "walk: %zu strategies x %zu trials in %.1f s on %d threads\n",
                 e.strategies.size(), r.trials.front().size(), wall_s, r.threads);
  }
  if (!o.out.empty()) {
    const WalkShard shard =
        MakeWalkShard(RunKeysOf(o, e, needs_weights ? &weights : nullptr), e.shard, r);
    if (e.shard.whole()) {
      WriteWalkOutputs(o.out, shard, e, weights, "walk");
    } else {
      WriteShardFile(OutFiles(o, e.shard).front(), shard);
    }
  }
  if (o.json) {
    PrintJson(ExperimentSummaryJson(r));
  } else {
    PrintText(o, e, r);
  }
  return 0;
}

std::function<int()> SetupWalk(CLI::App& app) {
  auto o = std::make_shared<WalkCommandOptions>();
  app.add_option("--strategy", o->strategy,
                 JoinEnumNames(kStrategyNames, ", ") +
                     ", a comma list of them (run on the same steps), or all")
      ->required();
  app.add_option("--trials", o->trials, "trials per strategy, 1 to 100000")
      ->check(IntRange(1, kMaxExperimentTrials));
  AddSeedOption(app, o->seed, "seed of the step placements and sensor noise");
  CLI::Option* weights_option = app.add_option(
      "--weights", o->weights,
      "cost weights: a weights file, 'paper' (Table 4) or 'default' (shipped); checked even "
      "when no strategy uses them");
  app.add_option("--out", o->out,
                 "folder for trials.json and the figures (Figs. 14-16), or for the shard file of "
                 "--shard; default: none, nothing written");
  app.add_option("--shard", o->shard,
                 "K/N: run shard K of N (K from 0 to N-1, N at most --trials): the trials i with "
                 "i mod N = K, each as in the whole run, into --out/shard-K-of-N.json (no "
                 "figures) for walk-merge; default: the whole run");
  app.add_option("--map", o->map,
                 "map the robot plans on: camera (its own TOF camera), prior (one scan "
                 "before the walk) or exact (the terrain sampled; for debugging)");
  app.add_option("--noise", o->noise,
                 "camera noise: comma list of none, range, mixed, dropout, all");
  app.add_option("--localisation", o->localisation,
                 "where the robot believes it is: truth (the simulator's pose), odometry (the "
                 "gait's motion with seeded drift) or camera (odometry corrected by registering "
                 "every frame); needs --map camera unless truth (docs/LOCALISATION.md)");
  app.add_option("--map-uncertainty", o->map_uncertainty,
                 "on: with --localisation odometry or camera, a foothold keeps away from edges by "
                 "twice the map's drift relative to the robot since the region was seen; off: the "
                 "map is taken as exact; default off: on measured no better (docs/LOCALISATION.md)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--trunk", o->trunk,
                 "the trunk's attitude: level (the paper's robot, Section 6.2) or fitted (tilted "
                 "to the plane through the four feet, the rule of select --fit-body; "
                 "docs/SIMULATION.md)")
      ->check(CLI::IsMember({"level", "fitted"}));
  app.add_option("--balance", o->balance,
                 "what the trunk shift keeps inside the support triangle: centre (the trunk's "
                 "centre, the paper's static gait) or com (the whole robot's centre of mass, the "
                 "legs' mass included); docs/SIMULATION.md")
      ->check(CLI::IsMember({"centre", "com"}));
  app.add_option("--mixed-filter", o->mixed_filter,
                 "on: remove the mixed pixels of every camera frame (points floating between an "
                 "edge and what lies behind it) before the map and the localisation see them; "
                 "default off (docs/SIMULATION.md)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--support-spread", o->support_spread,
                 "on: the leg check takes each map cell's height as the mean of its points "
                 "minus and plus two standard deviations of them, so a cell of mixed pixels "
                 "beyond an edge shows the drop it hides; default off (docs/LEG_CHECK.md)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--threads", o->threads, "worker threads, 0 to 256 (0: one per core)")
      ->check(IntRange(0, kMaxWalkThreads));
  app.add_option("--robot", o->robot, kRobotOptionHelp)->check(NonEmptyValue());
  app.add_option("--terrain", o->terrain,
                 "step (the step of Section 6.2, scaled to the robot) or flat (flat ground, the "
                 "same distance scaled); default step")
      ->check(CLI::IsMember({"step", "flat"}));
  app.add_flag("--json", o->json, "print one JSON object");
  AddQuietFlag(app, o->quiet);
  app.footer(
      "Each trial places the 30 x 10 cm step (scaled to a URDF robot's body height) at a seeded "
      "random distance and yaw ahead of the robot, which walks a static crawl gait across it. "
      "Failures: edge (a stance foot slides or "
      "rests on an edge), collision (a leg touches the step), fall, stuck. The same seed gives the "
      "same result with any thread count, and the shards of --shard merged by walk-merge the same "
      "trials.json as one run. See docs/EXPERIMENT.md.");
  return [o, weights_option]() { return RunWalk(*o, weights_option->count() > 0); };
}

}  // namespace

FOOTHOLD_COMMAND("walk", "walking trials across a random step (Section 6.2)", 60, SetupWalk);

}  // namespace foothold::cli
