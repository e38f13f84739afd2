// foothold reproduce: the paper's pipeline end to end on the built-in scenes, one page with every
// result beside the paper's number (docs/REPRODUCE.md).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/base/json_parse.h"
#include "foothold/base/random.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/expert_study.h"
#include "foothold/learning/label_group.h"
#include "foothold/output/html_report.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/simulation/experiment.h"
#include "foothold/simulation/offscreen_render.h"
#include "foothold/simulation/robot_figures.h"
#include "foothold/simulation/walk_figures.h"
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
  std::string model{"both"};
  bool json{false};
  bool quiet{false};
};

// The models --model asks for: linear (the paper's), boosted, or both side by side.
struct Models {
  bool linear{true};
  bool boosted{true};
  std::string name() const { return linear && boosted ? "both" : linear ? "linear" : "boosted"; }
};

Models ParseModels(const std::string& text) {
  if (text == "both") return {};
  if (text != kLinearModelName && text != kBoostedModelName) {
    throw UsageError("--model: unknown model '" + QuoteForMessage(text) + "'" +
                     "; give linear, boosted or both");
  }
  const bool linear = ParseCostModel(text, "--model") == CostModel::kLinear;
  return {linear, !linear};
}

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
// One feature set's learned costs: the linear one, the boosted one, or both.
struct SetCosts {
  std::optional<LearnedCost> linear, boosted;
  // The cost the walk and the step use: the linear one when there is one (the paper's).
  const CostWeights& walk_weights() const { return linear ? linear->weights : boosted->weights; }
};

struct Learning {
  TrainingData data;
  SetCosts paper_set;     // the 11 features of Eq. 20
  SetCosts extended_set;  // and the leg and stance features
};

SetCosts LearnSet(const std::vector<LabelGroup>& labels, const FeatureSet& set,
                  const ReproduceArgs& args, const Models& models, const ProgressCallback& p) {
  const std::string stage = std::string(set.name()) + " features";
  SetCosts c;
  if (models.linear) {
    c.linear = LearnCost(labels, set, args.seed, WithStagePrefix(p, stage + ": "));
  }
  if (models.boosted) {
    c.boosted = LearnCost(labels, set, args.seed, WithStagePrefix(p, stage + ", boosted: "),
                          CostModel::kBoosted);
  }
  return c;
}

Learning Learn(const RobotModel& model, const ReproduceArgs& args, const Models& models,
               const fs::path& dir, const ProgressCallback& progress) {
  Learning l{
      MakeTrainingData(model, args.groups, args.seed, (dir / "training.map").string(), progress),
      {},
      {}};
  const std::vector<LabelGroup>& labels = l.data.labels.labels;
  l.paper_set = LearnSet(labels, FeatureSet::Paper(), args, models, progress);
  l.extended_set = LearnSet(labels, FeatureSet::Extended(), args, models, progress);
  if (l.extended_set.linear) {
    l.extended_set.linear->weights.source =
        "foothold reproduce: ranking SVM on synthetic expert labels";
  }
  if (l.extended_set.boosted) {
    l.extended_set.boosted->weights.source =
        "foothold reproduce: boosted tree ranker on synthetic expert labels";
  }
  return l;
}

