#pragma once
/// @file
/// Every header of foothold::walk: the walking experiment of Section 6.2.
/// Link foothold::walk (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/walk/experiment.h"         // IWYU pragma: export
#include "foothold/walk/failure.h"            // IWYU pragma: export
#include "foothold/walk/foothold_strategy.h"  // IWYU pragma: export
#include "foothold/walk/gait.h"               // IWYU pragma: export
#include "foothold/walk/localisation.h"       // IWYU pragma: export
#include "foothold/walk/robot_figures.h"      // IWYU pragma: export
#include "foothold/walk/trial.h"              // IWYU pragma: export
#include "foothold/walk/walk_figures.h"       // IWYU pragma: export
#include "foothold/walk/walk_files.h"         // IWYU pragma: export
#include "foothold/walk/walk_map.h"           // IWYU pragma: export
