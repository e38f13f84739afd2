// foothold reproduce: the paper's pipeline end to end on the built-in scenes, one page with every
// result beside the paper's number (docs/REPRODUCE.md).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/random.h"
#include "foothold/learning/expert_study.h"
#include "foothold/learning/label_group.h"
#include "foothold/output/html_report.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/offscreen_render.h"
#include "foothold/simulation/robot_figures.h"
#include "foothold/simulation/walk_files.h"
#include "foothold/studies/pipeline.h"
#include "progress_bar.h"
#include "signal_cleanup.h"
#include "walk_output.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;

struct ReproduceArgs {
  std::string out;
  int trials{100};  // Section 6.2: "100 times"
  int groups{300};
  std::uint64_t seed{7};
  bool json{false};
  bool quiet{false};
};

// A link to docs/NAME from the page's folder `out`: through the source tree this program was
// built from when it is there, else "docs/NAME" (relative to the repository's root).
std::string DocHref(const fs::path& out, const std::string& name) {
  const fs::path doc = fs::path(FOOTHOLD_DOCS_DIR) / name;
  std::error_code ec;
  if (!fs::exists(doc, ec)) return "docs/" + name;
  return fs::weakly_canonical(doc)
      .lexically_relative(fs::weakly_canonical(fs::absolute(out)))
      .generic_string();
}

// One deviation: its reason and the document that measures it.
void AddDeviation(HtmlReport& report, const fs::path& out, const std::string& reason,
                  const std::string& doc, const std::string& section) {
  report.AddLinkedParagraph("Deviation: " + reason, "docs/" + doc + ", \"" + section + "\"",
                            DocHref(out, doc));
}

// ------------------------------------------------------------------------------ Table 6, Eq. 1
// Table 6: the default footholds of O_c = (1.50, 1.43) m, heading 0, in metres and 1 cm cells.
constexpr double kTable6CenterX = 1.50, kTable6CenterY = 1.43;
constexpr PerLeg<std::array<double, 2>> kTable6Xy{
    {{1.98, 1.73}}, {{2.01, 1.13}}, {{1.02, 1.73}}, {{0.99, 1.13}}};
constexpr PerLeg<std::array<int, 2>> kTable6Cells{
    {{198, 173}}, {{201, 113}}, {{102, 173}}, {{99, 113}}};

struct KinematicsCheck {
  std::vector<std::vector<std::string>> table6;
  double table6_max_error_m{0.0};
  double eq1_dh_max_m{0.0};
  int joint_sets{1000};
};

// Largest |Eq. 1 - Table 3's DH chain| over `n` seeded joint sets inside Table 2 [m]
// (docs/ROBOT.md, "Reading Table 3": X = a - y0, Y = x0 + b, Z = z0).
double MaxEq1DhDifference(const RobotModel& m, int n, std::uint64_t seed) {
  DeterministicRandom rng(seed);
  auto draw = [&](const JointRange& r) { return rng.CanonicalUniform(r.min_deg, r.max_deg); };
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = draw(m.alpha_deg), b = draw(m.beta_deg), g = draw(m.gamma_deg);
    const JointAngles q = JointAngles::FromDegrees(a, b, g);
    const Eigen::Vector3d p0 = RightBackFootDh(m, q);
    const Eigen::Vector3d from_dh(m.a - p0.y(), p0.x() + m.b, p0.z());
    worst = std::max(worst, (from_dh - FootInHipEq1(m, q)).norm());
  }
  return worst;
}

