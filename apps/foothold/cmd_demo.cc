// foothold demo: the whole pipeline on the built-in terrain, with a report a person can look at.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.h"
#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/cost/cost_weights.h"
#include "foothold/features/feature_map.h"
#include "foothold/learn/expert/expert_labeling.h"
#include "foothold/learn/expert/expert_study.h"
#include "foothold/learn/pairwise_accuracy.h"
#include "foothold/learn/ranking_svm.h"
#include "foothold/map/elevation_map.h"
#include "foothold/map/map_io.h"
#include "foothold/report/html_report.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/robot_model.h"
#include "foothold/select/foothold_selector.h"
#include "foothold/sim/tof_scan.h"
#include "foothold/sim/world.h"
#include "foothold/terrain/terrain.h"
#include "progress_bar.h"
#include "selection_output.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string Percent(double x) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * x << "%";
  return out.str();
}

// Scans `terrain` with the simulated TOF camera (all noise models on) along the default path.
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

struct DemoArgs {
  std::string out{"demo-out"};
  int groups{300};
  std::uint64_t seed{7};
  bool json{false};
  bool quiet{false};
};

// Most --groups: 10 times the 1,000 groups per leg of Section 5.2, as for foothold study.
constexpr int kMaxDemoGroups = kMaxStudyGroupsPerLeg;

