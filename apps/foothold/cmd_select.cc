// foothold select: chosen footholds with costs around the four default footholds (Section 6.1),
// optionally with the leg check (docs/LEG_CHECK.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/io/point_cloud.h"
#include "foothold/output/selection_output.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/body_fit.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/robot_model.h"
#include "pose_options.h"

namespace foothold::cli {
namespace {

struct SelectArgs {
  std::string map_path, mode{"rect"}, png;
  PoseOptionValues pose;
  std::optional<double> body_z;
  std::string radii;
  SelectionOptions options;
  bool no_reach{false};
  bool check_legs{true};  // the leg check by default; --no-check-legs: Section 6.1 as printed
  CheckedSelectionOptions checked;
  std::string support_spread{"off"};  // LegCheckOptions::support_spread_sigmas
  bool full_figure{false};
  bool fit_body{false};
  bool json{false};
};

nlohmann::json BodyFitToJson(const BodyFit& fit) {
  nlohmann::json j;
  j["body_z"] = fit.body_z_W;
  j["pitch_deg"] = RadToDeg(fit.pose.pitch_rad);
  j["roll_deg"] = RadToDeg(fit.pose.roll_rad);
  j["plane_z"] = fit.plane_z_W;
  j["plane_body_z"] = fit.plane_body_z_W;
  j["slope"] = {fit.slope.x(), fit.slope.y()};
  j["tilt_clamped"] = fit.tilt_clamped;
  j["legs_on_plane"] = fit.legs_on_plane;
  for (Leg leg : kAllLegs) {
    nlohmann::json l;
    l["ground_z"] = fit.ground_z_W[leg] ? nlohmann::json(*fit.ground_z_W[leg]) : nlohmann::json();
    l["region_cells"] = fit.region_cells[leg];
    l["reachable_cells"] = fit.reachable_cells[leg];
    j["legs"][std::string(LegName(leg))] = l;
  }
  j["least_reachable_share"] = fit.least_reachable_share;
  return j;
}

std::function<int()> SetupSelect(CLI::App& app) {
  auto args = std::make_shared<SelectArgs>();
  app.add_option("MAP", args->map_path, "elevation map file (from `foothold map`)")->required();
  AddPoseOptions(app, args->pose, /*required=*/true);
  app.add_option("--mode", args->mode, "candidates: rect (whole rectangle) or line (along D)");
  app.add_option("--ahead", args->options.ahead_m, "rectangle extent ahead of the default [m]")
      ->check(FiniteIn(0.0, kMaxRegionExtentM));
  app.add_option("--behind", args->options.behind_m, "rectangle extent behind the default [m]")
      ->check(FiniteIn(0.0, kMaxRegionExtentM));
  app.add_option("--side", args->options.side_m, "rectangle extent to each side [m]")
      ->check(FiniteIn(0.0, kMaxRegionExtentM));
  app.add_option("--curvature-limit", args->options.curvature_limit,
                 "exclude cells curved more than this, dimensionless (Section 4.1: 0.16)")
      ->check(FiniteIn(0.0, std::numeric_limits<double>::max(), /*open_lo=*/true));
  app.add_option("--average-radius", args->options.average_radius_m,
                 "radius of the cost averaging circle [m]")
      ->check(FiniteIn(0.0, kMaxSelectionRadiusM));
  app.add_option("--max-slope", args->options.max_slope_deg,
                 "exclude cells whose slope exceeds this at either radius [deg] (friction limit)")
      ->check(FiniteIn(0.0, 90.0, /*open_lo=*/true));
  app.add_option("--max-height-spread", args->options.max_height_spread_m,
                 "exclude cells whose measured heights within --spread-radius span more [m]")
      ->check(FiniteIn(0.0, std::numeric_limits<double>::max(), /*open_lo=*/true));
  app.add_option("--spread-radius", args->options.spread_radius_m,
                 "radius of the disk under the foot for --max-height-spread [m] (default: the "
                 "robot's foot radius)")
      ->check(FiniteIn(0.0, kMaxSelectionRadiusM));
  app.add_flag("--allow-filled", args->options.allow_filled,
               "let hole-filled (unmeasured) cells be candidates");
  auto* body_z =
      app.add_option("--body-z", args->body_z,
                     "body centre height [m] (default: the ground under the four default footholds "
                     "plus the robot's body height)")
          ->check(FiniteIn(-kMaxPointCoordinateM, kMaxPointCoordinateM));
  AddRadiiOption(app, args->radii, "of the terrain features");
  app.add_flag("--no-reach-check", args->no_reach, "do not exclude unreachable cells");
  app.add_flag("--check-legs,!--no-check-legs", args->check_legs,
               "--check-legs (the default): choose the best candidate whose thigh and shank "
               "clear the map over the stance (docs/LEG_CHECK.md); --no-check-legs: the best "
               "candidate by cost alone, the paper's selection (Section 6.1), which may be a "
               "foothold the leg cannot keep");
  auto* stance = app.add_option("--stance-travel", args->checked.stance_travel_m,
                                "--check-legs: body travel along the heading over the stance [m] "
                                "(default 0.20, the walk's stride)");
  auto* spread =
      app.add_option("--support-spread", args->support_spread,
                     "--check-legs: on takes each map cell's height under the foot as the mean "
                     "of its points minus and plus two standard deviations of them (a cell of "
                     "mixed pixels shows the drop it hides); default off (docs/LEG_CHECK.md)")
          ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--png", args->png,
                 "write a cost-map figure (like Fig. 11b) to this PNG file (default: none)");
  app.add_flag("--full-map", args->full_figure, "draw the whole map in --png, not just the robot");
  auto* fit_body = app.add_flag(
      "--fit-body", args->fit_body,
      "choose the body's height, pitch and roll from the terrain under the default footholds "
      "within the legs' reach (docs/SELECTION.md, \"The body over the terrain\"); not with "
      "--pitch, --roll or --body-z");
  for (const char* name : {"--pitch", "--roll"}) fit_body->excludes(app.get_option(name));
  fit_body->excludes(body_z);
  app.add_flag("--json", args->json, "print one JSON object");
  return [args, stance, spread] {
    for (const CLI::Option* o : {stance, spread}) {
      if (o->count() > 0 && !args->check_legs) {
        throw CLI::ValidationError(o->get_name() +
                                   " is the leg check's; it cannot be given with --no-check-legs");
      }
    }
    if (!std::isfinite(args->checked.stance_travel_m) || args->checked.stance_travel_m < 0.0) {
      std::ostringstream out;
      out << "--stance-travel must be a distance >= 0 in metres, got "
          << args->checked.stance_travel_m;
      throw CLI::ValidationError(out.str());
    }
    BodyPose2 pose = ParsePose(args->pose);
    if (!args->png.empty()) {
      // The figure must not overwrite an input.
      ParseOptionValue([&] {
        RequireDistinctPaths(args->png, "--png", args->map_path, "MAP");
        if (!args->pose.robot.empty()) {
          RequireDistinctPaths(args->png, "--png", args->pose.robot, "--robot");
        }
        RequireDistinctPaths(args->png, "--png", args->pose.weights, "--weights");
      });
    }
    const RobotModel model = RobotFromOption(args->pose.robot);
    const CostWeights weights = LoadWeightsOrPreset(args->pose.weights);
    args->options.mode = ParseSelectionMode(args->mode, "--mode");
    args->options.check_reachability = !args->no_reach;
    args->options.body_z_W = args->body_z;
    args->options.features = ParseRadii(args->radii);
    const ElevationMap map = LoadElevationMap(args->map_path);
    RequireCenterOnMap(args->pose, pose, map, args->map_path);
    WarnIfRadiiTooSmall(args->options.features, map, args->map_path);
    std::optional<BodyFit> fit;
    if (args->fit_body) {
      fit = FitBodyPose(model, map, pose, args->options);
      pose = fit->pose;
      args->options.body_z_W = fit->body_z_W;
    }
    std::optional<CheckedSelectionResult> checked;
    SelectionResult plain;
    if (args->check_legs) {
      args->checked.check = LegCheckOptionsForFoot(model);  // the support in the foot's radii
      if (args->support_spread == "on") {
        args->checked.check.support_spread_sigmas = kSupportSpreadSigmasOn;
      }
      checked = SelectFootholdsChecked(model, map, weights, pose, args->options, args->checked);
    } else {
      plain = SelectFootholds(model, map, weights, pose, args->options);
    }
    const SelectionResult& result = checked ? checked->selection : plain;
    if (!args->png.empty()) {
      const std::string robot = args->pose.robot.empty()
                                    ? std::string("paper")
                                    : std::filesystem::path(args->pose.robot).filename().string();
      RenderSelectionFigure(map, result,
                            "foothold cost (" + args->pose.weights + " weights" +
                                (checked ? ", leg check" : "") + ")",
                            robot, !args->full_figure, checked ? &checked->checks : nullptr)
          .SavePng(args->png);
    }
    if (args->json) {
      nlohmann::json j = checked ? CheckedSelectionToJson(*checked) : SelectionToJson(result);
      j["weights"] = args->pose.weights;
      j["feature_set"] = std::string(weights.feature_set().name());
      j["mode"] = args->mode;
      j["check_legs"] = args->check_legs;
      if (checked) j["stance_travel"] = args->checked.stance_travel_m;
      if (checked) j["support_spread"] = args->support_spread;
      if (fit) j["body_fit"] = BodyFitToJson(*fit);
      if (!args->png.empty()) j["png"] = args->png;
      PrintJson(j);
    } else {
      if (fit) std::cout << fit->summary << "\n";
      std::cout << (checked ? CheckedSelectionToText(*checked) : SelectionToText(result));
      if (!args->png.empty()) std::cout << "figure: " << args->png << "\n";
    }
    return 0;
  };
}

FOOTHOLD_COMMAND("select", "chosen footholds with costs (Section 6.1)", 40, SetupSelect);

}  // namespace
}  // namespace foothold::cli
