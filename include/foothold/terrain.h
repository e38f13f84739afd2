#pragma once
/// @file
/// Every header of foothold::terrain: analytic terrain scenes with exact heights.
/// Link foothold::terrain (docs/ARCHITECTURE.md, "Dependencies").

#include "foothold/terrain/terrain.h"  // IWYU pragma: export
