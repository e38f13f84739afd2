// Writes the small analytic map the label page test works on: the Fig. 7 training terrain
// (wooden blocks on a floor, seed 7) over 2.4 m x 2.4 m, sampled at 4 points per 1 cm cell.
// Usage: label_make_test_map OUT.map
#include <exception>
#include <iostream>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/terrain/terrain.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: label_make_test_map OUT.map\n";
    return 2;
  }
  try {
    foothold::TrainingTerrainSpec spec;
    spec.extent = {0.0, 2.4, 0.0, 2.4};
    spec.group_count = 4;
    const auto terrain = foothold::MakeTrainingTerrain(spec);
    foothold::MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    const foothold::ElevationMap map =
        foothold::BuildElevationMap(foothold::SampleTerrain(*terrain), options, "test terrain").map;
    foothold::SaveElevationMap(argv[1], map);
  } catch (const std::exception& e) {
    std::cerr << "label_make_test_map: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
