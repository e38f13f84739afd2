#include <foothold/planning.h>

#include <iostream>
using namespace foothold;
int main() {  // 2 m x 2 m at 1 cm: flat, with a 10 cm step at x = 1.2 m; the robot at (1, 1).
  ElevationMap map({{0.0, 0.0}, 0.01, 200, 200}, 0.0);
  for (int i = 0; i < 400; ++i)
    for (int j = 0; j < 400; ++j) map.AddPoint({i * 0.005, j * 0.005, i < 240 ? 0.0 : 0.1});
  const auto result = SelectFootholds(RobotModel::Paper(), map, PaperWeights(), {{1.0, 1.0}, 0.0});
  for (const LegSelection& leg : result.legs)
    if (auto p = leg.p_W_chosen()) std::cout << LegName(leg.leg) << ' ' << p->transpose() << '\n';
}
