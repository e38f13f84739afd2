#pragma once
/// @file
/// The per-cell layers of a map that `foothold export` writes (docs/RASTER.md): elevation, point
/// count, the PCA normal and curvature (Eq. 17-18) and the terrain features f2-f4 (Section 4.2) at
/// each radius, and the cost W^T xi of each leg (Eq. 22) for one body pose. All of them come from
/// one table (kLayerTable in map_layers.cc): a new layer is one entry there.

#include <optional>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_layer.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// The body pose, robot and weights that the heading-dependent layers (uphill f4, cost) need.
struct LayerPose {
  RobotModel model;     ///< For the default footholds (Eq. 4-5).
  CostWeights weights;  ///< W of each leg (Eq. 21).
  BodyPose2 pose;       ///< Body centre and walking direction D.
};

/// Everything a layer is computed from. `features` must be computed on `map`'s grid (it may be
/// empty when no layer computed needs it).
struct LayerInputs {
  const ElevationMap& map;
  const FeatureMap& features;
  const std::optional<LayerPose>& pose;
};

/// One layer that can be computed: a table entry, expanded for a radius index or a leg.
struct LayerSpec {
  std::string name;            ///< e.g. "elevation", "normal_z_2cm", "cost_LF".
  std::string unit;            ///< As MapLayer::unit.
  std::string meaning;         ///< As MapLayer::meaning.
  bool needs_pose{false};      ///< Needs LayerInputs::pose (uphill, cost).
  bool needs_features{false};  ///< Needs LayerInputs::features (all but elevation and points).
  int table_row{0};            ///< Entry of the table.
  int index{0};                ///< Radius index (0, 1) or leg index (kAllLegs order); 0 otherwise.
};

/// The name suffix of radius `radius_m` [m] in centimetres, e.g. "2cm" for 0.02, "2.5cm" for
/// 0.025 (shortest decimal of the radius in cm, at most 0.01 mm resolution).
std::string RadiusSuffix(double radius_m);

/// Every layer for features computed at `options`'s radii, in table order: the pose-free ones,
/// then (when `with_pose`) uphill and cost.
std::vector<LayerSpec> AvailableLayers(const FeatureOptions& options, bool with_pose);

/// Computes layer `spec` on every cell of `in.map`. Precondition (checked): `in.pose` is set
/// when spec.needs_pose, and in.features lies on the map's grid.
MapLayer ComputeMapLayer(const LayerInputs& in, const LayerSpec& spec);

}  // namespace foothold
