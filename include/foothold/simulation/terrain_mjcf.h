#pragma once
/// @file
/// Turns an analytic Terrain into MuJoCo geoms (docs/SIMULATION.md, "Terrain"):
///  - a terrain with boxes (step, training blocks) -> an infinite plane at the floor height plus
///    one box geom per TerrainBox, same footprint, yaw and top height;
///  - a terrain without boxes whose height equals the floor everywhere on the sampling grid
///    (flat) -> the plane alone;
///  - any other terrain (rough) -> a height field sampled from Terrain::HeightAt on a regular
///    grid over the extent plus a margin, ringed by four floor boxes so that the floor continues
///    outside it (a plane would cut through the height field's pits).
/// Every terrain geom is static (world body), in geom group kTerrainGeomGroup, with contype 1
/// and conaffinity 0, so it collides with the robot but not with itself.

#include <cstddef>
#include <string>
#include <vector>

#include "foothold/terrain/terrain.h"

namespace foothold {

/// MuJoCo geom group of every terrain geom; the TOF camera casts rays against this group only.
inline constexpr int kTerrainGeomGroup = 0;

/// How the terrain is converted.
struct TerrainMjcfOptions {
  /// Height field grid spacing [m]. 1 cm, the map resolution of Table 6, so the height field's
  /// linear interpolation error stays far below the map's cell size (docs/SIMULATION.md).
  double hfield_spacing_m{0.01};
  /// The height field covers the extent grown by this margin on every side [m]. Rough-terrain
  /// bumps are centred up to 0.3 m outside the extent with sigma up to 0.35 m (terrain.h); 1.5 m
  /// puts the border 3.4 sigma from the farthest centre, where a bump has faded to 0.3 % of its
  /// peak (TerrainMjcf::hfield_border_step_m reports what is left).
  double hfield_margin_m{1.5};
  /// Thickness of the height field's base below its lowest sample [m] (MuJoCo hfield size[3]).
  double hfield_base_m{0.2};
  /// Sliding friction coefficient of the terrain (MuJoCo combines geom frictions by max) [-].
  /// Rubber on dry wood or concrete is about 0.6-0.9; 0.8 is used.
  double friction{0.8};
};

/// The MuJoCo description of a terrain.
struct TerrainMjcf {
  /// "plane", "boxes" or "hfield".
  std::string kind;
  /// XML for <asset> (the hfield element), possibly empty.
  std::string asset_xml;
  /// XML for <worldbody>: the terrain geoms, named "terrain_*".
  std::string worldbody_xml;
  /// Number of geoms in worldbody_xml.
  int geom_count{0};
  /// Height field only: grid size and the normalised elevations in MuJoCo's layout (row r at
  /// y = y0 + r * spacing, column c at x = x0 + c * spacing, data[r * ncol + c] in [0, 1]); the
  /// World copies them into mjModel::hfield_data after compiling, because MJCF has no attribute
  /// for inline elevation data in MuJoCo 2.2.2.
  int hfield_nrow{0};
  int hfield_ncol{0};
  std::vector<float> hfield_data;
  /// Height field only: its rectangle [x0, x1] x [y0, y1] and the height range of the samples [m].
  double hfield_x0{0}, hfield_x1{0}, hfield_y0{0}, hfield_y1{0};
  double hfield_zmin{0}, hfield_zmax{0};
  /// Height field only: the largest |HeightAt - floor| on the height field's border [m], i.e. the
  /// step where it meets the surrounding floor boxes (reported, not hidden).
  double hfield_border_step_m{0};
};

/// Converts `terrain` as described in the file comment. Throws InputError when an option is not
/// positive/finite or the height field would have more than 25 million samples.
TerrainMjcf MakeTerrainMjcf(const Terrain& terrain, const TerrainMjcfOptions& options = {});

}  // namespace foothold