KinematicsCheck CheckKinematics(const RobotModel& model, std::uint64_t seed) {
  KinematicsCheck c;
  GridGeometry grid;
  grid.origin = Eigen::Vector2d::Zero();
  grid.resolution_m = 0.01;  // Table 6's cells
  const PerLeg<Eigen::Vector2d> feet =
      DefaultFootholds(model, {{kTable6CenterX, kTable6CenterY}, 0.0});
  for (Leg leg : kAllLegs) {
    const std::array<double, 2>& xy = kTable6Xy[leg];
    const std::array<int, 2>& paper_cell = kTable6Cells[leg];
    const Eigen::Vector2d& f = feet[leg];
    const CellIndex cell = grid.UncheckedCellAt(f);
    c.table6_max_error_m =
        std::max(c.table6_max_error_m, (f - Eigen::Vector2d(xy[0], xy[1])).norm());
    std::ostringstream cells, paper_cells;
    cells << "(" << cell.i << ", " << cell.j << ")";
    paper_cells << "(" << paper_cell[0] << ", " << paper_cell[1] << ")";
    c.table6.push_back(
        {std::string(LegName(leg)), FormatFixed(f.x(), 4) + ", " + FormatFixed(f.y(), 4),
         FormatFixed(xy[0], 2) + ", " + FormatFixed(xy[1], 2), cells.str(), paper_cells.str()});
  }
  c.eq1_dh_max_m = MaxEq1DhDifference(model, c.joint_sets, seed);
  return c;
}

void AddKinematicsSection(HtmlReport& report, const fs::path& out, const KinematicsCheck& c) {
  report.AddSection("Default footholds (Table 6) and Eq. 1 against the DH chain (Table 3)");
  report.AddParagraph(
      "The default footholds of Eq. 4-5 for the body centre (1.50, 1.43) m, "
      "heading 0, on 1 cm cells from the origin; the paper's Table 6 beside.");
  report.AddTable({"leg", "x, y [m]", "paper x, y [m]", "cell", "paper cell"}, c.table6);
  std::ostringstream p;
  p << "Largest distance to Table 6: " << FormatFixed(c.table6_max_error_m * 1000.0, 2)
    << " mm (Table 6 rounds to 1 cm). Eq. 1 against the DH chain of Table 3 for the right back "
    << "leg over " << c.joint_sets << " seeded joint sets inside Table 2: largest difference "
    << std::scientific << std::setprecision(2) << c.eq1_dh_max_m << " m.";
  report.AddParagraph(p.str());
  AddDeviation(report, out,
               "Section 2.2's d_r = 1.02 m breaks Eq. 2 (d_r <= 2a = 1.0014 m); it is kept, as a "
               "warning, because Table 6 needs it.",
               "ROBOT.md", "Validation");
}

// --------------------------------------------------------------------------- Table 4, Table 5
struct Learning {
  TrainingData data;
  LearnedCost paper_set;     // the 11 features of Eq. 20
  LearnedCost extended_set;  // and the leg and stance features
};

Learning Learn(const RobotModel& model, const ReproduceArgs& args, const fs::path& dir,
               const ProgressCallback& progress) {
  Learning l{
      MakeTrainingData(model, args.groups, args.seed, (dir / "training.map").string(), progress),
      {},
      {}};
  l.paper_set = LearnCost(l.data.labels.labels, FeatureSet::Paper(), args.seed,
                          WithStagePrefix(progress, "paper features: "));
  l.extended_set = LearnCost(l.data.labels.labels, FeatureSet::Extended(), args.seed,
                             WithStagePrefix(progress, "extended features: "));
  l.extended_set.weights.source = "foothold reproduce: ranking SVM on synthetic expert labels";
  return l;
}

// Table 4 beside the weights learned over the paper's 11 features: one row per feature.
std::vector<std::vector<std::string>> Table4Rows(const CostWeights& learned) {
  const CostWeights paper = PaperWeights();
  std::vector<std::vector<std::string>> rows;
  const FeatureSet& set = learned.feature_set();
  for (int f = 0; f < set.size(); ++f) {
    std::vector<std::string> row{std::string(set.at(f).name)};
    for (Leg leg : kAllLegs) {
      row.push_back(FormatFixed(learned.ForLeg(leg)[static_cast<Eigen::Index>(f)], 4));
      row.push_back(FormatFixed(paper.ForLeg(leg)[static_cast<Eigen::Index>(f)], 4));
    }
    rows.push_back(row);
  }
  return rows;
}

