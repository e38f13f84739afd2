#include "foothold/perception/terrain_features.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "foothold/base/error.h"

namespace foothold {

double SlopeDeg(const Eigen::Vector3d& n) {
  // atan2 of the horizontal and vertical parts: accurate near 0 where acos(n_z) is not.
  return RadToDeg(std::atan2(n.head<2>().norm(), n.z()));
}

std::optional<double> UphillDeg(const Eigen::Vector3d& n, double heading_rad) {
  const double along = n.x() * std::cos(heading_rad) + n.y() * std::sin(heading_rad);  // n . D
  if (along == 0.0 && n.z() == 0.0) return std::nullopt;  // n' = 0: no angle
  // n' = (n.D) D + n_z z; its angle from D towards +z in the plane (D, z).
  return RadToDeg(std::atan2(n.z(), along));
}

std::optional<double> ConcavityDeg(const ElevationMap& map, CellIndex c, const Eigen::Vector3d& n,
                                   double radius_m) {
  const GridGeometry& g = map.geometry();
  const auto z_c = map.ground_elevation(c);  // G, or the filled height (docs/FEATURES.md)
  if (!z_c || !n.allFinite()) return std::nullopt;
  const Eigen::Vector2d center = g.CellCenter(c);
  const Eigen::Vector3d p_c(center.x(), center.y(), *z_c);
  double sum_deg = 0.0;
  // Section 4.2, f3: eight points evenly spaced around p_c.
  for (int k = 0; k < 8; ++k) {
    const double angle = k * std::numbers::pi / 4.0;
    const Eigen::Vector2d p = center + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const auto cell = g.CellAt(p);
    if (!cell || *cell == c) return std::nullopt;
    const auto z = map.ground_elevation(*cell);
    if (!z) return std::nullopt;
    const Eigen::Vector2d q = g.CellCenter(*cell);
    const Eigen::Vector3d v = Eigen::Vector3d(q.x(), q.y(), *z) - p_c;
    sum_deg += RadToDeg(std::atan2(v.cross(n).norm(), v.dot(n)));
  }
  return sum_deg / 8.0;
}

TerrainFeatures ComputeTerrainFeatures(const ElevationMap& map, CellIndex c, const PcaResult& pca,
                                       double radius_m, std::optional<double> heading_rad) {
  FOOTHOLD_CHECK(map.geometry().Contains(c), "cell (" << c.i << "," << c.j << ") off the map");
  TerrainFeatures f;
  f.radius_m = radius_m;
  f.pca = pca;
  if (!pca.valid) return f;
  f.curvature = pca.curvature;
  f.slope_deg = SlopeDeg(pca.normal);
  f.concavity_deg = ConcavityDeg(map, c, pca.normal, radius_m);
  if (heading_rad) f.uphill_deg = UphillDeg(pca.normal, *heading_rad);
  return f;
}

}  // namespace foothold
