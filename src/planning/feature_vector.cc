#include "foothold/planning/feature_vector.h"

#include <cmath>
#include <limits>

#include "foothold/base/error.h"

namespace foothold {

PositionFeatures ComputePositionFeatures(const Eigen::Vector2d& p_W_candidate,
                                         const Eigen::Vector2d& p_W_default, double heading_rad) {
  // docs/FEATURES.md, "Position features": frame O_d at p_d, x along D, y to its left.
  const Eigen::Vector2d d = p_W_candidate - p_W_default;
  const Eigen::Vector2d x_axis(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d y_axis(-x_axis.y(), x_axis.x());
  return {d.norm(), d.dot(y_axis), d.dot(x_axis)};
}

bool FeatureEvaluation::complete() const {
  for (bool v : valid) {
    if (!v) return false;
  }
  return true;
}

namespace {

FeatureEvaluation Assemble(const ElevationMap& map, CellIndex cell,
                           const std::array<PcaResult, kFeatureRadiusCount>& pca,
                           const std::array<double, kFeatureRadiusCount>& radii_m,
                           const Eigen::Vector2d& p_W_default, double heading_rad) {
  FeatureEvaluation e;
  e.cell = cell;
  e.values.setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto set = [&](int index, const std::optional<double>& v) {
    e.valid[static_cast<std::size_t>(index)] = v.has_value();
    if (v) e.values(index) = *v;
  };
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    const auto& t = e.terrain[static_cast<std::size_t>(k)] =
        ComputeTerrainFeatures(map, cell, pca[static_cast<std::size_t>(k)],
                               radii_m[static_cast<std::size_t>(k)], heading_rad);
    set(4 * k + 0, t.curvature);      // f1
    set(4 * k + 1, t.slope_deg);      // f2
    set(4 * k + 2, t.concavity_deg);  // f3
    set(4 * k + 3, t.uphill_deg);     // f4
  }
  const PositionFeatures p =
      ComputePositionFeatures(map.geometry().CellCenter(cell), p_W_default, heading_rad);
  set(kDistance, p.distance_m);
  set(kLateral, p.lateral_m);
  set(kForward, p.forward_m);
  return e;
}

void CheckCell(const ElevationMap& map, CellIndex cell) {
  FOOTHOLD_CHECK(map.geometry().Contains(cell),
                 "candidate cell (" << cell.i << "," << cell.j << ") off the map");
}

}  // namespace

FeatureEvaluation EvaluateFeatures(const ElevationMap& map, const FeatureMap& features,
                                   CellIndex cell, const Eigen::Vector2d& p_W_default,
                                   double heading_rad) {
  CheckCell(map, cell);
  const GridGeometry& a = map.geometry();
  const GridGeometry& b = features.geometry();
  FOOTHOLD_CHECK(a.cols == b.cols && a.rows == b.rows && a.resolution_m == b.resolution_m &&
                     a.origin == b.origin,
                 "feature map on another grid than the elevation map");
  return Assemble(map, cell, {features.at(cell, 0), features.at(cell, 1)},
                  features.options().radii_m, p_W_default, heading_rad);
}

FeatureEvaluation EvaluateFeaturesOnDemand(const ElevationMap& map, CellIndex cell,
                                           const Eigen::Vector2d& p_W_default, double heading_rad,
                                           const FeatureOptions& options) {
  CheckCell(map, cell);
  options.Validate();
  return Assemble(map, cell,
                  {ComputeCellPcaFast(map, cell, options.radii_m[0]),
                   ComputeCellPcaFast(map, cell, options.radii_m[1])},
                  options.radii_m, p_W_default, heading_rad);
}

std::optional<FeatureVector> ComputeFeatureVector(const ElevationMap& map,
                                                  const FeatureMap& features, CellIndex cell,
                                                  const Eigen::Vector2d& p_W_default,
                                                  double heading_rad) {
  const FeatureEvaluation e = EvaluateFeatures(map, features, cell, p_W_default, heading_rad);
  if (!e.complete()) return std::nullopt;
  return e.values;
}

std::optional<FeatureVector> ComputeFeatureVector(const ElevationMap& map, CellIndex cell,
                                                  const Eigen::Vector2d& p_W_default,
                                                  double heading_rad,
                                                  const FeatureOptions& options) {
  const FeatureEvaluation e =
      EvaluateFeaturesOnDemand(map, cell, p_W_default, heading_rad, options);
  if (!e.complete()) return std::nullopt;
  return e.values;
}

}  // namespace foothold
