#pragma once
/// @file
/// The simulated world: the robot (robot_mjcf.h) standing in a terrain scene (terrain_mjcf.h),
/// compiled once into a constant MuJoCo model with one reusable workspace (MuJoCo's mjModel +
/// mjData), so a control loop can set joint targets, step and read contacts without allocating.
///
/// Frames: W is the world (z up, gravity -z); B is the trunk's body frame (origin at the body
/// centre O_c, x forward, y left, z up), the frame of kinematics.h. MuJoCo is linked privately:
/// this header does not include it, and the walk asks the World the questions below instead of
/// reading MuJoCo's structs (only the library's own MuJoCo code reaches them, through the private
/// src/simulation/world_mujoco.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/robot_mjcf.h"
#include "foothold/simulation/terrain_mjcf.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

namespace internal {
struct WorldMujoco;
}  // namespace internal

/// Joint angles of the four legs, in kAllLegs order (LF, RF, LB, RB) [rad].
using LegJointArray = std::array<JointAngles, 4>;

/// Everything the world is built from besides the robot model and the terrain.
struct WorldOptions {
  /// Physics time step [s]. 1 ms resolves the stiff hydraulic servos (docs/SIMULATION.md).
  double timestep_s{0.001};
  /// MuJoCo's stack for one step, in mjtNums (MJCF `size/nstack`); 0 keeps MuJoCo's own size.
  /// At most kMaxStackMjtNums. Too small a stack makes MuJoCo raise an error (MujocoError).
  int stack_mjtnums{0};
  RobotSimParams robot;
  TerrainMjcfOptions terrain;
};

/// Largest WorldOptions::stack_mjtnums: 2^27 mjtNums = 1 GiB.
inline constexpr int kMaxStackMjtNums = 1 << 27;

/// An error MuJoCo raised (mju_error) inside a World call, e.g. a stack overflow. The World
/// stays usable after Reset(). World::Step() reports it as a failed step instead.
class MujocoError : public std::runtime_error {
 public:
  explicit MujocoError(const std::string& message) : std::runtime_error(message) {}
};

/// The robot geoms that can touch the terrain.
enum class RobotPart { kTrunk, kRod, kThigh, kShank, kFoot };

/// The names of the RobotPart values, one per value, in the order messages list them.
inline constexpr EnumNameTable<RobotPart, 5> kRobotPartNames{{{RobotPart::kTrunk, "trunk"},
                                                              {RobotPart::kRod, "rod"},
                                                              {RobotPart::kThigh, "thigh"},
                                                              {RobotPart::kShank, "shank"},
                                                              {RobotPart::kFoot, "foot"}}};

/// "trunk", "rod", "thigh", "shank" or "foot".
std::string_view RobotPartName(RobotPart part);

/// One contact between a robot geom and a terrain geom.
struct RobotContact {
  RobotPart part{RobotPart::kFoot};   ///< Which robot geom.
  std::optional<Leg> leg;             ///< Its leg; nullopt for the trunk.
  int terrain_geom{-1};               ///< MuJoCo id of the terrain geom (World::GeomName).
  Eigen::Vector3d p_W{0, 0, 0};       ///< Contact point, world frame [m].
  Eigen::Vector3d normal_W{0, 0, 1};  ///< Unit contact normal, from the terrain into the robot.
  double normal_force_N{0.0};         ///< Normal force the terrain exerts on the robot [N] (>= 0).
  double distance_m{0.0};             ///< Signed distance; negative is penetration [m].
};

/// Where a ray met the terrain.
struct TerrainRayHit {
  double distance_m{0.0};             ///< Distance along the unit ray direction [m].
  Eigen::Vector3d p_W{0, 0, 0};       ///< Hit point, world frame [m].
  Eigen::Vector3d normal_W{0, 0, 1};  ///< Unit surface normal of the hit face, facing the ray.
  int geom{-1};                       ///< MuJoCo id of the terrain geom hit.
};

