// foothold label: the human expert of Section 5.1. Serves a local web page that shows the
// training groups of `foothold expert` (same seed, same groups) in 3D, one at a time, and
// appends each group the expert orders to the label file (JSON Lines, docs/LEARNING.md). Page,
// keys, API and resume rules: docs/LABEL.md.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/leg.h"
#include "foothold/base/parse.h"
#include "foothold/learning/label/label_server.h"
#include "foothold/learning/label/label_session.h"
#include "foothold/learning/training_groups.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/feature_set.h"
#include "foothold/robot/robot_model.h"

namespace foothold::cli {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal) {
  g_stop_signal = signal;
}

// Installs the SIGINT/SIGTERM handlers (and ignores SIGPIPE from closed browser connections)
// for the lifetime of the object; the previous handlers come back afterwards.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
  struct sigaction old_pipe_ {};
};

struct LabelCommandOptions {
  std::string map, output, robot, leg, name, groups;
  std::string host{"127.0.0.1"};
  int port{8000};
  std::uint64_t seed{1};
  std::string pool{"selectable"};
  std::string heading_range{"-180,180"};
  std::string web_dir{DefaultWebDir()};
  std::string features{"extended"};
  std::string weights_out;
  bool json = false;
};

std::string DefaultExpertName() {
  const char* user = std::getenv("USER");
  return user != nullptr && *user != '\0' ? std::string(user) : std::string("anonymous");
}

LabelSessionOptions ParseOptions(const LabelCommandOptions& o) {
  LabelSessionOptions options;
  options.groups.seed = o.seed;
  options.features = &FeatureSet::ByName(o.features, "--features");
  options.groups.pool = ParseOptionValue([&] { return ParseCandidatePool(o.pool, "--pool"); });
  const auto range = ParseNumberList(o.heading_range, 2, "--heading-range");
  if (range[0] > range[1] || range[1] - range[0] > 360.0) {
    throw UsageError(
        "--heading-range: MIN must not exceed MAX and the range must be at most 360 deg wide, "
        "got '" +
        o.heading_range + "'");
  }
  options.groups.heading_min_deg = range[0];
  options.groups.heading_max_deg = range[1];
  if (!o.groups.empty()) {
    // A person labels far fewer; the bound keeps the count an int with room to spare.
    options.target_groups = static_cast<int>(ParseWholeNumber(o.groups, "--groups", 1, 1000000));
  }
  if (!o.leg.empty())
    options.leg = ParseOptionValue([&] { return ParseLegOrThrow(o.leg, "--leg"); });
  options.expert_name = o.name.empty() ? DefaultExpertName() : o.name;
  options.map_path = o.map;
  options.labels_path = o.output;
  options.weights_path = o.weights_out;
  options.Validate();  // a bad value is a UsageError (exit status 2)
  return options;
}

nlohmann::ordered_json SummaryJson(const LabelSession& session, const LabelServer& server,
                                   double seconds) {
  const LabelSessionSummary& s = session.summary();
  const LabelSessionOptions& o = session.options();
  nlohmann::ordered_json j;
  j["output"] = o.labels_path;
  j["map"] = o.map_path;
  j["url"] = server.url();
  j["source"] = session.source();
  j["seed"] = o.groups.seed;
  j["leg"] = o.leg ? std::string(LegName(*o.leg)) : std::string("all");
  j["pool"] = CandidatePoolName(o.groups.pool);
  j["target"] = o.target_groups ? nlohmann::ordered_json(*o.target_groups) : nullptr;
  j["existing"] = s.existing;
  j["existing_matched"] = s.existing_matched;
  j["resumed_at_group"] = s.resumed_at;
  j["saved"] = s.saved;
  j["skipped"] = s.skipped;
  j["total"] = s.existing + s.saved;
  nlohmann::ordered_json legs;
  for (const Leg leg : kAllLegs) {
    legs[std::string(LegName(leg))] = s.saved_per_leg[leg];
  }
  j["saved_per_leg"] = legs;
  j["stopped_by"] = LabelStopReasonName(s.stop_reason);
  j["sampling"] = {{"groups_drawn", s.sequence_drawn},
                   {"poses_drawn", s.sampling.poses_drawn},
                   {"poses_kept", s.sampling.poses_kept},
                   {"rejected_off_map", s.sampling.rejected_off_map},
                   {"rejected_unmapped", s.sampling.rejected_unmapped},
                   {"rejected_candidates", s.sampling.rejected_candidates},
                   {"cells_invalid", s.sampling.cells_invalid},
                   {"cells_curvature", s.sampling.cells_curvature},
                   {"cells_unreachable", s.sampling.cells_unreachable}};
  j["seconds"] = seconds;
  return j;
}

