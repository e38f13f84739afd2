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
#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/core/parse.h"
#include "foothold/cost/cost_weights.h"
#include "foothold/walk/experiment.h"
#include "foothold/walk/walk_figures.h"
#include "progress_bar.h"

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
  std::string noise{"all"};
  std::string robot;
  std::string terrain{"step"};
  int threads{0};
  bool json{false};
  bool quiet{false};
};

// Limits of --trials and --threads: 1,000 times the 100 trials per strategy of Section 6.2, and
// more threads than any machine this runs on has cores (each holds its own simulated world).
constexpr int kMaxWalkTrials = 100000;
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

// The files WriteOutputs writes into --out.
std::vector<std::string> OutputFiles(const std::string& out) {
  std::vector<std::string> files;
  for (const char* name : {"trials.json", "fig14_body_angles.png", "fig15_foot_heights.png",
                           "fig16_failure_rates.png"}) {
    files.push_back((fs::path(out) / name).string());
  }
  return files;
}

std::string Percent(double x, int digits = 1) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << 100.0 * x << " %";
  return out.str();
}

// The trial shown in Figs. 14 and 15: the first successful trial of the best strategy (lowest
// failure rate, the earlier strategy on a tie); trial 0 of the first strategy when none succeeded.
std::pair<std::size_t, int> FigureTrial(const ExperimentResult& r) {
  std::size_t best = 0;
  for (std::size_t s = 1; s < r.summaries.size(); ++s) {
    if (r.summaries[s].failures < r.summaries[best].failures) best = s;
  }
  for (const TrialResult& t : r.trials[best]) {
    if (t.success) return {best, t.index};
  }
  return {0, 0};
}

void WriteOutputs(const WalkCommandOptions& o, const ExperimentOptions& e,
                  const CostWeights& weights, const ExperimentResult& r, double wall_s) {
  // All trials and the summaries.
  nlohmann::ordered_json all;
  all["seed"] = o.seed;
  all["trials_per_strategy"] = o.trials;
  all["weights"] = o.weights;
  all["map"] = o.map;
  all["localisation"] = o.localisation;
  all["robot"] = o.robot.empty() ? std::string("paper") : o.robot;
  all["terrain"] = o.terrain;
  all["noise"] = e.trial.noise.EnabledList();
  all["threads"] = r.threads;
  all["wall_time_s"] = wall_s;
  nlohmann::ordered_json summaries = nlohmann::ordered_json::array();
  for (const StrategySummary& s : r.summaries) summaries.push_back(SummaryToJson(s));
  all["strategies"] = summaries;
  nlohmann::ordered_json paired = nlohmann::ordered_json::array();
  for (const PairedComparison& c : CompareConsecutive(r))
    paired.push_back(PairedComparisonToJson(c));
  all["paired"] = paired;
  nlohmann::ordered_json trials = nlohmann::ordered_json::array();
  for (const auto& per_strategy : r.trials) {
    for (const TrialResult& t : per_strategy) trials.push_back(TrialToJson(t));
  }
  all["trials"] = trials;
  WriteFileAtomically((fs::path(o.out) / "trials.json").string(),
                      [&](std::ostream& out) { out << all.dump(1) << "\n"; });

  // Fig. 16 over every strategy run.
  RenderFailureRateFigure(r.summaries,
                          "Fig. 16: failures, " + std::to_string(o.trials) + " trials each")
      .SavePng((fs::path(o.out) / "fig16_failure_rates.png").string());

  // Figs. 14 and 15 for one trial, run again with its record (the same seed gives the same run).
  const auto [s, index] = FigureTrial(r);
  const Strategy strategy = r.summaries[s].strategy;
  const TrialScene scene = ExperimentScene(e, index);
  TrialRecord record;
  const TrialResult again = RunTrial(scene, strategy, weights, e.trial, &record);
  std::ostringstream what;
  what << " (" << StrategyName(strategy) << ", trial " << index
       << (again.success ? "" : ", " + std::string(FailureCauseName(again.failure.cause))) << ")";
  RenderBodyAngleFigure(record, "Fig. 14: trunk roll, pitch" + what.str())
      .SavePng((fs::path(o.out) / "fig14_body_angles.png").string());
  const CrossingPhases phases =
      scene.step ? ComputeCrossingPhases(record, *scene.step, e.trial.step_depth_m)
                 : CrossingPhases{};
  RenderFootHeightFigure(record, phases, "Fig. 15: foot z in body frame" + what.str())
      .SavePng((fs::path(o.out) / "fig15_foot_heights.png").string());
}

