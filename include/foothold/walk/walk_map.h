#pragma once
/// @file
/// The elevation map a walking robot plans on (Section 6.2: "The TOF camera is the only sensor to
/// construct the map"), and the few height queries the gait needs from it. The map has a fixed
/// grid covering the whole trial area and grows frame by frame (ElevationMap::AddPoint).

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string_view>

#include "foothold/map/elevation_map.h"

namespace foothold {

/// Where the planning map comes from.
enum class MapSource {
  kCamera,  ///< The robot's own TOF camera, one frame before each foothold choice (default).
  kPrior,   ///< One multi-frame TOF scan of the whole scene taken before the walk.
  kExact,   ///< The exact terrain sampled on a lattice (4 points per 1 cm cell); for debugging.
};

/// "camera", "prior" or "exact".
std::string_view MapSourceName(MapSource source);
/// Parses "camera", "prior" or "exact"; InputError naming `what` otherwise.
MapSource ParseMapSource(std::string_view text, std::string_view what);

/// Heights of the valid cells whose centres lie within a horizontal distance of a point or a
/// segment.
struct MapHeightStats {
  int cells{0};        ///< Cells of the neighbourhood on the grid.
  int valid{0};        ///< Of those, mapped (Eq. 11).
  double min_z{0.0};   ///< Lowest mapped elevation [m] (0 when valid == 0).
  double max_z{0.0};   ///< Highest mapped elevation [m] (0 when valid == 0).
  double mean_z{0.0};  ///< Mean mapped elevation [m] (0 when valid == 0).
  /// Fraction of the neighbourhood that is mapped (0 when it has no cell).
  double valid_fraction() const { return cells > 0 ? static_cast<double>(valid) / cells : 0.0; }
};

/// Stats of the cells whose centres lie within `radius_m` of `p_W` (at least the cell under it).
MapHeightStats HeightsInDisc(const ElevationMap& map, const Eigen::Vector2d& p_W, double radius_m);

/// Stats of the cells whose centres lie within `radius_m` of the segment a_W-b_W.
MapHeightStats HeightsAlongSegment(const ElevationMap& map, const Eigen::Vector2d& a_W,
                                   const Eigen::Vector2d& b_W, double radius_m);

/// Elevation for a foot placed at `p_W`: the cell's own elevation when it is mapped; otherwise
/// the mean of the mapped cells within `fallback_radius_m`; nullopt when none is mapped.
std::optional<double> FootholdElevation(const ElevationMap& map, const Eigen::Vector2d& p_W,
                                        double fallback_radius_m);

}  // namespace foothold
