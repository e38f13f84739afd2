#include "foothold/planning/map_layers.h"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "foothold/base/error.h"
#include "foothold/perception/terrain_features.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/planning/leg_features.h"
#include "foothold/robot/default_footholds.h"

namespace foothold {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Which copies of a table entry exist: one, one per PCA radius, one per leg.
enum class LayerFamily { kSingle, kPerRadius, kPerLeg };

/// One row of the layer table: the value of cell `c` for radius or leg index `k`.
struct LayerRow {
  const char* name;
  const char* unit;
  LayerFamily family;
  bool needs_pose;
  bool needs_features;
  const char* meaning;
  double (*value)(const LayerInputs& in, CellIndex c, int k);
};

const PcaResult& Pca(const LayerInputs& in, CellIndex c, int k) {
  return in.features.at(c, k);
}

/// f2 or f3 (or f4 with a pose) at radius index k; NaN when invalid.
double Feature(const LayerInputs& in, CellIndex c, int k,
               std::optional<double> TerrainFeatures::*feature) {
  const std::optional<double> heading =
      in.pose ? std::optional<double>(in.pose->pose.heading_rad) : std::nullopt;
  const TerrainFeatures f =
      ComputeTerrainFeatures(in.map, c, Pca(in, c, k), in.features.radius_m(k), heading);
  return (f.*feature).value_or(kNaN);
}

/// C_foot = W_leg^T xi (Eq. 22) with xi of Eq. 20 for the leg's default foothold (Eq. 4-5);
/// NaN when a feature of xi is invalid.
double LegCost(const LayerInputs& in, CellIndex c, int k) {
  const Leg leg = kAllLegs[static_cast<std::size_t>(k)];
  const Eigen::Vector2d p_d = DefaultFoothold(in.pose->model, in.pose->pose, leg);
  const FeatureEvaluation e =
      EvaluateFeatures(in.map, in.features, c, p_d, in.pose->pose.heading_rad);
  return e.complete() ? in.pose->weights.Cost(leg, e.values) : kNaN;
}

// The layer table: a new layer is one row. Heading-dependent rows come last.
const std::array<LayerRow, 12> kLayerTable{{
    {"elevation", "m", LayerFamily::kSingle, false, false,
     "G(i, j) of Eq. 10, the mean height of the cell's points; NaN where not measured",
     [](const LayerInputs& in, CellIndex c, int) { return in.map.elevation(c).value_or(kNaN); }},
    {"source", "class", LayerFamily::kSingle, false, false,
     "where the cell's height comes from: 0 unknown, 1 measured, 2 hole-filled "
     "(docs/MAP_FORMAT.md)",
     [](const LayerInputs& in, CellIndex c, int) {
       return static_cast<double>(static_cast<int>(in.map.source(c)));
     }},
    {"filled", "m", LayerFamily::kSingle, false, false,
     "the inpainted height of a hole-filled cell; NaN where measured or unknown",
     [](const LayerInputs& in, CellIndex c, int) {
       return in.map.filled_elevation(c).value_or(kNaN);
     }},
    {"points", "count", LayerFamily::kSingle, false, false, "points in the cell (Eq. 8)",
     [](const LayerInputs& in, CellIndex c, int) {
       return static_cast<double>(in.map.point_count(c));
     }},
    {"normal_x", "1", LayerFamily::kPerRadius, false, true,
     "x of the PCA unit normal (Eq. 17, n_z >= 0); NaN where the PCA is invalid",
     [](const LayerInputs& in, CellIndex c, int k) { return Pca(in, c, k).normal.x(); }},
    {"normal_y", "1", LayerFamily::kPerRadius, false, true, "y of the PCA unit normal (Eq. 17)",
     [](const LayerInputs& in, CellIndex c, int k) { return Pca(in, c, k).normal.y(); }},
    {"normal_z", "1", LayerFamily::kPerRadius, false, true, "z of the PCA unit normal (Eq. 17)",
     [](const LayerInputs& in, CellIndex c, int k) { return Pca(in, c, k).normal.z(); }},
    {"curvature", "1", LayerFamily::kPerRadius, false, true, "f1, the curvature of Eq. 18",
     [](const LayerInputs& in, CellIndex c, int k) { return Pca(in, c, k).curvature; }},
    {"slope", "deg", LayerFamily::kPerRadius, false, true,
     "f2, the angle between the normal and +z (Section 4.2)",
     [](const LayerInputs& in, CellIndex c, int k) {
       return Feature(in, c, k, &TerrainFeatures::slope_deg);
     }},
    {"concavity", "deg", LayerFamily::kPerRadius, false, true,
     "f3, the mean angle between the normal and the 8 vectors to the neighbours (Section 4.2); "
     "NaN where a neighbour is missing",
     [](const LayerInputs& in, CellIndex c, int k) {
       return Feature(in, c, k, &TerrainFeatures::concavity_deg);
     }},
    {"uphill", "deg", LayerFamily::kPerRadius, true, true,
     "f4, the angle from the walking direction D to the normal projected onto D and z "
     "(Section 4.2)",
     [](const LayerInputs& in, CellIndex c, int k) {
       return Feature(in, c, k, &TerrainFeatures::uphill_deg);
     }},
    {"cost", "cost", LayerFamily::kPerLeg, true, true,
     "W^T xi of Eq. 22 for the leg, position features relative to its default foothold "
     "(Eq. 4-5); NaN where xi is invalid",
     &LegCost},
}};

}  // namespace

