#pragma once
/// @file
/// The body-pose options that `select` and `export` share: --center, --heading, --pitch, --roll,
/// --weights and --robot, their parsing and checks.

#include <CLI/CLI.hpp>
#include <string>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"

namespace foothold::cli {

/// Values of the pose options.
struct PoseOptionValues {
  std::string center;              ///< X,Y [m].
  double heading_deg{0.0};         ///< Walking direction from +x, counter-clockwise [deg].
  double pitch_deg{0.0};           ///< Trunk pitch [deg], positive nose down (BodyPose2).
  double roll_deg{0.0};            ///< Trunk roll [deg], positive right side down.
  std::string weights{"default"};  ///< A weights file, "paper" or "default".
  std::string robot;               ///< Robot model file; empty = the paper's.
  CLI::Option* center_option{nullptr};
  CLI::Option* heading_option{nullptr};
  CLI::Option* weights_option{nullptr};
  CLI::Option* robot_option{nullptr};

  /// True when --center or --heading was given.
  bool given() const { return center_option->count() > 0 || heading_option->count() > 0; }
};

/// Adds --center, --heading, --pitch, --roll, --weights and --robot to `app`, bound to `values`;
/// `required` makes --center and --heading required.
void AddPoseOptions(CLI::App& app, PoseOptionValues& values, bool required);

/// The pose of --center, --heading, --pitch and --roll; UsageError naming --center for a bad
/// value.
BodyPose2 ParsePose(const PoseOptionValues& values);

/// Throws InputError (exit 1) when --center lies outside `map` (the file `map_path`).
void RequireCenterOnMap(const PoseOptionValues& values, const BodyPose2& pose,
                        const ElevationMap& map, const std::string& map_path);

/// Throws UsageError unless --center and --heading are both given or both absent, and --weights
/// and --robot come only with them; `why` (what the pose is for) ends the message.
void RequirePoseComplete(const PoseOptionValues& values, const std::string& why);

/// Adds --radii R1,R2 (the two PCA radii, Section 4.2) to `app`, bound to `text`; `what` says what
/// they are for.
void AddRadiiOption(CLI::App& app, std::string& text, const std::string& what);

/// The FeatureOptions of a --radii value (the defaults when empty); UsageError naming --radii for
/// a bad value.
FeatureOptions ParseRadii(const std::string& text);

/// Prints one warning on stderr when a radius of `options` is too small for the cells of `map`
/// (the file `map_path`): CoarseMapRadiiWarning, which names --radii and radii suited to the map.
void WarnIfRadiiTooSmall(const FeatureOptions& options, const ElevationMap& map,
                         const std::string& map_path);

}  // namespace foothold::cli
