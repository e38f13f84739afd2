// foothold study: learning curve and accuracy against expert noise (Section 5), as PNG plots.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/expert_study.h"
#include "foothold/learning/pairwise_accuracy.h"
#include "foothold/output/line_plot.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/feature_set.h"
#include "foothold/robot/robot_model.h"
#include "progress_bar.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string map_path, out{"study-out"}, robot;
  std::uint64_t seed{7};
  int test_groups{500};
  std::string group_counts{"50,100,200,500,1000"};
  std::string noise_levels{"0,0.05,0.1,0.2,0.3"};
  int noise_groups{1000};
  std::string features{"extended"};
  std::string model{kLinearModelName};
  int trees{BoostedRankerOptions{}.trees};
  bool json{false};
  bool quiet{false};
};

// The items of a comma list option, at most kMaxStudyCurvePoints of them.
std::vector<std::string> CurvePoints(const std::string& text, const char* option) {
  std::vector<std::string> parts = SplitCommaList(text);
  if (parts.size() > kMaxStudyCurvePoints) {
    throw UsageError(std::string(option) + ": " + std::to_string(parts.size()) +
                     " points, more than the limit of " + std::to_string(kMaxStudyCurvePoints));
  }
  return parts;
}

constexpr PerLeg<Rgb> kLegColors{colors::kBlue, colors::kRed, colors::kGreen, colors::kOrange};

// Accuracy per leg (test, solid) and the mean training accuracy (dashed) against `x`.
Figure PlotCurve(const std::vector<StudyPoint>& points, const std::string& title,
                 const std::string& x_label, bool train_series_label_noisy) {
  LinePlot plot(title, x_label, "pairwise accuracy [%]");
  for (Leg leg : kAllLegs) {
    LineSeries s;
    s.name = std::string(LegName(leg)) + " held-out";
    s.color = kLegColors[leg];
    s.marker = MarkerShape::kDot;
    for (const StudyPoint& p : points) {
      s.x.push_back(p.x);
      s.y.push_back(100.0 * p.legs[leg].test_accuracy);
    }
    plot.AddSeries(s);
  }
  LineSeries train;
  train.name = train_series_label_noisy ? "mean training (noisy labels)" : "mean training";
  train.color = colors::kBlack;
  train.dashed = true;
  for (const StudyPoint& p : points) {
    train.x.push_back(p.x);
    train.y.push_back(100.0 * p.mean_train_accuracy);
  }
  plot.AddSeries(train);
  // The paper's Table 5 range, for reference.
  HorizontalBand band;
  band.y_min = 100.0 * *std::min_element(kPaperTable5Accuracy.begin(), kPaperTable5Accuracy.end());
  band.y_max = 100.0 * *std::max_element(kPaperTable5Accuracy.begin(), kPaperTable5Accuracy.end());
  band.label = "paper Table 5";
  plot.AddHorizontalBand(band);
  return plot.Render();
}

