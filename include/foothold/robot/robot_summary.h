#pragma once
/// @file
/// What foothold read of a robot (`foothold robot ROBOT`, docs/ROBOT.md "What was read"): its
/// legs and their names, joints with axes and limits, collision shapes, the trunk, masses, the
/// stance and default footholds, links skipped and why, and the warnings.

#include <nlohmann/json.hpp>
#include <string>

#include "foothold/robot/robot_model.h"

namespace foothold {

/// The summary of `model` as one JSON object (docs/JSON.md, "foothold robot"): `source`, `name`,
/// `kinematics` ("eq1" or "urdf"), `body_height_m`, `foot_radius_m`, `trunk`, and per leg its
/// joints (name, limits; for a URDF axis and point in B), hip, nominal joints, default foothold
/// and collision shapes; for a URDF also the files, the root link, the masses, `stance_proposed`
/// with its notes, `skipped_links` and `warnings`.
nlohmann::ordered_json RobotSummaryJson(const RobotModel& model);

/// The same summary as text, one fact per line.
std::string RobotSummaryText(const RobotModel& model);

}  // namespace foothold
