// foothold demo: the whole pipeline on the built-in terrain, with a report a person can look at.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/learning/expert_study.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/learning/ranking_svm.h"
#include "foothold/output/html_report.h"
#include "foothold/output/selection_output.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/studies/pipeline.h"
#include "foothold/terrain/terrain.h"
#include "progress_bar.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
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
  const std::string map_path = (fs::path(args.out) / "training.map").string();
  const TrainingData training = MakeTrainingData(model, args.groups, args.seed, map_path, progress);
  SaveElevationMap(map_path, training.map);
  WriteLabelGroups((fs::path(args.out) / "labels.jsonl").string(), training.labels.labels);
  const double ms_expert = MsSince(t0);

  t0 = Clock::now();
  LearnedCost cost = LearnCost(training.labels.labels, CommonFeatureSet(training.labels.labels),
                               args.seed, progress);
  CostWeights& learned = cost.weights;
  learned.source = "foothold demo: ranking SVM on synthetic expert labels";
  const auto& table5 = cost.table5;
  SaveWeights((fs::path(args.out) / "weights.json").string(), learned);
  const double ms_train = MsSince(t0);
  summary["training"] = {{"groups_per_leg", args.groups},
                         {"feature_set", std::string(learned.feature_set().name())},
                         {"legs", cost.legs},
                         {"expert_ms", ms_expert},
                         {"train_ms", ms_train}};

  // 2. The wooden step of Section 6.2 -> map -> features -> selection in front of it.
  const StepScene step = SelectOnStep(model, learned, args.seed + 1, progress);
  const ElevationMap& map = step.built.map;
  const PointCloud& cloud = step.scan.cloud;
  const SelectionResult& chosen = step.chosen;
  SaveElevationMap((fs::path(args.out) / "step.map").string(), map);
  const StepFigures figures = DrawStepFigures(model, "paper", step);
  WriteStepFigures(args.out, figures);

  summary["step_map"] = {{"points", cloud.size()},
                         {"frames", step.scan.frames},
                         {"cols", map.cols()},
                         {"rows", map.rows()},
                         {"valid_cells", map.valid_cell_count()},
                         {"scan_ms", step.ms_scan},
                         {"build_ms", step.ms_map},
                         {"features_ms", step.ms_features}};
  summary["selection"] = SelectionToJson(chosen);
  summary["selection"]["select_ms"] = step.ms_select;
  summary["selection_paper_weights"] = SelectionToJson(step.chosen_paper);

  // 3. Report.
  report.AddParagraph(
      "The whole foothold pipeline on built-in terrains, each scanned by the simulated TOF camera "
      "(range noise, mixed pixels and dropouts on): a training terrain of wooden blocks (like "
      "Fig. 7 of the paper) labelled by the synthetic expert, a ranking SVM per leg, and the "
      "wooden step of Section 6.2 on which footholds are selected.");
  report.AddSection("Learning the cost function (Section 5, Table 5)");
  report.AddParagraph(LearnedCostParagraph(learned));
  report.AddTable(Table5Header(), table5);
  report.AddParagraph(Table4AccuracyNote());
  AddStepSections(report, step, figures);
  std::ostringstream timing;
  timing << std::fixed << std::setprecision(1) << "simulated scan of the step (" << step.scan.frames
         << " frames): " << step.ms_scan << " ms; map of its " << cloud.size()
         << " points (BuildElevationMap alone): " << step.ms_map
         << " ms; features of every cell at 2 and 5 cm: " << step.ms_features
         << " ms; selection for four feet: " << step.ms_select
         << " ms; expert labelling: " << ms_expert << " ms; training: " << ms_train << " ms";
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
