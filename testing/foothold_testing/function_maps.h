#pragma once
/// @file
/// Test helpers: hand-made elevation maps of any height function x, y -> z, with known geometry
/// (1 cm cells, exact lattice points), for tests whose answer follows from the geometry.

#include <functional>
#include <string>
#include <utility>

#include "foothold/perception/elevation_map.h"
#include "foothold/terrain/terrain.h"

namespace foothold::test {

// A terrain whose height is any function of (x, y).
class FunctionTerrain : public Terrain {
 public:
  FunctionTerrain(std::function<double(double, double)> height, Eigen::Vector4d extent)
      : height_(std::move(height)), extent_(extent) {}
  double HeightAt(double x, double y) const override { return height_(x, y); }
  std::string name() const override { return "test"; }
  Eigen::Vector4d extent() const override { return extent_; }

 private:
  std::function<double(double, double)> height_;
  Eigen::Vector4d extent_;
};

// The map of `terrain` at 1 cm from 4 exact points per cell (a 0.5 cm lattice, no jitter), with
// its origin at the extent's corner so that cell (i, j) covers [i, i+1) x [j, j+1) cm.
inline ElevationMap MapOf(const Terrain& terrain) {
  SampleOptions sample;
  sample.jitter = false;
  const PointCloud cloud = SampleTerrain(terrain, sample);
  MapOptions options;
  options.origin = Eigen::Vector2d(terrain.extent()[0], terrain.extent()[2]);
  return BuildElevationMap(cloud, options, "test terrain").map;
}

// The 3 m x 2 m test floor.
inline Eigen::Vector4d TestExtent() {
  return {0.0, 3.0, 0.0, 2.0};
}

// A map of `height` over the test floor.
inline ElevationMap MapOfFunction(std::function<double(double, double)> height) {
  return MapOf(FunctionTerrain(std::move(height), TestExtent()));
}

}  // namespace foothold::test
