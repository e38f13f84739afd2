#pragma once
/// @file
/// Every header of foothold::simulation: the MuJoCo world, the simulated TOF camera and the
/// walking experiment of Section 6.2.
/// Link foothold::simulation (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/simulation/experiment.h"         // IWYU pragma: export
#include "foothold/simulation/failure.h"            // IWYU pragma: export
#include "foothold/simulation/foothold_strategy.h"  // IWYU pragma: export
#include "foothold/simulation/gait.h"               // IWYU pragma: export
#include "foothold/simulation/localisation.h"       // IWYU pragma: export
#include "foothold/simulation/offscreen_render.h"   // IWYU pragma: export
#include "foothold/simulation/robot_figures.h"      // IWYU pragma: export
#include "foothold/simulation/robot_mjcf.h"         // IWYU pragma: export
#include "foothold/simulation/terrain_mjcf.h"       // IWYU pragma: export
#include "foothold/simulation/tof_camera.h"         // IWYU pragma: export
#include "foothold/simulation/tof_scan.h"           // IWYU pragma: export
#include "foothold/simulation/trial.h"              // IWYU pragma: export
#include "foothold/simulation/walk_figures.h"       // IWYU pragma: export
#include "foothold/simulation/walk_files.h"         // IWYU pragma: export
#include "foothold/simulation/walk_map.h"           // IWYU pragma: export
#include "foothold/simulation/world.h"              // IWYU pragma: export
