// Where the installed package's shipped data is found, and a selection with Go1 from its URDF and
// the default weights on a flat map, which it also writes to flat.map for the installed program.
#include <foothold/perception/map_io.h>
#include <foothold/planning.h>
#include <foothold/robot/urdf_robot.h>

#include <iostream>
using namespace foothold;
int main() {
  std::cout << "robots " << ShippedRobotsDir() << "\nweights " << DefaultWeightsPath() << '\n';
  ElevationMap map({{0.0, 0.0}, 0.01, 200, 200}, 0.0);  // 2 m x 2 m at 1 cm, flat
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) map.AddPoint({0.005 + 0.01 * i, 0.005 + 0.01 * j, 0.0});
  SaveElevationMap("flat.map", map);
  const auto result = SelectFootholds(LoadRobotModel("go1"), map, LoadWeightsOrPreset("default"),
                                      {{1.0, 1.0}, 0.0});
  for (const LegSelection& leg : result.legs)
    if (auto p = leg.p_W_chosen()) std::cout << LegName(leg.leg) << ' ' << p->transpose() << '\n';
}
