#pragma once
/// @file
/// Shared CLI parts of `foothold walk` and `foothold walk-merge`: the experiment of a run's
/// keys, the text summary, and the output folder (trials.json and Figs. 14-16).

#include <string>
#include <vector>

#include "foothold/planning/cost_weights.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/walk_files.h"

namespace foothold::cli {

/// The files WriteWalkOutputs writes into `out`: trials.json and the three figures.
std::vector<std::string> WalkOutputFiles(const std::string& out);

/// The experiment `run` describes, for `robot` (the whole experiment; threads 0).
ExperimentOptions ExperimentOfRun(const WalkRunKeys& run, const RobotModel& robot);

/// Creates the folder `out` (and its parents); InputError naming `option` when it cannot.
void CreateOutFolder(const std::string& out, const std::string& option);

/// The text summary: one line per strategy (failures, rate, Wilson interval, causes, the
/// paper's rate) and one per consecutive pair (the paired comparison).
void PrintExperimentSummary(const ExperimentResult& result);

/// {"strategy":...} of one strategy, {"strategies":[...],"paired":[...]} of several.
nlohmann::ordered_json ExperimentSummaryJson(const ExperimentResult& result);

/// The trial Figs. 14 and 15 show, run again with its record (the same seed gives the same
/// run): the first successful trial of the best strategy (lowest failure rate, the earlier
/// strategy on a tie); trial 0 of the first strategy when none succeeded.
struct FigureTrial {
  Strategy strategy{Strategy::kStatic};
  TrialScene scene;
  TrialResult result;
  TrialRecord record;
};

/// Runs the FigureTrial of `result` again with `e` and `weights`.
FigureTrial RecordFigureTrial(const ExperimentResult& result, const ExperimentOptions& e,
                              const CostWeights& weights);

/// Writes trials.json (ExperimentDocument) and Figs. 14-16 of `whole` into `out`; `e` and
/// `weights` run the figure's trial again with its record. Everything is computed before the
/// first file is written, each file atomically.
void WriteWalkOutputs(const std::string& out, const WalkShard& whole, const ExperimentOptions& e,
                      const CostWeights& weights);

/// The same with the figure's trial already recorded (RecordFigureTrial of ResultOf(whole)).
void WriteWalkOutputs(const std::string& out, const WalkShard& whole, const ExperimentOptions& e,
                      const FigureTrial& figure);

}  // namespace foothold::cli
