#pragma once
/// @file
/// Every public header of foothold, one include per component (foothold/<component>.h). The
/// headers need only Eigen and nlohmann-json; what a program links is chosen by the
/// foothold::<component> targets it links (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/core.h"      // IWYU pragma: export
#include "foothold/cost.h"      // IWYU pragma: export
#include "foothold/expert.h"    // IWYU pragma: export
#include "foothold/features.h"  // IWYU pragma: export
#include "foothold/io.h"        // IWYU pragma: export
#include "foothold/label.h"     // IWYU pragma: export
#include "foothold/learn.h"     // IWYU pragma: export
#include "foothold/map.h"       // IWYU pragma: export
#include "foothold/report.h"    // IWYU pragma: export
#include "foothold/robot.h"     // IWYU pragma: export
#include "foothold/select.h"    // IWYU pragma: export
#include "foothold/sim.h"       // IWYU pragma: export
#include "foothold/terrain.h"   // IWYU pragma: export
#include "foothold/walk.h"      // IWYU pragma: export
