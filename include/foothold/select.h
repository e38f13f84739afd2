#pragma once
/// @file
/// Every header of foothold::select: foothold selection around the default footholds (Section 6.1),
/// the leg check and the leg and stance features. Link foothold::select (docs/ARCHITECTURE.md,
/// "Dependencies").

#include "foothold/select/checked_selection.h"  // IWYU pragma: export
#include "foothold/select/foothold_selector.h"  // IWYU pragma: export
#include "foothold/select/leg_check.h"          // IWYU pragma: export
#include "foothold/select/leg_features.h"       // IWYU pragma: export
#include "foothold/select/map_layers.h"         // IWYU pragma: export