void AddLearningSections(HtmlReport& report, const fs::path& out, const Learning& l, int groups) {
  report.AddSection("Learned weights (Table 4)");
  std::ostringstream p;
  p << "A ranking SVM per leg on " << groups << " groups of four candidates per leg, ordered by "
    << "the synthetic expert on the training terrain, over the paper's 11 features (Eq. 20); "
    << "each leg's learned weights beside the paper's Table 4.";
  report.AddParagraph(p.str());
  report.AddTable(
      {"feature", "LF", "LF Table 4", "RF", "RF Table 4", "LB", "LB Table 4", "RB", "RB Table 4"},
      Table4Rows(l.paper_set.weights));
  AddDeviation(report, out,
               "the weights differ from Table 4 because the paper does not state its features' "
               "units or scaling, and our expert is synthetic; Table 4's weights rank our "
               "features poorly.",
               "LEARNING.md", "Learned weights next to Table 4");
  report.AddSection("Training and cross-validated accuracy (Table 5)");
  report.AddParagraph(LearnedCostParagraph(l.paper_set.weights));
  report.AddTable(Table5Header(), l.paper_set.table5);
  report.AddParagraph(LearnedCostParagraph(l.extended_set.weights));
  report.AddTable(Table5Header(), l.extended_set.table5);
  report.AddParagraph(Table4AccuracyNote());
  AddDeviation(report, out,
               "the labels come from a rule-based expert, not a person, so the accuracies "
               "measure how well a linear cost follows its eight rules.",
               "LEARNING.md", "Accuracy per leg, next to Table 5");
}

// ------------------------------------------------------------------------------- Figs. 12-13
// The free camera of the MuJoCo picture: beside and ahead of the trunk, looking down at it.
OffscreenView CameraAt(const Eigen::Vector3d& trunk_W) {
  OffscreenView v;
  v.lookat_W = trunk_W - Eigen::Vector3d(0.0, 0.0, 0.25);
  v.distance_m = 2.6;
  v.azimuth_deg = 235.0;
  v.elevation_deg = -20.0;
  return v;
}

Image ToImage(const OffscreenRendering& r) {
  Image image(r.width, r.height);
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const std::size_t k = 3 * (static_cast<std::size_t>(y) * r.width + x);
      image.SetPixel(x, y, Rgb{r.rgb[k], r.rgb[k + 1], r.rgb[k + 2]});
    }
  }
  return image;
}

// The figures of one moment; the MuJoCo picture's error when there is none.
struct MomentFigures {
  std::string name;   // file stem, e.g. "fig12"
  std::string title;  // what the moment is
  std::string render_error;
  Figure top, side;
};

MomentFigures DrawMoment(const fs::path& dir, const FigureTrial& f, const TrialOptions& o,
                         const CrossingMoment& m, const std::string& name,
                         const std::string& what) {
  const std::unique_ptr<Terrain> terrain = MakeTrialTerrain(f.scene, o);
  const Eigen::Isometry3d& X = f.record.body_pose_W[m.sample];
  const LegJointArray& q = f.record.joints[m.sample];
  const RobotSkeleton skeleton = SkeletonInWorld(o.robot, X, q);
  std::ostringstream title;
  title << what << " (" << LegName(m.leg) << ", t = " << FormatFixed(m.t_s, 2) << " s)";
  MomentFigures out{
      name,
      title.str(),
      {},
      RenderRobotTopView(ExactTrialMap(*terrain, o, f.scene.seed), skeleton, title.str()),
      RenderRobotSideView(*terrain, skeleton, title.str())};
  out.top.SavePng((dir / (name + "_top.png")).string());
  out.side.SavePng((dir / (name + "_side.png")).string());
  World world(o.robot, *terrain, o.world);
  world.SetBasePose(X);
  world.SetJointPositions(q);
  const OffscreenRendering picture = RenderOffscreen(world, CameraAt(X.translation()));
  if (picture.ok()) {
    ToImage(picture).SavePng((dir / (name + "_mujoco.png")).string());
  } else {
    out.render_error = picture.error;
  }
  return out;
}