// Table 4 beside what was learned over the paper's 11 features, one row per feature: per leg the
// linear cost's weight (a linear model only has weights), Table 4's, and the boosted ranker's
// feature importance (ImportanceRows, as `foothold train --model boosted` prints it).
std::vector<std::vector<std::string>> Table4Rows(const SetCosts& c) {
  const CostWeights paper = PaperWeights();
  const FeatureSet& set = FeatureSet::Paper();
  FOOTHOLD_CHECK(!c.linear || !c.linear->weights.is_boosted(),
                 "Table 4 needs the linear cost's weights, not a boosted model");
  const std::vector<std::vector<std::string>> importance =
      c.boosted ? ImportanceRows(set, BoostedResults(*c.boosted))
                : std::vector<std::vector<std::string>>{};
  std::vector<std::vector<std::string>> rows;
  for (int f = 0; f < set.size(); ++f) {
    const auto k = static_cast<Eigen::Index>(f);
    std::vector<std::string> row{std::string(set.at(f).name)};
    for (std::size_t leg = 0; leg < kAllLegs.size(); ++leg) {
      if (c.linear) row.push_back(FormatFixed(c.linear->weights.ForLeg(kAllLegs[leg])[k], 4));
      row.push_back(FormatFixed(paper.ForLeg(kAllLegs[leg])[k], 4));
      if (c.boosted) row.push_back(importance[static_cast<std::size_t>(f)][1 + leg]);
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> Table4Header(const SetCosts& c) {
  std::vector<std::string> header{"feature"};
  for (Leg leg : kAllLegs) {
    const std::string name(LegName(leg));
    if (c.linear) header.push_back(name + " learned W");
    header.push_back(name + " Table 4");
    if (c.boosted) header.push_back(name + " boosted importance");
  }
  return header;
}

// Table 5 of one feature set, the models side by side: per leg the groups, each model's
// training and cross-validated accuracy, Table 4's weights on the same labels and the paper's.
std::vector<std::string> Table5SideBySideHeader(const SetCosts& c) {
  std::vector<std::string> header{"leg", "groups"};
  for (const char* model : {"linear", "boosted"}) {
    if (!(model == std::string("linear") ? c.linear : c.boosted)) continue;
    header.push_back(std::string(model) + " train");
    header.push_back(std::string(model) + " cross-validated");
  }
  header.push_back("Table 4 weights on these labels");
  header.push_back("paper Table 5");
  return header;
}

std::vector<std::vector<std::string>> Table5SideBySideRows(const SetCosts& c) {
  const LearnedCost& any = c.linear ? *c.linear : *c.boosted;
  std::vector<std::vector<std::string>> rows;
  for (std::size_t leg = 0; leg < kAllLegs.size(); ++leg) {
    const std::vector<std::string>& first = any.table5[leg];  // Table5Header()'s columns
    std::vector<std::string> row{first[0], first[1]};
    for (const auto* cost : {&c.linear, &c.boosted}) {
      if (!*cost) continue;
      row.push_back((*cost)->table5[leg][2]);
      row.push_back((*cost)->table5[leg][3]);
    }
    row.push_back(first[4]);
    row.push_back(first[5]);
    rows.push_back(row);
  }
  return rows;
}

std::string Table5Paragraph(const SetCosts& c) {
  std::string p;
  if (c.linear) p += LearnedCostParagraph(c.linear->weights);
  if (c.boosted) p += (p.empty() ? "" : " Beside it: ") + LearnedCostParagraph(c.boosted->weights);
  return p;
}

void AddLearningSections(HtmlReport& report, const fs::path& out, const Learning& l, int groups) {
  const SetCosts& paper = l.paper_set;
  report.AddSection("Learned weights (Table 4)");
  std::ostringstream p;
  p << (paper.linear ? "A ranking SVM per leg" : "A boosted tree ranker per leg") << " on "
    << groups << " groups of four candidates per leg, ordered by the synthetic expert on the "
    << "training terrain, over the paper's 11 features (Eq. 20); each leg's "
    << (paper.linear ? "learned weights" : "feature importance") << " beside the paper's Table 4.";
  if (paper.linear && paper.boosted) {
    p << " A boosted ranker has no weights: its columns give each feature's importance, the "
      << "total gain of the splits on it normalised to sum 1 over the features, as "
      << "`foothold train --model boosted` prints it (docs/LEARNING.md, \"The boosted ranker\").";
  }
  report.AddParagraph(p.str());
  report.AddTable(Table4Header(paper), Table4Rows(paper));
  AddDeviation(report, out,
               "the weights differ from Table 4 because the paper does not state its features' "
               "units or scaling, and our expert is synthetic; Table 4's weights rank our "
               "features poorly.",
               "LEARNING.md", "Learned weights next to Table 4");
  report.AddSection("Training and cross-validated accuracy (Table 5)");
  for (const SetCosts* c : {&l.paper_set, &l.extended_set}) {
    report.AddParagraph(Table5Paragraph(*c));
    report.AddTable(Table5SideBySideHeader(*c), Table5SideBySideRows(*c));
  }
  report.AddParagraph(Table4AccuracyNote());
  AddDeviation(report, out,
               "the labels come from a rule-based expert, not a person, so the accuracies "
               "measure how well a learned cost (linear, or the boosted ranker) follows its "
               "eight rules.",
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
  ExperimentResult result;  // linear: all four strategies; boosted alone: static and rect
  FigureTrial figure;
  WalkFigures figures;
  std::vector<NamedSummary> bars;      // Fig. 16 and its table, the models side by side
  std::vector<NamedComparison> pairs;  // trial by trial on the same steps
};

constexpr const char* kBoostedRect = "rect (boosted)";

ExperimentOptions WalkOptions(const ReproduceArgs& args, std::vector<Strategy> strategies,
                              const ProgressCallback& progress) {
  ExperimentOptions e;
  e.strategies = std::move(strategies);
  e.trials = args.trials;
  e.seed = args.seed;
  e.trial = TrialOptionsForRobot(RobotModel::Paper());
  e.progress = progress;
  e.Validate();
  return e;
}

WalkShard ShardOf(const ExperimentOptions& e, const ExperimentResult& r,
                  const CostWeights& weights) {
  WalkRunKeys run;
  run.seed = e.seed;
  run.trials_per_strategy = e.trials;
  run.strategies = e.strategies;
  run.weights = weights.is_boosted() ? "foothold reproduce: boosted, extended feature set"
                                     : "foothold reproduce: learned, extended feature set";
  run.weights_hash = WeightsHash(weights);
  run.noise = e.trial.noise.EnabledList();
  return MakeWalkShard(run, {}, r);
}

// `rect` with the boosted cost, on the steps of the linear run (same seed): its bar goes right
// after the linear `rect`, and the two are compared trial by trial. trials_boosted.json keeps it.
void AddBoostedRect(const ReproduceArgs& args, const CostWeights& boosted, const fs::path& dir,
                    const ProgressCallback& progress, Walking& w) {
  const ExperimentOptions e =
      WalkOptions(args, {Strategy::kRect}, WithStagePrefix(progress, "walking, boosted: "));
  const ExperimentResult b = RunExperiment(e, boosted);
  WriteFileAtomically((dir / "trials_boosted.json").string(), [&](std::ostream& o) {
    o << ExperimentDocument(ShardOf(e, b, boosted)).dump(1) << "\n";
  });
  std::size_t rect = 0;
  while (w.result.summaries[rect].strategy != Strategy::kRect) ++rect;
  w.bars.insert(w.bars.begin() + static_cast<std::ptrdiff_t>(rect) + 1,
                {kBoostedRect, b.summaries.front(), false});
  ExperimentResult pair;
  pair.summaries = {w.result.summaries[rect], b.summaries.front()};
  pair.trials = {w.result.trials[rect], b.trials.front()};
  w.pairs.push_back({std::string("rect vs ") + kBoostedRect, ComparePaired(pair, 0, 1)});
}

Walking Walk(const ReproduceArgs& args, const Learning& l, const Models& models,
             const fs::path& dir, const ProgressCallback& progress) {
  Walking w;
  const CostWeights& weights = l.extended_set.walk_weights();
  w.options = WalkOptions(args,
                          models.linear
                              ? std::vector<Strategy>(kAllStrategies.begin(), kAllStrategies.end())
                              : std::vector<Strategy>{Strategy::kStatic, Strategy::kRect},
                          WithStagePrefix(progress, "walking: "));
  w.result = RunExperiment(w.options, weights);
  w.figure = RecordFigureTrial(w.result, w.options, weights);
  w.figures = WriteWalkOutputs(dir.string(), ShardOf(w.options, w.result, weights), w.options,
                               w.figure, "");
  w.bars = NamedSummaries(w.result.summaries);
  w.pairs = NamedComparisons(w.result);
  if (!models.linear) {
    for (NamedSummary& bar : w.bars) {
      if (bar.summary.strategy != Strategy::kRect) continue;
      bar.name = kBoostedRect;
      bar.paper_reference = false;
    }
    w.pairs.front().name = std::string("static vs ") + kBoostedRect;
  } else if (models.boosted) {
    AddBoostedRect(args, l.extended_set.boosted->weights, dir, progress, w);
  }
  // Fig. 16 again with every bar (WriteWalkOutputs drew the first run's alone).
  w.figures.failure_rates = RenderFailureRateFigure(
      w.bars, "Fig. 16: failures, " + std::to_string(args.trials) + " trials each");
  w.figures.failure_rates.SavePng((dir / "fig16_failure_rates.png").string());
  return w;
}

void AddWalkSections(HtmlReport& report, const fs::path& out, const Walking& w,
                     const Models& models) {
  report.AddSection("Walking across the step (Section 6.2, Figs. 14-16)");
  std::ostringstream p;
  p << w.options.trials << " trials per strategy over the same randomly placed steps (seed "
    << w.options.seed << "), the robot mapping with its own TOF camera; ";
  if (models.linear) {
    p << "the learned linear cost of the extended feature set chooses the footholds of line, "
      << "rect and rect+check.";
  }
  if (models.boosted) {
    p << (models.linear ? " " : "") << kBoostedRect << " is rect with the boosted ranker of the "
      << "extended feature set instead, on the same steps, compared trial by trial"
      << (models.linear ? " with the linear rect" : " with static") << "; the paper has no such "
      << "strategy, so it has no paper rate (docs/EXPERIMENT.md, \"The boosted cost\").";
  }
  report.AddParagraph(p.str());
  AddFailureTables(report, w.bars, w.pairs);
  AddDeviation(report, out,
               "the rates differ from the paper's 69 % / 28 % / 5 %: our simulated robot, step "
               "placement and failure definitions are ours, and most of our rect failures are "
               "leg collisions with the step, which rect+check (ours) removes.",
               "EXPERIMENT.md", "What the trials say");
  AddWalkFigures(report, w.figures);
}

// ------------------------------------------------------------------------------ the command
struct Outcome {
  Models models;
  KinematicsCheck kinematics;
  Learning learning;
  StepScene step;
  Walking walking;
};

// The labels and the extended set's learned costs (the ones the step and the walk use), so that
// `foothold evaluate` and `select --weights` can be run on them.
void WriteLearningFiles(const fs::path& dir, const Learning& l) {
  WriteLabelGroups((dir / "labels.jsonl").string(), l.data.labels.labels);
  for (const auto* cost : {&l.extended_set.linear, &l.extended_set.boosted}) {
    if (!*cost) continue;
    const CostWeights& w = (*cost)->weights;
    SaveWeights((dir / ("weights_" + std::string(w.model_name()) + ".json")).string(), w);
  }
}

// Every stage, its files into `dir`, the page linking documents from `out`.
Outcome BuildPage(const ReproduceArgs& args, const Models& models, const fs::path& dir,
                  const fs::path& out, const ProgressCallback& progress) {
  const RobotModel model = RobotModel::Paper();
  Outcome o;
  o.models = models;
  o.kinematics = CheckKinematics(model, args.seed);
  o.learning = Learn(model, args, models, dir, progress);
  WriteLearningFiles(dir, o.learning);
  o.step = SelectOnStep(model, o.learning.extended_set.walk_weights(), args.seed + 1, progress);
  const StepFigures step_figures = DrawStepFigures(model, "paper", o.step);
  WriteStepFigures(dir.string(), step_figures);
  o.walking = Walk(args, o.learning, models, dir, progress);
  HtmlReport report("foothold reproduce: Li et al., Sensors 2019");
  std::ostringstream intro;
  intro << "The paper's pipeline end to end on the built-in scenes, seed " << args.seed << ", "
        << args.groups << " expert groups per leg, " << args.trials
        << " walking trials per strategy, "
        << (models.linear && models.boosted ? "the paper's linear cost and a boosted tree ranker "
                                              "side by side"
            : models.linear                 ? "the paper's linear cost"
                                            : "a boosted tree ranker instead of the linear cost")
        << ". Each result stands beside the paper's number; every deviation has its reason and "
           "the document that measures it.";
  report.AddParagraph(intro.str());
  AddKinematicsSection(report, out, o.kinematics);
  AddLearningSections(report, out, o.learning, args.groups);
  AddStepSections(report, o.step, step_figures);
  AddMomentsSections(report, out, dir, o.walking.figure, o.walking.options.trial);
  AddWalkSections(report, out, o.walking, models);
  report.Write((dir / "index.html").string());
  return o;
}

// {"linear": {leg: {...}}, "boosted": {...}} of one feature set.
nlohmann::ordered_json Table5Json(const SetCosts& c) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  if (c.linear) j["linear"] = nlohmann::ordered_json::parse(c.linear->legs.dump());
  if (c.boosted) j["boosted"] = nlohmann::ordered_json::parse(c.boosted->legs.dump());
  return j;
}

nlohmann::ordered_json SummaryJson(const ReproduceArgs& args, const Outcome& o) {
  nlohmann::ordered_json rates = nlohmann::ordered_json::object();
  for (const NamedSummary& bar : o.walking.bars) rates[bar.name] = bar.summary.failure_rate();
  return {{"out", args.out},
          {"seed", args.seed},
          {"groups_per_leg", args.groups},
          {"trials_per_strategy", args.trials},
          {"model", o.models.name()},
          {"table6_max_error_m", o.kinematics.table6_max_error_m},
          {"eq1_dh_max_difference_m", o.kinematics.eq1_dh_max_m},
          {"table5",
           {{"paper", Table5Json(o.learning.paper_set)},
            {"extended", Table5Json(o.learning.extended_set)}}},
          {"failure_rates", rates}};
}

// A text table: each column as wide as its widest cell, two spaces apart.
void PrintTable(const std::vector<std::string>& header,
                const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size(), 0);
  for (std::size_t k = 0; k < header.size(); ++k) width[k] = header[k].size();
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());
  }
  auto print = [&](const std::vector<std::string>& row) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      const bool last = k + 1 == row.size();  // no trailing blanks
      std::cout << (k == 0 ? "" : "  ") << std::left
                << std::setw(last ? 0 : static_cast<int>(width[k])) << row[k];
    }
    std::cout << std::right << "\n";
  };
  print(header);
  for (const auto& row : rows) print(row);
}

