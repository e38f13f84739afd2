#pragma once
/// @file
/// The stages `foothold demo` and `foothold reproduce` share: the learning stage on the training
/// terrain (Section 5: map, synthetic expert, ranking SVM per leg, the rows of Table 5) and the
/// selection in front of the wooden step of Section 6.2 (Figs. 10 and 11b), with their figures
/// and report sections.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/base/progress.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/output/html_report.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

/// Scans `terrain` with the simulated TOF camera (all noise models on) along the default path.
TofScanResult ScanScene(const RobotModel& model, const Terrain& terrain, std::uint64_t seed,
                        const ProgressCallback& progress);

/// The training terrain (like Fig. 7) scanned and mapped at 1 cm, and the synthetic expert's
/// `groups` groups per leg on it (extended features).
struct TrainingData {
  ElevationMap map;
  ExpertLabelingResult labels;
};

/// Makes the TrainingData of `seed`; `map_path` is the map file the label lines name.
TrainingData MakeTrainingData(const RobotModel& model, int groups, std::uint64_t seed,
                              const std::string& map_path, const ProgressCallback& progress);

/// A learned cost per leg over one feature set (linear by the ranking SVM, or boosted), and its
/// rows of Table 5.
struct LearnedCost {
  CostWeights weights;
  /// Per leg: leg, groups, train accuracy, cross-validated (mean +- std), Table 4 weights on the
  /// same labels, the paper's Table 5 (Table5Header()).
  std::vector<std::vector<std::string>> table5;
  /// Per leg: groups, accuracies, C (linear) or importance (boosted), the paper's values.
  nlohmann::json legs;
  std::vector<LegCostResult> results;  ///< What training learned of each leg, kAllLegs order.
};

/// The header of LearnedCost::table5.
std::vector<std::string> Table5Header();

/// Trains every leg on `labels` projected onto `set` with `model` (seed for the folds and
/// XGBoost).
LearnedCost LearnCost(const std::vector<LabelGroup>& labels, const FeatureSet& set,
                      std::uint64_t seed, const ProgressCallback& progress,
                      CostModel model = CostModel::kLinear);

/// The boosted rankers' results of `cost` (empty for a linear cost), for ImportanceRows.
std::vector<BoostedLegResult> BoostedResults(const LearnedCost& cost);

/// The paragraph that says what LearnedCost's weights are (linear or boosted).
std::string LearnedCostParagraph(const CostWeights& learned);

/// The wooden step of Section 6.2 scanned and mapped, the robot standing in front of it, and
/// the footholds selected with `learned` and with Table 4's weights.
struct StepScene {
  StepSpec spec;
  TofScanResult scan;
  MapBuildResult built;
  FeatureMap features;
  BodyPose2 pose;
  SelectionResult chosen;        ///< With the learned weights.
  SelectionResult chosen_paper;  ///< With Table 4's.
  double ms_scan{0.0}, ms_map{0.0}, ms_features{0.0}, ms_select{0.0};
};

/// Runs the step stage with the scan seed `seed`.
StepScene SelectOnStep(const RobotModel& model, const CostWeights& learned, std::uint64_t seed,
                       const ProgressCallback& progress);

/// The figures of the step scene: elevation.png (Fig. 10), cost_map.png, cost_map_zoom.png and
/// cost_map_paper.png (Fig. 11b), their titles naming `robot` and the body pose.
struct StepFigures {
  Figure elevation, cost_map, cost_map_zoom, cost_map_paper;
};

/// Draws the StepFigures of `step` for `model`, named `robot` in the titles.
StepFigures DrawStepFigures(const RobotModel& model, const std::string& robot,
                            const StepScene& step);

/// Writes `figures` into `dir` as their PNG files.
void WriteStepFigures(const std::string& dir, const StepFigures& figures);

/// The report's sections on those figures (inline, each linking its PNG), with the selections
/// as text.
void AddStepSections(HtmlReport& report, const StepScene& step, const StepFigures& figures);

/// Why Table 4's weights order the synthetic expert's labels at about chance beside the paper's
/// 93 % (docs/LEARNING.md): one paragraph for the pages beside Table 5.
std::string Table4AccuracyNote();

}  // namespace foothold
