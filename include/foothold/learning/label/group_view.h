#pragma once
/// @file
/// What the label page draws for one group (Figs. 8-9 of the paper), as the JSON object of
/// GET /api/group (docs/LABEL.md): the elevation patch around the robot as a grid, the body
/// centre and heading, the trunk, the default foothold, the four candidates with their feature
/// vectors and the leg's joint points (inverse kinematics, Eq. 1) when the foot stands on each
/// candidate, and the three stance legs at their default footholds. World frame W, metres.

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string_view>

#include "foothold/learning/training_groups.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_shapes.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Colours of candidates 0..3 on the page, as in Figs. 8-9 ("spheres with green, red, yellow
/// and purple colors").
inline constexpr std::array<std::string_view, 4> kCandidateColorNames{"green", "red", "yellow",
                                                                      "purple"};

/// How the patch is cut from the map.
struct GroupViewOptions {
  /// Map shown beyond the box holding the trunk, the default footholds and the candidate
  /// rectangles of all legs [m] (ours: room to see a step the leg could hit).
  double margin_m{0.25};
  /// At most this many grid samples; a larger patch takes every k-th cell (k = stride).
  int max_patch_cells{250000};
  /// Patch heights are rounded to this [m] to keep the JSON small (display only; candidate
  /// positions and features are exact).
  double height_quantum_m{1e-5};
};

/// A rectangular window of the map, every `stride`-th cell.
struct MapPatch {
  CellIndex first;  ///< Cell at the patch's (0, 0).
  int cols{0};      ///< Samples along x.
  int rows{0};      ///< Samples along y.
  int stride{1};    ///< Cells between samples.
};

/// The patch around `group`'s robot: the box over the trunk (2a x 2b), all default footholds
/// and candidate rectangles (options.selection's rectangle), widened by margin_m, clipped to
/// the grid, with the smallest stride that keeps it within max_patch_cells.
MapPatch GroupPatch(const RobotModel& model, const ElevationMap& map, const TrainingGroup& group,
                    const SelectionOptions& selection, const GroupViewOptions& options = {});

/// The leg's joint points as JSON: {"hip":[x,y,z],"rod_end":[...],"knee":[...],"foot":[...]}.
nlohmann::ordered_json LegSegmentsToJson(const LegSegments& segments);

/// The leg model's capsules as JSON: [{a: [x, y, z], b: [x, y, z], radius, link}, ...] [m].
nlohmann::ordered_json LegCapsulesToJson(const std::vector<LegCapsule>& capsules);

/// The JSON object the page draws for `group` (keys and units: docs/LABEL.md, GET /api/group).
/// `group_id` is its index in the session's sequence. Every candidate must have a mapped cell
/// (true for a valid feature vector; checked).
nlohmann::ordered_json GroupViewToJson(const RobotModel& model, const ElevationMap& map,
                                       const TrainingGroup& group, int group_id,
                                       const SelectionOptions& selection,
                                       const GroupViewOptions& options = {});

}  // namespace foothold