// Table 5 and Fig. 16 with the models side by side, as on the page.
void PrintSummary(const ReproduceArgs& args, const Outcome& o) {
  for (const auto& [name, c] :
       {std::pair<const char*, const SetCosts*>{"paper", &o.learning.paper_set},
        {"extended", &o.learning.extended_set}}) {
    std::cout << "Table 5, " << name << " features (pairwise accuracy per leg):\n";
    PrintTable(Table5SideBySideHeader(*c), Table5SideBySideRows(*c));
  }
  std::cout << "Fig. 16, failures of " << args.trials << " trials per strategy:\n";
  std::vector<std::vector<std::string>> rows;
  for (const NamedSummary& bar : o.walking.bars) {
    const std::optional<double> paper =
        bar.paper_reference ? PaperFailureRate(bar.summary.strategy) : std::nullopt;
    rows.push_back({bar.name,
                    std::to_string(bar.summary.failures) + "/" + std::to_string(bar.summary.trials),
                    FormatPercent(bar.summary.failure_rate(), 1),
                    paper ? FormatPercent(*paper, 0) : std::string("-")});
  }
  PrintTable({"strategy", "failed", "rate", "paper"}, rows);
  std::cout << "report: " << (fs::path(args.out) / "index.html").string() << "\n";
}