void AddMomentSection(HtmlReport& report, const fs::path& out, const MomentFigures& m) {
  report.AddFigure(m.top, m.name + "_top.png",
                   "Top view on the elevation map: " + m.title +
                       "; black: trunk through the hips, coloured: legs.");
  report.AddFigure(
      m.side, m.name + "_side.png",
      "Side view over the terrain under the trunk: " + m.title + "; right legs dashed.");
  if (m.render_error.empty()) {
    report.AddImage(m.name + "_mujoco.png",
                    "The MuJoCo scene at the same moment, rendered offscreen: " + m.title + ".");
  } else {
    AddDeviation(report, out, "no MuJoCo picture: " + m.render_error + ".", "REPRODUCE.md",
                 "The MuJoCo rendering");
  }
}

void AddMomentsSections(HtmlReport& report, const fs::path& out, const fs::path& dir,
                        const FigureTrial& f, const TrialOptions& o) {
  report.AddSection("The robot crossing the step (Figs. 12 and 13)");
  std::ostringstream p;
  p << "The trial of Figs. 14-15 (" << StrategyName(f.strategy) << ", trial " << f.result.index
    << ") at the first touchdown of a front foot and of a back foot on the step; the legs are "
       "drawn from the recorded joint angles by the kinematics (hip, rod c, knee, foot).";
  report.AddParagraph(p.str());
  const auto moments = CrossingKeyMoments(f.record, o.step_height_m);
  const std::array<std::string, 2> names{"fig12", "fig13"};
  const std::array<std::string, 2> whats{"Fig. 12: a front foot onto the step",
                                         "Fig. 13: a back foot onto the step"};
  for (std::size_t k = 0; k < 2; ++k) {
    if (!moments[k]) {
      report.AddParagraph(whats[k] + ": not reached in this trial.");
      continue;
    }
    AddMomentSection(report, out, DrawMoment(dir, f, o, *moments[k], names[k], whats[k]));
  }
}

// ------------------------------------------------------------------------------- Figs. 14-16
struct Walking {
  ExperimentOptions options;
  ExperimentResult result;
  FigureTrial figure;
  WalkFigures figures;
};

Walking Walk(const ReproduceArgs& args, const CostWeights& weights, const fs::path& dir,
             const ProgressCallback& progress) {
  Walking w;
  w.options.strategies = {kAllStrategies.begin(), kAllStrategies.end()};
  w.options.trials = args.trials;
  w.options.seed = args.seed;
  w.options.trial = TrialOptionsForRobot(RobotModel::Paper());
  w.options.progress = WithStagePrefix(progress, "walking: ");
  w.options.Validate();
  w.result = RunExperiment(w.options, weights);
  WalkRunKeys run;
  run.seed = args.seed;
  run.trials_per_strategy = args.trials;
  run.strategies = w.options.strategies;
  run.weights = "foothold reproduce: learned, extended feature set";
  run.weights_hash = WeightsHash(weights);
  run.noise = w.options.trial.noise.EnabledList();
  w.figure = RecordFigureTrial(w.result, w.options, weights);
  w.figures =
      WriteWalkOutputs(dir.string(), MakeWalkShard(run, {}, w.result), w.options, w.figure, "");
  return w;
}

void AddWalkSections(HtmlReport& report, const fs::path& out, const Walking& w) {
  report.AddSection("Walking across the step (Section 6.2, Figs. 14-16)");
  std::ostringstream p;
  p << w.options.trials << " trials per strategy over the same randomly placed steps (seed "
    << w.options.seed << "), the robot mapping with its own TOF camera; the learned weights of "
    << "the extended feature set choose the footholds of line, rect and rect+check.";
  report.AddParagraph(p.str());
  AddWalkTables(report, w.result);
  AddDeviation(report, out,
               "the rates differ from the paper's 69 % / 28 % / 5 %: our simulated robot, step "
               "placement and failure definitions are ours, and most of our rect failures are "
               "leg collisions with the step, which rect+check (ours) removes.",
               "EXPERIMENT.md", "What the trials say");
  AddWalkFigures(report, w.figures);
}

// ------------------------------------------------------------------------------ the command
struct Outcome {
  KinematicsCheck kinematics;
  Learning learning;
  StepScene step;
  Walking walking;
};