std::function<int()> SetupWalk(CLI::App& app) {
  auto o = std::make_shared<WalkCommandOptions>();
  app.add_option(
         "--strategy", o->strategy,
         "static, line, rect, rect+check, a comma list of them (run on the same steps), or all")
      ->required();
  app.add_option("--trials", o->trials, "trials per strategy, 1 to 100000")
      ->check(IntRange(1, kMaxWalkTrials));
  AddSeedOption(app, o->seed, "seed of the step placements and sensor noise");
  CLI::Option* weights_option = app.add_option(
      "--weights", o->weights,
      "cost weights: a weights file, 'paper' (Table 4) or 'default' (shipped); checked even "
      "when no strategy uses them");
  app.add_option(
      "--out", o->out,
      "folder for trials.json and the figures (Figs. 14-16); default: none, nothing written");
  app.add_option("--map", o->map,
                 "map the robot plans on: camera (its own TOF camera), prior (one scan "
                 "before the walk) or exact (the terrain sampled; for debugging)");
  app.add_option("--noise", o->noise,
                 "camera noise: comma list of none, range, mixed, dropout, all");
  app.add_option("--localisation", o->localisation,
                 "where the robot believes it is: truth (the simulator's pose), odometry (the "
                 "gait's motion with seeded drift) or camera (odometry corrected by registering "
                 "every frame); needs --map camera unless truth (docs/LOCALISATION.md)");
  app.add_option("--threads", o->threads, "worker threads, 0 to 256 (0: one per core)")
      ->check(IntRange(0, kMaxWalkThreads));
  app.add_option("--robot", o->robot, kRobotOptionHelp);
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
      "same result with any thread count. See docs/EXPERIMENT.md.");
  return [o, weights_option]() {
    ExperimentOptions e;
    e.flat_ground = o->terrain == "flat";
    e.strategies = ParseStrategies(o->strategy);
    e.trials = o->trials;
    e.seed = o->seed;
    e.threads = o->threads;
    const MapSource map = ParseOptionValue([&] { return ParseMapSource(o->map, "--map"); });
    const Localisation localisation = ParseOptionValue(
        [&] { return ParseLocalisation(o->localisation, "--localisation"); });
    if (localisation != Localisation::kTruth && map != MapSource::kCamera) {
      throw UsageError("--localisation " + o->localisation + " needs --map camera, not --map " +
                       o->map);
    }
    const TofNoiseOptions noise =
        ParseOptionValue([&] { return TofNoiseOptions::Parse(o->noise, "--noise"); });
    if (!o->out.empty()) {
      for (const std::string& file : OutputFiles(o->out)) {
        RequireDistinctPaths(file, "--out", o->weights, "--weights");
        if (!o->robot.empty()) RequireDistinctPaths(file, "--out", o->robot, "--robot");
      }
    }
    // Every length and force of the trial scaled to the robot (docs/SIMULATION.md).
    e.trial = TrialOptionsForRobot(RobotFromOption(o->robot));
    e.trial.map_source = map;
    e.trial.localisation = localisation;
    e.trial.noise = noise;
    e.Validate();  // every option, the robot's simulated model included, before any trial runs
    bool needs_weights = weights_option->count() > 0;  // a given file is checked in any case
    for (const Strategy s : e.strategies) needs_weights = needs_weights || s != Strategy::kStatic;
    const CostWeights weights = needs_weights ? LoadWeightsOrPreset(o->weights) : CostWeights{};
    if (!o->out.empty()) {
      std::error_code ec;
      fs::create_directories(o->out, ec);
      if (ec || !fs::is_directory(o->out)) {
        throw InputError("--out '" + o->out + "' cannot be created as a folder");
      }
    }

    const auto t0 = std::chrono::steady_clock::now();
    ProgressBar bar(o->quiet);
    e.progress = bar.Callback();
    const ExperimentResult r = RunExperiment(e, weights);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!o->quiet) {
      std::fprintf(stderr, "walk: %zu strategies x %d trials in %.1f s on %d threads\n",
                   e.strategies.size(), e.trials, wall_s, r.threads);
    }
    if (!o->out.empty()) WriteOutputs(*o, e, weights, r, wall_s);

    if (o->json) {
      if (r.summaries.size() == 1) {
        PrintJson(SummaryToJson(r.summaries.front()));
      } else {
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (const StrategySummary& s : r.summaries) list.push_back(SummaryToJson(s));
        nlohmann::ordered_json paired = nlohmann::ordered_json::array();
        for (const PairedComparison& c : CompareConsecutive(r))
          paired.push_back(PairedComparisonToJson(c));
        PrintJson(nlohmann::ordered_json{{"strategies", list}, {"paired", paired}});
      }
      return 0;
    }
    std::cout << (e.flat_ground ? "walking on flat ground, "
                                : "walking across the step (Section 6.2), ")
              << e.trials << " trials per strategy, seed " << o->seed << ", map " << o->map
              << ", noise " << e.trial.noise.EnabledList() << "\n";
    for (const StrategySummary& s : r.summaries) {
      const auto ci = s.ci95();
      std::cout << std::left << std::setw(11) << StrategyName(s.strategy) << std::right << " "
                << s.failures << "/" << s.trials << " failed (" << Percent(s.failure_rate())
                << ", 95 % CI " << Percent(ci.first) << " - " << Percent(ci.second) << "):";
      for (const FailureCause c : kFailureCauses) {
        std::cout << " " << FailureCauseName(c) << " " << s.count(c);
      }
      if (const std::optional<double> paper = PaperFailureRate(s.strategy)) {
        std::cout << "; paper " << Percent(*paper, 0);
      }
      std::cout << "\n";
    }
    for (const PairedComparison& c : CompareConsecutive(r)) {
      std::cout << "paired " << StrategyName(c.a) << " vs " << StrategyName(c.b) << ": only "
                << StrategyName(c.a) << " failed " << c.only_a_failed << ", only "
                << StrategyName(c.b) << " failed " << c.only_b_failed << ", both " << c.both_failed
                << " (exact McNemar p = " << std::setprecision(3) << c.p_value << ")\n";
    }
    if (!o->out.empty()) {
      std::cout << "wrote " << (fs::path(o->out) / "trials.json").string()
                << " and fig14_body_angles.png, fig15_foot_heights.png, fig16_failure_rates.png\n";
    }
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("walk", "walking trials across a random step (Section 6.2)", 60, SetupWalk);

}  // namespace foothold::cli
