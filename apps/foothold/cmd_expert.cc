// foothold expert: the synthetic expert of Section 5.1. Draws random body poses on a map, four
// candidate footholds around each leg's default foothold, orders them with the eight rules and
// writes the label groups (JSON Lines, docs/LEARNING.md). Rules and thresholds: docs/EXPERT.md.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/learning/expert_labeling.h"
#include "foothold/learning/label_group.h"
#include "foothold/learning/synthetic_expert.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/feature_set.h"
#include "foothold/robot/robot_model.h"
#include "progress_bar.h"

namespace foothold::cli {
namespace {

struct ExpertCommandOptions {
  std::string map, output, robot;
  std::string groups;
  std::uint64_t seed{1};
  std::string noise{"0"};
  std::string pool{"selectable"};
  std::string heading_range{"-180,180"};
  std::string triangle{"next_swing"};
  std::string features{"extended"};
  bool json = false;
  bool quiet = false;
};

// The CLI's limit on --groups: 1,000 times the 1,000 groups per leg of Section 5.2.
constexpr long long kMaxExpertGroupsPerLeg = 1000000;

ExpertLabelingOptions ParseOptions(const ExpertCommandOptions& o) {
  ExpertLabelingOptions options;
  options.groups.groups_per_leg =
      static_cast<int>(ParseWholeNumber(o.groups, "--groups", 1, kMaxExpertGroupsPerLeg));
  options.groups.seed = o.seed;
  options.noise = ParseNumber(o.noise, "--noise");
  if (!(options.noise >= 0.0 && options.noise <= 1.0)) {
    throw UsageError("--noise: the swap probability must lie in [0, 1], got '" + o.noise + "'");
  }
  options.groups.pool = ParseOptionValue([&] { return ParseCandidatePool(o.pool, "--pool"); });
  const auto range = ParseNumberList(o.heading_range, 2, "--heading-range");
  if (range[0] > range[1] || range[1] - range[0] > 360.0) {
    throw UsageError(
        "--heading-range: MIN must not exceed MAX and the range must be at most "
        "360 deg wide, got '" +
        o.heading_range + "'");
  }
  options.groups.heading_min_deg = range[0];
  options.groups.heading_max_deg = range[1];
  options.expert.triangle =
      ParseOptionValue([&] { return ParseSupportTriangleMode(o.triangle, "--triangle"); });
  options.map_path = o.map;
  options.features = &FeatureSet::ByName(o.features, "--features");
  return options;
}

std::function<int()> SetupExpert(CLI::App& app) {
  auto o = std::make_shared<ExpertCommandOptions>();
  app.add_option("MAP", o->map, "elevation map file (foothold map)")->required();
  app.add_option("--groups", o->groups,
                 "groups of 4 candidates PER LEG (4 legs: the file gets 4 times as many), 1 to "
                 "1000000 (Section 5.2 used 1000)")
      ->required();
  app.add_option("-o,--output", o->output, "label file to write (JSON Lines, docs/LEARNING.md)")
      ->required();
  AddSeedOption(app, o->seed, "seed of the pose/candidate sampler");
  app.add_option("--noise", o->noise,
                 "probability P of swapping each adjacent pair of the expert's order, to model "
                 "an inconsistent human");
  app.add_option("--pool", o->pool,
                 "cells candidates are drawn from: selectable (valid, curvature <= 0.16, "
                 "reachable) or valid (all 11 features valid)");
  app.add_option("--heading-range", o->heading_range,
                 "body headings are uniform in [MIN, MAX) [deg]");
  app.add_option("--triangle", o->triangle,
                 "support triangle of rule 8: " + JoinEnumNames(kSupportTriangleModeNames));
  app.add_option("--robot", o->robot, kRobotOptionHelp)->check(NonEmptyValue());
  app.add_option("--features", o->features,
                 "feature vectors the labels carry: extended (default; the 11 of Eq. 20 and the "
                 "leg and stance features, trains it or paper), rules (extended and the "
                 "threshold features, trains any set) or paper (the 11 only)");
  app.add_flag("--json", o->json, "print one JSON object");
  AddQuietFlag(app, o->quiet);
  app.footer(
      "Each group is ordered by the rules of Section 5.1 in their priority: shallow pit, slope, "
      "leg-terrain collision, edge, slide vs stick, then distance to, position in front of the "
      "default foothold and the next support triangle; two candidates similar on a rule (within "
      "its tolerance) go to the next. The expert judges the map geometry, never the features. "
      "See docs/EXPERT.md. Nothing is written when an error occurs.");
  return [o]() {
    const auto start = std::chrono::steady_clock::now();
    ExpertLabelingOptions options = ParseOptions(*o);
    RequireDistinctPaths(o->output, "-o", o->map, "MAP");
    if (!o->robot.empty()) RequireDistinctPaths(o->output, "-o", o->robot, "--robot");
    const RobotModel model = RobotFromOption(o->robot);
    const ElevationMap map = LoadElevationMap(o->map);
    ExpertLabelingResult result;
    ProgressBar bar(o->quiet);
    options.groups.progress = bar.Callback();
    try {
      result = RunSyntheticExpert(model, map, options);
    } catch (const InputError& e) {
      throw InputError("map '" + o->map + "': " + e.what());
    }
    WriteLabelGroups(o->output, result.labels);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const ExpertLabelingStats& s = result.stats;
    if (o->json) {
      nlohmann::ordered_json j;
      j["groups"] = options.groups.groups_per_leg;
      nlohmann::ordered_json legs;
      nlohmann::ordered_json per_leg;
      for (const Leg leg : kAllLegs) {
        legs[std::string(LegName(leg))] = s.groups[leg];
        per_leg[std::string(LegName(leg))] = RuleCountsToJson(s.legs[leg]);
      }
      j["legs"] = legs;
      j["output"] = o->output;
      j["rules_decided"] = RuleCountsToJson(s.total);
      j["rules_decided_per_leg"] = per_leg;
      j["pairs"] = s.total.pairs();
      j["map"] = o->map;
      j["seed"] = options.groups.seed;
      j["noise"] = options.noise;
      j["noise_swaps"] = s.noise_swaps;
      j["pool"] = CandidatePoolName(options.groups.pool);
      j["heading_range_deg"] = {options.groups.heading_min_deg, options.groups.heading_max_deg};
      j["triangle"] = SupportTriangleModeName(options.expert.triangle);
      j["feature_set"] = std::string(options.features->name());
      j["sampling"] = {{"poses_drawn", s.sampling.poses_drawn},
                       {"poses_kept", s.sampling.poses_kept},
                       {"rejected_off_map", s.sampling.rejected_off_map},
                       {"rejected_unmapped", s.sampling.rejected_unmapped},
                       {"rejected_candidates", s.sampling.rejected_candidates},
                       {"cells_invalid", s.sampling.cells_invalid},
                       {"cells_curvature", s.sampling.cells_curvature},
                       {"cells_unreachable", s.sampling.cells_unreachable}};
      j["seconds"] = seconds;
      PrintJson(j);
      return 0;
    }
    std::cout << "wrote " << result.labels.size() << " groups (" << options.groups.groups_per_leg
              << " per leg, 4 legs) to " << o->output << " in " << seconds << " s\n";
    std::cout << "poses: " << s.sampling.poses_kept << " kept of " << s.sampling.poses_drawn
              << " drawn; candidate pool " << CandidatePoolName(options.groups.pool) << "\n";
    std::cout << "pairs decided by rule (of " << s.total.pairs() << "):\n";
    for (const ExpertRule rule : kAllExpertRules) {
      std::cout << "  " << static_cast<int>(rule) + 1 << " " << ExpertRuleName(rule) << ": "
                << s.total.decided[static_cast<std::size_t>(rule)] << "\n";
    }
    std::cout << "  similar on all rules: " << s.total.undecided
              << "; decided but reversed in the chosen order (their \"similar\" judgements "
                 "form a cycle): "
              << s.total.conflicts << "\n";
    if (options.noise > 0.0) std::cout << "noise swaps: " << s.noise_swaps << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("expert", "synthetic expert: ordered groups of 4 candidates (Section 5.1)", 40,
                 SetupExpert);

}  // namespace foothold::cli
