#pragma once
/// @file
/// Every header of foothold::cost: the per-leg cost weights W and the cost W^T xi (Eq. 21-22).
/// Link foothold::cost (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/cost/cost_weights.h"  // IWYU pragma: export
