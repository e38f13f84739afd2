#pragma once
/// @file
/// The four terrain features of Section 4.2 at one radius (docs/FEATURES.md, "Terrain features"),
/// angles in degrees: f1 curvature, f2 slope, f3 concave/convex, f4 uphill/downhill. Definitions:
/// docs/FEATURES.md.

#include <Eigen/Core>
#include <optional>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/pca.h"

namespace foothold {

/// Terrain features of one cell at one radius. A feature is nullopt when it is invalid: all four
/// when the PCA is, f3 also when a height it needs is missing, f4 when no heading was given.
struct TerrainFeatures {
  double radius_m{0.0};                 ///< The PCA radius r [m].
  PcaResult pca;                        ///< The normal and curvature they derive from.
  std::optional<double> curvature;      ///< f1: Eq. 18, dimensionless.
  std::optional<double> slope_deg;      ///< f2: angle between the normal and +z [deg]; 0 on flat.
  std::optional<double> concavity_deg;  ///< f3: mean angle between v_k and n [deg]; 90 on a plane.
  std::optional<double> uphill_deg;     ///< f4: angle from D to n' [deg]; 90 flat, > 90 uphill.
};

/// f2: the angle between the unit normal `n` and the vertical axis [deg], in [0, 90] for n_z >= 0.
double SlopeDeg(const Eigen::Vector3d& n);

/// f4: the normal `n` projected onto the vertical plane spanned by D = (cos h, sin h, 0) and z,
/// n' = (n.D) D + n_z z; the angle from D to n' turning towards +z, atan2(n_z, n.D) [deg], in
/// [0, 180] for n_z >= 0. 90 on flat ground, 90 + a walking up a slope of angle a along D,
/// 90 - a walking down. nullopt when n' vanishes (n horizontal and perpendicular to D).
std::optional<double> UphillDeg(const Eigen::Vector3d& n, double heading_rad);

/// f3 for cell `c` with normal `n` at radius `radius_m` [m]: p_c is the centre of c at its
/// elevation G(c); p_k, k = 0..7, are the points c_centre + r (cos 45k deg, sin 45k deg) (from
/// world +x, counter-clockwise), each replaced by the centre of the cell containing it at that
/// cell's elevation, so that all nine are samples of the same height field (exactly 90 on a plane).
/// f3 = mean_k angle(v_k = p_k - p_c, n) [deg]. nullopt when c or a cell under some p_k is
/// invalid or off the map, or when some p_k falls into c itself (radius below half a cell).
std::optional<double> ConcavityDeg(const ElevationMap& map, CellIndex c, const Eigen::Vector3d& n,
                                   double radius_m);

/// All four features of cell `c` from its PCA result `pca` at `radius_m` [m]; f4 only when
/// `heading_rad` (walking direction D from +x, counter-clockwise [rad]) is given.
/// Precondition: map.geometry().Contains(c) (checked).
TerrainFeatures ComputeTerrainFeatures(const ElevationMap& map, CellIndex c, const PcaResult& pca,
                                       double radius_m, std::optional<double> heading_rad);

}  // namespace foothold