int RunDemo(const DemoArgs& args) {
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec || !fs::is_directory(args.out)) {
    throw InputError("--out '" + args.out + "' cannot be created as a folder");
  }
  const RobotModel model = RobotModel::Paper();
  nlohmann::json summary;
  HtmlReport report("foothold demo");
  std::ostringstream text;
  ProgressBar bar(args.quiet);
  const ProgressCallback progress = bar.Callback();

  // 1. Training terrain (like Fig. 7) -> map -> synthetic expert -> ranking SVM (Section 5).
  auto t0 = Clock::now();
  const auto training = MakeTrainingTerrain(args.seed);
  const TofScanResult training_scan =
      ScanScene(model, *training, args.seed, WithStagePrefix(progress, "training terrain: "));
  MapOptions map_options;
  map_options.resolution_m = 0.01;
  const ElevationMap training_map = BuildElevationMap(training_scan.cloud, map_options).map;
  const FeatureMap training_features = ComputeFeatureMapFast(training_map);
  ExpertLabelingOptions expert_options;
  expert_options.groups.groups_per_leg = args.groups;
  expert_options.groups.seed = args.seed;
  expert_options.groups.progress = progress;
  expert_options.map_path = (fs::path(args.out) / "training.map").string();
  const ExpertLabelingResult labels =
      RunSyntheticExpert(model, training_map, expert_options, &training_features);
  SaveElevationMap(expert_options.map_path, training_map);
  WriteLabelGroups((fs::path(args.out) / "labels.jsonl").string(), labels.labels);
  const double ms_expert = MsSince(t0);

  t0 = Clock::now();
  RankingSvmOptions svm;
  svm.seed = args.seed;
  svm.progress = progress;
  CostWeights learned = CostWeights::Zero(CommonFeatureSet(labels.labels));
  learned.source = "foothold demo: ranking SVM on synthetic expert labels";
  std::vector<std::vector<std::string>> table5;
  nlohmann::json legs_json;
  const PairwiseReport paper_scores = EvaluatePairwise(labels.labels, PaperWeights());
  for (Leg leg : kAllLegs) {
    const LegTrainingResult r = TrainLegWeights(labels.labels, leg, svm, "demo labels");
    learned.ForLeg(leg) = r.fit.weights;
    const std::size_t k = static_cast<std::size_t>(LegIndex(leg));
    const double paper_preset = paper_scores.legs[k].accuracy().value_or(std::nan(""));
    table5.push_back({std::string(LegName(leg)), std::to_string(r.groups),
                      Percent(r.train.accuracy().value_or(std::nan(""))),
                      Percent(r.cv_accuracy) + " +- " + Percent(r.cv_std), Percent(paper_preset),
                      Percent(kPaperTable5Accuracy[k])});
    legs_json[std::string(LegName(leg))] = {
        {"groups", r.groups},
        {"train_accuracy", r.train.accuracy().value_or(std::nan(""))},
        {"cv_accuracy", r.cv_accuracy},
        {"cv_std", r.cv_std},
        {"C", r.c},
        {"paper_preset_accuracy", paper_preset},
        {"paper_table5", kPaperTable5Accuracy[k]}};
  }
  SaveWeights((fs::path(args.out) / "weights.json").string(), learned);
  const double ms_train = MsSince(t0);
  summary["training"] = {{"groups_per_leg", args.groups},
                         {"feature_set", std::string(learned.feature_set().name())},
                         {"legs", legs_json},
                         {"expert_ms", ms_expert},
                         {"train_ms", ms_train}};

  // 2. The wooden step of Section 6.2 -> map -> features -> selection in front of it.
  t0 = Clock::now();
  StepSpec step_spec;
  step_spec.center_W = {2.0, 1.5};
  step_spec.extent = {0.0, 3.5, 0.0, 3.0};
  const auto step = MakeStepTerrain(step_spec);
  const TofScanResult step_scan =
      ScanScene(model, *step, args.seed + 1, WithStagePrefix(progress, "step: "));
  const double ms_scan = MsSince(t0);
  t0 = Clock::now();
  const PointCloud& cloud = step_scan.cloud;
  const MapBuildResult built = BuildElevationMap(cloud, map_options);
  const ElevationMap& map = built.map;
  const double ms_map = MsSince(t0);
  t0 = Clock::now();
  const FeatureMap features = ComputeFeatureMapFast(map);
  const double ms_features = MsSince(t0);
  SaveElevationMap((fs::path(args.out) / "step.map").string(), map);

  // The body stands so that the front default footholds fall 3 cm short of the step's near edge.
  const double near_edge = step_spec.center_W.x() - step_spec.depth_m / 2.0;
  const BodyPose2 pose{{near_edge - 0.03 - model.d_r / 2.0, 1.5}, 0.0};
  const auto defaults = DefaultFootholds(model, pose);
  RenderDefaultFootholdFigure(map, pose, defaults, "elevation map and default footholds")
      .SavePng((fs::path(args.out) / "elevation.png").string());

  t0 = Clock::now();
  const SelectionResult chosen = SelectFootholds(model, map, learned, pose, {}, &features);
  const double ms_select = MsSince(t0);
  const SelectionResult chosen_paper =
      SelectFootholds(model, map, PaperWeights(), pose, {}, &features);
  RenderSelectionFigure(map, chosen, "normalised cost, learned weights")
      .SavePng((fs::path(args.out) / "cost_map.png").string());
  RenderSelectionFigure(map, chosen_paper, "normalised cost, paper Table 4 weights", true)
      .SavePng((fs::path(args.out) / "cost_map_paper.png").string());
  RenderSelectionFigure(map, chosen, "normalised cost, learned weights (zoom)", true)
      .SavePng((fs::path(args.out) / "cost_map_zoom.png").string());

  summary["step_map"] = {{"points", cloud.size()},
                         {"frames", step_scan.frames},
                         {"cols", map.cols()},
                         {"rows", map.rows()},
                         {"valid_cells", map.valid_cell_count()},
                         {"scan_ms", ms_scan},
                         {"build_ms", ms_map},
                         {"features_ms", ms_features}};
  summary["selection"] = SelectionToJson(chosen);
  summary["selection"]["select_ms"] = ms_select;
  summary["selection_paper_weights"] = SelectionToJson(chosen_paper);

  // 3. Report.
  report.AddParagraph(
      "The whole foothold pipeline on built-in terrains, each scanned by the simulated TOF camera "
      "(range noise, mixed pixels and dropouts on): a training terrain of wooden blocks (like "
      "Fig. 7 of the paper) labelled by the synthetic expert, a ranking SVM per leg, and the "
      "wooden step of Section 6.2 on which footholds are selected.");
  report.AddSection("Learning the cost function (Section 5, Table 5)");
  report.AddParagraph("A linear cost per leg over the " +
                      std::string(learned.feature_set().name()) + " feature set (" +
                      std::to_string(learned.feature_set().size()) +
                      " features: the 11 of Eq. 20" +
                      (learned.feature_set().needs_leg_features()
                           ? std::string(" and the leg and stance features")
                           : std::string()) +
                      "; docs/FEATURES.md, \"Feature sets\"), learned from the expert's groups.");
  report.AddTable({"leg", "groups", "train accuracy", "cross-validated",
                   "Table 4 weights on these labels", "paper Table 5"},
                  table5);
  report.AddSection("Elevation map and default footholds (Fig. 10)");
  report.AddImage("elevation.png",
                  "Elevation of the step scene; green: body centre and heading; "
                  "red: default footholds (Eq. 4).");
  report.AddSection("Cost map and chosen footholds (Fig. 11b)");
  report.AddImage("cost_map.png",
                  "Normalised, circle-averaged cost in each candidate rectangle "
                  "with the learned weights; diamonds: chosen footholds.");
  report.AddImage("cost_map_zoom.png", "The same, around the robot.");
  report.AddPreformatted(SelectionToText(chosen));
  report.AddImage("cost_map_paper.png", "The same with the paper's Table 4 weights.");
  report.AddPreformatted(SelectionToText(chosen_paper));
  std::ostringstream timing;
  timing << std::fixed << std::setprecision(1) << "simulated scan of the step ("
         << step_scan.frames << " frames): " << ms_scan << " ms; map of its " << cloud.size()
         << " points (BuildElevationMap alone): " << ms_map
         << " ms; features of every cell at 2 and 5 cm: " << ms_features << " ms; selection for four feet: " << ms_select << " ms; expert labelling: " << ms_expert
         << " ms; training: " << ms_train << " ms";
  report.AddSection("Timing on this machine");
  report.AddParagraph(timing.str());
  report.Write((fs::path(args.out) / "index.html").string());
  WriteFileAtomically((fs::path(args.out) / "summary.json").string(),
                      [&](std::ostream& o) { o << summary.dump(2) << "\n"; }, false);

  if (args.json) {
    summary["out"] = args.out;
    PrintJson(summary);
  } else {
    std::cout << "Learning (Section 5): " << args.groups << " expert groups per leg\n";
    std::cout << "leg  train    cross-validated   Table4-on-labels  paper-Table5\n";
    for (const auto& row : table5) {
      std::cout << std::left << std::setw(5) << row[0] << std::setw(9) << row[2] << std::setw(18)
                << row[3] << std::setw(18) << row[4] << row[5] << "\n";
    }
    std::cout << "\nSelection in front of the step (learned weights):\n" << SelectionToText(chosen);
    std::cout << "\n"
              << timing.str() << "\nreport: " << (fs::path(args.out) / "index.html").string()
              << "\n";
  }
  return 0;
}

std::function<int()> SetupDemo(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  app.add_option("--out", args->out, "folder for the report, figures and data")
      ->capture_default_str();
  app.add_option("--groups", args->groups, "expert groups per leg for training, 10 to 10000")
      ->capture_default_str()
      ->check(IntRange(10, kMaxDemoGroups));
  AddSeedOption(app, args->seed, "seed of the terrains, sampling and expert");
  app.add_flag("--json", args->json, "print one JSON object");
  AddQuietFlag(app, args->quiet);
  return [args] { return RunDemo(*args); };
}

FOOTHOLD_COMMAND("demo", "the whole pipeline on the built-in terrain, with a report", 90,
                 SetupDemo);

}  // namespace
}  // namespace foothold::cli
