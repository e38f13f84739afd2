// foothold walk-merge: the shards of one walking experiment (foothold walk --shard K/N), run on
// any number of machines, merged into the trials.json and figures one run writes
// (docs/EXPERIMENT.md, "Trials across machines").
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/simulation/walk_files.h"
#include "walk_output.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;

struct WalkMergeOptions {
  std::vector<std::string> folders;
  std::string out;
  bool json{false};
};

// The shard files of `folder` (shard-K-of-N.json), by name; InputError naming the folder when it
// is not a folder or holds none.
std::vector<std::string> ShardFilesIn(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw InputError("folder '" + folder + "' does not exist or is not a folder");
  }
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    if (ShardOfFileName(entry.path().filename().string())) files.push_back(entry.path().string());
  }
  if (ec) throw InputError("folder '" + folder + "' cannot be listed: " + ec.message());
  if (files.empty()) {
    throw InputError("folder '" + folder +
                     "' holds no shard file (shard-K-of-N.json, written by foothold walk "
                     "--shard K/N --out)");
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The weights the shards ran with, read again from their path or preset; InputError when they
// are not the same weights any more (another hash).
CostWeights WeightsOfRun(const WalkRunKeys& run) {
  if (run.weights_hash.empty()) return CostWeights{};
  const CostWeights weights = LoadWeightsOrPreset(run.weights);
  if (const std::string hash = WeightsHash(weights); hash != run.weights_hash) {
    throw InputError("weights '" + run.weights + "' are not the weights the shards ran with (" +
                     hash + ", the shards record " + run.weights_hash + ")");
  }
  return weights;
}

int RunWalkMerge(const WalkMergeOptions& o) {
  std::vector<std::pair<std::string, WalkShard>> shards;
  for (const std::string& folder : o.folders) {
    for (const std::string& file : ShardFilesIn(folder)) {
      shards.emplace_back(file, LoadWalkShard(file));
    }
  }
  const WalkShard whole = MergeWalkShards(shards);
  const WalkRunKeys& run = whole.run;
  for (const std::string& file : WalkOutputFiles(o.out)) {
    RequireDistinctPaths(file, "--out", run.weights, "the shards' weights");
    if (run.robot != "paper") RequireDistinctPaths(file, "--out", run.robot, "the shards' robot");
  }
  const CostWeights weights = WeightsOfRun(run);
  const ExperimentOptions e =
      ExperimentOfRun(run, RobotFromOption(run.robot == "paper" ? std::string() : run.robot));
  CreateOutFolder(o.out, "--out");
  WriteWalkOutputs(o.out, whole, e, weights, "walk-merge");
  if (o.json) {
    PrintJson(ExperimentSummaryJson(ResultOf(whole)));
    return 0;
  }
  std::cout << "merged " << shards.size() << " shards: " << run.trials_per_strategy
            << " trials per strategy, seed " << run.seed << "\n";
  PrintExperimentSummary(ResultOf(whole));
  std::cout << "wrote " << WalkOutputFiles(o.out).front()
            << ", fig14_body_angles.png, fig15_foot_heights.png, fig16_failure_rates.png and "
               "index.html\n";
  return 0;
}

std::function<int()> SetupWalkMerge(CLI::App& app) {
  auto o = std::make_shared<WalkMergeOptions>();
  app.add_option("DIR", o->folders,
                 "folders holding the shard files (shard-K-of-N.json) of foothold walk --shard; "
                 "every shard of the run, each once")
      ->required();
  app.add_option("--out", o->out, "folder for trials.json and the figures (Figs. 14-16)")
      ->required();
  app.add_flag("--json", o->json, "print one JSON object, as foothold walk --json");
  app.footer(
      "Merges the shards of one foothold walk run into the trials.json (byte for byte) and the "
      "figures that the run without --shard writes. The shards must come from the same command "
      "line but for --shard; the weights and robot they name are read again for the figures' "
      "trial (the weights must hash the same). Nothing is written when a shard is missing, given "
      "twice, malformed or of another run. See docs/EXPERIMENT.md.");
  return [o]() { return RunWalkMerge(*o); };
}

}  // namespace

FOOTHOLD_COMMAND("walk-merge", "merge the shards of walk --shard into one result", 61,
                 SetupWalkMerge);

}  // namespace foothold::cli