std::function<int()> SetupLabel(CLI::App& app) {
  auto o = std::make_shared<LabelCommandOptions>();
  app.add_option("MAP", o->map, "elevation map file (foothold map)")->required();
  app.add_option(
         "-o,--output", o->output,
         "label file (JSON Lines, docs/LEARNING.md); an existing one is resumed and appended to")
      ->required();
  app.add_option("--port", o->port, "TCP port of the page, 0 to 65535 (0: any free port)")
      ->check(IntRange(0, 65535));
  app.add_option("--host", o->host, "address to listen on (127.0.0.1: this machine only)");
  AddSeedOption(app, o->seed,
                "seed of the pose/candidate sampler (the groups of `foothold expert "
                "--seed S`)");
  app.add_option("--groups", o->groups,
                 "stop once this many new groups are saved (default: until finish or Ctrl-C)");
  app.add_option("--leg", o->leg,
                 "offer only this leg's groups: " + JoinEnumNames(kLegNames) + " (default all)");
  app.add_option("--name", o->name,
                 "the expert's name; labels get source human:NAME (default $USER)");
  app.add_option("--pool", o->pool,
                 "cells candidates are drawn from: " + JoinEnumNames(kCandidatePoolNames) +
                     ", as for `foothold expert`");
  app.add_option("--heading-range", o->heading_range,
                 "body headings are uniform in [MIN, MAX) [deg]");
  app.add_option("--robot", o->robot, kRobotOptionHelp)->check(NonEmptyValue());
  app.add_option("--features", o->features,
                 "feature vectors the labels carry: extended (default; trains it or paper), "
                 "rules (with the threshold features; trains any set) or paper (the 11 of Eq. 20)");
  app.add_option("--weights-out", o->weights_out,
                 "weights file the page's Train button (POST /api/train) writes, learned from "
                 "the label file with the model the page asks for (linear or boosted); default: "
                 "training off")
      ->check(NonEmptyValue());
  app.add_option("--web-dir", o->web_dir,
                 "folder with page/ and node_modules/three (default: the source tree's web/)");
  app.add_flag("--json", o->json,
               "print the URL on stderr and one JSON summary on stdout when the server stops");
  app.footer(
      "Open the printed URL in a browser. Click the four candidates (or press 1-4) from best to "
      "worst, Backspace undoes, Enter submits. The label file is rewritten atomically after "
      "every group, so stopping at any moment (finish button, --groups reached, Ctrl-C) leaves "
      "a valid file. See docs/LABEL.md.");
  return [o]() {
    const auto start = std::chrono::steady_clock::now();
    const LabelSessionOptions options = ParseOptions(*o);
    RequireDistinctPaths(o->output, "-o", o->map, "MAP");
    if (!o->robot.empty()) RequireDistinctPaths(o->output, "-o", o->robot, "--robot");
    if (!o->weights_out.empty()) {
      RequireDistinctOutputs(o->weights_out, "--weights-out", o->output, "-o");
      RequireDistinctPaths(o->weights_out, "--weights-out", o->map, "MAP");
      if (!o->robot.empty()) {
        RequireDistinctPaths(o->weights_out, "--weights-out", o->robot, "--robot");
      }
    }
    RequireWebAssets(o->web_dir);
    const RobotModel model = RobotFromOption(o->robot);
    ElevationMap map = LoadElevationMap(o->map);
    // Bound first: a port in use is reported before the label file is read or written.
    LabelServerOptions server_options;
    server_options.host = o->host;
    server_options.port = o->port;
    server_options.web_dir = o->web_dir;
    LabelServer server(server_options);
    LabelSession session(model, std::move(map), options);

    const LabelSessionSummary& s = session.summary();
    std::ostream& info = o->json ? std::cerr : std::cout;
    info << "foothold label: " << server.url() << "\n"
         << "  labels " << options.labels_path << ": " << s.existing << " groups there";
    if (s.existing > 0) {
      info << " (" << s.existing_matched << " from this sequence; resuming at group "
           << s.resumed_at << ")";
    }
    info << "; saving as " << session.source();
    if (options.target_groups) info << ", stopping after " << *options.target_groups << " groups";
    info << "\n  press Ctrl-C or the page's Finish button to stop" << std::endl;

    {
      StopSignals signals;
      server.Run(session, [] { return g_stop_signal != 0; });
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o->json) {
      PrintJson(SummaryJson(session, server, seconds));
      return 0;
    }
    std::cout << "stopped (" << LabelStopReasonName(s.stop_reason) << "): saved " << s.saved
              << " new groups, skipped " << s.skipped << "; " << options.labels_path << " holds "
              << s.existing + s.saved << " groups (" << s.existing << " were there)\n";
    std::cout << "candidate cells with an invalid feature, never offered: "
              << s.sampling.cells_invalid << "\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("label", "web page for a human expert to order groups of 4 (Section 5.1)", 45,
                 SetupLabel);

}  // namespace foothold::cli
