#pragma once
/// @file
/// A stance for a robot known only from its URDF (docs/ROBOT.md, "A stance from the URDF
/// alone"): joint angles per leg that put each foot under its hip, the knee bent to the side the
/// joint limits allow, and the body height these angles give. `foothold robot R --stance-out
/// FILE` writes it as a stance file for the user to edit; fk and ik use it when a URDF has no
/// stance file beside it.

#include <array>
#include <string>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

struct UrdfRobot;

/// Share of a leg's longest reach (the most its knee can stretch within its limits, measured
/// from the hip-flexion axis to the foot sphere's centre) at which the proposal puts the foot
/// under that axis: 0.8 keeps the knee bent away from the straight-leg singularity and leaves a
/// fifth of the reach to step down, as a standing quadruped does.
inline constexpr double kStanceReachFraction = 0.8;

/// What ProposeStance chose for one leg.
struct ProposedLeg {
  JointAngles q;              ///< The joint angles [rad].
  double depth_m{0.0};        ///< The foot sphere's centre below the hip-flexion axis [m].
  double longest_reach_m{0};  ///< The leg's longest reach within its knee limits [m].
  bool knee_inward{false};    ///< The knee points towards the body's centre (front-back).
  bool knee_choice{false};    ///< Both knee directions were within the limits.
};

/// A proposed stance: one ProposedLeg per leg (LegIndex order).
struct StanceProposal {
  std::array<ProposedLeg, 4> legs;
  /// How the rule was applied, one sentence each (e.g. which joint limits decided a knee).
  std::vector<std::string> notes;
};

/// Proposes the stance of `robot`, whose legs are read (their nominal angles unused): for each
/// leg, the abduction joint at the angle nearest 0 within its limits; the foot under the
/// hip-flexion joint's axis at kStanceReachFraction of its longest reach; of the inverse
/// kinematics' solutions within the limits, the one whose knee points towards the body's centre
/// along x (both directions allowed), else the one the limits allow. Throws InputError naming
/// `what` and the leg's joints when a leg cannot put its foot under its hip within its limits
/// (it cannot reach the ground in any stance) or no solution lies within them.
StanceProposal ProposeStance(const UrdfRobot& robot, const std::string& what);

/// The stance file text (YAML, docs/ROBOT.md "The stance file") of `robot` with its current
/// nominal angles, naming its URDF by `urdf_reference` (a path relative to the stance file), with
/// a comment saying it was proposed and by which rule.
std::string StanceFileText(const UrdfRobot& robot, const std::string& urdf_reference);

}  // namespace foothold
