#pragma once
/// @file
/// The elevation map a walking robot plans on (Section 6.2: "The TOF camera is the only sensor to
/// construct the map"), and the few height queries the gait needs from it. The map has a fixed
/// grid covering the whole trial area and grows frame by frame (ElevationMap::AddPoint).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string_view>

#include "foothold/base/enum_names.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/planning/leg_check.h"  // MapHeightStats, HeightsInDisc, HeightsAlongSegment

namespace foothold {

/// Where the planning map comes from.
enum class MapSource {
  kCamera,  ///< The robot's own TOF camera, one frame before each foothold choice (default).
  kPrior,   ///< One multi-frame TOF scan of the whole scene taken before the walk.
  kExact,   ///< The exact terrain sampled on a lattice (4 points per 1 cm cell); for debugging.
};

/// The names of the MapSource values, one per value, in the order messages list them.
inline constexpr EnumNameTable<MapSource, 3> kMapSourceNames{
    {{MapSource::kCamera, "camera"}, {MapSource::kPrior, "prior"}, {MapSource::kExact, "exact"}}};

/// "camera", "prior" or "exact".
std::string_view MapSourceName(MapSource source);
/// Parses "camera", "prior" or "exact"; InputError naming `what` otherwise.
MapSource ParseMapSource(std::string_view text, std::string_view what);

/// Elevation for a foot placed at `p_W`: the cell's own elevation when it is mapped; otherwise
/// the mean of the mapped cells within `fallback_radius_m`; nullopt when none is mapped.
std::optional<double> FootholdElevation(const ElevationMap& map, const Eigen::Vector2d& p_W,
                                        double fallback_radius_m);

}  // namespace foothold
