#pragma once
/// @file
/// Every header of foothold::robot: the robot model, leg kinematics and default footholds (Section
/// 2), and robots read from a URDF.
/// Link foothold::robot (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/robot/default_footholds.h"  // IWYU pragma: export
#include "foothold/robot/kinematics.h"         // IWYU pragma: export
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/leg_shapes.h"       // IWYU pragma: export
#include "foothold/robot/paper_urdf.h"       // IWYU pragma: export
#include "foothold/robot/robot_model.h"      // IWYU pragma: export
#include "foothold/robot/robot_summary.h"    // IWYU pragma: export
#include "foothold/robot/serial_leg.h"       // IWYU pragma: export
#include "foothold/robot/stance_proposal.h"  // IWYU pragma: export
#include "foothold/robot/urdf_robot.h"       // IWYU pragma: export