std::function<int()> SetupStudy(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  app.add_option("MAP", args->map_path, "elevation map of the training terrain")->required();
  app.add_option("--out", args->out, "folder for the plots and the JSON")->capture_default_str();
  AddSeedOption(app, args->seed, "seed of the poses, candidates and noise");
  app.add_option("--test-groups", args->test_groups, "clean held-out groups per leg")
      ->capture_default_str()
      ->check(IntRange(10, kMaxStudyGroupsPerLeg));
  app.add_option("--group-counts", args->group_counts,
                 "training groups per leg of the learning curve's points, each from 10 to 10000, "
                 "at most 20 points")
      ->capture_default_str();
  app.add_option("--noise-levels", args->noise_levels,
                 "expert noise of the noise curve's points, each in [0, 1], at most 20 points")
      ->capture_default_str();
  app.add_option("--noise-groups", args->noise_groups, "training groups per leg of the noise curve")
      ->capture_default_str()
      ->check(IntRange(10, kMaxStudyGroupsPerLeg));
  app.add_option("--robot", args->robot, kRobotOptionHelp)->check(NonEmptyValue());
  app.add_option("--features", args->features,
                 "feature set learned: extended (default), rules (with the threshold "
                 "features) or paper (the 11 of Eq. 20)")
      ->capture_default_str();
  app.add_option("--model", args->model,
                 "model learned at every point: linear (the paper's ranking SVM) or boosted (a "
                 "boosted tree ranker per leg, XGBoost rank:pairwise)")
      ->capture_default_str();
  CLI::Option* trees =
      app.add_option("--trees", args->trees, "boosted: number of trees (boosting rounds)")
          ->check(IntRange(1, static_cast<long long>(kMaxTrees)))
          ->capture_default_str();
  app.add_flag("--json", args->json, "print one JSON object");
  AddQuietFlag(app, args->quiet);
  app.footer(
      "Trains the ranking SVM (or with --model boosted the boosted ranker) on 50 to 1,000 expert "
      "groups per leg (learning curve) and on 1,000 groups labelled with expert noise 0 to 0.3 "
      "(noise curve), and scores each on clean held-out groups. Writes learning_curve.png, "
      "noise_curve.png and study.json.");
  return [args, trees] {
    ExpertStudyOptions options;
    options.model = ParseCostModel(args->model, "--model");
    if (options.model == CostModel::kLinear && trees->count() > 0) {
      throw UsageError("--trees is an option of --model boosted");
    }
    options.boosted.trees = args->trees;
    options.boosted.seed = args->seed;
    options.labeling.groups.seed = args->seed;
    options.labeling.map_path = args->map_path;
    options.labeling.features = &FeatureSet::ByName(args->features, "--features");
    options.test_groups = args->test_groups;
    options.noise_curve_groups = args->noise_groups;
    options.group_counts.clear();
    for (const std::string& part : CurvePoints(args->group_counts, "--group-counts")) {
      options.group_counts.push_back(
          static_cast<int>(ParseWholeNumber(part, "--group-counts", 10, kMaxStudyGroupsPerLeg)));
    }
    options.noise_levels.clear();
    for (const std::string& part : CurvePoints(args->noise_levels, "--noise-levels")) {
      const double v = ParseNumber(part, "--noise-levels");
      if (v < 0.0 || v > 1.0) throw UsageError("--noise-levels: '" + part + "' is not in [0, 1]");
      options.noise_levels.push_back(v);
    }
    options.Validate();
    options.svm.seed = args->seed;
    const std::vector<std::string> outputs = {(fs::path(args->out) / "learning_curve.png").string(),
                                              (fs::path(args->out) / "noise_curve.png").string(),
                                              (fs::path(args->out) / "study.json").string()};
    for (const std::string& output : outputs) {
      RequireDistinctPaths(output, "--out", args->map_path, "MAP");
      if (!args->robot.empty()) RequireDistinctPaths(output, "--out", args->robot, "--robot");
    }
    const RobotModel model = RobotFromOption(args->robot);
    const ElevationMap map = LoadElevationMap(args->map_path);
    std::error_code ec;
    fs::create_directories(args->out, ec);
    if (ec || !fs::is_directory(args->out)) {
      throw InputError("--out '" + args->out + "' cannot be created as a folder");
    }
    ProgressBar bar(args->quiet);
    options.progress = bar.Callback();
    const ExpertStudyResult result = RunExpertStudy(model, map, options);
    const std::string model_note = " (" + args->model + ")";
    PlotCurve(result.learning_curve, "learning curve, expert noise 0" + model_note,
              "groups per leg", false)
        .SavePng((fs::path(args->out) / "learning_curve.png").string());
    PlotCurve(result.noise_curve,
              "accuracy against expert noise, " + std::to_string(args->noise_groups) +
                  " groups per leg" + model_note,
              "probability of swapping adjacent candidates", true)
        .SavePng((fs::path(args->out) / "noise_curve.png").string());
    nlohmann::ordered_json j = ExpertStudyToJson(result);
    WriteFileAtomically((fs::path(args->out) / "study.json").string(),
                        [&](std::ostream& o) { o << j.dump(2) << "\n"; }, false);
    if (args->json) {
      j["out"] = args->out;
      PrintJson(j);
      return 0;
    }
    std::cout << std::fixed << std::setprecision(1);
    std::cout << "learning curve, " << args->model
              << " model (held-out accuracy, mean over legs):\n";
    for (const StudyPoint& p : result.learning_curve) {
      std::cout << "  " << std::setw(5) << p.groups_per_leg
                << " groups: " << 100.0 * p.mean_test_accuracy << " %  (training "
                << 100.0 * p.mean_train_accuracy << " %)\n";
    }
    std::cout << "noise curve (" << args->noise_groups << " groups per leg):\n";
    for (const StudyPoint& p : result.noise_curve) {
      std::cout << "  noise " << std::setprecision(2) << p.noise << std::setprecision(1)
                << ": held-out " << 100.0 * p.mean_test_accuracy << " %, training on noisy labels "
                << 100.0 * p.mean_train_accuracy << " %\n";
    }
    std::cout << "plots: " << (fs::path(args->out) / "learning_curve.png").string() << ", "
              << (fs::path(args->out) / "noise_curve.png").string() << "\n";
    return 0;
  };
}

FOOTHOLD_COMMAND("study", "learning curve and accuracy against expert noise, as plots", 43,
                 SetupStudy);

}  // namespace
}  // namespace foothold::cli
