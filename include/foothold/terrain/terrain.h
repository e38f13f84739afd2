#pragma once
/// @file
/// Analytic terrain scenes with an exact height function (towr's HeightMap idea: one pure
/// virtual, everything else derived). Used by tests, the demo and the simulator.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/io/point_cloud.h"

namespace foothold {

/// How far outside a box's footprint a point may lie and still count as on it [m]. The footprint
/// is closed (its boundary belongs to the box); this nanometre absorbs the rounding of the yaw
/// rotation, so a point exactly on an edge of a rotated box, or on the edge two flush boxes
/// share, is on the box. It is far below any sensor resolution.
inline constexpr double kBoxBoundaryTolerance_m = 1e-9;

/// An axis-aligned-in-its-own-frame box resting on the floor: a wooden block or step.
struct TerrainBox {
  Eigen::Vector2d center_W{0.0, 0.0};  ///< Centre of the footprint, world frame [m].
  double length_m{0.3};                ///< Side along the box's own x axis [m].
  double width_m{1.0};                 ///< Side along the box's own y axis [m].
  double height_m{0.1};                ///< Top above the floor [m].
  double yaw_rad{0.0};                 ///< Rotation of the box's x axis from world +x [rad].
  /// True when world point (x, y) lies on the footprint (closed boundary, within
  /// kBoxBoundaryTolerance_m).
  bool Covers(const Eigen::Vector2d& p_W) const;
  /// World point `p_W` expressed in the box frame B (origin at the footprint centre, x along
  /// the box's length) [m].
  Eigen::Vector2d ToBoxFrame(const Eigen::Vector2d& p_W) const;
  /// The four footprint corners in the world frame, counter-clockwise, starting at the box's
  /// (-x, -y) corner [m].
  std::array<Eigen::Vector2d, 4> Corners() const;
};

/// A terrain: height z = HeightAt(x, y) of the ground surface [m], exact. Where boxes overlap
/// the height is the highest top among the boxes covering (x, y).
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

/// A floor at `floor_z_m` with `boxes` on it (height = floor + the highest covering box),
/// sampled over `extent`, named `name`. InputError if a box has a non-positive or non-finite
/// size or a negative height, or the extent is empty.
std::unique_ptr<Terrain> MakeBoxTerrain(std::vector<TerrainBox> boxes,
                                        const Eigen::Vector4d& extent, double floor_z_m = 0.0,
                                        const std::string& name = "boxes");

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

/// Parameters of the training terrain (Fig. 7a: wooden blocks of several heights on a floor). The
/// paper shows the blocks only in a photo and gives no sizes; heights of 5 to 20 cm and sides of
/// 0.2 to 0.6 m are chosen so that the robot of Table 1 can stand on and between the blocks.
/// Blocks come in groups placed apart on the floor: a single block, two blocks side by side
/// sharing an edge (a step between two heights), or a smaller, taller block standing inside a
/// larger one (a two-level step). Groups keep `min_gap_m` of flat floor between them.
struct TrainingTerrainSpec {
  std::uint64_t seed{7};                       ///< Same seed, same scene.
  Eigen::Vector4d extent{0.0, 3.0, 0.0, 3.0};  ///< The floor, 3 m x 3 m [m] (Fig. 7).
  int group_count{7};                  ///< Groups tried; a group that finds no room is skipped.
  double min_height_m{0.05};           ///< Lowest block top above the floor [m].
  double max_height_m{0.20};           ///< Highest block top above the floor [m].
  double height_step_m{0.01};          ///< Heights are whole multiples of this [m].
  double min_side_m{0.20};             ///< Shortest block side [m].
  double max_side_m{0.60};             ///< Longest block side [m].
  double min_level_change_m{0.05};     ///< Height difference at an edge two blocks share [m].
  double min_gap_m{0.30};              ///< Flat floor between groups, at least [m].
  double edge_margin_m{0.15};          ///< Flat floor between a block and the extent's edge [m].
  double max_yaw_rad{DegToRad(30.0)};  ///< Largest block yaw; half the groups have yaw 0.
};
/// The training terrain described by `spec`. InputError for inconsistent parameters.
std::unique_ptr<Terrain> MakeTrainingTerrain(const TrainingTerrainSpec& spec);

/// The training terrain like Fig. 7: several wooden blocks 5 to 20 cm high on a 3 m x 3 m floor,
/// placed from `seed` (the same seed gives the same scene); TrainingTerrainSpec defaults.
std::unique_ptr<Terrain> MakeTrainingTerrain(std::uint64_t seed = 7);

/// Rough ground: a sum of smooth Gaussian bumps (one per 0.25 m^2 of extent, widths sigma 0.12 to
/// 0.35 m, signed), seeded, scaled so that the largest |z| on a 1 cm lattice over the extent is
/// `amplitude_m` (between lattice points |z| can exceed it by about 0.1 %). The floor is z = 0;
/// far from the extent the bumps fade to it. InputError for a negative or non-finite amplitude,
/// an empty extent or one larger than 100 m^2.
std::unique_ptr<Terrain> MakeRoughTerrain(std::uint64_t seed = 1, double amplitude_m = 0.05,
                                          const Eigen::Vector4d& extent = {0.0, 3.0, 0.0, 3.0});

/// Makes a scene by name ("flat", "step", "steps", "rough"); InputError for an unknown name.
std::unique_ptr<Terrain> MakeTerrainByName(const std::string& name, std::uint64_t seed = 7);

/// Options for sampling a point cloud from a terrain.
struct SampleOptions {
  double density_per_m2{40000.0};  ///< Expected points per square metre (4 per 1 cm cell).
  double noise_sigma_m{0.0};       ///< Std. dev. of Gaussian noise added to z [m].
  std::uint64_t seed{1};           ///< Seed of the jitter and the noise.
  /// The extent is cut into a lattice of nx x ny equal cells, nx = round(width sqrt(density)),
  /// ny = round(height sqrt(density)); each cell gets one point, uniformly random inside it
  /// (jitter, true) or at its centre (false).
  bool jitter{true};
};
/// Samples points z = HeightAt(x, y) (+ noise) over the terrain's extent: nx * ny points
/// (about density * area), in row-major lattice order (x fastest). The same options give a
/// bit-identical cloud. InputError for a non-positive density, a negative noise sigma or a
/// lattice of more than 2e8 points.
PointCloud SampleTerrain(const Terrain& terrain, const SampleOptions& options = {});

}  // namespace foothold
