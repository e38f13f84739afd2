// The layer table of `foothold export`: the names it offers and that every layer holds, cell for
// cell, what the library's own functions give.
#include "foothold/planning/map_layers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "foothold/perception/terrain_features.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

std::vector<std::string> NamesOf(const std::vector<LayerSpec>& specs) {
  std::vector<std::string> names;
  for (const LayerSpec& s : specs) names.push_back(s.name);
  return names;
}

// Equal as doubles, NaN equal to NaN.
bool Same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

TEST(MapLayers, NamesCarryTheRadiusInCentimetresAndTheLeg) {
  const std::vector<std::string> plain = {
      "elevation",    "source",       "filled",        "points",
      "normal_x_2cm", "normal_x_5cm", "normal_y_2cm",  "normal_y_5cm",
      "normal_z_2cm", "normal_z_5cm", "curvature_2cm", "curvature_5cm",
      "slope_2cm",    "slope_5cm",    "concavity_2cm", "concavity_5cm"};
  EXPECT_EQ(NamesOf(AvailableLayers({}, false)), plain);
  std::vector<std::string> with_pose = plain;
  for (const char* n : {"uphill_2cm", "uphill_5cm", "cost_LF", "cost_RF", "cost_LB", "cost_RB"}) {
    with_pose.push_back(n);
  }
  EXPECT_EQ(NamesOf(AvailableLayers({}, true)), with_pose);
  FeatureOptions other;
  other.radii_m = {0.025, 0.07};
  EXPECT_EQ(AvailableLayers(other, false)[4].name, "normal_x_2.5cm");
  EXPECT_EQ(AvailableLayers(other, false)[5].name, "normal_x_7cm");
  EXPECT_EQ(RadiusSuffix(0.1), "10cm");
}

TEST(MapLayers, EveryLayerIsTheLibraryValueOfEachCell) {
  SampleOptions sample;
  sample.density_per_m2 = 10000.0;
  sample.seed = 4;
  const auto terrain = MakeRoughTerrain(2, 0.04);
  MapOptions map_options;
  map_options.resolution_m = 0.02;
  PointCloud cloud = SampleTerrain(*terrain, sample);
  std::erase_if(cloud.points, [](const Eigen::Vector3d& p) {  // a hole the map fills
    return (p.head<2>() - Eigen::Vector2d(1.0, 1.0)).norm() < 0.03;
  });
  const ElevationMap map = BuildElevationMap(cloud, map_options).map;
  ASSERT_GT(map.filled_cell_count(), 0u);
  const FeatureMap features = ComputeFeatureMapFast(map);
  const GridGeometry& g = map.geometry();
  const Eigen::Vector2d centre = g.CellCenter({g.cols / 2, g.rows / 2});
  const std::optional<LayerPose> pose =
      LayerPose{RobotModel{}, PaperWeights(), BodyPose2{centre, 0.3}};
  const LayerInputs in{map, features, pose};
  std::size_t finite_costs = 0;
  std::array<int, 3> sources{0, 0, 0};  // cells compared per source
  for (const LayerSpec& spec : AvailableLayers({}, true)) {
    SCOPED_TRACE(spec.name);
    const MapLayer layer = ComputeMapLayer(in, spec);
    EXPECT_EQ(layer.name, spec.name);
    if (spec.name == "source") {
      EXPECT_EQ(static_cast<std::size_t>(std::count(layer.values.begin(), layer.values.end(), 2.0)),
                map.filled_cell_count());
    }
    ASSERT_EQ(layer.values.size(), g.cell_count());
    for (int j = 0; j < g.rows; j += 7) {
      for (int i = 0; i < g.cols; i += 5) {
        const CellIndex c{i, j};
        const int k = spec.index;
        const PcaResult& pca = features.at(c, k < 2 ? k : 0);
        const TerrainFeatures f =
            ComputeTerrainFeatures(map, c, pca, features.radius_m(k < 2 ? k : 0), 0.3);
        double expected = 0.0;
        const std::string& n = spec.name;
        if (n == "elevation") {
          expected = map.elevation(c).value_or(NAN);
        } else if (n == "source") {
          expected = map.valid(c) ? 1.0 : (map.filled_elevation(c) ? 2.0 : 0.0);
          sources[static_cast<std::size_t>(expected)] += 1;
        } else if (n == "filled") {
          expected = map.filled_elevation(c).value_or(NAN);
        } else if (n == "points") {
          expected = map.point_count(c);
        } else if (n.rfind("normal_x", 0) == 0) {
          expected = pca.normal.x();
        } else if (n.rfind("normal_y", 0) == 0) {
          expected = pca.normal.y();
        } else if (n.rfind("normal_z", 0) == 0) {
          expected = pca.normal.z();
        } else if (n.rfind("curvature", 0) == 0) {
          expected = pca.curvature;
        } else if (n.rfind("slope", 0) == 0) {
          expected = f.slope_deg.value_or(NAN);
        } else if (n.rfind("concavity", 0) == 0) {
          expected = f.concavity_deg.value_or(NAN);
        } else if (n.rfind("uphill", 0) == 0) {
          expected = f.uphill_deg.value_or(NAN);
        } else {
          const Leg leg = kAllLegs[static_cast<std::size_t>(k)];
          const auto xi = ComputeFeatureVector(map, features, c,
                                               DefaultFoothold(pose->model, pose->pose, leg), 0.3);
          expected = xi ? PaperWeights().Cost(leg, *xi) : NAN;
          finite_costs += xi.has_value();
        }
        EXPECT_TRUE(Same(layer.values[g.Linear(c)], expected))
            << "cell " << i << "," << j << ": " << layer.values[g.Linear(c)] << " vs " << expected;
      }
    }
  }
  EXPECT_GT(finite_costs, 100u);  // the comparison saw real costs, not only NaN
  EXPECT_GT(sources[1], 0);       // and measured cells
}

}  // namespace
}  // namespace foothold
