#pragma once
/// @file
/// Every header of foothold::sim: the MuJoCo world and the simulated TOF camera.
/// Link foothold::sim (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/sim/offscreen_render.h"  // IWYU pragma: export
#include "foothold/sim/robot_mjcf.h"        // IWYU pragma: export
#include "foothold/sim/terrain_mjcf.h"      // IWYU pragma: export
#include "foothold/sim/tof_camera.h"        // IWYU pragma: export
#include "foothold/sim/tof_scan.h"          // IWYU pragma: export
#include "foothold/sim/world.h"             // IWYU pragma: export
