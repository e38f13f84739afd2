#pragma once
/// @file
/// The paper's kinematics written as a URDF and a stance file (docs/ROBOT.md, "The paper's robot
/// as a URDF"): a robot of the Eq. 1 type is one URDF robot among others. The shipped
/// data/robots/paper.urdf and paper.stance.yaml are these texts for RobotModel::Paper().

#include <string>

#include "foothold/robot/robot_model.h"

namespace foothold {

/// The URDF of a robot of the paper's kinematics (Tables 1-3): a root link "body" (the trunk box
/// 2a x 2b), and per leg LF, RF, LB, RB the revolute joints <LEG>_alpha (side-sway, about the
/// body's long axis at the hip (+-a, +-b, 0)), <LEG>_beta (hip, c below it) and <LEG>_gamma (knee,
/// d further), a fixed joint to the leaf link <LEG>_foot at the foot point of Eq. 1 (e further),
/// limits of Table 2; the collision shapes are the leg model's capsules as cylinders (radii
/// rod_radius, thigh_radius, shank_radius) and the foot sphere (foot_radius), placed on the shank
/// so that in the default stance (DefaultStanceIk) its centre lies foot_radius above the foot
/// point; masses are the simulated robot's (docs/SIMULATION.md). At every joint angle the foot
/// link's origin is Eq. 1's foot point. Throws InputError for an invalid model or one that cannot
/// reach its default stance.
std::string PaperUrdf(const RobotModel& model);

/// The stance file of PaperUrdf: `urdf_file` (the URDF's file name, relative to the stance
/// file), body_height, the default stance's joint angles and the default footholds of Eq. 4.
std::string PaperStance(const RobotModel& model, const std::string& urdf_file);

}  // namespace foothold