// Every stage, its files into `dir`, the page linking documents from `out`.
Outcome BuildPage(const ReproduceArgs& args, const fs::path& dir, const fs::path& out,
                  const ProgressCallback& progress) {
  const RobotModel model = RobotModel::Paper();
  Outcome o;
  o.kinematics = CheckKinematics(model, args.seed);
  o.learning = Learn(model, args, dir, progress);
  o.step = SelectOnStep(model, o.learning.extended_set.weights, args.seed + 1, progress);
  const StepFigures step_figures = DrawStepFigures(model, "paper", o.step);
  WriteStepFigures(dir.string(), step_figures);
  o.walking = Walk(args, o.learning.extended_set.weights, dir, progress);
  HtmlReport report("foothold reproduce: Li et al., Sensors 2019");
  std::ostringstream intro;
  intro << "The paper's pipeline end to end on the built-in scenes, seed " << args.seed << ", "
        << args.groups << " expert groups per leg, " << args.trials
        << " walking trials per strategy. Each result stands beside the paper's number; every "
           "deviation has its reason and the document that measures it.";
  report.AddParagraph(intro.str());
  AddKinematicsSection(report, out, o.kinematics);
  AddLearningSections(report, out, o.learning, args.groups);
  AddStepSections(report, o.step, step_figures);
  AddMomentsSections(report, out, dir, o.walking.figure, o.walking.options.trial);
  AddWalkSections(report, out, o.walking);
  report.Write((dir / "index.html").string());
  return o;
}

nlohmann::ordered_json SummaryJson(const ReproduceArgs& args, const Outcome& o) {
  nlohmann::ordered_json rates = nlohmann::ordered_json::object();
  for (const StrategySummary& s : o.walking.result.summaries) {
    rates[std::string(StrategyName(s.strategy))] = s.failure_rate();
  }
  return {{"out", args.out},
          {"seed", args.seed},
          {"groups_per_leg", args.groups},
          {"trials_per_strategy", args.trials},
          {"table6_max_error_m", o.kinematics.table6_max_error_m},
          {"eq1_dh_max_difference_m", o.kinematics.eq1_dh_max_m},
          {"failure_rates", rates}};
}

int RunReproduce(const ReproduceArgs& args) {
  const fs::path out(args.out);
  RemoveStagedFoldersOnSignal();
  StagedFolder staged(args.out, "--out");
  const fs::path dir(staged.path());
  const auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar(args.quiet);
  const Outcome o = BuildPage(args, dir, out, bar.Callback());
  staged.Commit();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!args.quiet) std::fprintf(stderr, "reproduce: %.1f s\n", s);  // wall clock: not in the page
  if (args.json) {
    PrintJson(SummaryJson(args, o));
  } else {
    std::cout << "report: " << (out / "index.html").string() << "\n";
  }
  return 0;
}

std::function<int()> SetupReproduce(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  app.add_option("--out", args->out,
                 "folder for index.html and its figures: new or empty; built beside it and "
                 "renamed into place, nothing left on an error")
      ->required();
  app.add_option("--trials", args->trials, "walking trials per strategy, 1 to 100000")
      ->capture_default_str()
      ->check(IntRange(1, kMaxExperimentTrials));
  app.add_option("--groups", args->groups, "expert groups per leg for training, 10 to 10000")
      ->capture_default_str()
      ->check(IntRange(10, kMaxStudyGroupsPerLeg));
  AddSeedOption(app, args->seed, "seed of the terrains, expert, step placements and noise");
  app.add_flag("--json", args->json, "print one JSON object");
  AddQuietFlag(app, args->quiet);
  app.footer(
      "Runs Table 6, Eq. 1 against Table 3, Tables 4-5, Figs. 10-16 and writes one "
      "self-contained page. See docs/REPRODUCE.md.");
  return [args] { return RunReproduce(*args); };
}

FOOTHOLD_COMMAND("reproduce", "the paper's results end to end, on one page", 95, SetupReproduce);

}  // namespace
}  // namespace foothold::cli
