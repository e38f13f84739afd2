#pragma once
/// @file
/// Shared CLI output of a foothold selection: JSON, text and the Fig. 11b-like figure.

#include <nlohmann/json.hpp>
#include <string>

#include "foothold/map/elevation_map.h"
#include "foothold/report/image.h"
#include "foothold/select/foothold_selector.h"

namespace foothold::cli {

/// {"legs":{"LF":{"default":[x,y],"chosen":[x,y]|null,"cost":c|null,...},...},"body_z":z}.
nlohmann::json SelectionToJson(const SelectionResult& result);

/// A human-readable table of the selection.
std::string SelectionToText(const SelectionResult& result);

/// The map with the four rectangles coloured by normalised cost, the default and chosen
/// footholds, the body centre and heading, and a colour bar (Fig. 11b). With `zoom`, only the
/// part of the map around the robot is drawn.
Image RenderSelectionFigure(const ElevationMap& map, const SelectionResult& result,
                            const std::string& title, bool zoom = false);

/// The map with the body centre, heading and default footholds (Fig. 10).
Image RenderDefaultFootholdFigure(const ElevationMap& map, const BodyPose2& pose,
                                  const std::array<Eigen::Vector2d, 4>& defaults,
                                  const std::string& title);

}  // namespace foothold::cli
