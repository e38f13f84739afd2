#pragma once
/// @file
/// Every public header of foothold, one include per layer (foothold/<layer>.h).
/// The headers need only Eigen and nlohmann-json; what a program links is chosen by the
/// foothold::<layer> targets it links (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/base.h"            // IWYU pragma: export
#include "foothold/io.h"              // IWYU pragma: export
#include "foothold/io/recording.h"    // IWYU pragma: export
#include "foothold/learning.h"        // IWYU pragma: export
#include "foothold/learning/label.h"  // IWYU pragma: export
#include "foothold/output.h"          // IWYU pragma: export
#include "foothold/perception.h"      // IWYU pragma: export
#include "foothold/planning.h"        // IWYU pragma: export
#include "foothold/robot.h"           // IWYU pragma: export
#include "foothold/simulation.h"      // IWYU pragma: export
#include "foothold/studies.h"         // IWYU pragma: export
#include "foothold/terrain.h"         // IWYU pragma: export
