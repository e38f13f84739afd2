#include "walk_output.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <system_error>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/format.h"
#include "foothold/output/html_report.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/walk_figures.h"
#include "foothold/simulation/walk_map.h"

namespace foothold::cli {
namespace {

namespace fs = std::filesystem;

// The trial shown in Figs. 14 and 15 (FigureTrial): strategy index and trial index.
std::pair<std::size_t, int> FigureTrialIndex(const ExperimentResult& r) {
  std::size_t best = 0;
  for (std::size_t s = 1; s < r.summaries.size(); ++s) {
    if (r.summaries[s].failures < r.summaries[best].failures) best = s;
  }
  for (const TrialResult& t : r.trials[best]) {
    if (t.success) return {best, t.index};
  }
  return {0, 0};
}

// Fig. 16 over every strategy; Figs. 14 and 15 for the recorded trial.
WalkFigures RenderFigures(const ExperimentResult& r, const ExperimentOptions& e,
                          const FigureTrial& figure) {
  WalkFigures f;
  f.failure_rates = RenderFailureRateFigure(
      r.summaries, "Fig. 16: failures, " + std::to_string(e.trials) + " trials each");
  std::ostringstream what;
  what << " (" << StrategyName(figure.strategy) << ", trial " << figure.result.index
       << (figure.result.success
               ? ""
               : ", " + std::string(FailureCauseName(figure.result.failure.cause)))
       << ")";
  f.body_angles = RenderBodyAngleFigure(figure.record, "Fig. 14: trunk roll, pitch" + what.str());
  const CrossingPhases phases =
      figure.scene.step
          ? ComputeCrossingPhases(figure.record, *figure.scene.step, e.trial.step_depth_m)
          : CrossingPhases{};
  f.foot_heights =
      RenderFootHeightFigure(figure.record, phases, "Fig. 15: foot z in body frame" + what.str());
  return f;
}

}  // namespace

std::vector<std::string> WalkOutputFiles(const std::string& out) {
  std::vector<std::string> files;
  for (const char* name : {"trials.json", "fig14_body_angles.png", "fig15_foot_heights.png",
                           "fig16_failure_rates.png", "index.html"}) {
    files.push_back((fs::path(out) / name).string());
  }
  return files;
}

ExperimentOptions ExperimentOfRun(const WalkRunKeys& run, const RobotModel& robot) {
  ExperimentOptions e;
  e.flat_ground = run.terrain == "flat";
  e.strategies = run.strategies;
  e.trials = run.trials_per_strategy;
  e.seed = run.seed;
  // Every length and force of the trial scaled to the robot (docs/SIMULATION.md).
  e.trial = TrialOptionsForRobot(robot);
  e.trial.map_source = ParseMapSource(run.map, "map");
  e.trial.noise = TofNoiseOptions::Parse(run.noise, "noise");
  e.trial.localisation = ParseLocalisation(run.localisation, "localisation");
  return e;
}

void CreateOutFolder(const std::string& out, const std::string& option) {
  std::error_code ec;
  if (out.empty()) throw UsageError(option + ": the folder name is empty");
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw UsageError(option + " '" + out + "' exists and is not a folder");
  }
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    throw InputError(option + " '" + out + "' cannot be created as a folder");
  }
}

void PrintExperimentSummary(const ExperimentResult& r) {
  for (const StrategySummary& s : r.summaries) {
    const auto ci = s.ci95();
    std::cout << std::left << std::setw(11) << StrategyName(s.strategy) << std::right << " "
              << s.failures << "/" << s.trials << " failed (" << FormatPercent(s.failure_rate(), 1)
              << ", 95 % CI " << FormatPercent(ci.first, 1) << " - " << FormatPercent(ci.second, 1)
              << "):";
    for (const FailureCause c : kFailureCauses) {
      std::cout << " " << FailureCauseName(c) << " " << s.count(c);
    }
    if (const std::optional<double> paper = PaperFailureRate(s.strategy)) {
      std::cout << "; paper " << FormatPercent(*paper, 0);
    }
    if (s.pose_error_max_m > 0.0) {
      std::cout << "; localisation error mean " << std::setprecision(3) << 100 * s.pose_error_mean_m
                << " cm, max " << 100 * s.pose_error_max_m << " cm / " << s.pose_error_max_yaw_deg
                << " deg (filter's 1 sigma " << 100 * s.pose_sigma_mean_m << " cm), "
                << s.rejected_frames << " frames rejected, " << s.gated_frames << " gated";
    }
    std::cout << "\n";
  }
  for (const PairedComparison& c : CompareConsecutive(r)) {
    std::cout << "paired " << StrategyName(c.a) << " vs " << StrategyName(c.b) << ": only "
              << StrategyName(c.a) << " failed " << c.only_a_failed << ", only "
              << StrategyName(c.b) << " failed " << c.only_b_failed << ", both " << c.both_failed
              << " (exact McNemar p = " << std::setprecision(3) << c.p_value << ")\n";
  }
}

nlohmann::ordered_json ExperimentSummaryJson(const ExperimentResult& r) {
  if (r.summaries.size() == 1) return SummaryToJson(r.summaries.front());
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const StrategySummary& s : r.summaries) list.push_back(SummaryToJson(s));
  nlohmann::ordered_json paired = nlohmann::ordered_json::array();
  for (const PairedComparison& c : CompareConsecutive(r)) {
    paired.push_back(PairedComparisonToJson(c));
  }
  return {{"strategies", list}, {"paired", paired}};
}

