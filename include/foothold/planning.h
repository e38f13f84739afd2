#pragma once
/// @file
/// Every header of foothold::planning: the feature vector of a candidate (Section 4), the per-leg
/// cost W^T xi (Eq. 21-22) or a boosted tree ensemble's, foothold selection around the default
/// footholds (Section 6.1), the leg check and the leg and stance features. Link foothold::planning
/// (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/planning/body_fit.h"           // IWYU pragma: export
#include "foothold/planning/checked_selection.h"  // IWYU pragma: export
#include "foothold/planning/cost_weights.h"       // IWYU pragma: export
#include "foothold/planning/feature_set.h"        // IWYU pragma: export
#include "foothold/planning/feature_vector.h"     // IWYU pragma: export
#include "foothold/planning/foothold_selector.h"  // IWYU pragma: export
#include "foothold/planning/leg_check.h"          // IWYU pragma: export
#include "foothold/planning/leg_features.h"       // IWYU pragma: export
#include "foothold/planning/map_layers.h"         // IWYU pragma: export
#include "foothold/planning/region_features.h"    // IWYU pragma: export
#include "foothold/planning/tree_ensemble.h"      // IWYU pragma: export
