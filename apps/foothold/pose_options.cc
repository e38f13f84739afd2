#include "pose_options.h"

#include <iostream>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/parse.h"
#include "foothold/planning/foothold_selector.h"

namespace foothold::cli {

void AddPoseOptions(CLI::App& app, PoseOptionValues& values, bool required) {
  values.center_option = app.add_option("--center", values.center, "body centre X,Y [m]");
  values.heading_option = app.add_option("--heading", values.heading_deg,
                                         "walking direction from +x, counter-clockwise [deg]")
                              ->check(FiniteHeading());
  if (required) {
    values.center_option->required();
    values.heading_option->required();
  } else {
    values.center_option->description("body centre X,Y [m] (default: none, no pose)");
  }
  app.add_option("--pitch", values.pitch_deg,
                 "trunk pitch [deg], positive nose down (so negative climbing along the heading); "
                 "the paper keeps the trunk level")
      ->check(FiniteIn(-kMaxTrunkTiltDeg, kMaxTrunkTiltDeg));
  app.add_option("--roll", values.roll_deg, "trunk roll [deg], positive right side down")
      ->check(FiniteIn(-kMaxTrunkTiltDeg, kMaxTrunkTiltDeg));
  values.weights_option =
      app.add_option("--weights", values.weights,
                     "cost weights: a weights JSON file, 'paper' (Table 4) or 'default' (shipped)");
  values.robot_option =
      app.add_option("--robot", values.robot, kRobotOptionHelp)->check(NonEmptyValue());
}

BodyPose2 ParsePose(const PoseOptionValues& values) {
  const auto c = ParseOptionValue([&] { return ParseNumberList(values.center, 2, "--center"); });
  return BodyPose2{{c[0], c[1]},
                   DegToRad(values.heading_deg),
                   DegToRad(values.pitch_deg),
                   DegToRad(values.roll_deg)};
}

void RequireCenterOnMap(const PoseOptionValues& values, const BodyPose2& pose,
                        const ElevationMap& map, const std::string& map_path) {
  if (!map.geometry().CellAt(pose.p_W_center)) {
    throw InputError("--center (" + values.center + ") lies outside the map '" + map_path + "'");
  }
}

void RequirePoseComplete(const PoseOptionValues& values, const std::string& why) {
  const bool center = values.center_option->count() > 0;
  const bool heading = values.heading_option->count() > 0;
  if (center != heading) {
    throw UsageError(std::string(center ? "--center needs --heading" : "--heading needs --center") +
                     " (" + why + ")");
  }
  for (const CLI::Option* o : {values.weights_option, values.robot_option}) {
    if (!center && o->count() > 0) {
      throw UsageError(o->get_name() + " needs --center and --heading (" + why + ")");
    }
  }
}

void AddRadiiOption(CLI::App& app, std::string& text, const std::string& what) {
  app.add_option("--radii", text,
                 "the two PCA radii R1,R2 [m] " + what +
                     " (default 0.02,0.05, Section 4.2; at least one cell wide on coarse maps)");
}

FeatureOptions ParseRadii(const std::string& text) {
  FeatureOptions options;
  if (text.empty()) return options;
  const auto v =
      ParseOptionValue([&] { return ParseNumberList(text, kFeatureRadiusCount, "--radii"); });
  options.radii_m = {v[0], v[1]};
  options.Validate("--radii");  // a bad value is a UsageError (exit status 2)
  return options;
}

void WarnIfRadiiTooSmall(const FeatureOptions& options, const ElevationMap& map,
                         const std::string& map_path) {
  const std::string warning = CoarseMapRadiiWarning(options, map.geometry().resolution_m);
  if (!warning.empty())
    std::cerr << "foothold: warning: map '" << map_path << "': " << warning << "\n";
}

}  // namespace foothold::cli