/// A robot in a terrain, simulated by MuJoCo. Not copyable; movable (a moved-from World may only
/// be destroyed or assigned to). One World may be used from one thread at a time; const methods
/// only read, so several threads may cast rays at once while nobody steps.
class World {
 public:
  /// Builds and compiles the scene: the robot of `robot` (Validate()d) in `terrain`, the trunk at
  /// its MJCF reference pose (level, at the origin, body_height up) with every leg in the
  /// default stance. Throws InputError for an invalid model or option; InternalError if MuJoCo
  /// rejects the generated MJCF (a bug).
  World(const RobotModel& robot, const Terrain& terrain, const WorldOptions& options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotModel& robot() const { return robot_; }
  const WorldOptions& options() const { return options_; }
  /// How the terrain was converted.
  const TerrainMjcf& terrain_mjcf() const { return terrain_mjcf_; }
  /// The complete MJCF text that was compiled (for inspection or for MuJoCo's viewer).
  const std::string& mjcf() const { return mjcf_; }
  /// The default stance of every leg (the joints' MJCF reference angles) [rad].
  const LegJointArray& stance_joints() const { return stance_joints_; }

  // ------------------------------------------------------------------------------------------
  // State.

  /// Back to the initial state (time 0, trunk at the reference pose, default stance, targets
  /// equal to the stance, no velocity).
  void Reset();
  /// Places the trunk: X_W_B is the pose of the body frame B in W. Zeroes the trunk's velocity.
  void SetBasePose(const Eigen::Isometry3d& X_W_B);
  /// Sets every joint angle (and its servo target) to `q` and zeroes the joint velocities.
  /// Throws InputError naming the leg when an angle is outside Table 2's range or not finite.
  void SetJointPositions(const LegJointArray& q);
  /// Sets the position servo targets of all legs (what a controller does every control step).
  /// Throws InputError naming the leg when a target is outside Table 2's range or not finite
  /// (MuJoCo would silently clamp it).
  void SetJointTargets(const LegJointArray& q_target);
  /// Sets the servo targets of one leg; same checks.
  void SetLegJointTargets(Leg leg, const JointAngles& q_target);

  /// Advances the simulation by `steps` time steps. Returns false (and stops early) if MuJoCo
  /// reported an instability (a NaN or huge value in position, velocity or acceleration, after
  /// which MuJoCo resets the state) or a full contact/constraint buffer (after which it drops
  /// contacts), or raised an error (MujocoError, e.g. a stack overflow): the caller must treat
  /// the run as failed; last_warning() says what happened. After an error, call Reset().
  [[nodiscard]] bool Step(int steps = 1);
  /// The last MuJoCo warning met by Step (empty when none).
  const std::string& last_warning() const { return last_warning_; }

  /// Simulated time [s].
  double time_s() const;

  // ------------------------------------------------------------------------------------------
  // Reading.

  /// Pose of the trunk's body frame B in W.
  Eigen::Isometry3d BasePose() const;
  /// Linear velocity of the trunk's origin in W [m/s].
  Eigen::Vector3d BaseLinearVelocity() const;
  /// Current joint angles [rad].
  LegJointArray JointPositions() const;
  /// Current servo targets [rad].
  LegJointArray JointTargets() const;
  /// Servo torques of the last step, in kAllLegs order, (alpha, beta, gamma) per leg [N m].
  std::array<Eigen::Vector3d, 4> JointTorques() const;
  /// The foot point of `leg` in W [m]: for the paper's kinematics the Eq. 1 foot point (MuJoCo
  /// site "<leg>_foot"); for a URDF robot FootInBody's point, foot_radius below the foot
  /// sphere's centre along body z (the site marks it in the default stance only).
  Eigen::Vector3d FootPosition(Leg leg) const;
  /// Centre of `leg`'s foot sphere in W [m].
  Eigen::Vector3d FootSphereCenter(Leg leg) const;
  /// Total mass of the robot as compiled [kg].
  double RobotMassKg() const;
  /// Centre of mass of the whole robot in W [m], as of the last forward pass (the start of the
  /// last step).
  Eigen::Vector3d RobotCenterOfMass() const;
  /// Centre of mass of the whole robot in W [m] with its trunk at `X_W_B` and its joints at `q`,
  /// computed on a copy of the model's state: the simulation is left as it is.
  Eigen::Vector3d CenterOfMassAt(const Eigen::Isometry3d& X_W_B, const LegJointArray& q) const;

  /// All current robot-terrain contacts; clears `out` and refills it (reusing its capacity).
  void CollectContacts(std::vector<RobotContact>* out) const;
  /// All current robot-terrain contacts (allocates; CollectContacts does not).
  std::vector<RobotContact> Contacts() const;
  /// True for each leg (kAllLegs order) whose foot sphere touches the terrain.
  std::array<bool, 4> FeetInContact() const;
  /// True when a rod, thigh, shank or the trunk touches the terrain (a leg-terrain collision).
  bool AnyNonFootContact() const;

  // ------------------------------------------------------------------------------------------
  // Rays.

  /// Casts a ray from p_W along dir_W (need not be unit) against the terrain geoms only (geom
  /// group kTerrainGeomGroup; the robot is invisible to it). nullopt when it hits nothing.
  std::optional<TerrainRayHit> CastTerrainRay(const Eigen::Vector3d& p_W,
                                              const Eigen::Vector3d& dir_W) const;

  /// Name of MuJoCo geom `geom` (e.g. "terrain_box0", "LF_shank").
  std::string GeomName(int geom) const;
  /// MuJoCo ids of the terrain geoms that are boxes of the Terrain (Terrain::boxes(), e.g. the
  /// step), ascending; not the floor, the height field or the floor boxes around it.
  std::vector<int> TerrainBoxGeoms() const;

 private:
  friend struct internal::WorldMujoco;
  struct Impl;
  void CheckTargets(const LegJointArray& q, const char* what) const;

  RobotModel robot_;
  WorldOptions options_;
  TerrainMjcf terrain_mjcf_;
  std::string mjcf_;
  LegJointArray stance_joints_{};
  std::string last_warning_;
  std::unique_ptr<Impl> impl_;
};

/// The full scene MJCF World compiles (without the height field data, which is set after
/// compiling): robot, terrain, options.
std::string MakeSceneMjcf(const RobotMjcf& robot, const TerrainMjcf& terrain,
                          const WorldOptions& options);

/// The pose X_W_B of a level trunk at planar pose `pose` (centre, heading) and height
/// `body_z_W` of the body centre in W.
Eigen::Isometry3d LevelBasePose(const BodyPose2& pose, double body_z_W);

}  // namespace foothold
