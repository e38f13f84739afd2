#pragma once
/// @file
/// Analytic terrain scenes with an exact height function (towr's HeightMap idea: one pure
/// virtual, everything else derived). Used by tests, the demo and the simulator.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "foothold/core/point_cloud.h"

namespace foothold {

/// An axis-aligned-in-its-own-frame box resting on the floor: a wooden block or step.
struct TerrainBox {
  Eigen::Vector2d center_W{0.0, 0.0};  ///< Centre of the footprint, world frame [m].
  double length_m{0.3};                ///< Side along the box's own x axis [m].
  double width_m{1.0};                 ///< Side along the box's own y axis [m].
  double height_m{0.1};                ///< Top above the floor [m].
  double yaw_rad{0.0};                 ///< Rotation of the box's x axis from world +x [rad].
  /// True when world point (x, y) lies on the footprint (closed boundary).
  bool Covers(const Eigen::Vector2d& p_W) const;
};

/// A terrain: height z = HeightAt(x, y) of the ground surface [m], exact.
class Terrain {
 public:
  virtual ~Terrain() = default;
  /// Height of the ground at world (x, y) [m]. Defined everywhere (the floor extends forever).
  virtual double HeightAt(double x, double y) const = 0;
  /// A short machine name: "flat", "step", "steps", "rough".
  virtual std::string name() const = 0;
  /// The rectangle [xmin, xmax] x [ymin, ymax] the scene is meant to be sampled over [m].
  virtual Eigen::Vector4d extent() const = 0;
  /// Boxes that make up the scene above the floor (empty for flat and rough); the simulator
  /// turns them into MuJoCo boxes.
  virtual std::vector<TerrainBox> boxes() const { return {}; }
  /// Floor height under the boxes [m].
  virtual double floor_height() const { return 0.0; }
};

/// A level floor at height `z_m` over `extent`.
std::unique_ptr<Terrain> MakeFlatTerrain(double z_m = 0.0,
                                         const Eigen::Vector4d& extent = {0.0, 3.0, 0.0, 3.0});

/// The wooden step of Section 6.2: 30 cm deep along its x axis, 10 cm high, `width_m` wide (long
/// enough to span the robot's path), centred at `center_W` and rotated by `yaw_rad`.
struct StepSpec {
  Eigen::Vector2d center_W{2.0, 1.5};
  double yaw_rad{0.0};
  double depth_m{0.30};   // Section 6.2: "the width of the step is 30 cm"
  double height_m{0.10};  // Section 6.2: "the height is 10 cm"
  double width_m{2.0};
  Eigen::Vector4d extent{0.0, 4.0, 0.0, 3.0};
};
std::unique_ptr<Terrain> MakeStepTerrain(const StepSpec& spec = {});

/// The training terrain like Fig. 7: several wooden blocks 5 to 20 cm high on a 3 m x 3 m floor,
/// placed from `seed` (the same seed gives the same scene).
std::unique_ptr<Terrain> MakeTrainingTerrain(std::uint64_t seed = 7);

/// Rough ground: a sum of smooth Gaussian bumps, seeded, amplitude up to `amplitude_m`.
std::unique_ptr<Terrain> MakeRoughTerrain(std::uint64_t seed = 1, double amplitude_m = 0.05,
                                          const Eigen::Vector4d& extent = {0.0, 3.0, 0.0, 3.0});

/// Makes a scene by name ("flat", "step", "steps", "rough"); InputError for an unknown name.
std::unique_ptr<Terrain> MakeTerrainByName(const std::string& name, std::uint64_t seed = 7);

/// Options for sampling a point cloud from a terrain.
struct SampleOptions {
  double density_per_m2{40000.0};  ///< Expected points per square metre (4 per 1 cm cell).
  double noise_sigma_m{0.0};       ///< Std. dev. of Gaussian noise added to z [m].
  std::uint64_t seed{1};
  bool jitter{true};               ///< Uniform random x, y (true) or a regular lattice (false).
};
/// Samples points z = HeightAt(x, y) (+ noise) over the terrain's extent.
PointCloud SampleTerrain(const Terrain& terrain, const SampleOptions& options = {});

}  // namespace foothold
