#pragma once
/// @file
/// Filling small holes of an elevation map (docs/MAP_FORMAT.md, "Filled layer"): the measured
/// layer stays as it is; the inpainted heights go into the map's filled layer, so a filled cell is
/// never taken for a measured one.

#include <cstddef>
#include <optional>

#include "foothold/perception/elevation_map.h"

namespace foothold {

/// Largest half-width of a filled hole [cells]: 0.1 m on a 0.05 mm map. A map finer than its
/// hole width needs (the default 0.1 m on 1e-12 m cells is 5e10 cells) is refused, not filled.
inline constexpr double kMaxHoleFillReachCells = 1000.0;

/// What FillHoles did.
struct HoleFillStats {
  std::size_t filled{0};        ///< Unmeasured cells inside holes at most the width: filled.
  std::size_t unknown_left{0};  ///< Unmeasured cells left unknown (in wider areas).
};

/// Fills every hole of `map` at most `max_width_m` wide [m] and stores the heights as its filled
/// layer (replacing any earlier one); `max_width_m` = 0 removes the layer.
///
/// Which cells: the unmeasured cells covered by the morphological closing of the measured cells
/// with a disk of diameter `max_width_m` (dilate by the radius, then erode by it, Euclidean
/// distances between cell centres; the grid's outside does not erode). So a hole, gap or shadow
/// strip is filled when its unmeasured cells span at most `max_width_m` across it (k cells of
/// side res span k res), whatever its length; an unknown area wider than that, such as the world
/// beyond the sensor's view, stays unknown, except for its concave corners.
///
/// Heights: inpainted from the outside in, in order of distance to the nearest measured cell;
/// each cell takes the mean of its already known 8-neighbours (measured or filled before it),
/// weighted 1 for an edge neighbour and 1/sqrt(2) for a corner one. A flat hole fills flat and
/// a hole on a plane fills with heights within the plane's range around it.
///
/// Time is linear in the cells: two exact Euclidean distance transforms truncated at the radius
/// (about 2R + 1 operations per cell for a radius of R cells); nothing when no cell is unmeasured.
/// `measured_cells`, when given, must equal map.valid_cell_count() (checked whenever the grid is
/// read); it saves a pass over the grid without a width or when no cell or every cell is
/// measured (BuildElevationMap counts them as it maps).
/// @throws InputError when `max_width_m` is not a finite number >= 0, or when half of it spans
///   more than kMaxHoleFillReachCells cells of the map (the message names the width and the
///   resolution).
HoleFillStats FillHoles(ElevationMap& map, double max_width_m,
                        std::optional<std::size_t> measured_cells = std::nullopt);

}  // namespace foothold