int RunReproduce(const ReproduceArgs& args) {
  const Models models = ParseModels(args.model);
  const fs::path out(args.out);
  RemoveStagedFoldersOnSignal();
  StagedFolder staged(args.out, "--out");
  const fs::path dir(staged.path());
  const auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar(args.quiet);
  const Outcome o = BuildPage(args, models, dir, out, bar.Callback());
  staged.Commit();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!args.quiet) std::fprintf(stderr, "reproduce: %.1f s\n", s);  // wall clock: not in the page
  if (args.json) {
    PrintJson(SummaryJson(args, o));
  } else {
    PrintSummary(args, o);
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
  app.add_option("--model", args->model,
                 "learned cost: linear (the paper's ranking SVM), boosted (a boosted tree "
                 "ranker per leg) or both side by side")
      ->capture_default_str();
  app.add_flag("--json", args->json, "print one JSON object");
  AddQuietFlag(app, args->quiet);
  app.footer(
      "Runs Table 6, Eq. 1 against Table 3, Tables 4-5, Figs. 10-16 and writes one "
      "self-contained page. With --model both (the default) the boosted ranker is trained on "
      "the same labels beside the linear cost, and walks one more strategy, rect with the "
      "boosted cost (rect (boosted)). See docs/REPRODUCE.md.");
  return [args] { return RunReproduce(*args); };
}

FOOTHOLD_COMMAND("reproduce", "the paper's results end to end, on one page", 95, SetupReproduce);

}  // namespace
}  // namespace foothold::cli
