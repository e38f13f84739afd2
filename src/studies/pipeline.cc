#include "foothold/studies/pipeline.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "foothold/base/format.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/output/selection_output.h"
#include "foothold/perception/map_io.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/simulation/world.h"

namespace foothold {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

MapOptions CentimetreMap() {
  MapOptions map_options;
  map_options.resolution_m = 0.01;  // Table 6's 1 cm cells
  return map_options;
}

}  // namespace

TofScanResult ScanScene(const RobotModel& model, const Terrain& terrain, std::uint64_t seed,
                        const ProgressCallback& progress) {
  World world(model, terrain);
  TofScanOptions options;
  options.noise = TofNoiseOptions::All();
  options.seed = seed;
  options.progress = progress;
  const int lanes = DefaultScanLanes(terrain, model, options.camera);
  return ScanWithTof(world, DefaultScanPath(terrain, model, options.camera, 0, lanes), options);
}

TrainingData MakeTrainingData(const RobotModel& model, int groups, std::uint64_t seed,
                              const std::string& map_path, const ProgressCallback& progress) {
  const auto training = MakeTrainingTerrain(seed);
  const TofScanResult scan =
      ScanScene(model, *training, seed, WithStagePrefix(progress, "training terrain: "));
  TrainingData out{BuildElevationMap(scan.cloud, CentimetreMap()).map, {}};
  const FeatureMap features = ComputeFeatureMapFast(out.map);
  ExpertLabelingOptions expert_options;
  expert_options.groups.groups_per_leg = groups;
  expert_options.groups.seed = seed;
  expert_options.groups.progress = progress;
  expert_options.map_path = map_path;
  out.labels = RunSyntheticExpert(model, out.map, expert_options, &features);
  return out;
}

std::vector<std::string> Table5Header() {
  return {"leg",
          "groups",
          "train accuracy",
          "cross-validated",
          "Table 4 weights on these labels",
          "paper Table 5"};
}

LearnedCost LearnCost(const std::vector<LabelGroup>& labels, const FeatureSet& set,
                      std::uint64_t seed, const ProgressCallback& progress, CostModel model) {
  CostLearningOptions options;
  options.model = model;
  options.SetSeedAndProgress(seed, progress);
  LearnedCostModel learned = LearnCostModel(labels, set, options, "expert labels");
  LearnedCost out{
      std::move(learned.weights), {}, nlohmann::json::object(), std::move(learned.legs)};
  const PairwiseReport paper_scores = EvaluatePairwise(labels, PaperWeights(), "expert labels");
  for (const LegCostResult& r : out.results) {
    const Leg leg = r.leg;
    const double paper_preset = paper_scores.ForLeg(leg).accuracy().value_or(std::nan(""));
    out.table5.push_back(
        {std::string(LegName(leg)), std::to_string(r.groups),
         FormatPercent(r.train.accuracy().value_or(std::nan("")), 1, "%"),
         FormatPercent(r.cv_accuracy, 1, "%") + " +- " + FormatPercent(r.cv_std, 1, "%"),
         FormatPercent(paper_preset, 1, "%"), FormatPercent(kPaperTable5Accuracy[leg], 1, "%")});
    nlohmann::json& j = out.legs[std::string(LegName(leg))];
    j = {{"groups", r.groups},
         {"train_accuracy", r.train.accuracy().value_or(std::nan(""))},
         {"cv_accuracy", r.cv_accuracy},
         {"cv_std", r.cv_std}};
    if (r.linear) j["C"] = r.linear->c;
    if (r.boosted) j["importance"] = BoostedLegResultToJson(*r.boosted)["importance"];
    j["paper_preset_accuracy"] = paper_preset;
    j["paper_table5"] = kPaperTable5Accuracy[leg];
  }
  return out;
}

std::vector<BoostedLegResult> BoostedResults(const LearnedCost& cost) {
  std::vector<BoostedLegResult> out;
  for (const LegCostResult& r : cost.results) {
    if (r.boosted) out.push_back(*r.boosted);
  }
  return out;
}

std::string LearnedCostParagraph(const CostWeights& learned) {
  const FeatureSet& set = learned.feature_set();
  return std::string(learned.is_boosted() ? "A boosted tree ranker (XGBoost rank:pairwise; "
                                            "docs/LEARNING.md, \"The boosted ranker\")"
                                          : "A linear cost") +
         " per leg over the " + std::string(set.name()) + " feature set (" +
         std::to_string(set.size()) + " features: the 11 of Eq. 20" +
         (set.needs_leg_features() ? std::string(" and the leg and stance features")
                                   : std::string()) +
         "; docs/FEATURES.md, \"Feature sets\"), learned from the expert's groups.";
}

