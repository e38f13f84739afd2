#pragma once
/// @file
/// Shared CLI parts of `foothold walk`, `foothold walk-merge` and `foothold reproduce`: the
/// experiment of a run's keys, the text summary, and the output folder (trials.json, Figs. 14-16
/// and the page index.html).

#include <string>
#include <vector>

#include "foothold/output/html_report.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/walk_figures.h"
#include "foothold/simulation/walk_files.h"

namespace foothold::cli {

/// The files WriteWalkOutputs writes into `out`: trials.json, the three figures and
/// index.html.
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

/// Figs. 14-16 of a run.
struct WalkFigures {
  Figure body_angles, foot_heights, failure_rates;
};

/// Writes trials.json (ExperimentDocument), Figs. 14-16 of `whole` and, unless `command` is
/// empty, the page index.html (WalkPage) into `out`; `e` and `weights` run the figure's trial
/// again with its record. Everything is computed before the first file is written, each file
/// atomically.
void WriteWalkOutputs(const std::string& out, const WalkShard& whole, const ExperimentOptions& e,
                      const CostWeights& weights, const std::string& command);

/// The same with the figure's trial already recorded (RecordFigureTrial of ResultOf(whole));
/// returns the figures.
WalkFigures WriteWalkOutputs(const std::string& out, const WalkShard& whole,
                             const ExperimentOptions& e, const FigureTrial& figure,
                             const std::string& command);

/// A paired comparison of two runs on the same steps under a name ("rect vs rect (boosted)").
struct NamedComparison {
  std::string name;
  PairedComparison comparison;
};

/// The consecutive pairs of `result` (CompareConsecutive), each named "A vs B".
std::vector<NamedComparison> NamedComparisons(const ExperimentResult& result);

/// The table of failures by cause of each row (failed, rate, Wilson interval, one column per
/// cause, the paper's rate where it applies) and, when `pairs` is not empty, the paired
/// comparisons.
void AddFailureTables(HtmlReport& report, const std::vector<NamedSummary>& rows,
                      const std::vector<NamedComparison>& pairs);

/// AddFailureTables of every strategy of `result` and its consecutive pairs.
void AddWalkTables(HtmlReport& report, const ExperimentResult& result);

/// Figs. 14-16 inline, each linking its PNG, captions saying what t1 .. t4 are.
void AddWalkFigures(HtmlReport& report, const WalkFigures& figures);

/// The page of a walk titled "foothold COMMAND": the run's settings (the keys of trials.json),
/// AddWalkTables and AddWalkFigures.
HtmlReport WalkPage(const std::string& command, const WalkRunKeys& run,
                    const ExperimentResult& result, const WalkFigures& figures);

}  // namespace foothold::cli