FigureTrial RecordFigureTrial(const ExperimentResult& r, const ExperimentOptions& e,
                              const CostWeights& weights) {
  const auto [s, index] = FigureTrialIndex(r);
  FigureTrial f;
  f.strategy = r.summaries[s].strategy;
  f.scene = ExperimentScene(e, index);
  f.result = RunTrial(f.scene, f.strategy, weights, e.trial, &f.record);
  f.result.index = index;
  return f;
}

void WriteWalkOutputs(const std::string& out, const WalkShard& whole, const ExperimentOptions& e,
                      const CostWeights& weights, const std::string& command) {
  WriteWalkOutputs(out, whole, e, RecordFigureTrial(ResultOf(whole), e, weights), command);
}

WalkFigures WriteWalkOutputs(const std::string& out, const WalkShard& whole,
                             const ExperimentOptions& e, const FigureTrial& figure,
                             const std::string& command) {
  const std::string document = ExperimentDocument(whole).dump(1) + "\n";
  const ExperimentResult result = ResultOf(whole);
  const WalkFigures f = RenderFigures(result, e, figure);
  const std::vector<std::string> files = WalkOutputFiles(out);
  std::optional<HtmlReport> page;
  if (!command.empty()) page = WalkPage(command, whole.run, result, f);
  WriteFileAtomically(files[0], [&](std::ostream& o) { o << document; });
  f.body_angles.SavePng(files[1]);
  f.foot_heights.SavePng(files[2]);
  f.failure_rates.SavePng(files[3]);
  if (page) page->Write(files[4]);
  return f;
}

std::vector<std::vector<std::string>> FailureRows(const std::vector<NamedSummary>& named) {
  std::vector<std::vector<std::string>> rows;
  for (const NamedSummary& n : named) {
    const StrategySummary& s = n.summary;
    const auto ci = s.ci95();
    const std::optional<double> paper =
        n.paper_reference ? PaperFailureRate(s.strategy) : std::nullopt;  // Section 6.2
    std::vector<std::string> row{n.name,
                                 std::to_string(s.failures) + "/" + std::to_string(s.trials),
                                 FormatPercent(s.failure_rate(), 1),
                                 FormatPercent(ci.first, 1) + " - " + FormatPercent(ci.second, 1)};
    for (const FailureCause c : kFailureCauses) row.push_back(std::to_string(s.count(c)));
    row.push_back(paper ? FormatPercent(*paper, 0) : std::string("- (not in the paper)"));
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::vector<std::string>> PairedRows(const std::vector<NamedComparison>& pairs) {
  std::vector<std::vector<std::string>> rows;
  for (const NamedComparison& n : pairs) {
    const PairedComparison& c = n.comparison;
    std::ostringstream p;
    p << std::setprecision(3) << c.p_value;
    rows.push_back({n.name, std::to_string(c.only_a_failed), std::to_string(c.only_b_failed),
                    std::to_string(c.both_failed), std::to_string(c.neither_failed), p.str()});
  }
  return rows;
}

std::vector<NamedComparison> NamedComparisons(const ExperimentResult& r) {
  std::vector<NamedComparison> out;
  for (const PairedComparison& c : CompareConsecutive(r)) {
    out.push_back({std::string(StrategyName(c.a)) + " vs " + std::string(StrategyName(c.b)), c});
  }
  return out;
}

void AddFailureTables(HtmlReport& report, const std::vector<NamedSummary>& rows,
                      const std::vector<NamedComparison>& pairs) {
  std::vector<std::string> header{"strategy", "failed", "rate", "95 % interval (Wilson)"};
  for (const FailureCause c : kFailureCauses) header.push_back(std::string(FailureCauseName(c)));
  header.push_back("paper");
  report.AddTable(header, FailureRows(rows));
  if (pairs.empty()) return;
  report.AddParagraph("Paired comparisons, trial by trial on the same steps (exact McNemar test):");
  report.AddTable({"pair", "only the first failed", "only the second failed", "both failed",
                   "neither failed", "p"},
                  PairedRows(pairs));
}

void AddWalkTables(HtmlReport& report, const ExperimentResult& r) {
  AddFailureTables(report, NamedSummaries(r.summaries), NamedComparisons(r));
}

void AddWalkFigures(HtmlReport& report, const WalkFigures& f) {
  report.AddFigure(f.body_angles, "fig14_body_angles.png",
                   "Fig. 14: trunk roll and pitch over the crossing.");
  report.AddFigure(f.foot_heights, "fig15_foot_heights.png",
                   "Fig. 15: foot heights in the body frame. " + std::string(kPhaseCaption));
  report.AddFigure(f.failure_rates, "fig16_failure_rates.png",
                   "Fig. 16: failure rates by cause, each bar labelled with its rate and count, "
                   "with 95 % Wilson intervals; diamonds: the paper.");
}

HtmlReport WalkPage(const std::string& command, const WalkRunKeys& run, const ExperimentResult& r,
                    const WalkFigures& f) {
  HtmlReport report("foothold " + command);
  report.AddSection("Settings");
  std::vector<std::vector<std::string>> rows;
  const nlohmann::ordered_json keys = WalkRunKeysToJson(run);
  for (const auto& [key, value] : keys.items()) {
    rows.push_back({key, value.is_string() ? value.get<std::string>() : value.dump()});
  }
  report.AddTable({"setting", "value"}, rows);
  report.AddSection("Failures by cause per strategy");
  AddWalkTables(report, r);
  report.AddSection("Figures (Figs. 14-16)");
  AddWalkFigures(report, f);
  return report;
}

}  // namespace foothold::cli