StepScene SelectOnStep(const RobotModel& model, const CostWeights& learned, std::uint64_t seed,
                       const ProgressCallback& progress) {
  StepScene s;
  auto t0 = Clock::now();
  s.spec.center_W = {2.0, 1.5};
  s.spec.extent = {0.0, 3.5, 0.0, 3.0};
  const auto step = MakeStepTerrain(s.spec);
  s.scan = ScanScene(model, *step, seed, WithStagePrefix(progress, "step: "));
  s.ms_scan = MsSince(t0);
  t0 = Clock::now();
  s.built = BuildElevationMap(s.scan.cloud, CentimetreMap());
  s.ms_map = MsSince(t0);
  t0 = Clock::now();
  s.features = ComputeFeatureMapFast(s.built.map);
  s.ms_features = MsSince(t0);
  // The body stands so that the front default footholds fall 3 cm short of the step's near edge.
  const double near_edge = s.spec.center_W.x() - s.spec.depth_m / 2.0;
  s.pose = BodyPose2{{near_edge - 0.03 - model.d_r / 2.0, 1.5}, 0.0};
  t0 = Clock::now();
  s.chosen = SelectFootholds(model, s.built.map, learned, s.pose, {}, &s.features);
  s.ms_select = MsSince(t0);
  s.chosen_paper = SelectFootholds(model, s.built.map, PaperWeights(), s.pose, {}, &s.features);
  return s;
}

StepFigures DrawStepFigures(const RobotModel& model, const std::string& robot,
                            const StepScene& step) {
  const ElevationMap& map = step.built.map;
  return {RenderDefaultFootholdFigure(map, step.pose, DefaultFootholds(model, step.pose),
                                      "elevation map and default footholds", robot),
          RenderSelectionFigure(map, step.chosen, "normalised cost, learned weights", robot),
          RenderSelectionFigure(map, step.chosen, "normalised cost, learned weights (zoom)", robot,
                                true),
          RenderSelectionFigure(map, step.chosen_paper, "normalised cost, paper Table 4 weights",
                                robot, true)};
}

void WriteStepFigures(const std::string& dir, const StepFigures& figures) {
  const fs::path d(dir);
  figures.elevation.SavePng((d / "elevation.png").string());
  figures.cost_map.SavePng((d / "cost_map.png").string());
  figures.cost_map_paper.SavePng((d / "cost_map_paper.png").string());
  figures.cost_map_zoom.SavePng((d / "cost_map_zoom.png").string());
}

void AddStepSections(HtmlReport& report, const StepScene& step, const StepFigures& figures) {
  report.AddSection("Elevation map and default footholds (Fig. 10)");
  report.AddFigure(figures.elevation, "elevation.png",
                   "Elevation of the step scene; green: body centre and heading; "
                   "red: default footholds (Eq. 4).");
  report.AddSection("Cost map and chosen footholds (Fig. 11b)");
  report.AddFigure(figures.cost_map, "cost_map.png",
                   "Normalised, circle-averaged cost in each candidate rectangle with the learned "
                   "weights; red dots: default footholds; hollow diamonds: chosen footholds.");
  report.AddFigure(figures.cost_map_zoom, "cost_map_zoom.png", "The same, around the robot.");
  report.AddPreformatted(SelectionToText(step.chosen));
  report.AddFigure(figures.cost_map_paper, "cost_map_paper.png",
                   "The same with the paper's Table 4 weights.");
  report.AddPreformatted(SelectionToText(step.chosen_paper));
}

std::string Table4AccuracyNote() {
  return "Why Table 4's weights score about 50 % here beside the paper's 93 %: they are the "
         "paper's, learned from its own expert's labels on features in units and a scaling the "
         "paper does not state (degrees or radians, metres, centimetres or cells; normalised or "
         "not). Applied as published to our features, in the raw units of docs/FEATURES.md, "
         "they do not transfer, and on our synthetic expert's labels they order pairs about as "
         "well as a coin: their forward weights are positive for all four legs, so in our units "
         "they prefer candidates behind the default foothold where our expert prefers those in "
         "front, and RB's distance weight is negative, preferring candidates far from the "
         "default foothold (docs/LEARNING.md, \"Accuracy per leg, next to Table 5\" and "
         "\"Learned weights next to Table 4\"). The weights learned from the same labels are "
         "the ones to compare with the paper's accuracy.";
}

}  // namespace foothold
