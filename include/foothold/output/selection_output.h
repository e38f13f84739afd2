#pragma once
/// @file
/// Shared CLI output of a foothold selection: JSON, text and the Fig. 11b-like figure.

#include <nlohmann/json.hpp>
#include <string>

#include "foothold/base/leg.h"
#include "foothold/output/canvas.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/foothold_selector.h"

namespace foothold {

/// {"legs":{"LF":{"default":[x,y],"chosen":[x,y]|null,"cost":c|null,...},...},"body_z":z}.
nlohmann::json SelectionToJson(const SelectionResult& result);

/// A human-readable table of the selection.
std::string SelectionToText(const SelectionResult& result);

/// SelectionToJson of result.selection, each leg with
/// "leg_check":{"outcome":s,"rejected":n,"by_reason":{"support":n,"unreachable":n,"thigh":n,
/// "shank":n},"fallback":b,"unchecked":[x,y]|null,"first_reason":s} (and "fallback_clearance"
/// [m] on a fallback), and "reason" the check's when it left nothing.
nlohmann::json CheckedSelectionToJson(const CheckedSelectionResult& result);

/// SelectionToText of result.selection and one line per leg on its leg check.
std::string CheckedSelectionToText(const CheckedSelectionResult& result);

/// The map with the four rectangles' candidates coloured by normalised cost, their excluded
/// cells in dark grey (plain: invalid features, grey stripes: curvature, orange stripes:
/// unreachable; one legend entry each), the default and chosen footholds, the body centre and
/// heading, and a colour bar (Fig. 11b). The title is `title` over a line naming `robot` and
/// the body pose (SelectionPoseLine). Leg labels sit outside their rectangles, clear of the
/// other rectangles and labels, inside the map area. With `zoom`, only the part of the map
/// around the robot is drawn. With `checks` (kAllLegs order), the candidates the leg check
/// rejected are left uncoloured (the elevation shows) and crossed in light grey, and an
/// unchecked choice that the check replaced is an orange ring.
Figure RenderSelectionFigure(const ElevationMap& map, const SelectionResult& result,
                             const std::string& title, const std::string& robot, bool zoom = false,
                             const PerLeg<LegCheckSearch>* checks = nullptr);

/// The map with the body centre, heading and default footholds (Fig. 10), titled `title` over
/// the line naming `robot` and `pose`.
Figure RenderDefaultFootholdFigure(const ElevationMap& map, const BodyPose2& pose,
                                   const PerLeg<Eigen::Vector2d>& defaults,
                                   const std::string& title, const std::string& robot);

/// "robot ROBOT, body centre (X, Y) m, heading H deg" (centimetres and tenths of a degree).
std::string SelectionPoseLine(const std::string& robot, const BodyPose2& pose);

}  // namespace foothold