std::string RadiusSuffix(double radius_m) {
  // Rounded to 1e-3 cm (0.01 mm) so that 0.07 m reads "7cm", not "7.000000000000001cm".
  const double cm = std::round(radius_m * 100.0 * 1000.0) / 1000.0;
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), cm);
  FOOTHOLD_CHECK(ec == std::errc(), "radius " << radius_m);
  return std::string(buffer, end) + "cm";
}

std::vector<LayerSpec> AvailableLayers(const FeatureOptions& options, bool with_pose) {
  std::vector<LayerSpec> specs;
  for (std::size_t row = 0; row < kLayerTable.size(); ++row) {
    const LayerRow& r = kLayerTable[row];
    if (r.needs_pose && !with_pose) continue;
    const auto add = [&](const std::string& name, int k) {
      specs.push_back(
          {name, r.unit, r.meaning, r.needs_pose, r.needs_features, static_cast<int>(row), k});
    };
    switch (r.family) {
      case LayerFamily::kSingle: add(r.name, 0); break;
      case LayerFamily::kPerRadius:
        for (int k = 0; k < kFeatureRadiusCount; ++k) {
          add(std::string(r.name) + "_" + RadiusSuffix(options.radii_m[k]), k);
        }
        break;
      case LayerFamily::kPerLeg:
        for (int k = 0; k < 4; ++k) {
          add(std::string(r.name) + "_" + std::string(LegName(kAllLegs[k])), k);
        }
        break;
    }
  }
  return specs;
}

namespace {

// The cost layer of leg index `k` when its weights read the leg and stance features (the
// extended set): those are computed for every cell with a complete xi at once, at the body height
// and with the options SelectFootholds uses by default, so each cell costs what the selection
// gives it.
std::vector<double> LegCostWithLegFeatures(const LayerInputs& in, int k) {
  const GridGeometry& g = in.map.geometry();
  const LayerPose& pose = *in.pose;
  const Leg leg = kAllLegs[static_cast<std::size_t>(k)];
  const Eigen::Vector2d p_d = DefaultFoothold(pose.model, pose.pose, leg);
  std::vector<double> cost(g.cell_count(), kNaN);
  std::vector<FeatureVector> xi;
  std::vector<RegionLegCandidate> candidates;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const FeatureEvaluation e =
          EvaluateFeatures(in.map, in.features, {i, j}, p_d, pose.pose.heading_rad);
      const std::optional<double> z = in.map.ground_elevation({i, j});
      if (!e.complete() || !z) continue;
      const Eigen::Vector2d c = g.CellCenter({i, j});
      xi.push_back(e.values);
      candidates.push_back({{i, j}, Eigen::Vector3d(c.x(), c.y(), *z)});
    }
  }
  PerLeg<Eigen::Vector2d> feet;
  for (const Leg l : kAllLegs) feet[l] = DefaultFoothold(pose.model, pose.pose, l);
  const double body_z_W = BodyHeightOverMap(pose.model, in.map, pose.pose);
  const std::vector<LegFeatures> legs =
      ComputeRegionLegFeatures(pose.model, in.map, leg, pose.pose, body_z_W, feet, candidates,
                               SelectionOptions{}.leg_features);
  for (std::size_t q = 0; q < candidates.size(); ++q) {
    cost[g.Linear(candidates[q].cell)] = pose.weights.Cost(leg, CandidateValues{&xi[q], &legs[q]});
  }
  return cost;
}

}  // namespace

MapLayer ComputeMapLayer(const LayerInputs& in, const LayerSpec& spec) {
  const GridGeometry& g = in.map.geometry();
  FOOTHOLD_CHECK(spec.table_row >= 0 && spec.table_row < static_cast<int>(kLayerTable.size()),
                 "layer row " << spec.table_row);
  FOOTHOLD_CHECK(!spec.needs_pose || in.pose.has_value(), "layer " << spec.name << " needs a pose");
  FOOTHOLD_CHECK(!spec.needs_features || (in.features.geometry().cols == g.cols &&
                                          in.features.geometry().rows == g.rows),
                 "layer " << spec.name << " needs features on the map's grid");
  const LayerRow& row = kLayerTable[static_cast<std::size_t>(spec.table_row)];
  MapLayer layer{spec.name, spec.unit, spec.meaning, g, {}};
  if (row.value == &LegCost && in.pose->weights.feature_set().needs_leg_features()) {
    layer.values = LegCostWithLegFeatures(in, spec.index);
    return layer;
  }
  layer.values.resize(g.cell_count());
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      layer.values[g.Linear({i, j})] = row.value(in, {i, j}, spec.index);
    }
  }
  return layer;
}

}  // namespace foothold
