#pragma once
/// @file
/// The failure causes of a walking trial (Section 6.2 of the paper: "stepping on the edge of the
/// step, which will lead to the foot sliding" and "collisions between the leg and step", plus a
/// fall and being stuck) and the monitor that watches the simulated world for them.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/leg.h"
#include "foothold/simulation/world.h"

namespace foothold {

/// Why a trial ended before its goal.
enum class FailureCause {
  kNone,       ///< No failure: the robot crossed the step.
  kEdge,       ///< A stance foot slid, or rests across an edge (paper Fig. 16a).
  kCollision,  ///< A rod, thigh, shank or the trunk touched the step (paper Fig. 16b), or a
               ///< swinging foot struck it before its descent.
  kFall,       ///< The trunk tilted beyond the limit or sank too low.
  kStuck,      ///< Time limit, no reachable foothold, or a foot that found no ground.
};

/// The four failure causes in report order (edge, collision, fall, stuck).
inline constexpr std::array<FailureCause, 4> kFailureCauses{
    FailureCause::kEdge, FailureCause::kCollision, FailureCause::kFall, FailureCause::kStuck};

/// The names of the FailureCause values, one per value, in the order messages list them.
inline constexpr EnumNameTable<FailureCause, 5> kFailureCauseNames{
    {{FailureCause::kNone, "none"},
     {FailureCause::kEdge, "edge"},
     {FailureCause::kCollision, "collision"},
     {FailureCause::kFall, "fall"},
     {FailureCause::kStuck, "stuck"}}};

/// "none", "edge", "collision", "fall" or "stuck".
std::string_view FailureCauseName(FailureCause cause);

/// Thresholds of the failure definitions (docs/EXPERIMENT.md gives the reasons).
struct FailureThresholds {
  /// A stance foot slides when its sphere centre moves more than this horizontally from where it
  /// was at touchdown [m]: one radius of the paper's 3 cm foot (a URDF robot's: its own foot
  /// radius, TrialOptionsForRobot). On flat ground the gait's own foot roll stays far below it.
  double slide_limit_m{0.03};
  /// A stance foot rests across an edge when a contact carrying at least edge_min_force_N has a
  /// normal tilted more than this from the vertical [deg] (a sphere on an edge is pushed along
  /// the line from the edge to its centre; 30 deg means the centre is half a radius past it).
  double edge_normal_tilt_deg{30.0};
  double edge_min_force_N{50.0};
  /// The trunk falls when its roll or pitch exceeds this [deg] (the task's limit; the paper's
  /// Fig. 14 stays within +-2 deg) ...
  double fall_tilt_deg{10.0};
  /// ... or when its centre sinks this far below the planned height [m].
  double fall_drop_m{0.10};
  /// A collision is a contact of a rod, thigh, shank or the trunk carrying at least this normal
  /// force [N] (a grazing touch without force is not one) ...
  double collision_min_force_N{5.0};
  /// ... except on the shank's last ankle_length_m next to the foot sphere (its ankle: within
  /// foot_radius + ankle_length_m of the sphere's centre), which counts as the foot [m]. The
  /// shank capsule (radius 2.5 cm) ends at the centre of the 3 cm foot sphere, so a loaded foot
  /// that sinks 5 mm into the soft contact would otherwise "collide" with the ground it stands on.
  double ankle_length_m{0.01};
  /// The trial is stuck when the goal is not reached within this simulated time [s].
  double time_limit_s{150.0};

  /// Throws InputError naming the field when a value is out of its domain.
  void Validate() const;
};

/// One failure.
struct Failure {
  FailureCause cause{FailureCause::kNone};
  double time_s{0.0};      ///< Simulated time of detection [s].
  std::optional<Leg> leg;  ///< The leg involved, if any.
  std::string detail;      ///< One phrase, e.g. "RF shank touched terrain_box0".
};

/// Roll and pitch of a trunk orientation [rad] (Z-Y-X Euler angles about the world axes: yaw,
/// then pitch about the new y, then roll about the new x).
Eigen::Vector2d RollPitch(const Eigen::Matrix3d& R_W_B);

/// Watches the world every physics step for a fall, a leg-terrain collision and a sliding or
/// edge-resting stance foot. The monitor is told when each foot starts and ends its stance.
class FailureMonitor {
 public:
  /// `world` tells which terrain geoms are the step's boxes (World::TerrainBoxGeoms; the floor is
  /// not one).
  FailureMonitor(const World& world, const FailureThresholds& thresholds);

  /// Starts the stance of `leg` now: the foot's sphere centre is the reference for sliding.
  void BeginStance(const World& world, Leg leg);
  /// Ends the stance of `leg` (it is about to be lifted).
  void EndStance(Leg leg);
  /// True while `leg` is in stance.
  bool in_stance(Leg leg) const { return stance_[leg]; }
  /// Largest horizontal slide of any stance foot so far [m].
  double max_slide_m() const { return max_slide_m_; }

  /// Checks the current state. `planned_body_z_W` is the controller's planned body height [m],
  /// `planned_roll_pitch_rad` its planned roll and pitch [rad] (zero for a level trunk): a fall
  /// is a tilt of more than fall_tilt_deg away from the plan. Fall first, then collision, then
  /// edge. Reuses `contacts` as scratch.
  std::optional<Failure> Check(const World& world, double planned_body_z_W,
                               const Eigen::Vector2d& planned_roll_pitch_rad,
                               std::vector<RobotContact>* contacts);

  /// True for a foot contact, or a shank contact at the ankle (see FailureThresholds).
  bool IsFootContact(const World& world, const RobotContact& c) const;
  /// True when `geom` is one of the step's boxes.
  bool IsStepGeom(int geom) const;

 private:
  FailureThresholds thresholds_;
  std::vector<int> step_geoms_;
  PerLeg<bool> stance_{false, false, false, false};
  PerLeg<Eigen::Vector3d> stance_center_W_{};
  double max_slide_m_{0.0};
};

}  // namespace foothold
