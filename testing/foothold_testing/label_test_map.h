#pragma once
// The small analytic map the label tests work on: a floor with one 8 cm block and one 15 cm
// block, 2.2 m x 2.2 m at 1 cm (the robot of Table 1 fits at any heading near the middle).

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "foothold/perception/elevation_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/terrain/terrain.h"

namespace foothold::label_test {

inline const ElevationMap& TestMap() {
  static const ElevationMap map = [] {
    std::vector<TerrainBox> boxes;
    TerrainBox low;
    low.center_W = {0.95, 1.05};
    low.length_m = 0.30;
    low.width_m = 0.60;
    low.height_m = 0.08;
    boxes.push_back(low);
    TerrainBox high;
    high.center_W = {1.35, 1.20};
    high.length_m = 0.25;
    high.width_m = 0.25;
    high.height_m = 0.15;
    high.yaw_rad = 0.3;
    boxes.push_back(high);
    const auto terrain = MakeBoxTerrain(boxes, {0.0, 2.2, 0.0, 2.2}, 0.0, "label test");
    MapOptions options;
    options.origin = Eigen::Vector2d(0.0, 0.0);
    return BuildElevationMap(SampleTerrain(*terrain), options, "label test terrain").map;
  }();
  return map;
}

/// A fresh path in the test's temporary folder (per process: ctest runs tests in parallel).
inline std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "foothold_label_" + std::to_string(::getpid()) + "_" + name;
}

/// The test map saved once per process.
inline const std::string& TestMapPath() {
  static const std::string path = [] {
    const std::string p = TempPath("test.map");
    SaveElevationMap(p, TestMap());
    return p;
  }();
  return path;
}

/// The session's token in the label page's HTML (the foothold-token meta tag), or "".
inline std::string TokenInPage(const std::string& html) {
  const std::string meta = R"(<meta name="foothold-token" content=")";
  const std::size_t at = html.find(meta);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + meta.size();
  return html.substr(begin, html.find('"', begin) - begin);
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace foothold::label_test
